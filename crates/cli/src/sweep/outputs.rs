//! The results a sweep (or a merge) leaves in its directory, all made from the journal's
//! entries in plan order, so that an interrupted and resumed sweep, or merged shards, write
//! the same bytes as one uninterrupted sweep: runs.csv, table.md, table.csv, plot.svg,
//! coverage.svg, and ablation.md when the sweep has `… without …` variants.

use std::path::Path;

use crate::sweep::files::write_atomically;
use crate::sweep::journal::Entry;
use crate::sweep::manifest::Manifest;
use crate::sweep::record::SweepRun;
use crate::sweep::{ablation, coverage_plot, plot, runs_csv, table};

/// The runs of the entries, in the same order.
pub fn sweep_runs(entries: &[Entry]) -> Vec<SweepRun> {
    entries
        .iter()
        .map(|e| SweepRun {
            algorithm: e.algorithm.clone(),
            robots: e.robots,
            seed: e.seed,
            figures: e.figures.clone(),
        })
        .collect()
}

/// Writes the result files of `entries` (in plan order) into `dir`.
pub fn write(dir: &Path, manifest: &Manifest, entries: &[Entry]) -> Result<(), String> {
    let runs = sweep_runs(entries);
    let world = entries.first().map_or("", |e| e.figures.world.as_str());
    let files = [
        ("runs.csv", runs_csv::runs_csv(entries)?),
        (
            "table.md",
            table::markdown(&runs, &manifest.algorithms, &manifest.robots),
        ),
        (
            "table.csv",
            table::csv(&runs, &manifest.algorithms, &manifest.robots),
        ),
        (
            "plot.svg",
            plot::svg(&runs, &manifest.algorithms, &manifest.robots, world),
        ),
        (
            "coverage.svg",
            coverage_plot::svg(&runs, &manifest.algorithms, &manifest.robots, world),
        ),
    ];
    for (name, text) in files {
        write_atomically(&dir.join(name), &text)?;
    }
    if let Some(text) = ablation::markdown(&runs, &manifest.algorithms, &manifest.robots) {
        write_atomically(&dir.join("ablation.md"), &text)?;
    }
    Ok(())
}
