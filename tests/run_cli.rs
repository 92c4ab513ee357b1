//! `trisearch run` through the built binary: the JSON summary has every documented key, the
//! same seed and flags give the same summary byte for byte, flags override the world, and
//! bad flags exit 2 with a message.

use e2e_support::run_trisearch;
use serde_json::Value;

/// Keys `--json` promises (issue 4), in the order they are printed.
const KEYS: [&str; 23] = [
    "world",
    "seed",
    "robots",
    "algorithm",
    "mission",
    "outcome",
    "sim_time_s",
    "consensus_time_s",
    "grids",
    "vertices_total",
    "vertices_visited",
    "vertex_coverage",
    "coverage_complete_time_s",
    "area_coverage",
    "targets_total",
    "targets_found",
    "target_times_s",
    "distance_m",
    "collisions",
    "packets",
    "failed_robots",
    "wall_time_s",
    "real_time_factor",
];

fn run_json(args: &[&str]) -> Value {
    let mut full = vec!["run"];
    full.extend_from_slice(args);
    full.push("--json");
    let output = run_trisearch(&full);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(
        output.status.code(),
        Some(0),
        "trisearch {full:?} failed:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(
        stdout.lines().count(),
        1,
        "exactly one JSON line:\n{stdout}"
    );
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("not JSON ({e}):\n{stdout}"))
}

/// The summary without the fields that measure the machine rather than the run.
fn without_timing(mut summary: Value) -> Value {
    if let Some(object) = summary.as_object_mut() {
        object.remove("wall_time_s");
        object.remove("real_time_factor");
    }
    summary
}

#[test]
fn json_summary_has_every_key_and_the_flags_win() {
    let summary = run_json(&[
        "worlds/paper-528.json",
        "--algorithm",
        "wander",
        "--robots",
        "4",
        "--seed",
        "11",
        "--time-limit",
        "20",
        "--loss",
        "0.5",
    ]);
    let object = summary.as_object().expect("an object");
    for key in KEYS {
        assert!(object.contains_key(key), "missing key {key} in {summary}");
    }
    assert_eq!(summary["world"], "paper-528");
    assert_eq!(summary["robots"], 4);
    assert_eq!(summary["seed"], 11);
    assert_eq!(summary["algorithm"], "wander");
    assert_eq!(summary["outcome"], "time_limit");
    assert_eq!(summary["sim_time_s"], 20.0);
    assert_eq!(summary["distance_m"].as_array().map(Vec::len), Some(4));
    // The wander baseline builds no grid: those fields are null, not invented.
    for key in [
        "consensus_time_s",
        "grids",
        "vertices_total",
        "vertex_coverage",
    ] {
        assert!(summary[key].is_null(), "{key} should be null: {summary}");
    }
    let packets = &summary["packets"];
    assert!(packets["sent"].as_u64() > Some(0), "{packets}");
    assert!(
        packets["dropped_by_cause"]["random_loss"].as_u64() > Some(0),
        "--loss 0.5 dropped nothing: {packets}"
    );
}

#[test]
fn same_seed_same_summary_byte_for_byte() {
    for seed in ["1", "2"] {
        let args = [
            "worlds/paper-obstacles.json",
            "--algorithm",
            "wander",
            "--robots",
            "5",
            "--seed",
            seed,
            "--time-limit",
            "15",
        ];
        let first = without_timing(run_json(&args));
        let second = without_timing(run_json(&args));
        assert_eq!(first.to_string(), second.to_string(), "seed {seed}");
    }
}

#[test]
fn bad_run_flags_exit_2_with_a_message() {
    let cases: [(&[&str], &str); 5] = [
        (
            &["run", "worlds/paper-528.json", "--loss", "1.5"],
            "probability",
        ),
        (
            &["run", "worlds/paper-528.json", "--algorithm", "nope"],
            "possible values",
        ),
        (&["run", "worlds/paper-528.json", "--robots", "-3"], "-3"),
        (
            &["run", "worlds/paper-528.json", "--time-limit", "-1"],
            "time_limit_s",
        ),
        (&["run", "worlds/no-such-world.json"], "no-such-world.json"),
    ];
    for (args, expected) in cases {
        let output = run_trisearch(args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}:\n{stderr}");
        assert!(
            stderr.contains(expected),
            "{args:?}: `{expected}` not in:\n{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{args:?}:\n{stderr}");
    }
}
