//! The campaign's checks (docs/reliability.md, "The stress campaign"). Each failure names
//! the scenario and seed and carries the command that replays it.

use trisearch_sim::scheduler::RunOutcome;

use crate::stress::measure::RunFigures;
use crate::stress::scenarios::{Expectation, RADIO_CUT, Scenario};
use crate::stress::table::median;

/// After a partition heals, the connected robots' maps must agree (`maps_agree` in
/// `measure.rs`) within this many seconds.
pub const CONVERGENCE_BOUND_S: f64 = 60.0;

/// A failed check.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckFailure {
    pub check: &'static str,
    pub scenario: &'static str,
    /// The seeds it concerns (one for a run's check, the scenario's for a median).
    pub seeds: (u64, u64),
    pub message: String,
    /// Extra scenarios the replay needs (the radio cut, for a comparison).
    pub with: Option<&'static str>,
}

/// The command line that repeats a campaign's runs: what a failure prints.
#[derive(Debug, Clone)]
pub struct Replay {
    /// Everything before `--only` (program, world, team size, algorithm, time scale).
    pub prefix: String,
}

impl Replay {
    pub fn command(&self, failure: &CheckFailure) -> String {
        let only = match failure.with {
            Some(other) => format!("{},{other}", failure.scenario),
            None => failure.scenario.to_owned(),
        };
        format!(
            "{} --only {only} --seeds {}..{}",
            self.prefix, failure.seeds.0, failure.seeds.1
        )
    }
}

/// The checks of one run of `scenario` with `robots` robots.
pub fn check_run(scenario: &Scenario, robots: u32, run: &RunFigures) -> Vec<CheckFailure> {
    let mut failures = Vec::new();
    let mut fail = |check: &'static str, message: String| {
        failures.push(CheckFailure {
            check,
            scenario: scenario.name,
            seeds: (run.seed, run.seed),
            message,
            with: None,
        })
    };
    for panic in &run.panics {
        fail("no panic", format!("a controller panicked: {panic}"));
    }
    let expected = scenario.expectation(robots) == Expectation::Complete;
    if expected && !run.ended_by_itself() {
        let why = match run.outcome {
            RunOutcome::TimeLimit => {
                format!("ran into its time limit of {:.0} s", run.time_limit_s)
            }
            _ => "stopped: every robot crashed or failed".to_owned(),
        };
        fail("ends by itself", why);
    }
    // The issue asks the acceptance coverage of a team connected over time: robots that
    // never shared a map search alone, which the radio cut measures.
    if expected && run.connected_over_time && run.ended_by_itself() && !run.complete() {
        fail(
            "acceptance coverage",
            format!(
                "ended incomplete: area {:.2} % (needs 99.9 %), vertices {}",
                run.area_coverage * 100.0,
                percent(run.vertex_coverage)
            ),
        );
    }
    if run.crashed > 0 && expected && run.vertex_coverage != Some(1.0) {
        fail(
            "crashed robots' vertices covered",
            format!(
                "the survivors left vertices unvisited: vertex coverage {}",
                percent(run.vertex_coverage)
            ),
        );
    }
    match run.convergence_s {
        Some(None) => fail(
            "maps converge after the heal",
            "the connected robots' maps never became equal after the partition healed".to_owned(),
        ),
        Some(Some(t_s)) if t_s > CONVERGENCE_BOUND_S => fail(
            "maps converge after the heal",
            format!("maps equal only {t_s:.1} s after the heal (bound {CONVERGENCE_BOUND_S} s)"),
        ),
        _ => {}
    }
    if let Some(consensus) = &run.consensus {
        for (check, message) in consensus.failures(&run.consensus_tolerance) {
            fail(check, message);
        }
    }
    failures
}

/// "Talking never hurts": the median mission time of a scenario with loss below 100 %
/// and a team connected over time is no worse than the radio cut's.
pub fn check_talking(
    scenario: &Scenario,
    robots: u32,
    runs: &[&RunFigures],
    radio_cut: &[&RunFigures],
) -> Option<CheckFailure> {
    // The condition, as for the acceptance coverage: a team that never shared a
    // map is the radio cut itself.
    if scenario.expectation(robots) != Expectation::Complete
        || radio_cut.is_empty()
        || !runs.iter().all(|r| r.connected_over_time)
    {
        return None;
    }
    let time = |runs: &[&RunFigures]| median(runs.iter().map(|r| r.sim_time_s).collect());
    let (talking, alone) = (time(runs)?, time(radio_cut)?);
    let first = runs.iter().map(|r| r.seed).min()?;
    let last = runs.iter().map(|r| r.seed).max()?;
    (talking > alone).then(|| CheckFailure {
        check: "talking never hurts",
        scenario: scenario.name,
        seeds: (first, last),
        message: format!(
            "median mission time {talking:.1} s, worse than {alone:.1} s with the radio cut"
        ),
        with: Some(RADIO_CUT),
    })
}

fn percent(fraction: Option<f64>) -> String {
    fraction.map_or("—".to_owned(), |f| format!("{:.1} %", f * 100.0))
}
