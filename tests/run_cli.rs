//! `trisearch run` through the built binary: the JSON summary has every documented key, the
//! same seed and flags give the same summary byte for byte, flags override the world, and
//! bad flags exit 2 with a message.

use e2e_support::run_trisearch;
use serde_json::Value;

/// Keys `--json` promises (issue 4), in the order they are printed.
const KEYS: [&str; 39] = [
    "world",
    "seed",
    "robots",
    "algorithm",
    "without",
    "params",
    "mission",
    "outcome",
    "sim_time_s",
    "consensus_time_s",
    "grids",
    "grids_final",
    "free_area_m2",
    "searchable_area_m2",
    "area_coverage",
    "area_coverage_times_s",
    "area_coverage_curve",
    "missed_area_m2",
    "missed_regions",
    "missed_regions_total",
    "unsearchable_area_m2",
    "vertices_total",
    "vertices_visited",
    "vertex_coverage",
    "coverage_complete_time_s",
    "vertex_grids",
    "targets_total",
    "targets_found",
    "target_times_s",
    "distance_m",
    "belief_error_m",
    "belief_error_mean_m",
    "belief_error_max_m",
    "collisions",
    "packets",
    "failed_robots",
    "wall_time_s",
    "real_time_factor",
    "config",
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
    // Per robot too (docs/reliability.md), in robot order, summing to the team's figures.
    let per_robot = packets["per_robot"].as_array().cloned().unwrap_or_default();
    assert_eq!(
        Some(per_robot.len() as u64),
        summary["robots"].as_u64(),
        "{packets}"
    );
    for key in ["sent", "delivered", "dropped", "bytes"] {
        let sum: u64 = per_robot.iter().filter_map(|r| r[key].as_u64()).sum();
        assert_eq!(Some(sum), packets[key].as_u64(), "{key}: {packets}");
    }
}

#[test]
fn a_run_reruns_exactly_from_the_config_in_its_own_summary() {
    let args = [
        "worlds/paper-528.json",
        "--robots",
        "3",
        "--seed",
        "5",
        "--time-limit",
        "40",
        "--loss",
        "0.2",
    ];
    let first = run_json(&args);
    let config = &first["config"];
    assert_eq!(config["seed"], 5, "{config}");
    assert_eq!(config["time_limit_s"], 40.0, "{config}");
    assert!(
        config["robot"]["radius_m"].as_f64().is_some(),
        "defaults filled in: {config}"
    );
    assert!(
        config["radio"]["loss"].is_object(),
        "--loss is part of the world as run: {config}"
    );
    let dir = std::env::temp_dir().join(format!("trisearch-config-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let path = dir.join("config.json");
    std::fs::write(&path, config.to_string()).unwrap_or_else(|e| panic!("{e}"));
    let again = run_json(&[path.to_str().unwrap_or("")]);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(
        without_timing(first).to_string(),
        without_timing(again).to_string()
    );
}

#[test]
fn the_area_figures_are_consistent() {
    let summary = run_json(&[
        "worlds/room-corridor.json",
        "--seed",
        "2",
        "--time-limit",
        "20",
    ]);
    let free = summary["free_area_m2"].as_f64().unwrap_or(f64::NAN);
    let searchable = summary["searchable_area_m2"].as_f64().unwrap_or(f64::NAN);
    let coverage = summary["area_coverage"].as_f64().unwrap_or(f64::NAN);
    let missed = summary["missed_area_m2"].as_f64().unwrap_or(f64::NAN);
    // 12 × 8 m room plus a 6 × 0.7 m corridor (100.2 m²; the figures are counted on the
    // coverage raster of r_s/6 cells), all of it within sight of somewhere a robot can drive.
    assert!((free - 100.2).abs() < 2.0, "{summary}");
    assert!((searchable - free).abs() < 0.5, "{summary}");
    assert!(
        coverage > 0.0 && coverage < 1.0,
        "20 s is not enough: {summary}"
    );
    assert!(
        (missed - searchable * (1.0 - coverage)).abs() < 0.2,
        "{summary}"
    );
    let regions = summary["missed_regions"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert!(!regions.is_empty(), "{summary}");
    let areas: Vec<f64> = regions
        .iter()
        .filter_map(|r| r["area_m2"].as_f64())
        .collect();
    assert!(
        areas.windows(2).all(|w| w[0] >= w[1]),
        "largest first: {areas:?}"
    );
    assert_eq!(summary["outcome"], "time_limit");
    assert!(
        summary["area_coverage_times_s"]["100"].is_null(),
        "{summary}"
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
    let cases: [(&[&str], &str); 9] = [
        (
            &["run", "worlds/paper-528.json", "--param", "alpha=1"],
            "algorithm.params.alpha: `trisearch` takes no parameters (`alpha` given) (set by --param alpha=1)",
        ),
        (
            &["run", "worlds/paper-528.json", "--param", "alpha"],
            "`alpha` is not key=value",
        ),
        (
            &["run", "worlds/paper-528.json", "--without", "intents,nope"],
            "`nope` is not a piece of `trisearch`; the pieces are: calibration,",
        ),
        (
            &[
                "run",
                "worlds/paper-528.json",
                "--algorithm",
                "paper",
                "--without",
                "intents",
            ],
            "--without works with `trisearch` only",
        ),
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
        e2e_support::assert_refused(args, expected);
    }
}

#[test]
fn sweep_runs_every_combination_and_does_not_depend_on_thread_timing() {
    let args = [
        "sweep",
        "worlds/experiment-16.json",
        "--robots",
        "1,2",
        "--seeds",
        "2",
        "--format",
        "csv",
        "--quiet",
    ];
    let first = run_trisearch(args);
    assert_eq!(
        first.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&first.stderr)
    );
    let csv = String::from_utf8_lossy(&first.stdout).to_string();
    let rows: Vec<&str> = csv.lines().filter(|l| !l.is_empty()).collect();
    // Header, then 2 algorithms × 2 team sizes × 2 seeds.
    assert_eq!(rows.len(), 1 + 8, "{csv}");
    assert!(
        rows[0].starts_with("algorithm,robots,seed,outcome"),
        "{csv}"
    );
    for algorithm in ["trisearch", "paper"] {
        assert_eq!(
            rows.iter()
                .filter(|r| r.starts_with(&format!("{algorithm},")))
                .count(),
            4,
            "{csv}"
        );
    }
    // Two runs at a time, finishing in any order: the table is sorted, so it is the same.
    let mut jobs_one = args.to_vec();
    jobs_one.extend(["--jobs", "1"]);
    let second = run_trisearch(&jobs_one);
    assert_eq!(
        csv,
        String::from_utf8_lossy(&second.stdout),
        "sweep output changed"
    );
}

#[test]
fn sweep_and_bench_refuse_bad_team_sizes() {
    let cases: [&[&str]; 3] = [
        &["sweep", "worlds/open-400.json", "--robots", "0"],
        &["sweep", "worlds/open-400.json", "--robots", "5-2"],
        &["bench", "--robots", "x", "--ticks", "1"],
    ];
    for args in cases {
        let output = run_trisearch(args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("team-size list"), "{args:?}: {stderr}");
    }
}

/// The figures every measured run of `trisearch bench` reports (timings are present and
/// numbers, never compared with anything).
const RUN_FIGURES: [&str; 9] = [
    "wall_s",
    "ticks_per_s",
    "real_time_factor",
    "handshake_s",
    "floor_ratio",
    "sim_time_s",
    "cpu_s",
    "scheduler_cpu_s",
    "peak_resident_mb",
];
const PHASES: [&str; 9] = [
    "setup_s",
    "faults_s",
    "sensing_s",
    "radio_s",
    "exchange_s",
    "controllers_s",
    "physics_s",
    "metrics_s",
    "recorder_s",
];

fn assert_figures(row: &Value, figures: &[&str], report: &Value) {
    for figure in figures {
        assert!(
            row[figure].as_f64().is_some_and(|x| x >= 0.0),
            "{figure} missing in {row}\n{report}"
        );
    }
}

#[test]
fn bench_quick_writes_every_figure() {
    let dir = std::env::temp_dir().join(format!("trisearch-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let out = dir.join("bench.json");
    let out_arg = out.display().to_string();
    let output = run_trisearch(["bench", "--quick", "--out", out_arg.as_str()]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stdout}{stderr}");
    assert!(stdout.contains("| target |"), "{stdout}");
    let text = std::fs::read_to_string(&out).expect("bench.json written");
    let report: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
    let _ = std::fs::remove_dir_all(&dir);
    assert!(report["machine"]["cores"].as_u64() >= Some(1), "{report}");
    assert!(report["machine"].get("cpu_model").is_some(), "{report}");
    let wander = report["wander"].as_array().expect("wander rows");
    let search = report["search"].as_array().expect("search rows");
    assert_eq!(column(wander, "robots"), [15, 100], "{report}");
    assert_eq!(column(search, "robots"), [3, 15], "{report}");
    for row in wander.iter().chain(search) {
        assert_figures(row, &RUN_FIGURES, &report);
        assert_figures(&row["phases"], &PHASES, &report);
        assert!(row["floor"]["ticks"] == row["ticks"], "{row}");
        // Measured, not left at the zero of runs that do not ask for it.
        let controllers_s = row["phases"]["controllers_s"].as_f64();
        assert!(controllers_s > Some(0.0), "controllers not measured: {row}");
    }
    assert!(wander.iter().all(|r| r["ticks"] == 20), "{report}");
    assert!(
        search.iter().all(|r| r["algorithm"] == "trisearch"),
        "{report}"
    );
    let sweep = &report["sweep"];
    assert_eq!(sweep["runs"], 4, "{report}");
    assert_figures(
        sweep,
        &["wall_s", "floor_s", "floor_ratio", "cpu_s"],
        &report,
    );
    assert_figures(&sweep["phases"], &PHASES, &report);
    let handshake = report["handshake"].as_array().expect("handshake rows");
    let mut sizes = column(handshake, "threads");
    sizes.dedup();
    assert_eq!(sizes, [3, 15, 100], "{report}");
    for size in [3, 15, 100] {
        let rows: Vec<&Value> = handshake.iter().filter(|r| r["threads"] == size).collect();
        // The scheduler waking every robot, and the wake chains.
        assert_eq!(rows[0]["wake_chains"], 0, "{report}");
        assert_ne!(rows[1]["wake_chains"], 0, "{report}");
        // A team that spins is measured parking at once too, to show what the spin saves.
        if rows[0]["spins"] == true {
            assert_eq!(rows.len(), 3, "{report}");
            assert_eq!(rows[2]["spins"], false, "{report}");
        } else {
            assert_eq!(rows.len(), 2, "{report}");
        }
    }
    for row in handshake {
        assert_figures(row, &["us_per_robot_tick", "tick_ms", "spawn_s"], &report);
    }
    assert!(
        !report["targets"].as_array().expect("targets").is_empty(),
        "{report}"
    );
}

fn column(rows: &[Value], key: &str) -> Vec<Value> {
    rows.iter().map(|r| r[key].clone()).collect()
}

#[test]
fn bench_refuses_an_unwritable_report_before_measuring() {
    let output = run_trisearch(["bench", "--quick", "--out", "/nonexistent-dir/bench.json"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--out /nonexistent-dir/bench.json"),
        "{stderr}"
    );
    assert!(
        !stderr.contains("measured"),
        "measured before refusing: {stderr}"
    );
}

#[test]
fn a_reader_that_stops_early_ends_the_run_quietly() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    let world = e2e_support::shipped_worlds_dir().join("experiment-16.json");
    for args in [
        vec!["run", "--robots", "1"],
        vec!["sweep", "--robots", "1", "--seeds", "1"],
    ] {
        let mut child = Command::new(e2e_support::trisearch_bin())
            .args(&args)
            .arg(&world)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start trisearch: {e}"));
        // Close the read end before anything is written, like `trisearch run … | head -0`.
        drop(child.stdout.take());
        let mut stderr = String::new();
        if let Some(mut err) = child.stderr.take() {
            err.read_to_string(&mut stderr).unwrap_or_default();
        }
        let status = child.wait().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(status.code(), Some(0), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

#[test]
fn validate_counts_the_vertices_run_scores() {
    for name in ["experiment-16", "room-corridor"] {
        let world = e2e_support::shipped_worlds_dir().join(format!("{name}.json"));
        let validate = run_trisearch([std::ffi::OsStr::new("validate"), world.as_os_str()]);
        let line = String::from_utf8_lossy(&validate.stdout).to_string();
        let counted: f64 = line
            .split(", ")
            .find_map(|part| {
                part.strip_suffix(" required grid vertices (on robot 0's starting grid)\n")
            })
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("{name}: no vertex count in `{line}`"));
        for seed in ["1", "2"] {
            let path = world.to_string_lossy().to_string();
            let summary = run_json(&[&path, "--seed", seed, "--time-limit", "40"]);
            for grid in summary["vertex_grids"].as_array().into_iter().flatten() {
                let scored = grid["total"].as_f64().unwrap_or(0.0);
                assert!(
                    (scored - counted).abs() <= 0.1 * counted,
                    "{name} seed {seed}: validate says {counted}, run scores {scored} on {grid}"
                );
            }
        }
    }
}

#[test]
fn a_run_cut_short_in_stage_1_says_so() {
    let world = e2e_support::shipped_worlds_dir().join("paper-528.json");
    let path = world.to_string_lossy().to_string();
    let stage_line = |algorithm: &str| {
        let output = run_trisearch([
            "run",
            &path,
            "--time-limit",
            "0.5",
            "--algorithm",
            algorithm,
        ]);
        String::from_utf8_lossy(&output.stdout)
            .lines()
            .find(|l| l.trim_start().starts_with("stage 1"))
            .unwrap_or_default()
            .to_string()
    };
    for algorithm in ["trisearch", "paper"] {
        let line = stage_line(algorithm);
        assert!(
            line.ends_with("stage 1    not finished at the time limit"),
            "{algorithm}: `{line}`"
        );
    }
    let line = stage_line("wander");
    assert!(line.contains("builds no grid"), "wander: `{line}`");
}

#[test]
fn the_summary_title_names_the_dropped_pieces_and_every_tunable() {
    let world = e2e_support::shipped_worlds_dir().join("open-400.json");
    let path = world.to_string_lossy().to_string();
    let title = |extra: &[&str]| {
        let mut args = vec!["run", &path, "--time-limit", "1", "--robots", "1"];
        args.extend_from_slice(extra);
        let output = run_trisearch(&args);
        String::from_utf8_lossy(&output.stdout)
            .lines()
            .next()
            .unwrap_or_default()
            .to_string()
    };
    let levy = title(&["--algorithm", "levy", "--param", "alpha=1.2"]);
    assert!(
        levy.contains("(levy with alpha=1.2,min_step_m=1, seed 1)"),
        "{levy}"
    );
    let dropped = title(&["--without", "intents,peeling"]);
    assert!(
        dropped.contains("(trisearch without intents+peeling, seed 1)"),
        "{dropped}"
    );
}
