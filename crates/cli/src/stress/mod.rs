//! `trisearch stress WORLD`: the stress campaign of docs/reliability.md. Every scenario
//! (`scenarios.rs`) is a change of the world's radio or faults; each runs over the seeds
//! on the sweep's worker pool; the figures (`measure.rs`) make one table row per scenario
//! (`table.rs`) and feed the checks (`checks.rs`). A failing check names its scenario and
//! seed and prints the command that replays it; any failure makes the exit code 1.

mod checks;
mod consensus;
mod measure;
mod scenarios;
mod table;

use std::path::Path;
use std::sync::Mutex;

use trisearch_control::{Algorithm, resolve};

use crate::args::StressArgs;
use crate::failure::{Failure, emit, emit_line};
use crate::stress::checks::{CheckFailure, Replay, check_run, check_talking};
use crate::stress::measure::{PlannedRun, RunFigures, run_one, world_of};
use crate::stress::scenarios::{Expectation, RADIO_CUT, Scenario, Timing};
use crate::stress::table::Row;
use crate::sweep::execute::on_workers;
use crate::sweep::files::{ensure_directory, write_atomically};
use crate::sweep::progress::Progress;

fn bad(message: String) -> Failure {
    Failure::BadInput(format!("trisearch stress: {message}"))
}

pub fn main(args: &StressArgs) -> Result<(), Failure> {
    let algorithm = resolve(&args.algorithm).map_err(bad)?;
    let chosen = chosen_scenarios(args).map_err(bad)?;
    let timing = Timing {
        event_s: args.event_at_s,
    };
    // The world with the campaign's team size, once up front: a bad file or flag fails
    // before any run.
    let first_seed = seeds(args).0;
    world_of(&args.world, args.robots, first_seed, chosen[0], timing).map_err(Failure::BadInput)?;
    if let Some(dir) = &args.out {
        ensure_directory(dir, "--out").map_err(bad)?;
    }
    let plan = plan(args, &chosen);
    let figures = carry_out(args, algorithm, &plan, timing)?;
    let rows = rows(args, &chosen, &figures);
    let failures = check(args, &rows);
    report(args, &rows, &failures)
}

/// The scenarios of this campaign, in the table's order; those that need a larger team
/// than `--robots` left out.
fn chosen_scenarios(args: &StressArgs) -> Result<Vec<&'static Scenario>, String> {
    for name in &args.only {
        if scenarios::by_name(name).is_none() {
            return Err(format!(
                "--only: `{name}` is not a scenario; the scenarios are: {}",
                scenarios::names()
            ));
        }
    }
    let wanted = |s: &Scenario| {
        if !args.only.is_empty() {
            args.only.iter().any(|n| n == s.name)
        } else {
            !args.quick || scenarios::QUICK.contains(&s.name)
        }
    };
    let chosen: Vec<&'static Scenario> = scenarios::ALL
        .iter()
        .filter(|s| wanted(s) && s.min_robots <= args.robots)
        .collect();
    if chosen.is_empty() {
        return Err(format!(
            "no scenario left: those chosen need at least 2 robots (--robots {})",
            args.robots
        ));
    }
    Ok(chosen)
}

/// The seeds, first and last: `--quick` runs 2 unless `--seeds` was given as a range.
fn seeds(args: &StressArgs) -> (u64, u64) {
    let given = args.seeds;
    let default_count = given.as_count && given.first == 1 && given.last == 10;
    if args.quick && default_count {
        (1, 2)
    } else {
        (given.first, given.last)
    }
}

fn plan(args: &StressArgs, chosen: &[&'static Scenario]) -> Vec<PlannedRun> {
    let (first, last) = seeds(args);
    chosen
        .iter()
        .flat_map(|&scenario| (first..=last).map(move |seed| PlannedRun { scenario, seed }))
        .collect()
}

/// Every run of the plan on `--jobs` workers; the figures in plan order.
fn carry_out(
    args: &StressArgs,
    algorithm: &'static Algorithm,
    plan: &[PlannedRun],
    timing: Timing,
) -> Result<Vec<RunFigures>, Failure> {
    let results: Mutex<Vec<Option<Result<RunFigures, String>>>> =
        Mutex::new(vec![None; plan.len()]);
    let progress = Mutex::new(Progress::new(plan.len(), 0, args.quiet));
    let indexed: Vec<(usize, &PlannedRun)> = plan.iter().enumerate().collect();
    on_workers(args.jobs, &indexed, &|(index, planned)| {
        let outcome = world_of(
            &args.world,
            args.robots,
            planned.seed,
            planned.scenario,
            timing,
        )
        .and_then(|world| run_one(&world, algorithm, planned, args.jobs));
        if let Ok(mut all) = results.lock() {
            all[*index] = Some(outcome);
        }
        if let Ok(mut bar) = progress.lock() {
            bar.advance();
        }
    });
    if let Ok(mut bar) = progress.lock() {
        bar.finish();
    }
    let all = results.into_inner().unwrap_or_default();
    all.into_iter()
        .zip(plan)
        .map(|(outcome, planned)| {
            outcome
                .unwrap_or_else(|| Err("not run".to_owned()))
                .map_err(|e| {
                    Failure::Failed(format!(
                        "trisearch stress: scenario {} seed {} could not be run: {e}",
                        planned.scenario.name, planned.seed
                    ))
                })
        })
        .collect()
}

fn rows<'a>(
    args: &StressArgs,
    chosen: &[&'static Scenario],
    figures: &'a [RunFigures],
) -> Vec<Row<'a>> {
    chosen
        .iter()
        .map(|&scenario| Row {
            scenario,
            runs: figures
                .iter()
                .filter(|f| f.scenario == scenario.name)
                .collect(),
            exempt: match scenario.expectation(args.robots) {
                Expectation::Complete => None,
                Expectation::Exempt(why) => Some(why),
            },
        })
        .collect()
}

fn check(args: &StressArgs, rows: &[Row]) -> Vec<CheckFailure> {
    let radio_cut: Vec<&RunFigures> = rows
        .iter()
        .find(|r| r.scenario.name == RADIO_CUT)
        .map(|r| r.runs.clone())
        .unwrap_or_default();
    let mut failures = Vec::new();
    for row in rows {
        for run in &row.runs {
            failures.extend(check_run(row.scenario, args.robots, run));
        }
        failures.extend(check_talking(
            row.scenario,
            args.robots,
            &row.runs,
            &radio_cut,
        ));
    }
    failures
}

/// The command line up to `--only`: this campaign's world, team, algorithm and time scale.
fn replay_prefix(args: &StressArgs) -> Replay {
    let mut prefix = format!(
        "trisearch stress {} --robots {} --algorithm {}",
        shell_word(&args.world.display().to_string()),
        args.robots,
        shell_word(&args.algorithm)
    );
    if args.event_at_s != 120.0 {
        prefix.push_str(&format!(" --event-at {}", args.event_at_s));
    }
    Replay { prefix }
}

fn shell_word(text: &str) -> String {
    let plain = text
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || "/._-+=,".contains(c));
    if plain {
        text.to_owned()
    } else {
        format!("'{}'", text.replace('\'', "'\\''"))
    }
}

fn report(args: &StressArgs, rows: &[Row], failures: &[CheckFailure]) -> Result<(), Failure> {
    let replay = replay_prefix(args);
    let mut text = table::markdown(rows);
    let tolerance = rows.iter().flat_map(|r| &r.runs).next();
    let consensus = tolerance.map_or(String::new(), |run| {
        let t = run.consensus_tolerance;
        format!(
            "; stage-1 tolerances {:.2}° and {:.2} m",
            t.angle_rad.to_degrees(),
            t.origin_m
        )
    });
    text.push_str(&format!(
        "\nchecks: {} failed (map convergence bound {} s{consensus})\n",
        failures.len(),
        checks::CONVERGENCE_BOUND_S
    ));
    for failure in failures {
        text.push_str(&format!(
            "FAILED {} — scenario {} seeds {}..{}: {}\n  replay: {}\n",
            failure.check,
            failure.scenario,
            failure.seeds.0,
            failure.seeds.1,
            failure.message,
            replay.command(failure)
        ));
    }
    for row in rows {
        for run in &row.runs {
            text.push_str(&format!(
                "run {} seed {}: {} after {:.1} s, trajectory digest {:016x}\n",
                row.scenario.name,
                run.seed,
                outcome_name(run),
                run.sim_time_s,
                run.trajectory_digest
            ));
        }
    }
    emit(&text)?;
    if let Some(dir) = &args.out {
        write_outputs(dir, args, rows, &text)
            .map_err(|e| Failure::Failed(format!("trisearch stress: {e}")))?;
    }
    if failures.is_empty() {
        Ok(())
    } else {
        emit_line("")?;
        Err(Failure::Failed(format!(
            "trisearch stress: {} check(s) failed",
            failures.len()
        )))
    }
}

fn outcome_name(run: &RunFigures) -> String {
    serde_json::to_value(run.outcome)
        .ok()
        .and_then(|v| v.as_str().map(str::to_owned))
        .unwrap_or_default()
}

fn write_outputs(dir: &Path, args: &StressArgs, rows: &[Row], text: &str) -> Result<(), String> {
    let world = args
        .world
        .file_stem()
        .map_or("world".to_owned(), |s| s.to_string_lossy().into_owned());
    write_atomically(&dir.join("stress.csv"), &table::csv(rows))?;
    write_atomically(&dir.join("stress.md"), text)?;
    write_atomically(&dir.join("loss.svg"), &table::loss_svg(rows, &world))
}
