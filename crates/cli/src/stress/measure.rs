//! One run of the campaign: its world (the scenario's change, the team size, the seed), the
//! run itself, and the figures the table and the checks read from its report.

use trisearch_control::{Algorithm, Phase};
use trisearch_sim::radio::DropCounts;
use trisearch_sim::scheduler::{RunOptions, RunOutcome, RunReport, run};
use trisearch_sim::timeline::Timeline;
use trisearch_world::{Overrides, World};

use crate::algorithms::Registry;
use crate::stress::consensus::{ConsensusFigures, ConsensusTolerance, consensus_figures};
use crate::stress::scenarios::{Scenario, Timing};

/// One run of the plan.
#[derive(Debug, Clone, Copy)]
pub struct PlannedRun {
    pub scenario: &'static Scenario,
    pub seed: u64,
}

/// What the table and the checks need of a run.
#[derive(Debug, Clone)]
pub struct RunFigures {
    pub scenario: &'static str,
    pub seed: u64,
    pub outcome: RunOutcome,
    pub sim_time_s: f64,
    pub time_limit_s: f64,
    pub stage_1_time_s: Option<f64>,
    pub grids_after_stage_1: Option<usize>,
    pub grids_final: Option<usize>,
    pub area_coverage: f64,
    pub vertex_coverage: Option<f64>,
    pub sent_packets: u64,
    pub sent_bytes: u64,
    pub dropped: DropCounts,
    /// Controllers that panicked: robot and message.
    pub panics: Vec<String>,
    /// Robots crashed by the scenario.
    pub crashed: usize,
    /// Seconds from the partition's heal until every live robot's map digest was the same
    /// (each map then equals the union of the live team's); `Some(None)`: never; None: the
    /// scenario has no heal.
    pub convergence_s: Option<Option<f64>>,
    /// Stage 1 as the robots' telemetry shows it (None: the algorithm has no consensus),
    /// and the tolerances its checks allow in this world.
    pub consensus: Option<ConsensusFigures>,
    pub consensus_tolerance: ConsensusTolerance,
    /// The recorded trajectories' digest (equal digests: the same run).
    pub trajectory_digest: u64,
}

impl RunFigures {
    /// Ended by itself (every live robot said it had finished, or every target was found).
    pub fn ended_by_itself(&self) -> bool {
        matches!(
            self.outcome,
            RunOutcome::Complete | RunOutcome::FinishedIncomplete | RunOutcome::TargetsFound
        )
    }

    /// The mission's acceptance: `complete` (explore) or every target found (targets).
    pub fn complete(&self) -> bool {
        matches!(
            self.outcome,
            RunOutcome::Complete | RunOutcome::TargetsFound
        )
    }
}

/// The world of one run: the file with the team size and seed, then the scenario's change.
pub fn world_of(
    path: &std::path::Path,
    robots: u32,
    seed: u64,
    scenario: &Scenario,
    timing: Timing,
) -> Result<World, String> {
    let overrides = Overrides {
        robots: Some(robots),
        seed: Some(seed),
        ..Overrides::default()
    };
    let world = trisearch_world::load_checked(path, &overrides, &Registry)
        .map_err(|diagnostics| diagnostics.to_string())?;
    Ok(scenario.world(world, timing))
}

/// Carries out one run and measures it.
pub fn run_one(
    world: &World,
    algorithm: &'static Algorithm,
    planned: &PlannedRun,
    runs_at_once: usize,
) -> Result<RunFigures, String> {
    let mut options = RunOptions::new(algorithm).with_runs_at_once(runs_at_once);
    options.timeline = true;
    let report = run(world, &options).map_err(|e| e.to_string())?;
    let heal_s = world
        .radio
        .partitions
        .iter()
        .map(|p| p.end_s)
        .filter(|end_s| *end_s < world.time_limit_s)
        .fold(None, |latest: Option<f64>, end_s| {
            Some(latest.map_or(end_s, |l| l.max(end_s)))
        });
    let convergence_s = heal_s.map(|heal_s| convergence_after(&report, heal_s));
    Ok(figures(planned, world, &report, convergence_s))
}

fn figures(
    planned: &PlannedRun,
    world: &World,
    report: &RunReport,
    convergence_s: Option<Option<f64>>,
) -> RunFigures {
    let total = report.radio.total();
    let panics = report
        .failed_robots
        .iter()
        .filter(|f| f.reason.starts_with("controller panicked"))
        .map(|f| format!("robot {} at {:.1} s: {}", f.robot, f.time_s, f.reason))
        .collect();
    RunFigures {
        scenario: planned.scenario.name,
        seed: planned.seed,
        outcome: report.outcome,
        sim_time_s: report.sim_time_s,
        time_limit_s: world.time_limit_s,
        stage_1_time_s: report.consensus_time_s,
        grids_after_stage_1: report.grids,
        grids_final: report.grids_final,
        area_coverage: report.area_coverage,
        vertex_coverage: report.vertices.as_ref().map(|v| v.coverage),
        sent_packets: total.sent_packets,
        sent_bytes: total.sent_bytes,
        dropped: total.dropped,
        panics,
        crashed: world.faults.crashes.len(),
        convergence_s,
        consensus: report.timeline.as_ref().and_then(|timeline| {
            let samples = timeline.consensus();
            (!samples.is_empty()).then(|| consensus_figures(samples, report.robots))
        }),
        consensus_tolerance: ConsensusTolerance::of(world),
        trajectory_digest: report.recorder.digest(),
    }
}

/// Seconds from `heal_s` to the first tick at which every live robot (not crashed, not
/// failed by then) reports the same map digest; None if that never happens.
fn convergence_after(report: &RunReport, heal_s: f64) -> Option<f64> {
    let timeline = report.timeline.as_ref()?;
    let tick_s = report.sim_time_s / report.ticks.max(1) as f64;
    let first = (heal_s / tick_s).ceil() as usize;
    (first..timeline.ticks())
        .find(|&tick| maps_agree(timeline, report, tick, tick as f64 * tick_s))
        .map(|tick| tick as f64 * tick_s - heal_s)
}

fn maps_agree(timeline: &Timeline, report: &RunReport, tick: usize, t_s: f64) -> bool {
    let live = (0..timeline.robot_count()).filter(|&robot| {
        !report
            .failed_robots
            .iter()
            .any(|f| f.robot as usize == robot && f.time_s <= t_s)
    });
    let mut digests = live.filter_map(|robot| {
        // A robot still in stage 1 has no map worth comparing yet.
        (timeline.stage(tick, robot) != Some(Phase::Consensus))
            .then(|| timeline.map_digest(tick, robot))
            .flatten()
    });
    match digests.next() {
        Some(first) => digests.all(|d| d == first),
        None => false,
    }
}
