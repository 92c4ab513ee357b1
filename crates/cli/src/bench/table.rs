//! The human side of `trisearch bench`: the tables and the targets of docs/benchmarks.md,
//! each with what was measured and whether it was met.

use crate::bench::BenchReport;
use crate::bench::measure::RunRow;
use trisearch_sim::scheduler::PhaseTimes;

/// One target of the suite against its measurement.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Target {
    pub what: String,
    pub target: String,
    pub measured: String,
    pub met: bool,
}

/// Every target whose scenario ran.
pub fn targets(report: &BenchReport) -> Vec<Target> {
    let mut out = Vec::new();
    let mut real_time = |rows: &[RunRow], what: &str, robots: usize, factor: f64| {
        if let Some(row) = rows.iter().find(|r| r.robots == robots) {
            out.push(Target {
                what: format!("{what}, {robots} robots"),
                target: format!("≥ {factor}× real time"),
                measured: format!("{:.1}×", row.real_time_factor),
                met: row.real_time_factor >= factor,
            });
        }
    };
    real_time(&report.wander, "wander", 15, 1000.0);
    real_time(&report.wander, "wander", 1000, 10.0);
    real_time(&report.wander, "wander", 10_000, 1.0);
    real_time(&report.search, "trisearch on paper-528", 3, 1000.0);
    let memory = |rows: &[RunRow], robots: usize, limit_mb: f64| {
        let row = rows.iter().find(|r| r.robots == robots)?;
        let mb = row.peak_resident_mb?;
        Some(Target {
            what: format!("wander, {robots} robots, peak memory"),
            target: format!("≤ {limit_mb} MB"),
            measured: format!("{mb:.0} MB"),
            met: mb <= limit_mb,
        })
    };
    out.extend(memory(&report.wander, 1000, 300.0));
    out.extend(memory(&report.wander, 10_000, 2048.0));
    for row in &report.search {
        let controllers = row.phases.controllers_s;
        let physics_sensing = row.phases.physics_s + row.phases.sensing_s;
        out.push(Target {
            what: format!(
                "trisearch on paper-528, {} robots: controllers' share",
                row.robots
            ),
            target: "≤ physics + sensing".into(),
            measured: format!(
                "{:.0} % against {:.0} %",
                percent(controllers, row.wall_s),
                percent(physics_sensing, row.wall_s)
            ),
            met: controllers <= physics_sensing,
        });
    }
    if let Some(sweep) = &report.sweep
        && !report.quick
    {
        out.push(Target {
            what: "Table I sweep".into(),
            target: "≤ 120 s wall".into(),
            measured: format!("{:.0} s", sweep.wall_s),
            met: sweep.wall_s <= 120.0,
        });
    }
    out
}

fn percent(part: f64, whole: f64) -> f64 {
    100.0 * part / whole.max(1e-12)
}

/// The report as markdown tables.
pub fn table(report: &BenchReport) -> String {
    let mut out = format!("{}\n\n", report.machine.describe());
    out.push_str("| scenario | robots | ticks | wall s | CPU s | scheduler on CPU / waiting s | ticks/s | real time | floor s | × floor | peak MB |\n");
    out.push_str("|---|---|---|---|---|---|---|---|---|---|---|\n");
    for row in report.wander.iter().chain(&report.search) {
        out.push_str(&format!(
            "| {} {} | {} | {} | {:.2} | {} | {} / {} | {:.0} | {:.1}× | {:.2} | {:.1} | {} |\n",
            row.scenario,
            row.world,
            row.robots,
            row.ticks,
            row.wall_s,
            cpu(row.cpu_s),
            cpu(row.scheduler_cpu_s),
            cpu(row.scheduler_waiting_s),
            row.ticks_per_s,
            row.real_time_factor,
            row.floor.total_s(),
            row.floor_ratio,
            mb(row.peak_resident_mb)
        ));
    }
    if let Some(sweep) = &report.sweep {
        out.push_str(&format!(
            "| Table I sweep ({} runs, {} jobs) | {}-{} | {} | {:.1} | {} | | {:.0} | {:.0}× | {:.2} | {:.1} | {} |\n",
            sweep.runs,
            sweep.jobs,
            sweep.robots.first().copied().unwrap_or(0),
            sweep.robots.last().copied().unwrap_or(0),
            sweep.ticks,
            sweep.wall_s,
            cpu(sweep.cpu_s),
            sweep.ticks as f64 / sweep.wall_s.max(1e-9),
            sweep.sim_time_s / sweep.wall_s.max(1e-9),
            sweep.floor_s,
            sweep.floor_ratio,
            mb(sweep.peak_resident_mb)
        ));
    }
    out.push_str(&phase_table(report));
    out.push_str("\n| handshake alone: threads | wake chains | waiting | ticks | µs/robot/tick | ms/tick | CPU s | spawn s | peak MB |\n|---|---|---|---|---|---|---|---|---|\n");
    for row in &report.handshake {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {:.2} | {:.2} | {} | {:.2} | {} |\n",
            row.threads,
            chains_text(row.wake_chains),
            if row.spins { "spin, then park" } else { "park" },
            row.ticks,
            row.us_per_robot_tick,
            row.tick_ms,
            cpu(row.cpu_s),
            row.spawn_s,
            mb(row.peak_resident_mb)
        ));
    }
    out.push_str("\n| target | wanted | measured | met |\n|---|---|---|---|\n");
    for t in &report.targets {
        let met = if t.met { "yes" } else { "**no**" };
        out.push_str(&format!(
            "| {} | {} | {} | {met} |\n",
            t.what, t.target, t.measured
        ));
    }
    out
}

/// Milliseconds per tick of each phase (docs/benchmarks.md, "Phases").
fn phase_table(report: &BenchReport) -> String {
    let mut out = String::from(
        "\n| ms per tick | sensing | physics | radio | handshake | controllers | metrics | recorder | faults | setup |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut line = |name: String, phases: &PhaseTimes, handshake_s: f64, ticks: u64| {
        let ms = |s: f64| format!("{:.3}", s * 1e3 / ticks.max(1) as f64);
        out.push_str(&format!(
            "| {name} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            ms(phases.sensing_s),
            ms(phases.physics_s),
            ms(phases.radio_s),
            ms(handshake_s),
            ms(phases.controllers_s),
            ms(phases.metrics_s),
            ms(phases.recorder_s),
            ms(phases.faults_s),
            ms(phases.setup_s),
        ));
    };
    for row in report.wander.iter().chain(&report.search) {
        line(
            format!("{} {} robots", row.scenario, row.robots),
            &row.phases,
            row.handshake_s,
            row.ticks,
        );
    }
    if let Some(sweep) = &report.sweep {
        let handshake_s = sweep.phases.handshake_s(1, 1);
        line(
            "sweep (summed over runs)".into(),
            &sweep.phases,
            handshake_s,
            sweep.ticks,
        );
    }
    out
}

fn chains_text(chains: usize) -> String {
    if chains == 0 {
        "none (scheduler wakes all)".into()
    } else {
        chains.to_string()
    }
}

fn cpu(value: Option<f64>) -> String {
    value.map_or("?".into(), |s| format!("{s:.2}"))
}

fn mb(value: Option<f64>) -> String {
    value.map_or("?".into(), |mb| format!("{mb:.0}"))
}
