//! The campaign's table (one row per scenario: stdout, stress.md, stress.csv) and
//! loss.svg (mission time and coverage against the loss rate), drawn with the sweep's
//! chart code.

use crate::stress::consensus::ConsensusFigures;
use crate::stress::measure::RunFigures;
use crate::stress::scenarios::Scenario;
use crate::sweep::plot::{Chart, Point, document};
use crate::sweep::runs_csv::quote;

/// One scenario's runs and what the campaign says of them.
pub struct Row<'a> {
    pub scenario: &'static Scenario,
    pub runs: Vec<&'a RunFigures>,
    /// Why completion is not expected, if it is not.
    pub exempt: Option<&'static str>,
}

/// The median (mean of the middle two for an even count); None without values.
pub fn median(values: Vec<f64>) -> Option<f64> {
    quantile(values, 0.5)
}

/// The `q`-quantile by linear interpolation between order statistics.
fn quantile(mut values: Vec<f64>, q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let at = q * (values.len() - 1) as f64;
    let (low, high) = (at.floor() as usize, at.ceil() as usize);
    Some(values[low] + (values[high] - values[low]) * (at - low as f64))
}

fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let all: Vec<f64> = values.collect();
    (!all.is_empty()).then(|| all.iter().sum::<f64>() / all.len() as f64)
}

fn lowest(values: impl Iterator<Item = f64>) -> Option<f64> {
    values.fold(None, |low: Option<f64>, v| {
        Some(low.map_or(v, |l| l.min(v)))
    })
}

/// The figures of a row, unrounded; None where there are none.
struct RowFigures {
    ended: usize,
    complete: usize,
    connected: usize,
    time_median_s: Option<f64>,
    time_p90_s: Option<f64>,
    stage_1_median_s: Option<f64>,
    grids_stage_1_mean: Option<f64>,
    grids_final_mean: Option<f64>,
    area_min: Option<f64>,
    vertex_min: Option<f64>,
    packets_mean: Option<f64>,
    bytes_mean: Option<f64>,
    /// Drops by cause summed over the runs, in [`DROP_CAUSES`] order.
    drops: [u64; 7],
    /// The longest convergence after the heal; `Some(None)` when a run never converged.
    convergence_max_s: Option<Option<f64>>,
    /// Stage 1: the farthest a θ went outside the initial range (degrees), and the most
    /// the disagreement rose above its lowest (degrees, metres); None without a consensus.
    angle_outside_max_deg: Option<f64>,
    angle_growth_max_deg: Option<f64>,
    origin_growth_max_m: Option<f64>,
}

const DROP_CAUSES: [&str; 7] = [
    "line_of_sight",
    "path_loss",
    "partition",
    "blackout",
    "random_loss",
    "corrupted",
    "queue_overflow",
];

fn row_figures(runs: &[&RunFigures]) -> RowFigures {
    let times: Vec<f64> = runs.iter().map(|r| r.sim_time_s).collect();
    let mut drops = [0; 7];
    for r in runs {
        let d = &r.dropped;
        let each = [
            d.line_of_sight,
            d.path_loss,
            d.partition,
            d.blackout,
            d.random_loss,
            d.corrupted,
            d.queue_overflow,
        ];
        for (sum, n) in drops.iter_mut().zip(each) {
            *sum += n;
        }
    }
    let convergences: Vec<Option<f64>> = runs.iter().filter_map(|r| r.convergence_s).collect();
    let convergence_max_s = (!convergences.is_empty()).then(|| {
        convergences
            .iter()
            .try_fold(0.0f64, |worst, c| c.map(|t| worst.max(t)))
    });
    let highest = |figure: fn(&ConsensusFigures) -> f64| {
        runs.iter()
            .filter_map(|r| r.consensus.as_ref().map(figure))
            .reduce(f64::max)
    };
    RowFigures {
        angle_outside_max_deg: highest(|c| c.angle_outside_rad.to_degrees()),
        angle_growth_max_deg: highest(|c| c.angle_growth_rad.to_degrees()),
        origin_growth_max_m: highest(|c| c.origin_growth_m),
        ended: runs.iter().filter(|r| r.ended_by_itself()).count(),
        complete: runs.iter().filter(|r| r.complete()).count(),
        connected: runs.iter().filter(|r| r.connected_over_time).count(),
        time_median_s: median(times.clone()),
        time_p90_s: quantile(times, 0.9),
        stage_1_median_s: median(runs.iter().filter_map(|r| r.stage_1_time_s).collect()),
        grids_stage_1_mean: mean(
            runs.iter()
                .filter_map(|r| r.grids_after_stage_1.map(|g| g as f64)),
        ),
        grids_final_mean: mean(runs.iter().filter_map(|r| r.grids_final.map(|g| g as f64))),
        area_min: lowest(runs.iter().map(|r| r.area_coverage)),
        vertex_min: lowest(runs.iter().filter_map(|r| r.vertex_coverage)),
        packets_mean: mean(runs.iter().map(|r| r.sent_packets as f64)),
        bytes_mean: mean(runs.iter().map(|r| r.sent_bytes as f64)),
        drops,
        convergence_max_s,
    }
}

const MD_HEADER: [&str; 17] = [
    "scenario",
    "runs",
    "ended by itself",
    "complete",
    "team connected over time",
    "mission time median (s)",
    "p90 (s)",
    "stage 1 median (s)",
    "grids after stage 1 (mean)",
    "grids at the end (mean)",
    "area coverage (min)",
    "vertex coverage (min)",
    "packets sent (mean)",
    "bytes sent (mean)",
    "map convergence after the heal (max, s)",
    "stage-1 θ outside the initial range (max, °)",
    "stage-1 disagreement growth (max, ° / m)",
];

fn fixed(value: Option<f64>, decimals: usize) -> String {
    value.map_or("—".to_owned(), |v| format!("{v:.decimals$}"))
}

fn percent(value: Option<f64>) -> String {
    value.map_or("—".to_owned(), |v| format!("{:.1} %", v * 100.0))
}

/// The table as Markdown, then a second one with the drops by cause.
pub fn markdown(rows: &[Row]) -> String {
    let mut out = format!(
        "| {} |\n|{}\n",
        MD_HEADER.join(" | "),
        "---|".repeat(MD_HEADER.len())
    );
    for row in rows {
        let f = row_figures(&row.runs);
        let convergence = match f.convergence_max_s {
            None => "—".to_owned(),
            Some(None) => "never".to_owned(),
            Some(Some(t)) => format!("{t:.1}"),
        };
        let complete = match row.exempt {
            Some(why) => format!("{}/{} (not expected: {why})", f.complete, row.runs.len()),
            None => format!("{}/{}", f.complete, row.runs.len()),
        };
        let cells = [
            format!("`{}`", row.scenario.name),
            row.runs.len().to_string(),
            format!("{}/{}", f.ended, row.runs.len()),
            complete,
            format!("{}/{}", f.connected, row.runs.len()),
            fixed(f.time_median_s, 1),
            fixed(f.time_p90_s, 1),
            fixed(f.stage_1_median_s, 1),
            fixed(f.grids_stage_1_mean, 1),
            fixed(f.grids_final_mean, 1),
            percent(f.area_min),
            percent(f.vertex_min),
            fixed(f.packets_mean, 0),
            fixed(f.bytes_mean, 0),
            convergence,
            fixed(f.angle_outside_max_deg, 2),
            match (f.angle_growth_max_deg, f.origin_growth_max_m) {
                (Some(angle), Some(origin)) => format!("{angle:.2} / {origin:.2}"),
                _ => "—".to_owned(),
            },
        ];
        out.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    out.push_str(&format!(
        "\n| scenario | {} |\n|---|{}\n",
        DROP_CAUSES.join(" | "),
        "---|".repeat(DROP_CAUSES.len())
    ));
    for row in rows {
        let drops = row_figures(&row.runs).drops.map(|d| d.to_string());
        out.push_str(&format!(
            "| `{}` | {} |\n",
            row.scenario.name,
            drops.join(" | ")
        ));
    }
    out.push_str("\nScenarios:\n");
    for row in rows {
        out.push_str(&format!(
            "- `{}`: {}\n",
            row.scenario.name, row.scenario.describe
        ));
    }
    out
}

/// stress.csv: one row per scenario, figures unrounded, empty where there are none.
pub fn csv(rows: &[Row]) -> String {
    let number = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    let drops: Vec<String> = DROP_CAUSES.iter().map(|c| format!("dropped_{c}")).collect();
    let mut out = format!(
        "scenario,runs,ended_by_itself,complete,completion_expected,connected_over_time,mission_time_median_s,mission_time_p90_s,\
stage_1_time_median_s,grids_after_stage_1_mean,grids_final_mean,area_coverage_min,vertex_coverage_min,\
sent_packets_mean,sent_bytes_mean,{},map_convergence_max_s,maps_never_converged,\
stage_1_angle_outside_max_deg,stage_1_angle_growth_max_deg,stage_1_origin_growth_max_m\n",
        drops.join(",")
    );
    for row in rows {
        let f = row_figures(&row.runs);
        let cells = [
            quote(row.scenario.name),
            row.runs.len().to_string(),
            f.ended.to_string(),
            f.complete.to_string(),
            row.exempt.is_none().to_string(),
            f.connected.to_string(),
            number(f.time_median_s),
            number(f.time_p90_s),
            number(f.stage_1_median_s),
            number(f.grids_stage_1_mean),
            number(f.grids_final_mean),
            number(f.area_min),
            number(f.vertex_min),
            number(f.packets_mean),
            number(f.bytes_mean),
            f.drops.map(|d| d.to_string()).join(","),
            number(f.convergence_max_s.flatten()),
            (f.convergence_max_s == Some(None)).to_string(),
            number(f.angle_outside_max_deg),
            number(f.angle_growth_max_deg),
            number(f.origin_growth_max_m),
        ];
        out.push_str(&format!("{}\n", cells.join(",")));
    }
    out
}

/// loss.svg: the Bernoulli rows and the radio cut, mission time (median, bar to p90) and
/// area coverage (mean, bar from the lowest to the highest) against the loss rate.
pub fn loss_svg(rows: &[Row], world: &str) -> String {
    let on_loss: Vec<(f64, &Row)> = rows
        .iter()
        .filter_map(|r| r.scenario.loss.map(|l| (l * 100.0, r)))
        .collect();
    let ticks = on_loss
        .iter()
        .map(|(x, _)| (*x, format!("{x}")))
        .collect::<Vec<_>>();
    let time = on_loss.iter().filter_map(|(x, r)| {
        let f = row_figures(&r.runs);
        let (median, p90) = (f.time_median_s?, f.time_p90_s?);
        Some(Point {
            x: *x,
            value: median / 60.0,
            low: median / 60.0,
            high: p90 / 60.0,
        })
    });
    let coverage = on_loss.iter().filter_map(|(x, r)| {
        let area: Vec<f64> = r.runs.iter().map(|f| f.area_coverage * 100.0).collect();
        Some(Point {
            x: *x,
            value: mean(area.iter().copied())?,
            low: area.iter().copied().fold(f64::INFINITY, f64::min),
            high: area.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        })
    });
    let chart = |title: &str, subtitle: &str, y_title: &str, series: Vec<Point>| Chart {
        title: format!("{world}: {title} against radio loss"),
        subtitle: subtitle.to_owned(),
        x_title: "Bernoulli loss (%)".to_owned(),
        y_title: y_title.to_owned(),
        x_ticks: ticks.clone(),
        x_range: (-5.0, 105.0),
        empty_note: "no runs on the loss axis".to_owned(),
        series: vec![("stress".to_owned(), series)],
        dodge: 0.0,
    };
    document(&[
        chart(
            "mission time",
            "median over the seeds; bar up to the 90th percentile",
            "mission time (min)",
            time.collect(),
        ),
        chart(
            "area coverage",
            "mean over the seeds; bar from the lowest to the highest",
            "area coverage (%)",
            coverage.collect(),
        ),
    ])
}
