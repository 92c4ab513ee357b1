//! Fault injection: crashes (scheduled or at random), stuck wheels, a mute radio, sonar
//! dropouts and extra odometry noise. The plan comes from the world's `faults` section; the
//! random crashes draw from the run's own fault stream, in robot-id order each tick, so a
//! seed gives the same faults every time. Every fault is recorded when it takes effect.

use rand::RngExt;
use rand_pcg::Pcg64;
use serde::Serialize;
use trisearch_control::RobotId;
use trisearch_world::spec::FaultsSpec;

/// What kind of fault happened.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// Stops moving and talking for good.
    Crash,
    /// Crashed at random (from `crash_rate_per_h`).
    RandomCrash,
    /// Wheels stop; the radio keeps talking.
    Stuck,
    /// Radio goes silent; the robot keeps moving.
    Mute,
    SonarDropoutStart,
    SonarDropoutEnd,
    /// Odometry noise multiplied from now on.
    OdometryNoise,
    /// The controller panicked; the robot stops where it is.
    ControllerPanic,
}

/// A fault as it happened.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultEvent {
    pub time_s: f64,
    pub robot: RobotId,
    pub kind: FaultKind,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detail: Option<String>,
}

/// The state of every robot's faults during a run.
#[derive(Debug)]
pub struct Faults {
    spec: FaultsSpec,
    tick_s: f64,
    rng: Pcg64,
    crashed: Vec<bool>,
    stuck: Vec<bool>,
    muted: Vec<bool>,
    sonar_out: Vec<bool>,
    odometry_factor: Vec<f64>,
    events: Vec<FaultEvent>,
}

impl Faults {
    pub fn new(spec: &FaultsSpec, robot_count: usize, tick_s: f64, rng: Pcg64) -> Faults {
        Faults {
            spec: spec.clone(),
            tick_s,
            rng,
            crashed: vec![false; robot_count],
            stuck: vec![false; robot_count],
            muted: vec![false; robot_count],
            sonar_out: vec![false; robot_count],
            odometry_factor: vec![1.0; robot_count],
            events: Vec::new(),
        }
    }

    /// Applies every fault due in tick `tick` (time `tick · tick_s`); returns the robots
    /// that crashed in this tick.
    pub fn begin_tick(&mut self, tick: u64) -> Vec<RobotId> {
        let t_s = tick as f64 * self.tick_s;
        let tick_s = self.tick_s;
        let due = |at_s: f64| at_s <= t_s && t_s < at_s + tick_s;
        let mut crashed_now = Vec::new();
        for crash in self.spec.crashes.clone() {
            if due(crash.at_s) && self.set(crash.robot, t_s, FaultKind::Crash, None) {
                crashed_now.push(crash.robot);
            }
        }
        if self.spec.crash_rate_per_h > 0.0 {
            let p = self.spec.crash_rate_per_h * self.tick_s / 3600.0;
            for robot in 0..self.crashed.len() {
                if !self.crashed[robot] && self.rng.random::<f64>() < p {
                    let id = robot as RobotId;
                    self.set(id, t_s, FaultKind::RandomCrash, None);
                    crashed_now.push(id);
                }
            }
        }
        for stuck in self.spec.stuck.clone() {
            if due(stuck.at_s) {
                self.set(stuck.robot, t_s, FaultKind::Stuck, None);
            }
        }
        for mute in self.spec.mute.clone() {
            if due(mute.at_s) {
                self.set(mute.robot, t_s, FaultKind::Mute, None);
            }
        }
        for window in self.spec.sonar_dropouts.clone() {
            let robot = window.robot as usize;
            let inside = window.start_s <= t_s && t_s < window.end_s;
            if robot < self.sonar_out.len() && inside != self.sonar_out[robot] {
                let kind = if inside {
                    FaultKind::SonarDropoutStart
                } else {
                    FaultKind::SonarDropoutEnd
                };
                self.sonar_out[robot] = inside;
                self.record(window.robot, t_s, kind, None);
            }
        }
        for noise in self.spec.odometry_noise.clone() {
            let robot = noise.robot as usize;
            if robot < self.odometry_factor.len() && due(noise.from_s) {
                self.odometry_factor[robot] = noise.factor;
                self.record(
                    noise.robot,
                    t_s,
                    FaultKind::OdometryNoise,
                    Some(format!("×{}", noise.factor)),
                );
            }
        }
        crashed_now.sort_unstable();
        crashed_now
    }

    /// Records that a controller panicked; the robot then counts as crashed.
    pub fn controller_panicked(&mut self, robot: RobotId, tick: u64, message: &str) {
        let t_s = tick as f64 * self.tick_s;
        self.set(
            robot,
            t_s,
            FaultKind::ControllerPanic,
            Some(message.to_string()),
        );
    }

    /// Sets the flag a fault kind stands for; returns whether it changed.
    fn set(&mut self, robot: RobotId, t_s: f64, kind: FaultKind, detail: Option<String>) -> bool {
        let index = robot as usize;
        let flags = match kind {
            FaultKind::Crash | FaultKind::RandomCrash | FaultKind::ControllerPanic => {
                &mut self.crashed
            }
            FaultKind::Stuck => &mut self.stuck,
            FaultKind::Mute => &mut self.muted,
            _ => return false,
        };
        match flags.get_mut(index) {
            Some(flag) if !*flag => {
                *flag = true;
                self.record(robot, t_s, kind, detail);
                true
            }
            _ => false,
        }
    }

    fn record(&mut self, robot: RobotId, time_s: f64, kind: FaultKind, detail: Option<String>) {
        self.events.push(FaultEvent {
            time_s,
            robot,
            kind,
            detail,
        });
    }

    pub fn is_crashed(&self, robot: RobotId) -> bool {
        self.crashed.get(robot as usize).copied().unwrap_or(false)
    }

    /// Its wheels do not turn (stuck or crashed).
    pub fn is_immobile(&self, robot: RobotId) -> bool {
        self.is_crashed(robot) || self.stuck.get(robot as usize).copied().unwrap_or(false)
    }

    /// It transmits nothing (mute or crashed).
    pub fn is_silent(&self, robot: RobotId) -> bool {
        self.is_crashed(robot) || self.muted.get(robot as usize).copied().unwrap_or(false)
    }

    pub fn sonar_dropped(&self, robot: RobotId) -> bool {
        self.sonar_out.get(robot as usize).copied().unwrap_or(false)
    }

    pub fn odometry_factor(&self, robot: RobotId) -> f64 {
        self.odometry_factor
            .get(robot as usize)
            .copied()
            .unwrap_or(1.0)
    }

    pub fn events(&self) -> &[FaultEvent] {
        &self.events
    }
}
