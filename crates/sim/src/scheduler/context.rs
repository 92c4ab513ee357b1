//! One run in progress: everything the tick loop of [`run`](super::run::run) carries from
//! one tick to the next, the tick itself (DESIGN.md, "The tick"), the end test and the
//! report.
//!
//! 1. faults due this tick take effect;
//! 2. the arena computes every robot's Observation, the medium the packets due this tick;
//! 3. every live robot thread gets its (Observation, inbox) and replies (Command, outbox);
//! 4. replies are applied in robot-id order, outboxes go to the medium;
//! 5. physics sub-steps; the medium transmits from the new positions; metrics update.

use std::time::Instant;

use trisearch_control::{
    Algorithm, Command, ControllerContext, ControllerEvent, Observation, OdometryPose, Phase,
    Received, RobotId, Telemetry, param_value,
};
use trisearch_lattice::Grid;
use trisearch_world::reach::Reach;
use trisearch_world::{Mission, Point, World};

use crate::arena::Arena;
use crate::error::SimError;
use crate::metrics::belief::belief_errors_m;
use crate::metrics::{
    AreaCoverage, TargetLog, VertexSummary, distinct_grids, grid_in_world, score_vertices,
};
use crate::radio::{LineOfSight, Medium};
use crate::rng::{Purpose, stream};
use crate::scheduler::agents::{AgentPool, Outcome};
use crate::scheduler::applied_faults::AppliedFaults;
use crate::scheduler::faults::Faults;
use crate::scheduler::run::{
    ACCEPTED_AREA_COVERAGE, FailedRobot, RunOptions, RunOutcome, RunReport, controller_context,
};
use crate::scheduler::timings::{PhaseTimes, lap};
use crate::timeline::Timeline;

/// The arena's walls answer the radio's line-of-sight question.
struct ArenaSight<'a>(&'a Arena);

impl LineOfSight for ArenaSight<'_> {
    fn blocked(&self, from: Point, to: Point) -> bool {
        self.0.segment_blocked(from, to)
    }
}

/// A run between its ticks.
#[derive(Debug)]
pub struct RunContext<'w> {
    world: &'w World,
    algorithm: &'static str,
    without: &'static [&'static str],
    params: Vec<(&'static str, f64)>,
    arena: Arena,
    agents: AgentPool,
    medium: Medium,
    faults: Faults,
    applied: AppliedFaults,
    reach: Reach,
    coverage: AreaCoverage,
    targets: TargetLog,
    detector_needs_sight: bool,
    sample_every_ticks: u64,
    failed_robots: Vec<FailedRobot>,
    observations: Vec<Observation>,
    inboxes: Vec<Vec<Received>>,
    commands: Vec<Command>,
    listening: Vec<bool>,
    telemetry: Vec<Telemetry>,
    /// The odometry each robot last observed (its belief when its controller reports none).
    last_odometry: Vec<OdometryPose>,
    /// Each robot's grid as it ended stage 1 (the grid count is taken from these).
    stage1_grids: Vec<Option<Grid>>,
    /// What the output files need beyond the report (`RunOptions::timeline`).
    timeline: Option<Timeline>,
    /// Wall-clock time per phase (never read by anything simulated).
    timings: PhaseTimes,
    pub tick_s: f64,
    /// Ticks simulated so far.
    pub tick: u64,
}

impl<'w> RunContext<'w> {
    pub fn new(world: &'w World, options: &RunOptions) -> Result<RunContext<'w>, SimError> {
        let mut clock = Instant::now();
        let arena = Arena::with_config(world, options.arena)?;
        let robots = arena.robot_count();
        let tick_s = arena.tick_s();
        let contexts = (0..robots as RobotId)
            .map(|id| ControllerContext {
                pieces_without: options.algorithm.without,
                params: options.algorithm.param_values,
                ..controller_context(world, id, tick_s)
            })
            .collect();
        let agents = AgentPool::spawn(options.algorithm.factory, contexts, options.agents)?;
        let medium = Medium::new(
            &world.radio,
            world.comm_range_m,
            tick_s,
            robots,
            stream(world.seed, Purpose::Radio, 0),
        );
        let faults = Faults::new(
            &world.faults,
            robots,
            tick_s,
            stream(world.seed, Purpose::Faults, 0),
        );
        let cell_m = options
            .coverage_cell_m
            .unwrap_or((world.sensing_range_m / 6.0).clamp(0.05, 0.25));
        let reach = Reach::new(world, world.robot.radius_m);
        let coverage = AreaCoverage::new(world, &reach, cell_m);
        let mut context = RunContext {
            world,
            algorithm: options.algorithm.name,
            without: options.algorithm.without,
            params: every_param(options.algorithm),
            arena,
            agents,
            medium,
            faults,
            applied: AppliedFaults::new(robots),
            reach,
            coverage,
            targets: TargetLog::new(&world.targets),
            detector_needs_sight: world.robot.target_detector.line_of_sight,
            sample_every_ticks: ((options.coverage_sample_s / tick_s).round() as u64).max(1),
            failed_robots: Vec::new(),
            observations: Vec::with_capacity(robots),
            inboxes: vec![Vec::new(); robots],
            commands: vec![Command::STOP; robots],
            listening: vec![true; robots],
            telemetry: vec![Telemetry::default(); robots],
            last_odometry: vec![OdometryPose::default(); robots],
            stage1_grids: vec![None; robots],
            timeline: options.timeline.then(|| Timeline::new(world)),
            timings: PhaseTimes::default(),
            tick_s,
            tick: 0,
        };
        // What the robots sense at their start poses counts too.
        context.mark_metrics(0.0);
        context.coverage.sample(0.0);
        context.sample_radio(0.0);
        context.timings.setup_s = lap(&mut clock);
        Ok(context)
    }

    fn robots(&self) -> usize {
        self.telemetry.len()
    }

    /// One tick; the outcome when the mission ended with it. Each phase's wall-clock time
    /// goes to `timings`.
    pub fn step(&mut self) -> Result<Option<RunOutcome>, SimError> {
        let mut clock = Instant::now();
        self.begin_faults();
        self.applied.sync(&self.faults, &mut self.arena)?;
        self.timings.faults_s += lap(&mut clock);
        self.arena.observe_all(&mut self.observations);
        self.timings.sensing_s += lap(&mut clock);
        for inbox in &mut self.inboxes {
            inbox.clear();
        }
        self.medium.deliver(self.tick, &mut self.inboxes);
        self.timings.radio_s += lap(&mut clock);
        self.begin_timeline_tick();
        let outcomes = self.exchange()?;
        self.timings.exchange_s += lap(&mut clock);
        self.apply_replies(outcomes);
        self.timings.radio_s += lap(&mut clock);
        self.applied.sync(&self.faults, &mut self.arena)?;
        self.timings.faults_s += lap(&mut clock);
        self.arena.set_commands(&self.commands)?;
        self.arena.step_physics();
        self.timings.physics_s += lap(&mut clock);
        self.arena.record();
        self.timings.recorder_s += lap(&mut clock);
        self.tick += 1;
        self.transmit();
        self.timings.radio_s += lap(&mut clock);
        let t_s = self.tick as f64 * self.tick_s;
        self.mark_metrics(t_s);
        if self.tick.is_multiple_of(self.sample_every_ticks) {
            self.coverage.sample(t_s);
            self.sample_radio(t_s);
        }
        let ended = self.ended();
        self.timings.metrics_s += lap(&mut clock);
        Ok(ended)
    }

    /// The medium sends what the robots put out this tick, from their new positions, to
    /// the robots still listening.
    fn transmit(&mut self) {
        for (id, listens) in self.listening.iter_mut().enumerate() {
            *listens = !self.faults.is_crashed(id as RobotId);
        }
        self.medium.transmit(
            self.tick - 1,
            self.arena.positions(),
            &self.listening,
            &ArenaSight(&self.arena),
        );
        if let Some(timeline) = &mut self.timeline {
            // A mute robot hears but passes nothing on: no link of the maps' join.
            let talking: Vec<bool> = (0..self.listening.len())
                .map(|id| !self.faults.is_silent(id as RobotId))
                .collect();
            let labels = self.medium.components(
                self.tick - 1,
                self.arena.positions(),
                &talking,
                &ArenaSight(&self.arena),
            );
            timeline.record_components(&labels);
        }
    }

    /// The curves' and the recorder's samples at the end of the run.
    fn last_samples(&mut self, sim_time_s: f64) {
        if self.coverage.curve().last().map(|(t, _)| *t) != Some(sim_time_s) {
            self.coverage.sample(sim_time_s);
        }
        self.arena.record_now();
        self.sample_radio(sim_time_s);
    }

    /// Fraction of the searchable area sensed so far.
    pub fn area_coverage(&self) -> f64 {
        self.coverage.fraction()
    }

    fn sample_radio(&mut self, t_s: f64) {
        if let Some(timeline) = &mut self.timeline {
            timeline.sample_radio(t_s, &self.medium.stats().per_robot);
        }
    }

    /// Opens the timeline's row for this tick.
    fn begin_timeline_tick(&mut self) {
        if let Some(timeline) = &mut self.timeline {
            timeline.begin_tick(self.tick);
        }
    }

    /// A stepped robot's report into the timeline, with the odometry it observed this tick
    /// (the belief of a controller that reports none of its own).
    fn record_step(&mut self, robot: RobotId, telemetry: &Telemetry, events: Vec<ControllerEvent>) {
        if let Some(timeline) = &mut self.timeline {
            let observed = self.last_odometry[robot as usize];
            timeline.record_step(self.tick, robot, observed, telemetry, events);
        }
    }

    /// Crashes due this tick stop their robot's thread.
    fn begin_faults(&mut self) {
        for robot in self.faults.begin_tick(self.tick) {
            self.agents.halt(robot);
            self.failed_robots.push(FailedRobot {
                robot,
                time_s: self.tick as f64 * self.tick_s,
                reason: "crashed (fault injection)".into(),
            });
        }
    }

    /// Every live robot's thread steps on its observation and inbox.
    fn exchange(&mut self) -> Result<Vec<Outcome>, SimError> {
        let work = (0..self.robots())
            .map(|id| {
                self.agents.is_running(id as RobotId).then(|| {
                    self.last_odometry[id] = self.observations[id].odometry;
                    (
                        std::mem::take(&mut self.observations[id]),
                        std::mem::take(&mut self.inboxes[id]),
                    )
                })
            })
            .collect();
        self.agents.step(work)
    }

    /// The robots' replies applied in robot-id order: commands for the physics, outboxes to
    /// the medium.
    fn apply_replies(&mut self, outcomes: Vec<Outcome>) {
        for (id, outcome) in outcomes.into_iter().enumerate() {
            self.commands[id] = Command::STOP;
            match outcome {
                Outcome::Stepped(reply, reported, events) => {
                    let robot = id as RobotId;
                    self.record_step(robot, &reported, events);
                    if self.stage1_grids[id].is_none() {
                        self.stage1_grids[id] = reported.grid;
                    }
                    self.telemetry[id] = reported;
                    if !self.faults.is_immobile(robot) {
                        self.commands[id] = reply.command;
                    }
                    if !self.faults.is_silent(robot) {
                        self.medium.send(robot, reply.outbox);
                    }
                }
                Outcome::Panicked(message) => self.controller_panicked(id as RobotId, &message),
                Outcome::Skipped => {}
            }
        }
    }

    fn controller_panicked(&mut self, robot: RobotId, message: &str) {
        self.faults.controller_panicked(robot, self.tick, message);
        self.failed_robots.push(FailedRobot {
            robot,
            time_s: self.tick as f64 * self.tick_s,
            reason: format!("controller panicked: {message}"),
        });
    }

    /// Area sensed and targets detected from where the robots stand at `t_s`.
    fn mark_metrics(&mut self, t_s: f64) {
        let sensing_range_m = self.world.sensing_range_m;
        self.coverage
            .mark(t_s, self.arena.positions(), sensing_range_m);
        let (arena, needs_sight) = (&self.arena, self.detector_needs_sight);
        self.targets
            .update(t_s, arena.positions(), sensing_range_m, |a, b| {
                !needs_sight || !arena.segment_blocked(a, b)
            });
    }

    /// The end test: all targets found, every robot crashed, or (explore) every live robot
    /// finished by itself.
    fn ended(&self) -> Option<RunOutcome> {
        let robots = self.robots() as RobotId;
        if self.world.mission == Mission::Targets && self.targets.all_found() {
            return Some(RunOutcome::TargetsFound);
        }
        if (0..robots).all(|id| self.faults.is_crashed(id)) {
            return Some(RunOutcome::Stopped);
        }
        // Explore ends when no live robot has an unvisited vertex left.
        let finished = (0..robots)
            .filter(|&id| !self.faults.is_crashed(id))
            .all(|id| self.telemetry[id as usize].phase == Phase::Finished);
        (self.world.mission == Mission::Explore && finished).then_some(RunOutcome::Complete)
    }

    /// Per robot, how far its last belief lies from where it stands at the end: the belief
    /// it reported in its last step, after which the physics moved it at most one tick.
    fn belief_errors_m(&self) -> Vec<f64> {
        let beliefs: Vec<OdometryPose> = self
            .telemetry
            .iter()
            .zip(&self.last_odometry)
            .map(|(t, odometry)| t.belief.unwrap_or(*odometry))
            .collect();
        belief_errors_m(&self.world.robot_poses, &beliefs, self.arena.positions())
    }

    /// Joins the robot threads and scores the run against the ground truth.
    pub fn finish(mut self, outcome: RunOutcome, started: Instant) -> Result<RunReport, SimError> {
        let mut clock = Instant::now();
        let sim_time_s = self.tick as f64 * self.tick_s;
        self.last_samples(sim_time_s);
        let belief_error_m = self.belief_errors_m();
        self.timings.metrics_s += lap(&mut clock);
        self.timings.controllers_s = self.agents.controller_time().as_secs_f64();
        drop(self.agents); // joins every robot thread before the report is assembled
        self.timings.setup_s += lap(&mut clock);
        let world = self.world;
        let crashed: Vec<bool> = (0..self.telemetry.len())
            .map(|id| self.faults.is_crashed(id as RobotId))
            .collect();
        let consensus_time_s = consensus_time_s(&self.telemetry, &crashed, self.tick_s);
        let final_grids: Vec<Option<Grid>> = self.telemetry.iter().map(|t| t.grid).collect();
        let world_grids = grids_in_world(world, &final_grids);
        let stage1_world_grids = grids_in_world(world, &self.stage1_grids);
        let vertices = score_vertices(
            world,
            &self.reach,
            &world_grids,
            self.arena.recorder(),
            self.tick_s,
            sim_time_s,
        );
        let mut outcome = outcome;
        self.timings.metrics_s += lap(&mut clock);
        if outcome == RunOutcome::Complete
            && !ground_truth_agrees(self.coverage.fraction(), &vertices)
        {
            outcome = RunOutcome::FinishedIncomplete;
        }
        Ok(RunReport {
            world: world.name.clone(),
            seed: world.seed,
            robots: self.telemetry.len(),
            algorithm: self.algorithm,
            without: self.without,
            params: self.params.clone(),
            mission: world.mission,
            outcome,
            sim_time_s,
            ticks: self.tick,
            distance_m: self.arena.distance_driven_m().to_vec(),
            contacts: self.arena.contacts(),
            radio: self.medium.stats().clone(),
            faults: self.faults.events().to_vec(),
            failed_robots: self.failed_robots,
            free_area_m2: self.coverage.free_area_m2(),
            searchable_area_m2: self.coverage.searchable_area_m2(),
            area_coverage: self.coverage.fraction(),
            area_coverage_curve: self.coverage.curve().to_vec(),
            area_coverage_times_s: self.coverage.threshold_times_s(),
            missed_regions: self.coverage.missed_regions(),
            unsearchable_regions: self.coverage.unsearchable_regions(),
            targets_total: world.targets.len(),
            target_times_s: self.targets.times_s().to_vec(),
            target_finders: self.targets.finders().to_vec(),
            consensus_time_s: consensus_time_s.filter(|_| !world_grids.is_empty()),
            grids: (!stage1_world_grids.is_empty())
                .then(|| distinct_grids(world, &stage1_world_grids).len()),
            grids_final: vertices.as_ref().map(|v| v.grids.len()),
            vertices,
            belief_error_m,
            recorder: self.arena.recorder().clone(),
            coverage_map: self.timeline.is_some().then(|| self.coverage.map()),
            timeline: self.timeline,
            wall_time_s: started.elapsed().as_secs_f64(),
            timings: self.timings,
        })
    }
}

/// When the last robot ended stage 1: the latest stage-1 end of the robots that ended it,
/// provided every robot that did not crash did (a robot that crashed before it agreed does
/// not hold up the survivors' figure); `None` when no robot ended stage 1.
fn consensus_time_s(telemetry: &[Telemetry], crashed: &[bool], tick_s: f64) -> Option<f64> {
    let mut latest: Option<f64> = None;
    for (t, &crashed) in telemetry.iter().zip(crashed) {
        match t.consensus_done_tick {
            Some(k) => latest = Some(latest.unwrap_or(0.0).max(k as f64 * tick_s)),
            None if !crashed => return None,
            None => {}
        }
    }
    latest
}

/// The grids robots reported (in their odometry frames), in world coordinates.
fn grids_in_world(world: &World, grids: &[Option<Grid>]) -> Vec<(usize, Grid)> {
    grids
        .iter()
        .enumerate()
        .filter_map(|(id, g)| g.map(|g| (id, grid_in_world(&g, &world.robot_poses[id]))))
        .collect()
}

/// Whether the world's ground truth agrees that a team that ended by itself searched
/// everything: area coverage at least [`ACCEPTED_AREA_COVERAGE`] and, where robots have
/// grids, every required vertex visited.
fn ground_truth_agrees(area_coverage: f64, vertices: &Option<VertexSummary>) -> bool {
    area_coverage >= ACCEPTED_AREA_COVERAGE && vertices.as_ref().is_none_or(|v| v.all_visited())
}

/// Every tunable of `algorithm` with the value this run gives it (its default when unset).
fn every_param(algorithm: &Algorithm) -> Vec<(&'static str, f64)> {
    algorithm
        .params
        .iter()
        .map(|spec| (spec.name, param_value(algorithm.param_values, spec)))
        .collect()
}
