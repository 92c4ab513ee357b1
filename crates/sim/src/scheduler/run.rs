//! A run: its options, its outcome and report, and the loop that ticks a
//! [`RunContext`] until the mission or the time limit ends it.
//!
//! Nothing here depends on thread timing, wall-clock time or hash-map order, so a world,
//! seed and options give the same report byte for byte.

use std::time::Instant;

use rand::Rng;
use trisearch_control::{Algorithm, ControllerContext, MissionKind, RobotId};
use trisearch_world::searchable::RasterRegion;
use trisearch_world::{Mission, World};

use crate::arena::ArenaConfig;
use crate::error::SimError;
use crate::metrics::{CoverageMap, THRESHOLDS, VertexSummary};
use crate::physics::ContactCounts;
use crate::radio::RadioStats;
use crate::recorder::Recorder;
use crate::rng::{Purpose, stream};
use crate::scheduler::agents::AgentOptions;
use crate::scheduler::context::RunContext;
use crate::scheduler::faults::FaultEvent;
use crate::scheduler::timings::PhaseTimes;
use crate::timeline::Timeline;

/// How a run is carried out (the world file says what is simulated).
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    pub algorithm: &'static Algorithm,
    pub agents: AgentOptions,
    pub arena: ArenaConfig,
    /// Cell of the area-coverage raster; default r_s / 6, clamped to [5 cm, 25 cm].
    pub coverage_cell_m: Option<f64>,
    /// Seconds of simulated time between samples of the coverage curve (and of the
    /// timeline's radio counters).
    pub coverage_sample_s: f64,
    /// Record a [`Timeline`] (beliefs, stages, reported events, radio counters per second)
    /// and the final coverage map in the report, for `trisearch run --out`.
    pub timeline: bool,
}

impl RunOptions {
    pub fn new(algorithm: &'static Algorithm) -> RunOptions {
        RunOptions {
            algorithm,
            agents: AgentOptions::default(),
            arena: ArenaConfig::default(),
            coverage_cell_m: None,
            coverage_sample_s: 1.0,
            timeline: false,
        }
    }

    /// The same options for a run that shares the machine's cores with `runs_at_once - 1`
    /// others (a sweep's `--jobs`): its threads then wait as such a run should.
    pub fn with_runs_at_once(mut self, runs_at_once: usize) -> RunOptions {
        self.agents.runs_at_once = runs_at_once;
        self
    }
}

/// Area coverage (of the searchable area) at which an `explore` search counts as complete.
pub const ACCEPTED_AREA_COVERAGE: f64 = 0.999;

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunOutcome {
    /// Mission `explore`: every live robot ended by itself and the ground truth agrees
    /// (area coverage ≥ [`ACCEPTED_AREA_COVERAGE`], every required vertex visited).
    Complete,
    /// Mission `explore`: every live robot ended by itself, but parts of the searchable area
    /// or required vertices were never covered.
    FinishedIncomplete,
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
    /// The algorithm's pieces left out (`--without`).
    pub without: &'static [&'static str],
    /// Every tunable of the algorithm with the value it ran with, in name order.
    pub params: Vec<(&'static str, f64)>,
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
    /// Free area on the coverage raster, m².
    pub free_area_m2: f64,
    /// The part of it some robot could sense (see `trisearch_world::searchable`), m².
    pub searchable_area_m2: f64,
    /// Fraction of the searchable area sensed (within r_s and in line of sight).
    pub area_coverage: f64,
    pub area_coverage_curve: Vec<(f64, f64)>,
    /// First times the area coverage reached each of [`THRESHOLDS`].
    pub area_coverage_times_s: [Option<f64>; THRESHOLDS.len()],
    /// Connected parts of the searchable area nobody sensed, largest first.
    pub missed_regions: Vec<RasterRegion>,
    /// Free places no robot could sense (not counted against the team), largest first.
    pub unsearchable_regions: Vec<RasterRegion>,
    pub targets_total: usize,
    pub target_times_s: Vec<Option<f64>>,
    /// Per target, the robot that sensed it first (None if never found).
    pub target_finders: Vec<Option<usize>>,
    /// When the last robot ended stage 1 (None when some robot that did not crash never did,
    /// or the algorithm has no stage 1).
    pub consensus_time_s: Option<f64>,
    /// Number of distinct grids the team ended stage 1 with (None without stage 1).
    pub grids: Option<usize>,
    /// Number of distinct grids at the end of the run (groups that met later may have
    /// merged their grids).
    pub grids_final: Option<usize>,
    /// Ground-truth vertex coverage, grid by grid (None without a grid).
    pub vertices: Option<VertexSummary>,
    /// Per robot, the distance from its belief at the end to its true position, metres
    /// (`metrics::belief`).
    pub belief_error_m: Vec<f64>,
    pub recorder: Recorder,
    /// Every coverage cell's outcome (with [`RunOptions::timeline`]).
    pub coverage_map: Option<CoverageMap>,
    /// Beliefs, stages, reported events, radio counters (with [`RunOptions::timeline`]).
    pub timeline: Option<Timeline>,
    pub wall_time_s: f64,
    /// Where the wall-clock time went, phase by phase (for `trisearch bench` only).
    pub timings: PhaseTimes,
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
        pieces_without: &[],
        params: &[],
    }
}

/// How far a run has got, after a tick (for a progress display).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunProgress {
    pub tick: u64,
    /// The tick of the time limit.
    pub max_ticks: u64,
    pub sim_time_s: f64,
    pub time_limit_s: f64,
    /// Fraction of the searchable area sensed so far.
    pub area_coverage: f64,
}

/// Runs `world` to the end of its mission or its time limit.
pub fn run(world: &World, options: &RunOptions) -> Result<RunReport, SimError> {
    run_observed(world, options, |_| {})
}

/// [`run`], telling `observe` after every tick how far it has got. The observer sees only
/// figures the report has too, so it cannot change the run.
pub fn run_observed(
    world: &World,
    options: &RunOptions,
    mut observe: impl FnMut(&RunProgress),
) -> Result<RunReport, SimError> {
    let started = Instant::now();
    let mut context = RunContext::new(world, options)?;
    let max_ticks = (world.time_limit_s / context.tick_s).round().max(1.0) as u64;
    let mut outcome = RunOutcome::TimeLimit;
    while context.tick < max_ticks {
        let ended = context.step()?;
        observe(&RunProgress {
            tick: context.tick,
            max_ticks,
            sim_time_s: context.tick as f64 * context.tick_s,
            time_limit_s: world.time_limit_s,
            area_coverage: context.area_coverage(),
        });
        if let Some(ended) = ended {
            outcome = ended;
            break;
        }
    }
    context.finish(outcome, started)
}
