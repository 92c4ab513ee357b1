//! The Controller trait an algorithm implements, and what it is told at start.

use trisearch_lattice::{Grid, VertexIndex};

use crate::algorithm_params::{ParamSpec, ParamValues, param_value};

use crate::observation::{Command, Observation, OdometryPose, Outgoing, Received, RobotId};

/// What the team is asked to do (mirrors the world file's `mission`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MissionKind {
    Explore,
    Targets,
    Patrol,
}

/// What a robot knows about itself and its task when it starts: its own specification and
/// the mission parameters, never the world.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerContext {
    pub id: RobotId,
    /// Seed of this robot's own random stream (derived from the world seed and the id).
    pub seed: u64,
    pub tick_s: f64,
    pub radius_m: f64,
    pub wheel_base_m: f64,
    pub max_speed_m_s: f64,
    pub max_turn_rate_rad_s: f64,
    pub sonar_min_range_m: f64,
    pub sonar_max_range_m: f64,
    pub comm_range_m: f64,
    pub grid_side_m: f64,
    pub sensing_range_m: f64,
    pub mission: MissionKind,
    /// Number of targets to find (mission `targets`), 0 otherwise.
    pub targets_total: u32,
    /// The pieces of `trisearch` to leave out (`--without`; empty for the full variant and
    /// for every other algorithm).
    pub pieces_without: &'static [&'static str],
    /// The algorithm's tunables as the run sets them (checked against its declaration;
    /// read them with [`ControllerContext::param`]).
    pub params: ParamValues,
}

impl ControllerContext {
    /// A Pioneer 3DX on the paper's settings (r = 2 m, r_c = 10 m, 0.4 m/s, 100 °/s, sonar
    /// 0.1–5 m, r_s = r/√3, explore): what a robot configured by hand, or a test, starts from.
    pub fn pioneer(id: RobotId, seed: u64) -> ControllerContext {
        ControllerContext {
            id,
            seed,
            tick_s: 0.1,
            radius_m: 0.25,
            wheel_base_m: 0.33,
            max_speed_m_s: 0.4,
            max_turn_rate_rad_s: 100f64.to_radians(),
            sonar_min_range_m: 0.1,
            sonar_max_range_m: 5.0,
            comm_range_m: 10.0,
            grid_side_m: 2.0,
            sensing_range_m: 2.0 / 3f64.sqrt(),
            mission: MissionKind::Explore,
            targets_total: 0,
            pieces_without: &[],
            params: &[],
        }
    }

    /// The value the run gives the tunable `spec`, or its default.
    pub fn param(&self, spec: &ParamSpec) -> f64 {
        param_value(self.params, spec)
    }
}

/// One tick's reply of a controller: what to drive and what to broadcast.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Reply {
    pub command: Command,
    pub outbox: Vec<Outgoing>,
}

/// Where a robot is in the paper's two stages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Phase {
    /// Stage 1: agreeing on the common grid (rules (1), (2)).
    #[default]
    Consensus,
    /// Stage 2: visiting vertices (rules (4), (5)).
    Search,
    /// Nothing left to do: no unvisited vertex in its map (explore) or every target known
    /// to be found (targets).
    Finished,
}

/// What a controller reports to the simulator after each tick, for the run's end condition
/// and its summary. Other robots never see it: it is the experimenter's view, like a log
/// line, not a channel between robots.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Telemetry {
    pub phase: Phase,
    /// The tick at which this robot ended stage 1.
    pub consensus_done_tick: Option<u64>,
    /// The robot's grid, in its own odometry frame (the simulator maps it to the world with
    /// the robot's true start pose, to count distinct grids).
    pub grid: Option<Grid>,
    /// Vertices in the robot's map, and how many of them it knows visited.
    pub map_vertices: u32,
    pub map_visited: u32,
    /// Targets the robot knows to be found (by itself or by the team).
    pub targets_known: u32,
    /// Where the robot believes it is, in its own odometry frame, when it estimates its
    /// pose otherwise than by raw odometry (localisation, calibration). None: its belief
    /// is the odometry pose of its observation (the simulator records that instead).
    pub belief: Option<OdometryPose>,
    /// The digest of the robot's topological map (`TopoMap::digest`: equal maps, equal
    /// digests), so that the experimenter can tell when the team's maps agree (the stress
    /// campaign's map convergence); 0 for controllers without a map.
    pub map_digest: u64,
    /// During stage 1, the robot's current consensus value: θ and q of rule (1) as a grid in
    /// its own odometry frame, so that the experimenter can check the consensus (the stress
    /// campaign: values stay within the initial ones' range, disagreement never grows).
    /// None outside stage 1 and for controllers without a consensus.
    pub consensus: Option<Grid>,
}

/// Something a controller did that the experimenter's log (`events.jsonl`) should show.
/// Like [`Telemetry`], never seen by other robots. The scheduler collects them after each
/// step with the tick and the robot, so the log is ordered by (tick, robot, order emitted).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ControllerEvent {
    /// The robot stopped trying to reach `vertex` (an index of its current grid, the one
    /// in its telemetry) and left it unvisited, for `reason`.
    VertexGivenUp {
        vertex: VertexIndex,
        reason: GiveUpReason,
    },
}

/// Why a robot gave up a vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum GiveUpReason {
    /// Its own sonar shows a wall where the robot would stand on the vertex.
    Walled,
    /// The trip took, or would take, longer than its time budget (the paper's ET rule,
    /// also when foreseen from the way left or when the way stopped getting shorter).
    OverBudget,
    /// No way to the vertex is known.
    Unreachable,
}

impl GiveUpReason {
    /// The reason as written in the event log.
    pub fn name(self) -> &'static str {
        match self {
            GiveUpReason::Walled => "walled",
            GiveUpReason::OverBudget => "over_budget",
            GiveUpReason::Unreachable => "unreachable",
        }
    }
}

/// An algorithm driving one robot. It runs on its own thread and owns all its state.
pub trait Controller: Send {
    /// One control tick: read the observation and the packets delivered this tick, return
    /// the drive command and the broadcasts.
    fn step(&mut self, observation: &Observation, inbox: &[Received]) -> Reply;

    /// The robot's progress after the last step. Controllers without stages (the
    /// baselines) report the default: consensus never reached, nothing mapped.
    fn telemetry(&self) -> Telemetry {
        Telemetry::default()
    }

    /// The events of the last step, oldest first; the scheduler calls it once after each
    /// step. Controllers with nothing to log keep the default (none).
    fn drain_events(&mut self) -> Vec<ControllerEvent> {
        Vec::new()
    }
}

/// Builds a controller for one robot.
pub type ControllerFactory = fn(&ControllerContext) -> Box<dyn Controller>;
