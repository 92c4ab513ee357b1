//! Where a run's wall-clock time goes, phase by phase of the tick (docs/benchmarks.md,
//! "Phases"). Only `trisearch bench` reads these; nothing simulated ever does, so a run's
//! results stay the same whatever the machine's speed.

use std::time::{Duration, Instant};

/// Wall-clock seconds spent in each phase of the tick, summed over a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct PhaseTimes {
    /// Building the run (arena, robot threads, searchable area, coverage raster) and, at
    /// the end, joining the robot threads.
    pub setup_s: f64,
    /// Faults due this tick, and their effect on the arena.
    pub faults_s: f64,
    /// Every robot's Observation (sonar, odometry, range and bearing, targets).
    pub sensing_s: f64,
    /// The radio medium: delivering the packets due, taking the outboxes, transmitting.
    pub radio_s: f64,
    /// The scheduler's lockstep exchange with the robot threads: from leaving the first
    /// request to reading the last reply (it contains the controllers' time).
    pub exchange_s: f64,
    /// CPU time inside `Controller::step` (and `telemetry`), summed over every robot
    /// thread; with several cores it can exceed the exchange. Zero unless the run asked
    /// for it (`AgentOptions::measure_controllers`, as `trisearch bench` does).
    pub controllers_s: f64,
    /// Commands, physics sub-steps, odometry.
    pub physics_s: f64,
    /// Ground-truth metrics: area coverage, targets, the end test; and the final scoring.
    pub metrics_s: f64,
    /// The recorder's pose samples.
    pub recorder_s: f64,
}

impl PhaseTimes {
    /// The lockstep handshake's share of the exchange: the exchange minus the controllers'
    /// time spread over the cores that could run them (`min(cores, robots)`). Exact when
    /// controllers run one at a time, an estimate otherwise.
    pub fn handshake_s(&self, cores: usize, robots: usize) -> f64 {
        let parallel = cores.min(robots).max(1) as f64;
        (self.exchange_s - self.controllers_s / parallel).max(0.0)
    }

    /// Every timed phase together (the controllers are inside the exchange).
    pub fn total_s(&self) -> f64 {
        self.setup_s
            + self.faults_s
            + self.sensing_s
            + self.radio_s
            + self.exchange_s
            + self.physics_s
            + self.metrics_s
            + self.recorder_s
    }
}

impl std::ops::AddAssign<&PhaseTimes> for PhaseTimes {
    fn add_assign(&mut self, other: &PhaseTimes) {
        self.setup_s += other.setup_s;
        self.faults_s += other.faults_s;
        self.sensing_s += other.sensing_s;
        self.radio_s += other.radio_s;
        self.exchange_s += other.exchange_s;
        self.controllers_s += other.controllers_s;
        self.physics_s += other.physics_s;
        self.metrics_s += other.metrics_s;
        self.recorder_s += other.recorder_s;
    }
}

/// Seconds since `clock`, which moves on to now: one `Instant::now()` per phase boundary.
pub fn lap(clock: &mut Instant) -> f64 {
    let now = Instant::now();
    let elapsed: Duration = now - *clock;
    *clock = now;
    elapsed.as_secs_f64()
}
