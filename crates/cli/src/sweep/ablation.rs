//! ablation.md: each `A without P` of a sweep against `A` itself (docs/algorithm.md,
//! "Ablation"). The same seed gives both variants the same world and start poses, so the
//! differences are taken run by run: per team size, the mean over the seeds of
//! (without − whole) and its standard error, for the mission time and the area coverage.
//! A difference more than twice its standard error is marked: slower or less area when the
//! piece is dropped (the piece pays there), faster or more area (it costs there).

use std::collections::BTreeMap;

use crate::sweep::record::SweepRun;

/// How many standard errors make a paired difference count.
const SIGNIFICANT_SE: f64 = 2.0;

const WITHOUT: &str = " without ";

/// Per seed: mission time (minutes), area coverage (%), whether it hit the time limit.
type Seeds = BTreeMap<u64, (f64, f64, bool)>;

fn seeds_of(runs: &[SweepRun], algorithm: &str, robots: u32) -> Seeds {
    runs.iter()
        .filter(|r| r.algorithm == algorithm && r.robots == robots)
        .map(|r| {
            let figures = &r.figures;
            let limit = figures.outcome == "time_limit";
            (
                r.seed,
                (
                    figures.sim_time_s / 60.0,
                    figures.area_coverage * 100.0,
                    limit,
                ),
            )
        })
        .collect()
}

/// The mean and standard error of `variant − whole` over the seeds both have.
fn paired(
    whole: &Seeds,
    variant: &Seeds,
    figure: fn(&(f64, f64, bool)) -> f64,
) -> Option<(f64, f64)> {
    let d: Vec<f64> = variant
        .iter()
        .filter_map(|(seed, v)| whole.get(seed).map(|w| figure(v) - figure(w)))
        .collect();
    if d.len() < 2 {
        return None;
    }
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    Some((mean, (var / n).sqrt()))
}

/// What a difference says, if it is significant: `worse` names the direction in which
/// dropping the piece is worse.
fn mark(
    difference: (f64, f64),
    worse_when_positive: bool,
    worse: &str,
    better: &str,
) -> Option<String> {
    let (mean, se) = difference;
    if se <= 0.0 || mean.abs() <= SIGNIFICANT_SE * se {
        return None;
    }
    let positive_is_worse = (mean > 0.0) == worse_when_positive;
    Some(if positive_is_worse { worse } else { better }.to_owned())
}

fn cell(whole: Option<&Seeds>, variant: &Seeds) -> String {
    if variant.is_empty() {
        return "—".to_owned();
    }
    let n = variant.len();
    let mean_min = variant.values().map(|v| v.0).sum::<f64>() / n as f64;
    let lowest = variant.values().map(|v| v.1).fold(f64::INFINITY, f64::min);
    let full = variant.values().filter(|v| v.1 >= 99.9).count();
    let mut text = format!("{mean_min:.1} · {lowest:.1} · {full}/{n}");
    let limits = variant.values().filter(|v| v.2).count();
    if limits > 0 {
        text.push_str(&format!(", {limits} at the limit"));
    }
    let Some(whole) = whole else {
        return text;
    };
    let (Some(time), Some(area)) = (
        paired(whole, variant, |v| v.0),
        paired(whole, variant, |v| v.1),
    ) else {
        return text;
    };
    text.push_str(&format!(
        " (Δ {:+.1} ± {:.1} min, {:+.1} ± {:.1} pt)",
        time.0, time.1, area.0, area.1
    ));
    let mut marks: Vec<String> = [
        mark(time, true, "slower", "faster"),
        mark(area, false, "less area", "more area"),
    ]
    .into_iter()
    .flatten()
    .collect();
    let unchanged = [time, area]
        .iter()
        .all(|(mean, se)| *mean == 0.0 && *se == 0.0);
    if unchanged {
        marks.push("no run changed".to_owned());
    }
    if !marks.is_empty() {
        text.push_str(&format!(" **{}**", marks.join(", ")));
    }
    text
}

/// The ablation tables of a sweep, one per algorithm that has `… without …` variants in
/// it; None when it has none.
pub fn markdown(runs: &[SweepRun], algorithms: &[String], robots: &[u32]) -> Option<String> {
    let mut out = String::new();
    for whole in algorithms.iter().filter(|a| !a.contains(WITHOUT)) {
        let prefix = format!("{whole}{WITHOUT}");
        let variants: Vec<&String> = algorithms
            .iter()
            .filter(|a| a.starts_with(&prefix))
            .collect();
        if variants.is_empty() {
            continue;
        }
        out.push_str(&format!(
            "**{whole}**: mean mission time (min) · lowest area coverage (%) · runs ≥ 99.9 % / runs; \
             Δ: mean over the seeds of (without − whole) ± its standard error; marked when \
             beyond {SIGNIFICANT_SE} standard errors\n\n| dropped | {} |\n|---|{}\n",
            robots.iter().map(|n| format!("{n} robots")).collect::<Vec<_>>().join(" | "),
            "---|".repeat(robots.len())
        ));
        let row = |name: String, label: &str, against: bool| {
            let cells: Vec<String> = robots
                .iter()
                .map(|&n| {
                    let base = seeds_of(runs, whole, n);
                    cell(against.then_some(&base), &seeds_of(runs, label, n))
                })
                .collect();
            format!("| {name} | {} |\n", cells.join(" | "))
        };
        out.push_str(&row(format!("(none: `{whole}`)"), whole, false));
        for variant in variants {
            let dropped = &variant[prefix.len()..];
            out.push_str(&row(format!("`{dropped}`"), variant, true));
        }
        out.push('\n');
    }
    (!out.is_empty()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::record::Figures;

    fn run(algorithm: &str, seed: u64, minutes: f64, area: f64) -> SweepRun {
        SweepRun {
            algorithm: algorithm.to_owned(),
            robots: 3,
            seed,
            figures: Figures::of_test("finished_incomplete", minutes * 60.0, area),
        }
    }

    #[test]
    fn differences_are_paired_by_seed_and_marked_beyond_two_standard_errors() {
        let mut runs = Vec::new();
        for (seed, base) in [(1, 5.0), (2, 9.0), (3, 7.0)] {
            runs.push(run("a", seed, base, 0.95));
            // Always 1 to 1.2 min slower than the same seed whole: paired, that is clear
            // although the seeds spread by minutes.
            runs.push(run(
                "a without p",
                seed,
                base + 1.0 + 0.1 * seed as f64,
                0.95,
            ));
            runs.push(run("a without q", seed, base, 0.95));
        }
        let algorithms = ["a", "a without p", "a without q"].map(String::from);
        let text = markdown(&runs, &algorithms, &[3]).expect("a table");
        let line = |name: &str| {
            text.lines()
                .find(|l| l.starts_with(name))
                .unwrap_or_else(|| panic!("no row {name}:\n{text}"))
                .to_owned()
        };
        assert!(
            line("| `p` |").contains("(Δ +1.2 ± 0.1 min, +0.0 ± 0.0 pt) **slower**"),
            "{text}"
        );
        assert!(line("| `q` |").ends_with("**no run changed** |"), "{text}");
        assert!(
            line("| (none: `a`) |").contains("7.0 · 95.0 · 0/3"),
            "{text}"
        );
    }

    #[test]
    fn a_sweep_without_variants_has_no_ablation() {
        let runs = vec![run("a", 1, 5.0, 0.9)];
        assert_eq!(markdown(&runs, &["a".to_owned()], &[3]), None);
    }
}
