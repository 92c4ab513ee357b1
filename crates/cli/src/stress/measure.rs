//! One run of the campaign: its world (the scenario's change, the team size, the seed), the
//! run itself, and the figures the table and the checks read from its report.

use std::collections::{BTreeMap, BTreeSet};

use trisearch_control::{Algorithm, Phase};
use trisearch_sim::radio::DropCounts;
use trisearch_sim::radio::links::{Components, group_of};
use trisearch_sim::scheduler::{RunOptions, RunOutcome, RunReport, run};
use trisearch_sim::timeline::Timeline;
use trisearch_world::spec::PartitionSpec;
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
    /// Seconds from the partition's heal until every connected robot's map was the same as
    /// the robots' it is connected to, over both sides (see `maps_agree`); `Some(None)`:
    /// never; None: the scenario has no heal.
    pub convergence_s: Option<Option<f64>>,
    /// Whether every robot could reach every other over time: joined by the radio's
    /// links of one tick or another, hop by hop across the run (the issue's "team
    /// connected over time", under which the acceptance coverage is checked).
    pub connected_over_time: bool,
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
    let convergence_s = healed_partition(world).map(|partition| {
        let side_of = |robot: usize| group_of(partition, robot as u32);
        convergence_after(&report, partition.end_s, &side_of)
    });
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
        connected_over_time: report
            .timeline
            .as_ref()
            .is_some_and(team_connected_over_time),
        consensus: report.timeline.as_ref().and_then(|timeline| {
            let samples = timeline.consensus();
            (!samples.is_empty()).then(|| consensus_figures(samples, report.robots))
        }),
        consensus_tolerance: ConsensusTolerance::of(world),
        trajectory_digest: report.recorder.digest(),
    }
}

/// The partition that heals last within the time limit.
fn healed_partition(world: &World) -> Option<&PartitionSpec> {
    world
        .radio
        .partitions
        .iter()
        .filter(|p| p.end_s < world.time_limit_s)
        .max_by(|a, b| a.end_s.total_cmp(&b.end_s))
}

/// Seconds from `heal_s` to the first tick at which the maps agree ([`maps_agree`]);
/// None if that never happens.
fn convergence_after(
    report: &RunReport,
    heal_s: f64,
    side_of: &dyn Fn(usize) -> usize,
) -> Option<f64> {
    let timeline = report.timeline.as_ref()?;
    let tick_s = report.sim_time_s / report.ticks.max(1) as f64;
    let first = (heal_s / tick_s).ceil() as usize;
    (first..timeline.ticks())
        .find(|&tick| {
            maps_agree(
                timeline,
                &live_at(report, tick as f64 * tick_s),
                tick,
                side_of,
            )
        })
        .map(|tick| tick as f64 * tick_s - heal_s)
}

/// Whether the radio's components, tick after tick, join every robot to every other
/// (two robots in one component at some tick are joined from then on, for the maps they
/// exchanged; a chain of such meetings joins its ends).
fn team_connected_over_time(timeline: &Timeline) -> bool {
    let robots = timeline.robot_count();
    let mut joined = Components::new(robots);
    let mut first_of: Vec<Option<usize>> = vec![None; robots];
    for tick in 0..timeline.ticks() {
        first_of.fill(None);
        for robot in 0..robots {
            let Some(label) = timeline.component(tick, robot) else {
                continue;
            };
            match first_of.get_mut(label as usize) {
                Some(Some(first)) => joined.join(*first, robot),
                Some(slot) => *slot = Some(robot),
                None => {}
            }
        }
    }
    (1..robots).all(|robot| joined.joined(0, robot))
}

/// Per robot, whether it is live (not crashed, not failed) at `t_s`.
fn live_at(report: &RunReport, t_s: f64) -> Vec<bool> {
    (0..report.robots)
        .map(|robot| {
            !report
                .failed_robots
                .iter()
                .any(|f| f.robot as usize == robot && f.time_s <= t_s)
        })
        .collect()
}

/// Whether, at the end of `tick`, the connected robots' maps agree: among the live robots
/// past stage 1, those the radio joins (directly or over others, [`Timeline::component`])
/// all hold one map digest, and one such group has robots of every side of the partition
/// that has any such robot. A robot out of everyone's range is not waited for (nothing
/// can reach it) unless it is all that is left of its side; a robot still in stage 1
/// has no map worth comparing yet; one such robot alone has nothing to agree with.
fn maps_agree(
    timeline: &Timeline,
    live: &[bool],
    tick: usize,
    side_of: &dyn Fn(usize) -> usize,
) -> bool {
    let mut by_component: BTreeMap<u32, Vec<(u64, usize)>> = BTreeMap::new();
    for robot in (0..timeline.robot_count()).filter(|&r| live.get(r) == Some(&true)) {
        if timeline.stage(tick, robot) == Some(Phase::Consensus) {
            continue;
        }
        if let (Some(component), Some(digest)) = (
            timeline.component(tick, robot),
            timeline.map_digest(tick, robot),
        ) {
            by_component
                .entry(component)
                .or_default()
                .push((digest, side_of(robot)));
        }
    }
    if by_component.values().map(Vec::len).sum::<usize>() == 1 {
        return true;
    }
    let sides: BTreeSet<usize> = by_component.values().flatten().map(|(_, s)| *s).collect();
    let groups: Vec<&Vec<(u64, usize)>> = by_component.values().filter(|m| m.len() > 1).collect();
    let equal = |group: &[(u64, usize)]| group.iter().all(|(d, _)| *d == group[0].0);
    let spans = |group: &[(u64, usize)]| {
        sides
            .iter()
            .all(|side| group.iter().any(|(_, s)| s == side))
    };
    groups.iter().all(|g| equal(g)) && groups.iter().any(|g| spans(g))
}

#[cfg(test)]
mod tests {
    use trisearch_control::{OdometryPose, Telemetry};
    use trisearch_world::{Point, Polygon, Pose};

    use super::*;

    /// A timeline of one tick: each robot's map digest and radio component, all past
    /// stage 1.
    fn one_tick(digests: &[u64], components: &[u32]) -> Timeline {
        let region = Polygon {
            vertices: vec![
                Point::new(0.0, 0.0),
                Point::new(10.0, 0.0),
                Point::new(10.0, 10.0),
            ],
        };
        let start = Pose {
            x_m: 1.0,
            y_m: 1.0,
            heading_rad: 0.0,
        };
        let poses = vec![start; digests.len()];
        let mut timeline = Timeline::new(&World::from_geometry("t", region, Vec::new(), poses));
        timeline.begin_tick(0);
        for (robot, digest) in digests.iter().enumerate() {
            let telemetry = Telemetry {
                phase: Phase::Search,
                map_digest: *digest,
                ..Telemetry::default()
            };
            let odometry = OdometryPose::default();
            timeline.record_step(0, robot as u32, odometry, &telemetry, Vec::new());
        }
        timeline.record_components(components);
        timeline
    }

    #[test]
    fn a_team_is_connected_over_time_when_its_meetings_chain_everyone() {
        // Tick 0: robots 0 and 1 meet; tick 1: robots 1 and 2, robot 3 still alone.
        let mut timeline = one_tick(&[1, 1, 1, 1], &[0, 0, 2, 3]);
        timeline.begin_tick(1);
        timeline.record_components(&[0, 1, 1, 3]);
        assert!(!team_connected_over_time(&timeline));
        // Tick 2: robots 2 and 3, so a chain of meetings joins robot 3 to robot 0.
        timeline.begin_tick(2);
        timeline.record_components(&[0, 1, 2, 2]);
        assert!(team_connected_over_time(&timeline));
    }

    /// Robots 0 and 1 on one side, 2, 3 and 4 on the other.
    fn side(robot: usize) -> usize {
        usize::from(robot >= 2)
    }

    fn agree(digests: &[u64], components: &[u32], live: &[bool]) -> bool {
        maps_agree(&one_tick(digests, components), live, 0, &side)
    }

    #[test]
    fn a_robot_out_of_everyone_s_range_is_not_waited_for() {
        let live = [true; 5];
        // Robots 0-3 joined on one map; robot 4 alone with another.
        assert!(agree(&[7, 7, 7, 7, 9], &[0, 0, 0, 0, 4], &live));
        // Robot 4 joined to them but not yet merged: not converged.
        assert!(!agree(&[7, 7, 7, 7, 9], &[0, 0, 0, 0, 0], &live));
        // Nor when a crashed robot is the only odd one out in the component.
        assert!(agree(
            &[7, 7, 7, 7, 9],
            &[0, 0, 0, 0, 0],
            &[true, true, true, true, false]
        ));
    }

    #[test]
    fn the_two_sides_must_meet_and_every_joined_group_agree() {
        let live = [true; 5];
        // Each side on its own map, the sides apart: the heal changed nothing yet.
        assert!(!agree(&[1, 1, 2, 2, 2], &[0, 0, 2, 2, 2], &live));
        // Two groups spanning the sides, one of them still on two maps.
        assert!(!agree(&[1, 3, 1, 3, 4], &[0, 1, 0, 1, 1], &live));
        assert!(agree(&[1, 3, 1, 3, 3], &[0, 1, 0, 1, 1], &live));
        // Everyone alone: nobody can agree with anybody.
        assert!(!agree(&[1, 1, 1, 1, 1], &[0, 1, 2, 3, 4], &live));
        // The one robot left alive has nothing to agree with.
        let last = [false, false, true, false, false];
        assert!(agree(&[1, 1, 1, 1, 1], &[0, 1, 2, 3, 4], &last));
        // Robot 0 is all that is left of its side, and out of range: waited for.
        let side_a_one = [true, false, true, true, true];
        assert!(!agree(&[1, 1, 2, 2, 2], &[0, 1, 2, 2, 2], &side_a_one));
    }
}
