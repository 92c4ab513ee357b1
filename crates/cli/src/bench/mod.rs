//! `trisearch bench`: a fixed suite (docs/benchmarks.md) that measures how fast the whole
//! simulator runs on this machine and what it costs beyond plain rapier2d:
//!
//! 1. `wander` on open squares at 35 m² per robot, 15 to 10 000 robots, 30 s simulated;
//! 2. `trisearch` searches of paper-528 with 3 and 15 robots, to the end;
//! 3. the Table I sweep (`--robots 1-15 --seeds 10`, both variants);
//! 4. the lockstep handshake alone with 1000, 3000 and 10 000 robot threads.
//!
//! Runs report their wall time per phase of the tick, their peak memory and their floor
//! (`trisearch_sim::floor`: the same world, robots and ticks in plain rapier2d). It prints
//! a table, writes the report as JSON (`--out`, default `bench.json`) and names the
//! machine. `--quick` runs a small version of every part, for the tests.

mod machine;
mod measure;
mod table;
mod worlds;

use trisearch_control::{Algorithm, algorithm};
use trisearch_sim::scheduler::agents::wake_chains_per_core;
use trisearch_sim::scheduler::waiting::Waiting;

use crate::args::{BenchArgs, BenchPart};
use crate::failure::{Failure, emit_line};
use machine::{Machine, load_average};
use measure::{HandshakeRow, RunRow, SweepRow, measure_handshake, measure_run, measure_sweep};
use table::{Target, table, targets};
use worlds::{open_world, paper_528};

/// What the suite runs.
#[derive(Debug, Clone)]
struct Suite {
    wander_robots: Vec<u32>,
    wander_ticks: u64,
    search_robots: Vec<u32>,
    /// None: searches run to the end of the mission.
    search_time_limit_s: Option<f64>,
    sweep_robots: Vec<u32>,
    sweep_seeds: u32,
    sweep_time_limit_s: Option<f64>,
    handshake_threads: Vec<usize>,
    handshake_ticks: u64,
    parts: Vec<BenchPart>,
}

impl Suite {
    fn of(args: &BenchArgs) -> Suite {
        let mut suite = if args.quick {
            Suite {
                wander_robots: vec![15, 100],
                wander_ticks: 20,
                search_robots: vec![3, 15],
                search_time_limit_s: Some(5.0),
                sweep_robots: vec![1, 2],
                sweep_seeds: 1,
                sweep_time_limit_s: Some(5.0),
                handshake_threads: vec![3, 15, 100],
                handshake_ticks: 10,
                parts: Vec::new(),
            }
        } else {
            Suite {
                wander_robots: vec![15, 100, 1000, 10_000],
                wander_ticks: 300,
                search_robots: vec![3, 15],
                search_time_limit_s: None,
                sweep_robots: (1..=15).collect(),
                sweep_seeds: 10,
                sweep_time_limit_s: None,
                handshake_threads: vec![3, 15, 1000, 3000, 10_000],
                handshake_ticks: 100,
                parts: Vec::new(),
            }
        };
        if let Some(robots) = &args.robots {
            suite.wander_robots = robots.0.clone();
        }
        if let Some(ticks) = args.ticks {
            suite.wander_ticks = ticks;
        }
        suite.parts = args.only.clone();
        suite
    }

    fn runs(&self, part: BenchPart) -> bool {
        self.parts.is_empty() || self.parts.contains(&part)
    }
}

/// Everything one bench measured.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchReport {
    pub machine: Machine,
    pub quick: bool,
    pub wander: Vec<RunRow>,
    pub search: Vec<RunRow>,
    pub sweep: Option<SweepRow>,
    pub handshake: Vec<HandshakeRow>,
    pub targets: Vec<Target>,
}

/// The handshake's ways at one thread count: the scheduler waking everyone and the wake
/// chains, both waiting as a run of that size does; for a team that spins, the wake
/// chains parking at once too, to show what the spin saves.
fn handshake_variants(threads: usize) -> Vec<(usize, Waiting)> {
    let cores = wake_chains_per_core();
    let waiting = Waiting::for_team(threads, cores, 1);
    let mut variants = vec![(0, waiting), (cores, waiting)];
    if waiting.spins() {
        variants.push((cores, Waiting::PARK));
    }
    variants
}

pub fn main(args: &BenchArgs) -> Result<(), Failure> {
    let failed = |message: String| Failure::Failed(format!("trisearch bench: {message}"));
    let suite = Suite::of(args);
    // Checked before minutes of measuring, not after.
    std::fs::File::create(&args.out).map_err(|e| out_problem(args, &e))?;
    let mut report = BenchReport {
        machine: Machine::now(),
        quick: args.quick,
        wander: Vec::new(),
        search: Vec::new(),
        sweep: None,
        handshake: Vec::new(),
        targets: Vec::new(),
    };
    // Small memory first: the allocator keeps what a run freed, so a peak measured after a
    // large run would include it.
    if suite.runs(BenchPart::Search) {
        measure_searches(&suite, &mut report).map_err(failed)?;
        progress(args, "trisearch searches of paper-528");
    }
    if suite.runs(BenchPart::Sweep) {
        let sweep = measure::sweep_args(
            suite.sweep_robots.clone(),
            suite.sweep_seeds,
            suite.sweep_time_limit_s,
        );
        report.sweep = Some(measure_sweep(&sweep)?);
        progress(args, "Table I sweep");
    }
    if suite.runs(BenchPart::Handshake) {
        for &threads in &suite.handshake_threads {
            for (chains, waiting) in handshake_variants(threads) {
                let row = measure_handshake(threads, suite.handshake_ticks, chains, waiting);
                report.handshake.push(row.map_err(failed)?);
            }
            progress(args, &format!("handshake, {threads} threads"));
        }
    }
    if suite.runs(BenchPart::Wander) {
        measure_wander(args, &suite, &mut report)?;
    }
    report.machine.load_average_end = load_average();
    report.targets = targets(&report);
    write_report(args, &report)?;
    if args.json {
        let json = serde_json::to_string(&report).unwrap_or_default();
        return emit_line(&json);
    }
    emit_line(&table(&report))
}

fn measure_searches(suite: &Suite, report: &mut BenchReport) -> Result<(), String> {
    let trisearch = baseline("trisearch")?;
    for &robots in &suite.search_robots {
        let world = paper_528(robots, 1, suite.search_time_limit_s)?;
        report
            .search
            .push(measure_run("search", &world, trisearch, 1)?);
    }
    Ok(())
}

fn measure_wander(
    args: &BenchArgs,
    suite: &Suite,
    report: &mut BenchReport,
) -> Result<(), Failure> {
    let wander = baseline("wander").map_err(Failure::Failed)?;
    for &robots in &suite.wander_robots {
        let time_limit_s = suite.wander_ticks as f64 * 0.1;
        let world = open_world(robots, 1, time_limit_s).map_err(|message| {
            Failure::BadInput(format!(
                "trisearch bench: cannot build the {robots}-robot world: {message}"
            ))
        })?;
        let row = measure_run("wander", &world, wander, 10)
            .map_err(|e| Failure::Failed(format!("trisearch bench: {e}")))?;
        report.wander.push(row);
        progress(args, &format!("wander, {robots} robots"));
    }
    Ok(())
}

fn baseline(name: &str) -> Result<&'static Algorithm, String> {
    algorithm(name).ok_or_else(|| format!("the {name} algorithm is missing from this build"))
}

fn progress(args: &BenchArgs, what: &str) {
    if !args.json {
        eprintln!("  measured {what}");
    }
}

fn write_report(args: &BenchArgs, report: &BenchReport) -> Result<(), Failure> {
    let json = serde_json::to_string_pretty(report).unwrap_or_default();
    std::fs::write(&args.out, json + "\n").map_err(|e| out_problem(args, &e))
}

fn out_problem(args: &BenchArgs, error: &std::io::Error) -> Failure {
    Failure::BadInput(format!(
        "trisearch bench: cannot write the report to --out {}: {error} (give a file in a writable directory)",
        args.out.display()
    ))
}
