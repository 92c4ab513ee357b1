//! `trisearch sweep WORLD`: many runs over team sizes, seeds and algorithms, summarised like
//! the paper's Tables I and II, and with `--out DIR` the files of docs/outputs.md
//! ("Sweeps"): runs.csv, table.md, table.csv, plot.svg, and the journal that `--resume`
//! continues from. `--shard K/N` carries out one slice of the runs; `trisearch merge`
//! (`merge.rs`) joins slices; `--slurm N` prints a Slurm job script doing both
//! (`slurm.rs`).
//!
//! Every result is made from the runs' journal lines put in plan order (`plan.rs`), so it
//! does not depend on `--jobs`, on which run finished first, on interruptions or on
//! sharding.

mod ablation;
mod censored;
mod chart;
mod coverage_plot;
pub mod execute;
pub mod files;
mod journal;
mod manifest;
pub mod merge;
mod outputs;
mod plan;
pub mod plot;
pub mod progress;
mod record;
pub mod runs_csv;
mod slurm;
pub mod table;

use std::fs::File;
use std::path::Path;
use std::sync::Mutex;

use trisearch_control::{Algorithm, algorithm};

use crate::args::{ParamValues, SweepArgs, SweepFormat};
use crate::failure::{Failure, emit_line};
use crate::sweep::execute::{Outcome, execute, load};
use crate::sweep::journal::{Entry, Journal};
use crate::sweep::manifest::{Manifest, describe, manifest_path};
use crate::sweep::plan::{PlannedRun, slice};
use crate::sweep::progress::Progress;
use crate::sweep::record::SweepRun;

/// Most runs of one sweep.
pub const MAX_SWEEP_RUNS: u64 = 100_000;

fn bad(message: String) -> Failure {
    Failure::BadInput(format!("trisearch sweep: {message}"))
}

/// The sweep's algorithms as its rows name them: each of `--algorithm`, less the pieces
/// of `--without`, and with `--ablate` also once without each further piece; each of
/// those once per combination of the `--param` values.
pub fn variants(args: &SweepArgs) -> Result<Vec<String>, String> {
    let mut instances: Vec<&'static Algorithm> = Vec::new();
    for name in &args.algorithms {
        let chosen = algorithm(name).ok_or_else(|| format!("unknown algorithm `{name}`"))?;
        let base = if (chosen.pieces)().is_empty() {
            chosen
        } else {
            chosen
                .without(&args.without)
                .map_err(|e| format!("--without: {e}"))?
        };
        instances.push(base);
        if args.ablate {
            for piece in (base.pieces)() {
                if base.without.contains(&piece) {
                    continue;
                }
                let mut dropped: Vec<String> = base.without.iter().map(|s| s.to_string()).collect();
                dropped.push(piece.to_owned());
                instances.push(chosen.without(&dropped)?);
            }
        }
    }
    if !args.without.is_empty() && instances.iter().all(|a| a.without.is_empty()) {
        return Err("--without works with `trisearch` only: add it to --algorithm".to_owned());
    }
    let combinations = param_combinations(&args.params)?;
    let mut labels = Vec::new();
    for instance in instances {
        for given in &combinations {
            labels.push(
                instance
                    .with_params(given)
                    .map_err(|e| format!("--param: {e}"))?
                    .label(),
            );
        }
    }
    Ok(labels)
}

/// Every combination of the `--param` values, the last flag's varying fastest; one empty
/// combination without the flag. A value given twice for a key is refused (two rows of
/// the same name).
fn param_combinations(params: &[ParamValues]) -> Result<Vec<Vec<(String, f64)>>, String> {
    let mut combinations = vec![Vec::new()];
    for (index, param) in params.iter().enumerate() {
        if params[..index].iter().any(|p| p.key == param.key) {
            return Err(format!(
                "--param {}: the key is given twice; list all its values in one flag ({}=1,2,3)",
                param.key, param.key
            ));
        }
        for (at, value) in param.values.iter().enumerate() {
            if param.values[..at].contains(value) {
                return Err(format!(
                    "--param {}: the value {value} is given twice",
                    param.key
                ));
            }
        }
        combinations = combinations
            .iter()
            .flat_map(|given| {
                param.values.iter().map(move |value| {
                    let mut more = given.clone();
                    more.push((param.key.clone(), *value));
                    more
                })
            })
            .collect();
    }
    Ok(combinations)
}

pub fn main(args: &SweepArgs) -> Result<(), Failure> {
    variants(args).map_err(bad)?;
    let total = check_size(args).map_err(bad)?;
    check_flags(args, total).map_err(bad)?;
    // Validate every team size once up front, so a bad flag fails before hours of runs.
    for &robots in &args.robots.0 {
        load(args, robots, args.first_seed)
            .map_err(|diagnostics| Failure::BadInput(diagnostics.to_string()))?;
    }
    if let Some(shards) = args.slurm {
        return slurm::main(args, shards);
    }
    let runs = match &args.out {
        Some(dir) => sweep_into(args, dir)?,
        None => sweep_in_memory(args)?,
    };
    print_table(args, &runs)
}

/// Refuses flags that cannot go together or do not fit this sweep's `total` runs.
fn check_flags(args: &SweepArgs, total: u64) -> Result<(), String> {
    if args.out.is_none() {
        if args.resume {
            return Err(
                "--resume continues the sweep in an output directory: give it with --out DIR"
                    .to_owned(),
            );
        }
        if args.shard.is_some() {
            return Err("--shard writes its slice for `trisearch merge`: give the shard's directory with --out DIR".to_owned());
        }
        if args.slurm.is_some() {
            return Err(
                "--slurm needs --out DIR: where the shards and the merged outputs go".to_owned(),
            );
        }
    }
    let shards = args
        .shard
        .map(|s| s.count)
        .or(args.slurm)
        .map_or(1, u64::from);
    if shards > total {
        return Err(format!(
            "{shards} shards for {total} runs: at most one shard per run (use N ≤ {total})"
        ));
    }
    Ok(())
}

/// Without `--out`: the runs, kept in memory.
fn sweep_in_memory(args: &SweepArgs) -> Result<Vec<SweepRun>, Failure> {
    let runs = plan::plan(
        &variants(args).map_err(bad)?,
        &args.robots.0,
        args.first_seed,
        args.seeds,
    );
    let lines = Mutex::new(Vec::new());
    run_all(args, &runs, 0, &|line| {
        if let Ok(mut lines) = lines.lock() {
            lines.push(line.to_owned());
        }
        Ok(())
    })?;
    let mut entries: Vec<Entry> = lines
        .into_inner()
        .unwrap_or_default()
        .iter()
        .filter_map(|line| Entry::parse(line))
        .collect();
    entries.sort_by_key(|e| e.run);
    Ok(outputs::sweep_runs(&entries))
}

/// With `--out DIR`: the runs not yet in DIR's journal, each appended as it finishes,
/// then the result files from the whole journal.
fn sweep_into(args: &SweepArgs, dir: &Path) -> Result<Vec<SweepRun>, Failure> {
    let world_bytes = std::fs::read(&args.world)
        .map_err(|error| bad(format!("cannot read {}: {error}", args.world.display())))?;
    let manifest = Manifest::new(args, &world_bytes);
    let mine = slice(&manifest.plan(), manifest.shard);
    // `_lock` keeps DIR to this sweep until it returns.
    let (kept, _lock) = prepare(args, dir, &manifest, &mine)?;
    let left: Vec<PlannedRun> = mine
        .iter()
        .filter(|run| kept.binary_search_by_key(&run.index, |e| e.run).is_err())
        .cloned()
        .collect();
    let journal = Mutex::new(Journal::open(dir).map_err(Failure::Failed)?);
    run_all(args, &left, kept.len(), &|line| {
        journal
            .lock()
            .map_err(|_| "the journal's lock was poisoned".to_owned())
            .and_then(|mut journal| journal.append(line))
    })?;
    let entries = finished_entries(dir, &mine)?;
    if entries.len() < mine.len() {
        return Err(Failure::Failed(format!(
            "trisearch sweep: {} has {} of {} runs after the sweep: rerun with --resume",
            journal::journal_path(dir).display(),
            entries.len(),
            mine.len()
        )));
    }
    outputs::write(dir, &manifest, &entries).map_err(Failure::Failed)?;
    Ok(outputs::sweep_runs(&entries))
}

/// The journal's entries for `mine`, in plan order.
fn finished_entries(dir: &Path, mine: &[PlannedRun]) -> Result<Vec<Entry>, Failure> {
    let contents = journal::read(dir).map_err(Failure::Failed)?;
    journal::select(contents.entries, mine, &journal::journal_path(dir))
        .map(|selected| selected.entries)
        .map_err(bad)
}

/// Readies DIR for this sweep and returns the runs already finished there (in plan
/// order) with the lock on it: none for a new directory; with `--resume`, those of its journal, after checking
/// that DIR holds this very sweep.
fn prepare(
    args: &SweepArgs,
    dir: &Path,
    manifest: &Manifest,
    mine: &[PlannedRun],
) -> Result<(Vec<Entry>, Option<File>), Failure> {
    files::ensure_directory(dir, "--out").map_err(bad)?;
    let found = manifest::read_value(dir).map_err(bad)?;
    let journal_file = journal::journal_path(dir);
    match found {
        None if journal_file.exists() => Err(bad(format!(
            "--out {}: it holds a {} but no {}: not a sweep this trisearch wrote; choose another directory",
            dir.display(),
            journal::JOURNAL_FILE,
            manifest::MANIFEST_FILE
        ))),
        None => {
            files::write_atomically(&manifest_path(dir), &manifest.to_json())
                .map_err(Failure::Failed)?;
            Ok((Vec::new(), files::lock_manifest(dir).map_err(bad)?))
        }
        Some(_) if !args.resume => Err(bad(format!(
            "--out {}: it already holds a sweep ({}); add --resume to continue it, or choose another directory",
            dir.display(),
            manifest_path(dir).display()
        ))),
        Some(value) => {
            let lock = files::lock_manifest(dir).map_err(bad)?;
            let differences = manifest.differences(&value);
            if !differences.is_empty() {
                return Err(bad(format!(
                    "--resume: {} is of a different sweep: {}. Resume it with the flags and world it was started with, or choose another --out",
                    manifest_path(dir).display(),
                    describe(&differences, "asked for", "in the directory")
                )));
            }
            Ok((resume_journal(args, dir, mine)?, lock))
        }
    }
}

/// The finished runs of a journal being resumed; lines cut short (a kill mid-write) or
/// repeated are dropped from the file so that appending goes on from a clean end.
fn resume_journal(
    args: &SweepArgs,
    dir: &Path,
    mine: &[PlannedRun],
) -> Result<Vec<Entry>, Failure> {
    let path = journal::journal_path(dir);
    let contents = journal::read(dir).map_err(Failure::Failed)?;
    let dropped = contents.dropped_lines.clone();
    let selected = journal::select(contents.entries, mine, &path).map_err(bad)?;
    if !dropped.is_empty() || selected.duplicates > 0 {
        journal::rewrite(dir, &selected.entries).map_err(Failure::Failed)?;
    }
    if !args.quiet {
        if !dropped.is_empty() {
            eprintln!(
                "trisearch sweep: {}: line {} was cut short (the sweep was stopped while writing it); its run is done again",
                path.display(),
                dropped
                    .iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        eprintln!(
            "trisearch sweep: resuming {}: {} of {} runs already done",
            dir.display(),
            selected.entries.len(),
            mine.len()
        );
    }
    Ok(selected.entries)
}

/// Carries out `runs`, giving each finished run's line to `record` (called under no lock:
/// `record` locks what it writes to) and drawing the progress bar; fails after every run
/// was tried if one could not be run or recorded.
fn run_all(
    args: &SweepArgs,
    runs: &[PlannedRun],
    before: usize,
    record: &(dyn Fn(&str) -> Result<(), String> + Sync),
) -> Result<(), Failure> {
    let progress = Mutex::new(Progress::new(before + runs.len(), before, args.quiet));
    let failures: Mutex<Vec<(usize, String)>> = Mutex::new(Vec::new());
    let finished = |planned: &PlannedRun, outcome: Outcome| {
        let recorded = outcome.and_then(|line| record(&line));
        if let (Err(message), Ok(mut failures)) = (recorded, failures.lock()) {
            failures.push((planned.index, message));
        }
        if let Ok(mut progress) = progress.lock() {
            progress.advance();
        }
    };
    execute(args, runs, &finished);
    if let Ok(mut progress) = progress.lock() {
        progress.finish();
    }
    let mut failures = failures.into_inner().unwrap_or_default();
    failures.sort();
    match failures.into_iter().next() {
        Some((_, message)) => Err(bad(message)),
        None => Ok(()),
    }
}

/// The table on stdout in `--format`.
fn print_table(args: &SweepArgs, runs: &[SweepRun]) -> Result<(), Failure> {
    let text = match args.format {
        SweepFormat::Markdown => {
            table::markdown(runs, &variants(args).map_err(bad)?, &args.robots.0)
        }
        SweepFormat::Csv => stdout_csv(runs),
        SweepFormat::Json => serde_json::to_string(runs).unwrap_or_default(),
    };
    emit_line(&text)
}

/// Refuses a sweep whose seeds would wrap past 2⁶⁴ − 1 (seed 0 would silently repeat a
/// run) or whose run list, built before the first run, would be too long; returns the
/// number of runs.
fn check_size(args: &SweepArgs) -> Result<u64, String> {
    if args
        .first_seed
        .checked_add(u64::from(args.seeds) - 1)
        .is_none()
    {
        return Err(format!(
            "--first-seed {} with --seeds {} runs past the largest seed {}: use a smaller first seed or fewer seeds",
            args.first_seed,
            args.seeds,
            u64::MAX
        ));
    }
    let algorithms = variants(args)?.len();
    let sizes = args.robots.0.len();
    let total = algorithms as u64 * sizes as u64 * u64::from(args.seeds);
    if total > MAX_SWEEP_RUNS {
        return Err(format!(
            "{total} runs ({algorithms} algorithms × {sizes} team sizes × {} seeds); at most {MAX_SWEEP_RUNS} runs per sweep",
            args.seeds
        ));
    }
    Ok(total)
}

/// `--format csv`: the short per-run table (runs.csv of `--out` has every key).
fn stdout_csv(runs: &[SweepRun]) -> String {
    let mut out = String::from(
        "algorithm,robots,seed,outcome,sim_time_s,consensus_time_s,grids,grids_final,vertex_coverage,coverage_complete_time_s,area_coverage\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let count = |v: Option<usize>| v.map_or(String::new(), |v| v.to_string());
    for r in runs {
        let f = &r.figures;
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{}\n",
            r.algorithm,
            r.robots,
            r.seed,
            f.outcome,
            f.sim_time_s,
            opt(f.consensus_time_s),
            count(f.grids),
            count(f.grids_final),
            opt(f.vertex_coverage),
            opt(f.coverage_complete_time_s),
            f.area_coverage
        ));
    }
    out
}
