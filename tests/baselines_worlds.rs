//! Every baseline of issue 18 (`random-walk`, `levy`, `random-grid`, `frontier`) on every
//! world that ships and every external one: the run succeeds and the team senses more and
//! more of the searchable area. And `frontier`, the baseline that reaches 99 %, does so on
//! the open square with five robots within the world's time limit.

use e2e_support::{all_worlds, run_trisearch};
use serde_json::Value;

const BASELINES: [&str; 4] = ["random-walk", "levy", "random-grid", "frontier"];

/// Simulated seconds of the short runs: stage 1, which `random-grid` and `frontier` run
/// first and during which the robots stand on their vertices, may last its whole 120 s cap
/// (three `random-grid` robots in the hospital, seed 1, did), and the search has a minute
/// after it.
const SHORT_RUN_S: &str = "180";

/// Runs `args` through the binary, which must succeed; the summary it prints.
fn summary_of(args: &[&str]) -> Value {
    let output = run_trisearch(args);
    assert!(
        output.status.success(),
        "{args:?}: exit {:?}\n{}",
        output.status.code(),
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).unwrap_or_else(|e| panic!("{args:?}: {e}"))
}

/// The (time, area coverage) samples of a summary's coverage curve.
fn curve(summary: &Value) -> Vec<(f64, f64)> {
    summary["area_coverage_curve"]
        .as_array()
        .map(|points| {
            points
                .iter()
                .filter_map(|p| Some((p[0].as_f64()?, p[1].as_f64()?)))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn every_baseline_runs_on_every_world_and_senses_more_and_more() {
    let worlds = all_worlds();
    assert!(
        worlds.len() >= 10,
        "the shipped and external worlds: {worlds:?}"
    );
    for world in &worlds {
        let path = world.display().to_string();
        for algorithm in BASELINES {
            let args = [
                "run",
                &path,
                "--algorithm",
                algorithm,
                "--robots",
                "3",
                "--seed",
                "1",
                "--time-limit",
                SHORT_RUN_S,
                "--json",
                "--quiet",
            ];
            let summary = summary_of(&args);
            let samples = curve(&summary);
            let context = format!("{path} {algorithm}");
            let (Some(first), Some(last)) = (samples.first(), samples.last()) else {
                panic!("{context}: no coverage curve in {summary}");
            };
            assert!(
                samples.windows(2).all(|w| w[1].1 >= w[0].1),
                "{context}: coverage fell: {samples:?}"
            );
            assert!(
                last.1 > first.1,
                "{context}: no progress: {:.4} at {} s, {:.4} at {} s",
                first.1,
                first.0,
                last.1,
                last.0
            );
        }
    }
}

#[test]
fn frontier_covers_99_percent_of_the_open_square_with_five_robots_in_time() {
    for seed in ["1", "2", "3"] {
        let args = [
            "run",
            "worlds/open-400.json",
            "--algorithm",
            "frontier",
            "--robots",
            "5",
            "--seed",
            seed,
            "--json",
            "--quiet",
        ];
        let summary = summary_of(&args);
        let limit_s = summary["area_coverage_times_s"]["censored_at_s"].as_f64();
        let at_99 = summary["area_coverage_times_s"]["99"].as_f64();
        println!("frontier open-400 5 robots seed {seed}: 99 % at {at_99:?} s");
        assert!(
            at_99.is_some(),
            "seed {seed}: 99 % not reached by {limit_s:?} s (outcome {}, area {})",
            summary["outcome"],
            summary["area_coverage"]
        );
    }
}
