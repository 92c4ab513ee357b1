//! What a robot senses each tick and what it commands back.

/// A robot's id, 0-based, as the radio and the range-and-bearing sensor report it.
pub type RobotId = u32;

/// A pose in the robot's own odometry frame (origin and x-axis = its start pose).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OdometryPose {
    pub x_m: f64,
    pub y_m: f64,
    pub heading_rad: f64,
}

/// One sonar transducer's reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarReading {
    /// Transducer direction in the body frame, radians, counter-clockwise from forward.
    pub bearing_rad: f64,
    /// Measured range, metres, within [min, max]; `max_range_m` when nothing echoed.
    pub range_m: f64,
}

/// A neighbour seen by the range-and-bearing sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeighbourReading {
    pub id: RobotId,
    pub range_m: f64,
    /// Bearing in this robot's body frame, radians, in (-π, π].
    pub bearing_rad: f64,
}

/// A target within sensing range (and line of sight).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetReading {
    /// The target's id (targets carry a marker a robot can read).
    pub id: u32,
    pub range_m: f64,
    pub bearing_rad: f64,
}

/// Everything a controller gets in one tick; never a global pose.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Observation {
    /// Tick counter since the start of the run.
    pub tick: u64,
    /// Length of one tick, seconds (0.1, the ARIA cycle).
    pub tick_s: f64,
    /// Odometry pose estimate in the robot's own frame.
    pub odometry: OdometryPose,
    /// Sonar readings, in transducer order.
    pub sonar: Vec<SonarReading>,
    /// Robots within communication range.
    pub neighbours: Vec<NeighbourReading>,
    /// Targets within sensing range.
    pub targets: Vec<TargetReading>,
}

/// A packet the medium delivered this tick: the sender's id and the payload bytes exactly as
/// the sender encoded them (corrupted packets are never delivered).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Received {
    pub from: RobotId,
    pub payload: Vec<u8>,
}

/// A broadcast the controller asks the radio to send: payload bytes, encoded by the controller.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outgoing {
    pub payload: Vec<u8>,
}

/// A drive set-point: forward speed and turn rate. The body follows with its acceleration
/// and speed limits.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    pub linear_m_s: f64,
    pub angular_rad_s: f64,
}

impl Command {
    pub const STOP: Command = Command {
        linear_m_s: 0.0,
        angular_rad_s: 0.0,
    };

    /// A command from wheel speeds of a differential drive with the given wheel base.
    pub fn from_wheels(left_m_s: f64, right_m_s: f64, wheel_base_m: f64) -> Command {
        Command {
            linear_m_s: 0.5 * (left_m_s + right_m_s),
            angular_rad_s: (right_m_s - left_m_s) / wheel_base_m,
        }
    }
}
