//! Carrying out runs: `--jobs` worker threads, each taking the next run not yet taken (each
//! run has its own robot threads). A finished run is handed to the caller at once, in the
//! order the runs finish; everything written from them is put back in plan order later.

use std::sync::atomic::{AtomicUsize, Ordering};

use trisearch_control::resolve;
use trisearch_sim::scheduler::{RunOptions, run};
use trisearch_world::spec::LossSpec;
use trisearch_world::{Overrides, World};

use crate::algorithms::Registry;
use crate::args::SweepArgs;
use crate::summary::Summary;
use crate::sweep::journal::Entry;
use crate::sweep::plan::PlannedRun;

/// What a finished run gives: its journal line, or why it could not be run.
pub type Outcome = Result<String, String>;

/// Runs every one of `runs`, calling `finished` (from a worker thread) as each ends.
pub fn execute(
    args: &SweepArgs,
    runs: &[PlannedRun],
    finished: &(dyn Fn(&PlannedRun, Outcome) + Sync),
) {
    on_workers(args.jobs, runs, &|planned| {
        finished(planned, run_one(args, planned))
    });
}

/// The worker pool of sweeps and stress campaigns: `jobs` threads (1 to
/// [`MAX_JOBS`](crate::args::MAX_JOBS)), each calling `work` on the next item not yet
/// taken, until none is left.
pub fn on_workers<T: Sync>(jobs: usize, items: &[T], work: &(dyn Fn(&T) + Sync)) {
    let next = AtomicUsize::new(0);
    let workers = jobs.clamp(1, crate::args::MAX_JOBS).min(items.len().max(1));
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                while let Some(item) = items.get(next.fetch_add(1, Ordering::SeqCst)) {
                    work(item);
                }
            });
        }
    });
}

/// One run, as the journal line of its summary.
fn run_one(args: &SweepArgs, planned: &PlannedRun) -> Outcome {
    let world = load(args, planned.robots, planned.seed).map_err(|d| d.to_string())?;
    let chosen = resolve(&planned.algorithm)?;
    let options = RunOptions::new(chosen).with_runs_at_once(args.jobs);
    let report = run(&world, &options).map_err(|e| e.to_string())?;
    let mut summary = Summary::new(&report, &world);
    // The sweep's world with this row's team size and seed: not repeated on every line.
    summary.config = serde_json::Value::Null;
    Ok(Entry::line_of(planned, &summary))
}

/// The world of one run: the file with the sweep's flags, this team size and seed.
pub fn load(
    args: &SweepArgs,
    robots: u32,
    seed: u64,
) -> Result<World, trisearch_world::Diagnostics> {
    let overrides = Overrides {
        robots: Some(robots),
        seed: Some(seed),
        time_limit_s: args.time_limit_s,
        mission: args.mission,
        ..Overrides::default()
    };
    let mut world = trisearch_world::load_checked(&args.world, &overrides, &Registry)?;
    if let Some(probability) = args.loss {
        world.radio.loss = Some(LossSpec::Bernoulli { probability });
    }
    Ok(world)
}
