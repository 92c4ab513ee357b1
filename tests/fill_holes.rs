//! `trisearch-holes` (issue 15's hole filling) end to end: in room-corridor the 0.7 m
//! dead-end corridor holds no vertex, so `trisearch` never senses it; with `fill-holes` the
//! team drives in, senses ≥ 99.9 % of the searchable area and ends by itself, and without
//! the piece it does not reach 99.9 %. Measured by the ground truth (docs/metrics.md); seeds
//! printed on failure.

use e2e_support::{run_trisearch, shipped_worlds_dir};
use serde_json::Value;

/// Seeds 1–3 end at 461, 415 and 761 s (docs/algorithm.md, "Filling the holes" and
/// "Localisation"). The limit is what a user may expect of a room this size, not a margin
/// fitted to the slowest seed.
const TIME_LIMIT_S: &str = "900";

/// The run's area coverage and whether it ended by itself.
fn area_coverage(seed: u64, without: &[&str]) -> (f64, bool) {
    let world = shipped_worlds_dir().join("room-corridor.json");
    let mut args: Vec<String> = [
        "run",
        &world.display().to_string(),
        "--json",
        "--algorithm",
        "trisearch-holes",
        "--robots",
        "3",
        "--time-limit",
        TIME_LIMIT_S,
        "--seed",
        &seed.to_string(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if !without.is_empty() {
        args.push("--without".into());
        args.push(without.join(","));
    }
    let output = run_trisearch(&args);
    assert_eq!(output.status.code(), Some(0), "seed {seed}: {args:?}");
    let summary: Value = serde_json::from_slice(&output.stdout).expect("JSON summary");
    let area = summary["area_coverage"].as_f64().expect("area_coverage");
    (area, summary["outcome"] != "time_limit")
}

#[test]
fn filling_the_holes_senses_the_corridor_no_vertex_reaches() {
    for seed in 1..=3 {
        let (with, ended) = area_coverage(seed, &[]);
        assert!(with >= 0.999, "seed {seed}: {with} with fill-holes");
        assert!(
            ended,
            "seed {seed}: the search with fill-holes did not end by itself"
        );
        let (without, _) = area_coverage(seed, &["fill-holes"]);
        assert!(without < 0.999, "seed {seed}: {without} without fill-holes");
    }
}
