//! The sweep's tables, as in the paper's Tables I and II: per algorithm and team size, the
//! mission time of the runs that ended by themselves (min, max, mean, standard deviation),
//! then completion and the ground-truth coverage so that a fast but incomplete search
//! cannot hide. `table.md` is for people (minutes), `table.csv` for scripts (seconds and
//! fractions).

use crate::sweep::censored::{self, AREA_THRESHOLDS, Median};
use crate::sweep::record::SweepRun;

/// Mean and sample standard deviation.
pub fn mean_std(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = if values.len() > 1 {
        values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (mean, var.sqrt())
}

fn fmt_min(seconds: f64) -> String {
    if seconds.is_finite() {
        format!("{:.2}", seconds / 60.0)
    } else {
        "—".to_string()
    }
}

/// Formats one row cell from the runs of one team size.
type RowFormatter = fn(&[&SweepRun]) -> String;

/// The rows of a sweep table, as in the paper's Table I (search time in minutes over the
/// runs that finished), then completion and coverage.
const ROWS: [(&str, RowFormatter); 20] = [
    ("Min", |g| {
        fmt_min(finished_times(g).into_iter().fold(f64::INFINITY, f64::min))
    }),
    ("Max", |g| {
        fmt_min(
            finished_times(g)
                .into_iter()
                .fold(f64::NEG_INFINITY, f64::max),
        )
    }),
    ("Average", |g| fmt_min(mean_std(&finished_times(g)).0)),
    ("STD", |g| fmt_min(mean_std(&finished_times(g)).1)),
    ("ended by itself", |g| count(g, SweepRun::finished)),
    ("complete (ground truth agrees)", |g| {
        count(g, SweepRun::complete)
    }),
    ("area coverage (min)", |g| {
        lowest_percent(g.iter().map(|r| r.figures.area_coverage))
    }),
    ("area coverage (mean)", |g| {
        let area: Vec<f64> = g.iter().map(|r| r.figures.area_coverage).collect();
        percent(mean_std(&area).0)
    }),
    ("runs ≥ 99.9 % area", |g| {
        count(g, |r| r.figures.area_coverage >= 0.999)
    }),
    ("time to 90 % area (median; runs)", |g| threshold_cell(g, 0)),
    ("time to 99 % area (median; runs)", |g| threshold_cell(g, 1)),
    ("time to 99.9 % area (median; runs)", |g| {
        threshold_cell(g, 2)
    }),
    ("time to 100 % area (median; runs)", |g| {
        threshold_cell(g, 3)
    }),
    ("vertex coverage (min)", |g| {
        lowest_percent(g.iter().filter_map(|r| r.figures.vertex_coverage))
    }),
    ("runs at 100 %", |g| {
        count_with_grid(g, |r| r.figures.vertex_coverage, SweepRun::all_vertices)
    }),
    ("one grid at the end of stage 1", |g| {
        count_with_grid(g, |r| r.figures.grids, |r| r.figures.grids == Some(1))
    }),
    ("stage 1 (s, mean)", |g| {
        let t: Vec<f64> = g
            .iter()
            .filter_map(|r| r.figures.consensus_time_s)
            .collect();
        let (mean, _) = mean_std(&t);
        if mean.is_finite() {
            format!("{mean:.0}")
        } else {
            "—".to_string()
        }
    }),
    ("distance per robot (m, mean)", |g| {
        whole(mean_std(&per_run(g, distance_per_robot_m)).0)
    }),
    ("packets sent (mean)", |g| {
        whole(mean_std(&per_run(g, |r| r.figures.packets.sent as f64)).0)
    }),
    ("kB on the air (mean)", |g| {
        let kilobytes = per_run(g, |r| r.figures.packets.bytes as f64 / 1000.0);
        let (mean, _) = mean_std(&kilobytes);
        if mean.is_finite() {
            format!("{mean:.1}")
        } else {
            "—".to_string()
        }
    }),
];

/// "4.10 (5/5)": the median time to the `index`-th area threshold in minutes, ">60.00"
/// when the median run did not reach it, and how many runs did.
fn threshold_cell(group: &[&SweepRun], index: usize) -> String {
    let pick = AREA_THRESHOLDS[index].1;
    let median = match censored::median(group, pick) {
        Median::None => "—".to_owned(),
        Median::Reached(t) => fmt_min(t),
        Median::Censored { after_s } => format!(">{}", fmt_min(after_s)),
    };
    format!(
        "{median} ({}/{})",
        censored::reached(group, pick),
        group.len()
    )
}

/// Mean distance a robot of the run drove, metres.
fn distance_per_robot_m(run: &SweepRun) -> f64 {
    run.figures.distance_m.iter().sum::<f64>() / f64::from(run.robots.max(1))
}

fn per_run(group: &[&SweepRun], figure: fn(&SweepRun) -> f64) -> Vec<f64> {
    group.iter().map(|r| figure(r)).collect()
}

fn whole(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.0}")
    } else {
        "—".to_string()
    }
}

/// Simulated times of the runs that ended by themselves.
pub fn finished_times(group: &[&SweepRun]) -> Vec<f64> {
    group
        .iter()
        .filter(|r| r.finished())
        .map(|r| r.figures.sim_time_s)
        .collect()
}

/// "k/n": how many of the group's runs pass `test`.
fn count(group: &[&SweepRun], test: impl Fn(&SweepRun) -> bool) -> String {
    let passing = group.iter().filter(|r| test(r)).count();
    format!("{passing}/{}", group.len())
}

/// [`count`] for a grid figure: "—" when no run has the figure (an algorithm without a
/// grid), rather than a count of none passing.
fn count_with_grid<T>(
    group: &[&SweepRun],
    figure: impl Fn(&SweepRun) -> Option<T>,
    test: impl Fn(&SweepRun) -> bool,
) -> String {
    if group.iter().all(|r| figure(r).is_none()) {
        return "—".to_owned();
    }
    count(group, test)
}

/// The lowest of the fractions, as a percentage ("—" when there are none).
fn lowest_percent(values: impl Iterator<Item = f64>) -> String {
    percent(values.fold(f64::INFINITY, f64::min))
}

fn percent(x: f64) -> String {
    if x.is_finite() {
        format!("{:.1} %", x * 100.0)
    } else {
        "—".to_string()
    }
}

/// One table per algorithm: a column per team size, a row per entry of [`ROWS`].
pub fn markdown(runs: &[SweepRun], algorithms: &[String], robots: &[u32]) -> String {
    let mut out = String::new();
    for name in algorithms {
        out.push_str(&format!(
            "**{name}** — time to stop in minutes (runs that ended by themselves, complete or not)\n\n"
        ));
        let header: Vec<String> = robots.iter().map(u32::to_string).collect();
        out.push_str(&format!("| robots | {} |\n", header.join(" | ")));
        out.push_str(&format!("|---|{}\n", "---|".repeat(robots.len())));
        let groups: Vec<Vec<&SweepRun>> = robots.iter().map(|&n| group(runs, name, n)).collect();
        for (label, cell) in ROWS {
            let cells: Vec<String> = groups.iter().map(|g| cell(g)).collect();
            out.push_str(&format!("| {label} | {} |\n", cells.join(" | ")));
        }
        out.push('\n');
    }
    out
}

/// The runs of one algorithm with one team size, in the order given.
pub fn group<'a>(runs: &'a [SweepRun], algorithm: &str, robots: u32) -> Vec<&'a SweepRun> {
    runs.iter()
        .filter(|r| r.algorithm == algorithm && r.robots == robots)
        .collect()
}

/// Mission time of the runs of a group that ended by themselves, seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStats {
    pub min_s: f64,
    pub max_s: f64,
    pub mean_s: f64,
    pub std_s: f64,
}

/// `None` when no run of the group ended by itself.
pub fn time_stats(group: &[&SweepRun]) -> Option<TimeStats> {
    let times = finished_times(group);
    let (mean_s, std_s) = mean_std(&times);
    mean_s.is_finite().then(|| TimeStats {
        min_s: times.iter().copied().fold(f64::INFINITY, f64::min),
        max_s: times.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        mean_s,
        std_s,
    })
}

/// The columns of table.csv (docs/outputs.md, "Sweeps").
const CSV_HEADER: &str = "algorithm,robots,runs,ended_by_itself,complete,\
mission_time_min_s,mission_time_max_s,mission_time_mean_s,mission_time_std_s,\
area_coverage_min,area_coverage_mean,runs_area_coverage_at_least_99_9_percent,\
vertex_coverage_min,runs_every_vertex_visited,runs_one_grid_after_stage_1,stage_1_time_mean_s,\
area_coverage_90_median_s,runs_area_coverage_90,area_coverage_99_median_s,runs_area_coverage_99,\
area_coverage_99_9_median_s,runs_area_coverage_99_9,area_coverage_100_median_s,runs_area_coverage_100,\
distance_per_robot_mean_m,packets_sent_mean,bytes_mean";

/// table.csv: one row per algorithm and team size, figures unrounded, empty where there
/// are none.
pub fn csv(runs: &[SweepRun], algorithms: &[String], robots: &[u32]) -> String {
    let mut out = format!("{CSV_HEADER}\n");
    for name in algorithms {
        for &n in robots {
            out.push_str(&csv_row(name, n, &group(runs, name, n)));
        }
    }
    out
}

fn csv_row(algorithm: &str, robots: u32, g: &[&SweepRun]) -> String {
    let number = |x: f64| {
        if x.is_finite() {
            format!("{x}")
        } else {
            String::new()
        }
    };
    let tally = |test: fn(&SweepRun) -> bool| g.iter().filter(|r| test(r)).count().to_string();
    let times = time_stats(g);
    let time =
        |pick: fn(&TimeStats) -> f64| times.as_ref().map_or(String::new(), |t| number(pick(t)));
    let area: Vec<f64> = g.iter().map(|r| r.figures.area_coverage).collect();
    let vertex_min = g
        .iter()
        .filter_map(|r| r.figures.vertex_coverage)
        .fold(f64::INFINITY, f64::min);
    let stage_1: Vec<f64> = g
        .iter()
        .filter_map(|r| r.figures.consensus_time_s)
        .collect();
    let cells = [
        crate::sweep::runs_csv::quote(algorithm),
        robots.to_string(),
        g.len().to_string(),
        tally(SweepRun::finished),
        tally(SweepRun::complete),
        time(|t| t.min_s),
        time(|t| t.max_s),
        time(|t| t.mean_s),
        time(|t| t.std_s),
        number(area.iter().copied().fold(f64::INFINITY, f64::min)),
        number(mean_std(&area).0),
        tally(|r| r.figures.area_coverage >= 0.999),
        number(vertex_min),
        tally(SweepRun::all_vertices),
        tally(|r| r.figures.grids == Some(1)),
        number(mean_std(&stage_1).0),
    ];
    let mut cells = cells.to_vec();
    for (_, pick) in AREA_THRESHOLDS {
        // Empty when the median run did not reach it: the count says how many did.
        cells.push(match censored::median(g, pick) {
            Median::Reached(t) => number(t),
            Median::None | Median::Censored { .. } => String::new(),
        });
        cells.push(censored::reached(g, pick).to_string());
    }
    cells.push(number(mean_std(&per_run(g, distance_per_robot_m)).0));
    cells.push(number(
        mean_std(&per_run(g, |r| r.figures.packets.sent as f64)).0,
    ));
    cells.push(number(
        mean_std(&per_run(g, |r| r.figures.packets.bytes as f64)).0,
    ));
    format!("{}\n", cells.join(","))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_threshold_not_reached_is_shown_censored_never_as_the_time_limit() {
        let runs = [
            SweepRun::walk_of_test(1, Some(600.0)),
            SweepRun::walk_of_test(2, None),
            SweepRun::walk_of_test(3, None),
        ];
        let names = ["levy".to_owned()];
        let table = markdown(&runs, &names, &[1]);
        assert!(
            table.contains("| time to 90 % area (median; runs) | >60.00 (1/3) |"),
            "{table}"
        );
        assert!(
            table.contains("| time to 99 % area (median; runs) | >60.00 (0/3) |"),
            "{table}"
        );
        let text = csv(&runs, &names, &[1]);
        let header: Vec<&str> = text.lines().next().unwrap_or_default().split(',').collect();
        let row: Vec<&str> = text.lines().nth(1).unwrap_or_default().split(',').collect();
        let cell = |name: &str| header.iter().position(|h| *h == name).map(|i| row[i]);
        assert_eq!(cell("area_coverage_90_median_s"), Some(""), "{text}");
        assert_eq!(cell("runs_area_coverage_90"), Some("1"), "{text}");
        let reached = csv(&runs[..1], &names, &[1]);
        assert!(
            reached
                .lines()
                .nth(1)
                .unwrap_or_default()
                .contains(",600,1,"),
            "{reached}"
        );
    }
}
