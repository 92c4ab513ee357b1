//! The measurements of `trisearch bench`: a whole run with its phases, floor and peak
//! memory; the Table I sweep; the lockstep handshake alone.

use std::collections::BTreeMap;
use std::time::Instant;

use trisearch_control::{Algorithm, ControllerContext, Observation, algorithm};
use trisearch_sim::PhysicsConfig;
use trisearch_sim::floor::{FloorTimes, run_floor};
use trisearch_sim::scheduler::agents::{AgentOptions, AgentPool};
use trisearch_sim::scheduler::waiting::Waiting;
use trisearch_sim::scheduler::{PhaseTimes, RunOptions, RunOutcome, controller_context, run};
use trisearch_world::World;

use crate::bench::machine::{
    cores, peak_resident_mb, process_cpu_s, reset_peak_memory, thread_schedstat_s,
};
use crate::bench::worlds::paper_528;
use crate::failure::Failure;

/// Ticks of paper-528 each team size's floor is timed over in the sweep; the sweep's floor
/// is that time per tick times the ticks its runs of that size simulated.
const SWEEP_FLOOR_TICKS: u64 = 300;

/// One whole run, its phases and its floor.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RunRow {
    pub scenario: &'static str,
    pub world: String,
    pub algorithm: &'static str,
    pub robots: usize,
    pub outcome: RunOutcome,
    pub ticks: u64,
    pub sim_time_s: f64,
    pub wall_s: f64,
    pub ticks_per_s: f64,
    pub real_time_factor: f64,
    pub phases: PhaseTimes,
    /// The lockstep handshake's share of the exchange (`PhaseTimes::handshake_s`).
    pub handshake_s: f64,
    pub floor: FloorTimes,
    /// The run's wall time over its floor's.
    pub floor_ratio: f64,
    /// CPU time of the whole process during the run (every thread), seconds.
    pub cpu_s: Option<f64>,
    /// The scheduler thread's time on a CPU during the run, and its time runnable but
    /// waiting for a CPU (held back by other threads and processes), seconds.
    pub scheduler_cpu_s: Option<f64>,
    pub scheduler_waiting_s: Option<f64>,
    /// Peak resident memory during the run (the process's, when it cannot be reset).
    pub peak_resident_mb: Option<f64>,
}

/// CPU seconds used since `start` (a `process_cpu_s` reading).
fn cpu_since(start: Option<f64>) -> Option<f64> {
    Some(process_cpu_s()? - start?)
}

/// Runs `world` with `algorithm` to its end, then its floor for as many ticks.
pub fn measure_run(
    scenario: &'static str,
    world: &World,
    algorithm: &'static Algorithm,
    record_period_ticks: u64,
) -> Result<RunRow, String> {
    let mut options = RunOptions::new(algorithm);
    options.arena.record_period_ticks = record_period_ticks;
    options.agents.measure_controllers = true;
    reset_peak_memory();
    let cpu_start = process_cpu_s();
    let sched_start = thread_schedstat_s();
    let report = run(world, &options).map_err(|e| format!("{} run failed: {e}", world.name))?;
    let cpu_s = cpu_since(cpu_start);
    let sched = thread_schedstat_s()
        .zip(sched_start)
        .map(|((cpu, wait), (cpu0, wait0))| (cpu - cpu0, wait - wait0));
    let peak_resident_mb = peak_resident_mb();
    let floor = run_floor(world, options.arena.physics, report.ticks)
        .map_err(|e| format!("{} floor failed: {e}", world.name))?;
    Ok(RunRow {
        scenario,
        world: world.name.clone(),
        algorithm: report.algorithm,
        robots: report.robots,
        outcome: report.outcome,
        ticks: report.ticks,
        sim_time_s: report.sim_time_s,
        wall_s: report.wall_time_s,
        ticks_per_s: report.ticks as f64 / report.wall_time_s.max(1e-9),
        real_time_factor: report.real_time_factor(),
        phases: report.timings,
        handshake_s: report.timings.handshake_s(cores(), report.robots),
        floor,
        floor_ratio: report.wall_time_s / floor.total_s().max(1e-9),
        cpu_s,
        scheduler_cpu_s: sched.map(|s| s.0),
        scheduler_waiting_s: sched.map(|s| s.1),
        peak_resident_mb,
    })
}

/// The Table I sweep, its phases summed over every run, and its floor.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepRow {
    pub world: String,
    pub robots: Vec<u32>,
    pub seeds: u32,
    pub algorithms: Vec<String>,
    pub jobs: usize,
    pub runs: usize,
    /// Runs that ended by themselves (not by the time limit).
    pub finished: usize,
    pub wall_s: f64,
    pub sim_time_s: f64,
    pub ticks: u64,
    /// Summed over the runs (which run `jobs` at a time, so the sum exceeds the wall time).
    pub phases: PhaseTimes,
    /// Each team size's floor per tick times the ticks of its runs, summed.
    pub floor_s: f64,
    pub floor_ratio: f64,
    pub cpu_s: Option<f64>,
    pub peak_resident_mb: Option<f64>,
}

/// The Table I sweep as the bench runs it: `trisearch sweep worlds/paper-528.json --robots
/// SIZES --seeds N --algorithm trisearch,paper --jobs 2`, in this process.
#[derive(Debug, Clone)]
pub struct TableOne {
    pub robots: Vec<u32>,
    pub seeds: u32,
    pub algorithms: Vec<String>,
    pub time_limit_s: Option<f64>,
    pub jobs: usize,
}

/// The sweep's arguments.
pub fn sweep_args(robots: Vec<u32>, seeds: u32, time_limit_s: Option<f64>) -> TableOne {
    TableOne {
        robots,
        seeds,
        algorithms: vec!["trisearch".into(), "paper".into()],
        time_limit_s,
        jobs: 2,
    }
}

/// What the bench keeps of one run of the sweep.
struct SweepRun {
    robots: u32,
    finished: bool,
    sim_time_s: f64,
    timings: PhaseTimes,
    ticks: u64,
}

/// Every run of the sweep, on `jobs` worker threads (each run has its own robot threads).
fn run_sweep(sweep: &TableOne) -> Result<Vec<SweepRun>, Failure> {
    let mut jobs = Vec::new();
    for name in &sweep.algorithms {
        let chosen = algorithm(name)
            .ok_or_else(|| Failure::Failed(format!("unknown algorithm `{name}`")))?;
        for &robots in &sweep.robots {
            for seed in 1..=u64::from(sweep.seeds) {
                jobs.push((chosen, robots, seed));
            }
        }
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..sweep.jobs.max(1) {
            scope.spawn(|| {
                while let Some(&(chosen, robots, seed)) =
                    jobs.get(next.fetch_add(1, std::sync::atomic::Ordering::SeqCst))
                {
                    let result = sweep_run(chosen, robots, seed, sweep);
                    if let Ok(mut all) = results.lock() {
                        all.push(result);
                    }
                }
            });
        }
    });
    results
        .into_inner()
        .unwrap_or_default()
        .into_iter()
        .collect::<Result<Vec<_>, _>>()
        .map_err(Failure::Failed)
}

fn sweep_run(
    chosen: &'static Algorithm,
    robots: u32,
    seed: u64,
    sweep: &TableOne,
) -> Result<SweepRun, String> {
    let world = paper_528(robots, seed, sweep.time_limit_s)?;
    let mut options = RunOptions::new(chosen).with_runs_at_once(sweep.jobs);
    options.agents.measure_controllers = true;
    let report = run(&world, &options).map_err(|e| e.to_string())?;
    Ok(SweepRun {
        robots,
        finished: matches!(
            report.outcome,
            RunOutcome::Complete | RunOutcome::FinishedIncomplete | RunOutcome::TargetsFound
        ),
        sim_time_s: report.sim_time_s,
        timings: report.timings,
        ticks: report.ticks,
    })
}

pub fn measure_sweep(args: &TableOne) -> Result<SweepRow, Failure> {
    reset_peak_memory();
    let cpu_start = process_cpu_s();
    let started = Instant::now();
    let runs = run_sweep(args)?;
    let wall_s = started.elapsed().as_secs_f64();
    let cpu_s = cpu_since(cpu_start);
    let peak_resident_mb = peak_resident_mb();
    let mut phases = PhaseTimes::default();
    let mut ticks_by_size: BTreeMap<u32, u64> = BTreeMap::new();
    for run in &runs {
        phases += &run.timings;
        *ticks_by_size.entry(run.robots).or_default() += run.ticks;
    }
    let mut floor_s = 0.0;
    for (&robots, &ticks) in &ticks_by_size {
        let world = paper_528(robots, 1, None).map_err(Failure::Failed)?;
        let floor = run_floor(&world, PhysicsConfig::default(), SWEEP_FLOOR_TICKS)
            .map_err(|e| Failure::Failed(format!("floor failed: {e}")))?;
        floor_s += floor.ticks_s / SWEEP_FLOOR_TICKS as f64 * ticks as f64;
    }
    Ok(SweepRow {
        world: "paper-528".into(),
        robots: args.robots.clone(),
        seeds: args.seeds,
        algorithms: args.algorithms.clone(),
        jobs: args.jobs,
        runs: runs.len(),
        finished: runs.iter().filter(|run| run.finished).count(),
        wall_s,
        sim_time_s: runs.iter().map(|run| run.sim_time_s).sum(),
        ticks: ticks_by_size.values().sum(),
        phases,
        floor_s,
        floor_ratio: wall_s / floor_s.max(1e-9),
        cpu_s,
        peak_resident_mb,
    })
}

/// The lockstep handshake alone, at one thread count.
#[derive(Debug, Clone, serde::Serialize)]
pub struct HandshakeRow {
    pub threads: usize,
    /// Robots each robot thread wakes (0: the scheduler wakes every robot itself).
    pub wake_chains: usize,
    /// Whether the threads spin a little before parking (`trisearch_sim::scheduler::waiting`).
    pub spins: bool,
    pub ticks: u64,
    /// Starting the threads, seconds.
    pub spawn_s: f64,
    pub wall_s: f64,
    pub us_per_robot_tick: f64,
    pub tick_ms: f64,
    pub cpu_s: Option<f64>,
    pub peak_resident_mb: Option<f64>,
}

/// `threads` robot threads with `idle` controllers and empty observations, stepped `ticks`
/// times: what is measured is leaving N requests, the wake-ups and gathering N replies.
pub fn measure_handshake(
    threads: usize,
    ticks: u64,
    wake_chains: usize,
    waiting: Waiting,
) -> Result<HandshakeRow, String> {
    let idle = algorithm("idle").ok_or("the idle baseline is missing from this build")?;
    let world = paper_528(1, 1, None)?;
    let contexts: Vec<ControllerContext> = (0..threads as u32)
        .map(|id| controller_context(&world, id, 0.1))
        .collect();
    reset_peak_memory();
    let spawned = Instant::now();
    let options = AgentOptions {
        wake_chains,
        waiting: Some(waiting),
        ..AgentOptions::default()
    };
    let mut pool = AgentPool::spawn(idle.factory, contexts, options).map_err(|e| e.to_string())?;
    let spawn_s = spawned.elapsed().as_secs_f64();
    let cpu_start = process_cpu_s();
    let started = Instant::now();
    for tick in 0..ticks {
        let work = (0..threads)
            .map(|_| {
                let observation = Observation {
                    tick,
                    tick_s: 0.1,
                    ..Observation::default()
                };
                Some((observation, Vec::new()))
            })
            .collect();
        pool.step(work).map_err(|e| e.to_string())?;
    }
    let wall_s = started.elapsed().as_secs_f64();
    let cpu_s = cpu_since(cpu_start);
    let peak_resident_mb = peak_resident_mb();
    drop(pool);
    let steps = ticks.max(1) as f64;
    Ok(HandshakeRow {
        threads,
        wake_chains,
        spins: waiting.spins(),
        ticks,
        spawn_s,
        wall_s,
        us_per_robot_tick: wall_s * 1e6 / (steps * threads.max(1) as f64),
        tick_ms: wall_s * 1e3 / steps,
        cpu_s,
        peak_resident_mb,
    })
}
