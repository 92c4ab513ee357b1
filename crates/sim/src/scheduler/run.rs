//! The tick loop of a run (DESIGN.md, "The tick"):
//!
//! 1. faults due this tick take effect;
//! 2. the arena computes every robot's Observation, the medium the packets due this tick;
//! 3. every live robot thread gets its (Observation, inbox) and replies (Command, outbox);
//! 4. replies are applied in robot-id order, outboxes go to the medium;
//! 5. physics sub-steps; the medium transmits from the new positions; metrics update.
//!
//! Nothing here depends on thread timing, wall-clock time or hash-map order, so a world,
//! seed and options give the same report byte for byte.

use std::time::Instant;

use rand::Rng;
use trisearch_control::{
    Algorithm, Command, ControllerContext, MissionKind, Observation, Phase, Received, RobotId,
    Telemetry,
};
use trisearch_world::{Mission, Point, World};

use crate::arena::{Arena, ArenaConfig};
use crate::error::SimError;
use crate::metrics::{AreaCoverage, TargetLog, VertexTruth, distinct_grids, grid_in_world};
use crate::physics::ContactCounts;
use crate::radio::{LineOfSight, Medium, RadioStats};
use crate::recorder::Recorder;
use crate::rng::{Purpose, stream};
use crate::scheduler::agents::{AgentOptions, AgentPool, Outcome};
use crate::scheduler::faults::{FaultEvent, Faults};

/// How a run is carried out (the world file says what is simulated).
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    pub algorithm: &'static Algorithm,
    pub agents: AgentOptions,
    pub arena: ArenaConfig,
    /// Cell of the area-coverage raster; default r_s / 6, clamped to [5 cm, 25 cm].
    pub coverage_cell_m: Option<f64>,
    /// Seconds of simulated time between samples of the coverage curve.
    pub coverage_sample_s: f64,
    /// Ground truth: a vertex must be visited when its clearance is at least this; default
    /// the robots' own free margin plus [`GROUND_TRUTH_MARGIN_BAND_M`].
    pub vertex_margin_m: Option<f64>,
    /// Ground truth: a robot stood on a vertex when its true centre came this close;
    /// default r / 4.
    pub arrival_tolerance_m: Option<f64>,
}

impl RunOptions {
    pub fn new(algorithm: &'static Algorithm) -> RunOptions {
        RunOptions {
            algorithm,
            agents: AgentOptions::default(),
            arena: ArenaConfig::default(),
            coverage_cell_m: None,
            coverage_sample_s: 1.0,
            vertex_margin_m: None,
            arrival_tolerance_m: None,
        }
    }
}

/// Vertices whose clearance is within this band above the robots' free margin are not
/// required by the ground truth: noisy sonar cannot tell them from blocked ones to the
/// centimetre, so a robot may rightly leave them out of its map.
pub const GROUND_TRUTH_MARGIN_BAND_M: f64 = 0.15;

/// The ground truth accepts a visit this far from the vertex, as a fraction of the grid side:
/// wider than the robots' own arrival tolerance, because a robot's odometry drifts and the
/// robot only knows where it believes it stands.
pub const GROUND_TRUTH_TOLERANCE_SIDE_FRACTION: f64 = 0.25;

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunOutcome {
    /// Mission `explore`: the search is complete.
    Complete,
    /// Mission `targets`: every target was detected.
    TargetsFound,
    /// The time limit was reached first.
    TimeLimit,
    /// Nothing could go on: every robot crashed or failed.
    Stopped,
}

/// A robot whose controller failed or that crashed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FailedRobot {
    pub robot: RobotId,
    pub time_s: f64,
    pub reason: String,
}

/// Everything a run measured.
#[derive(Debug, Clone)]
pub struct RunReport {
    pub world: String,
    pub seed: u64,
    pub robots: usize,
    pub algorithm: &'static str,
    pub mission: Mission,
    pub outcome: RunOutcome,
    /// Simulated time when the run ended.
    pub sim_time_s: f64,
    pub ticks: u64,
    pub distance_m: Vec<f64>,
    pub contacts: ContactCounts,
    pub radio: RadioStats,
    pub faults: Vec<FaultEvent>,
    pub failed_robots: Vec<FailedRobot>,
    pub area_coverage: f64,
    pub area_coverage_curve: Vec<(f64, f64)>,
    pub targets_total: usize,
    pub target_times_s: Vec<Option<f64>>,
    /// When the last robot ended stage 1 (None when some robot never did, or the
    /// algorithm has no stage 1).
    pub consensus_time_s: Option<f64>,
    /// Number of distinct grids the team ended stage 1 with (None without stage 1).
    pub grids: Option<usize>,
    /// Number of distinct grids at the end of the run (groups that met later may have
    /// merged their grids).
    pub grids_final: Option<usize>,
    /// Ground-truth vertex coverage of the largest group's grid (None without a grid).
    pub vertices: Option<VertexSummary>,
    pub recorder: Recorder,
    pub wall_time_s: f64,
}

impl RunReport {
    pub fn targets_found(&self) -> usize {
        self.target_times_s.iter().filter(|t| t.is_some()).count()
    }

    /// Simulated seconds per wall-clock second.
    pub fn real_time_factor(&self) -> f64 {
        if self.wall_time_s > 0.0 {
            self.sim_time_s / self.wall_time_s
        } else {
            f64::INFINITY
        }
    }
}

/// Ground-truth vertex figures of a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct VertexSummary {
    pub total: usize,
    pub visited: usize,
    pub coverage: f64,
    /// When coverage reached 100 %.
    pub complete_time_s: Option<f64>,
    /// Mean and worst time between visits of a vertex (patrol's idleness).
    pub idleness_mean_s: f64,
    pub idleness_worst_s: f64,
    /// World positions `[x, y]` of the vertices no robot stood on.
    pub missed: Vec<[f64; 2]>,
}

/// What a robot knows of itself and its task at start.
pub fn controller_context(world: &World, id: RobotId, tick_s: f64) -> ControllerContext {
    let robot = &world.robot;
    ControllerContext {
        id,
        seed: stream(world.seed, Purpose::Controller, id).next_u64(),
        tick_s,
        radius_m: robot.radius_m,
        wheel_base_m: robot.wheel_base_m,
        max_speed_m_s: world.max_speed_m_s,
        max_turn_rate_rad_s: robot.max_turn_rate_deg_s.to_radians(),
        sonar_min_range_m: robot.sonar.min_range_m,
        sonar_max_range_m: robot.sonar.max_range_m,
        comm_range_m: world.comm_range_m,
        grid_side_m: world.grid_side_m,
        sensing_range_m: world.sensing_range_m,
        mission: match world.mission {
            Mission::Explore => MissionKind::Explore,
            Mission::Targets => MissionKind::Targets,
            Mission::Patrol => MissionKind::Patrol,
        },
        targets_total: u32::try_from(world.targets.len()).unwrap_or(u32::MAX),
    }
}

/// The arena's walls answer the radio's line-of-sight question.
struct ArenaSight<'a>(&'a Arena);

impl LineOfSight for ArenaSight<'_> {
    fn blocked(&self, from: Point, to: Point) -> bool {
        self.0.segment_blocked(from, to)
    }
}

/// Runs `world` to the end of its mission or its time limit.
pub fn run(world: &World, options: &RunOptions) -> Result<RunReport, SimError> {
    let started = Instant::now();
    let mut arena = Arena::with_config(world, options.arena)?;
    let robots = arena.robot_count();
    let tick_s = arena.tick_s();
    let contexts = (0..robots as RobotId)
        .map(|id| controller_context(world, id, tick_s))
        .collect();
    let mut agents = AgentPool::spawn(options.algorithm.factory, contexts, options.agents)?;
    let mut medium = Medium::new(
        &world.radio,
        world.comm_range_m,
        tick_s,
        robots,
        stream(world.seed, Purpose::Radio, 0),
    );
    let mut faults = Faults::new(
        &world.faults,
        robots,
        tick_s,
        stream(world.seed, Purpose::Faults, 0),
    );
    let cell_m = options
        .coverage_cell_m
        .unwrap_or((world.sensing_range_m / 6.0).clamp(0.05, 0.25));
    let mut coverage = AreaCoverage::new(world, cell_m);
    let mut targets = TargetLog::new(&world.targets);
    let detector_needs_sight = world.robot.target_detector.line_of_sight;
    let sample_every_ticks = ((options.coverage_sample_s / tick_s).round() as u64).max(1);

    let mut failed_robots = Vec::new();
    let mut observations: Vec<Observation> = Vec::with_capacity(robots);
    let mut inboxes: Vec<Vec<Received>> = vec![Vec::new(); robots];
    let mut commands = vec![Command::STOP; robots];
    let mut listening = vec![true; robots];
    let mut applied = AppliedFaults::new(robots);
    let mut telemetry = vec![Telemetry::default(); robots];
    // Each robot's grid as it ended stage 1 (the grid count is taken from these).
    let mut stage1_grids: Vec<Option<trisearch_lattice::Grid>> = vec![None; robots];
    let max_ticks = (world.time_limit_s / tick_s).round().max(1.0) as u64;

    // What the robots sense at their start poses counts too.
    coverage.mark(arena.positions(), world.sensing_range_m);
    targets.update(0.0, arena.positions(), world.sensing_range_m, |a, b| {
        !detector_needs_sight || !arena.segment_blocked(a, b)
    });
    coverage.sample(0.0);

    let mut outcome = RunOutcome::TimeLimit;
    let mut tick = 0;
    while tick < max_ticks {
        for robot in faults.begin_tick(tick) {
            agents.halt(robot);
            failed_robots.push(FailedRobot {
                robot,
                time_s: tick as f64 * tick_s,
                reason: "crashed (fault injection)".into(),
            });
        }
        applied.sync(&faults, &mut arena)?;

        arena.observe_all(&mut observations);
        for inbox in &mut inboxes {
            inbox.clear();
        }
        medium.deliver(tick, &mut inboxes);
        let work = (0..robots)
            .map(|id| {
                agents.is_running(id as RobotId).then(|| {
                    (
                        std::mem::take(&mut observations[id]),
                        std::mem::take(&mut inboxes[id]),
                    )
                })
            })
            .collect();
        let outcomes = agents.step(work)?;

        for (id, outcome) in outcomes.into_iter().enumerate() {
            let robot = id as RobotId;
            commands[id] = Command::STOP;
            match outcome {
                Outcome::Stepped(reply, reported) => {
                    if stage1_grids[id].is_none() {
                        stage1_grids[id] = reported.grid;
                    }
                    telemetry[id] = reported;
                    if !faults.is_immobile(robot) {
                        commands[id] = reply.command;
                    }
                    if !faults.is_silent(robot) {
                        medium.send(robot, reply.outbox);
                    }
                }
                Outcome::Panicked(message) => {
                    faults.controller_panicked(robot, tick, &message);
                    failed_robots.push(FailedRobot {
                        robot,
                        time_s: tick as f64 * tick_s,
                        reason: format!("controller panicked: {message}"),
                    });
                }
                Outcome::Skipped => {}
            }
        }
        applied.sync(&faults, &mut arena)?;
        arena.set_commands(&commands)?;
        arena.step_tick();
        tick += 1;

        for (id, listens) in listening.iter_mut().enumerate() {
            *listens = !faults.is_crashed(id as RobotId);
        }
        medium.transmit(tick - 1, arena.positions(), &listening, &ArenaSight(&arena));
        let t_s = tick as f64 * tick_s;
        coverage.mark(arena.positions(), world.sensing_range_m);
        targets.update(t_s, arena.positions(), world.sensing_range_m, |a, b| {
            !detector_needs_sight || !arena.segment_blocked(a, b)
        });
        if tick % sample_every_ticks == 0 {
            coverage.sample(t_s);
        }

        if world.mission == Mission::Targets && targets.all_found() {
            outcome = RunOutcome::TargetsFound;
            break;
        }
        if (0..robots as RobotId).all(|id| faults.is_crashed(id)) {
            outcome = RunOutcome::Stopped;
            break;
        }
        // Explore ends when no live robot has an unvisited vertex left.
        if world.mission == Mission::Explore
            && (0..robots)
                .filter(|&id| !faults.is_crashed(id as RobotId))
                .all(|id| telemetry[id].phase == Phase::Finished)
        {
            outcome = RunOutcome::Complete;
            break;
        }
    }
    let sim_time_s = tick as f64 * tick_s;
    if coverage.curve().last().map(|(t, _)| *t) != Some(sim_time_s) {
        coverage.sample(sim_time_s);
    }
    arena.record_now();
    drop(agents); // joins every robot thread before the report is assembled

    let consensus_time_s = telemetry
        .iter()
        .map(|t| t.consensus_done_tick.map(|k| k as f64 * tick_s))
        .try_fold(0.0f64, |latest, t| t.map(|t| latest.max(t)));
    let world_grids: Vec<(usize, trisearch_lattice::Grid)> = telemetry
        .iter()
        .enumerate()
        .filter_map(|(id, t)| {
            t.grid
                .map(|g| (id, grid_in_world(&g, &world.robot_poses[id])))
        })
        .collect();
    let groups = distinct_grids(&world_grids);
    let stage1_world_grids: Vec<(usize, trisearch_lattice::Grid)> = stage1_grids
        .iter()
        .enumerate()
        .filter_map(|(id, g)| g.map(|g| (id, grid_in_world(&g, &world.robot_poses[id]))))
        .collect();
    let vertices = groups.first().map(|largest| {
        let grid = world_grids
            .iter()
            .find(|(id, _)| *id == largest[0])
            .map(|(_, g)| *g)
            .unwrap_or_else(|| world_grids[0].1);
        let margin_m = options.vertex_margin_m.unwrap_or(
            trisearch_control::search::free_margin_m(world.robot.radius_m)
                + GROUND_TRUTH_MARGIN_BAND_M,
        );
        let tolerance_m = options
            .arrival_tolerance_m
            .unwrap_or(GROUND_TRUTH_TOLERANCE_SIDE_FRACTION * world.grid_side_m);
        let mut truth = VertexTruth::new(world, &grid, margin_m, world.robot.radius_m, tolerance_m);
        truth.replay(arena.recorder(), tick_s);
        let (idleness_mean_s, idleness_worst_s) = truth.idleness_s(sim_time_s);
        VertexSummary {
            total: truth.total(),
            visited: truth.visited(),
            coverage: truth.coverage(),
            complete_time_s: truth.complete_time_s(),
            idleness_mean_s,
            idleness_worst_s,
            missed: truth.missed().iter().map(|p| [p.x, p.y]).collect(),
        }
    });

    Ok(RunReport {
        world: world.name.clone(),
        seed: world.seed,
        robots,
        algorithm: options.algorithm.name,
        mission: world.mission,
        outcome,
        sim_time_s,
        ticks: tick,
        distance_m: arena.distance_driven_m().to_vec(),
        contacts: arena.contacts(),
        radio: medium.stats().clone(),
        faults: faults.events().to_vec(),
        failed_robots,
        area_coverage: coverage.fraction(),
        area_coverage_curve: coverage.curve().to_vec(),
        targets_total: world.targets.len(),
        target_times_s: targets.times_s().to_vec(),
        consensus_time_s: consensus_time_s.filter(|_| !world_grids.is_empty()),
        grids: (!stage1_world_grids.is_empty()).then(|| distinct_grids(&stage1_world_grids).len()),
        grids_final: (!world_grids.is_empty()).then_some(groups.len()),
        vertices,
        recorder: arena.recorder().clone(),
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

/// The fault flags last pushed into the arena, so the arena is only told about changes.
struct AppliedFaults {
    immobile: Vec<bool>,
    sonar_out: Vec<bool>,
    odometry_factor: Vec<f64>,
}

impl AppliedFaults {
    fn new(robots: usize) -> AppliedFaults {
        AppliedFaults {
            immobile: vec![false; robots],
            sonar_out: vec![false; robots],
            odometry_factor: vec![1.0; robots],
        }
    }

    fn sync(&mut self, faults: &Faults, arena: &mut Arena) -> Result<(), SimError> {
        for id in 0..self.immobile.len() {
            let robot = id as RobotId;
            let immobile = faults.is_immobile(robot);
            if immobile != self.immobile[id] {
                arena.set_wheels_locked(robot, immobile)?;
                self.immobile[id] = immobile;
            }
            let sonar_out = faults.sonar_dropped(robot);
            if sonar_out != self.sonar_out[id] {
                arena.set_sonar_dropout(robot, sonar_out)?;
                self.sonar_out[id] = sonar_out;
            }
            let factor = faults.odometry_factor(robot);
            if factor != self.odometry_factor[id] {
                arena.set_odometry_noise_factor(robot, factor)?;
                self.odometry_factor[id] = factor;
            }
        }
        Ok(())
    }
}
