//! `trisearch run WORLD --out DIR` through the built binary: every file is written and
//! parses as docs/outputs.md says (CSV columns, JSONL objects, well-formed SVG with one
//! trajectory per robot, an HTML page with no network reference), `config.json` reruns the
//! same run, and a bad `--out` is exit code 2 with a message.

use std::fs;
use std::path::{Path, PathBuf};

use e2e_support::{external_worlds_dir, run_trisearch, shipped_worlds_dir};
use serde_json::Value;

const FILES: [&str; 7] = [
    "summary.json",
    "config.json",
    "trajectory.csv",
    "events.jsonl",
    "coverage.csv",
    "figure.svg",
    "replay.html",
];
const TRAJECTORY_HEADER: &str =
    "time_s,robot,x_m,y_m,heading_deg,belief_x_m,belief_y_m,belief_heading_deg,stage";
const COVERAGE_HEADER: &str = "time_s,area_coverage,vertex_coverage,targets_found";

/// A fresh directory under the system's temporary directory, for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trisearch-out-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    dir
}

/// Runs `world` with `extra` flags into `dir`; returns the summary.
fn run_into(world: &Path, dir: &Path, extra: &[&str]) -> Value {
    let mut args: Vec<String> = vec!["run".into(), world.display().to_string()];
    args.extend(extra.iter().map(|s| s.to_string()));
    args.extend(["--out".into(), dir.display().to_string(), "--json".into()]);
    let out = run_trisearch(&args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{args:?}: stdout: {e}"))
}

fn read(dir: &Path, name: &str) -> String {
    fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn check_summary_and_config(dir: &Path, stdout: &Value) {
    let summary: Value = serde_json::from_str(&read(dir, "summary.json")).expect("summary.json");
    let config: Value = serde_json::from_str(&read(dir, "config.json")).expect("config.json");
    assert_eq!(
        summary["config"], config,
        "config.json is the summary's config"
    );
    assert_eq!(summary["world"], stdout["world"]);
    assert_eq!(summary["outcome"], stdout["outcome"]);
}

/// Every row has the documented columns; returns the rows split into fields.
fn csv_rows(text: &str, header: &str, name: &str) -> Vec<Vec<String>> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(header), "{name}: header");
    let columns = header.split(',').count();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    assert!(!rows.is_empty(), "{name}: no rows");
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), columns, "{name} row {}: {row:?}", k + 2);
    }
    rows
}

fn number(field: &str, what: &str) -> f64 {
    field
        .parse::<f64>()
        .unwrap_or_else(|_| panic!("{what}: `{field}` is not a number"))
}

fn check_trajectory(dir: &Path, robots: usize) {
    let rows = csv_rows(
        &read(dir, "trajectory.csv"),
        TRAJECTORY_HEADER,
        "trajectory.csv",
    );
    assert_eq!(rows.len() % robots, 0, "a row per robot per sample");
    let mut last_time = f64::NEG_INFINITY;
    for (k, row) in rows.iter().enumerate() {
        let time = number(&row[0], "time_s");
        assert_eq!(row[1], (k % robots).to_string(), "robot order in row {k}");
        assert!(time >= last_time, "time goes forward at row {k}");
        last_time = time;
        for field in &row[2..8] {
            number(field, "a pose column");
        }
        assert!(
            ["consensus", "search", "finished"].contains(&row[8].as_str()),
            "stage {}",
            row[8]
        );
    }
}

/// The summary's belief error at the end is, robot by robot, the distance between the
/// true and the believed position of the trajectory's last row; its mean and largest agree.
fn check_belief_error(dir: &Path, stdout: &Value, robots: usize) {
    let rows = csv_rows(
        &read(dir, "trajectory.csv"),
        TRAJECTORY_HEADER,
        "trajectory.csv",
    );
    let errors: Vec<f64> = stdout["belief_error_m"]
        .as_array()
        .expect("belief_error_m")
        .iter()
        .map(|e| e.as_f64().expect("a number"))
        .collect();
    assert_eq!(errors.len(), robots, "{stdout}");
    for (row, error) in rows[rows.len() - robots..].iter().zip(&errors) {
        let (x, y) = (number(&row[2], "x_m"), number(&row[3], "y_m"));
        let (bx, by) = (number(&row[5], "belief_x_m"), number(&row[6], "belief_y_m"));
        let from_trajectory = (x - bx).hypot(y - by);
        assert!(
            (from_trajectory - error).abs() < 0.01,
            "robot {}: {error} m in the summary, {from_trajectory} m in the trajectory",
            row[1]
        );
    }
    let mean = errors.iter().sum::<f64>() / robots as f64;
    let max = errors.iter().copied().fold(0.0, f64::max);
    let field = |key: &str| stdout[key].as_f64().expect(key);
    assert!(
        (field("belief_error_mean_m") - mean).abs() < 0.002,
        "{stdout}"
    );
    assert!(
        (field("belief_error_max_m") - max).abs() < 0.002,
        "{stdout}"
    );
}

fn check_coverage(dir: &Path) {
    let rows = csv_rows(&read(dir, "coverage.csv"), COVERAGE_HEADER, "coverage.csv");
    for row in rows {
        let area = number(&row[1], "area_coverage");
        assert!((0.0..=1.0).contains(&area), "{row:?}");
        if !row[2].is_empty() {
            assert!((0.0..=1.0).contains(&number(&row[2], "vertex_coverage")));
        }
        number(&row[3], "targets_found");
    }
}

/// Every line an object with time_s, robot and kind; times never go back; `end` last.
fn check_events(dir: &Path) -> Vec<Value> {
    let text = read(dir, "events.jsonl");
    let events: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("events.jsonl `{l}`: {e}")))
        .collect();
    let mut last = f64::NEG_INFINITY;
    for event in &events {
        assert!(event.is_object(), "{event}");
        let time = event["time_s"]
            .as_f64()
            .unwrap_or_else(|| panic!("{event}"));
        assert!(time >= last, "events in time order: {event}");
        last = time;
        assert!(
            event["robot"].is_u64() || event["robot"].is_null(),
            "{event}"
        );
        assert!(event["kind"].is_string(), "{event}");
    }
    assert_eq!(events.last().map(|e| e["kind"].clone()), Some("end".into()));
    events
}

fn check_figure(dir: &Path, robots: usize) {
    let text = read(dir, "figure.svg");
    let svg = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("figure.svg: {e}"));
    let mut drawn: Vec<usize> = svg
        .descendants()
        .filter(|n| n.has_tag_name("path") && n.attribute("class") == Some("trajectory"))
        .map(|n| {
            n.attribute("data-robot")
                .and_then(|r| r.parse().ok())
                .expect("data-robot")
        })
        .collect();
    drawn.sort_unstable();
    assert_eq!(
        drawn,
        (0..robots).collect::<Vec<_>>(),
        "one trajectory per robot"
    );
}

fn check_replay(dir: &Path) {
    let text = read(dir, "replay.html");
    for reference in [
        "http://",
        "https://",
        "<script src",
        "<link",
        "@import",
        "url(http",
    ] {
        assert!(
            !text.contains(reference),
            "replay.html refers outside: {reference}"
        );
    }
    assert!(text.contains("<canvas"), "replay.html has its canvas");
}

fn check_every_file(dir: &Path, stdout: &Value) -> Vec<Value> {
    for name in FILES {
        assert!(dir.join(name).is_file(), "{name} written");
    }
    let robots = stdout["robots"].as_u64().expect("robots") as usize;
    check_summary_and_config(dir, stdout);
    check_trajectory(dir, robots);
    check_belief_error(dir, stdout, robots);
    check_coverage(dir);
    check_figure(dir, robots);
    check_replay(dir);
    check_events(dir)
}

#[test]
fn run_out_writes_every_file_and_each_parses_on_a_shipped_world() {
    let dir = scratch("paper-targets");
    let world = shipped_worlds_dir().join("paper-targets.json");
    let stdout = run_into(&world, &dir, &["--time-limit", "120"]);
    let events = check_every_file(&dir, &stdout);
    let kinds: Vec<&str> = events.iter().filter_map(|e| e["kind"].as_str()).collect();
    for kind in ["stage_changed", "grid_adopted", "vertex_visited"] {
        assert!(kinds.contains(&kind), "{kind} in events.jsonl: {kinds:?}");
    }
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn run_out_writes_every_file_on_the_stage_worlds() {
    for name in ["stage-cave.json", "stage-hospital.json"] {
        let dir = scratch(name);
        let world = external_worlds_dir().join(name);
        let stdout = run_into(&world, &dir, &["--time-limit", "30", "--loss", "0.2"]);
        let events = check_every_file(&dir, &stdout);
        assert!(
            events.iter().any(|e| e["kind"] == "packets_dropped"),
            "{name}: a 20 % loss drops packets and the log says so"
        );
        let _ = fs::remove_dir_all(&dir);
    }
}

#[test]
fn config_json_reruns_the_same_run() {
    // The algorithm is part of the world as run: a rerun of config.json without flags must
    // run the same controller, with the same pieces dropped.
    let cases: [(&str, &[&str], &str); 3] = [
        ("default", &[], r#"{"name":"trisearch"}"#),
        ("paper", &["--algorithm", "paper"], r#"{"name":"paper"}"#),
        (
            "without",
            &["--without", "intents,peeling"],
            r#"{"name":"trisearch","without":["intents","peeling"]}"#,
        ),
    ];
    let world = shipped_worlds_dir().join("paper-528.json");
    for (name, flags, section) in cases {
        let (first, second) = (scratch(&format!("{name}-1")), scratch(&format!("{name}-2")));
        let mut args = vec!["--time-limit", "60", "--robots", "4", "--seed", "3"];
        args.extend_from_slice(flags);
        let summary = run_into(&world, &first, &args);
        let config: Value = serde_json::from_str(&read(&first, "config.json")).expect("json");
        let expected: Value = serde_json::from_str(section).expect("expected section");
        assert_eq!(
            config["algorithm"], expected,
            "{name}: config.json's algorithm"
        );
        let rerun = run_into(&first.join("config.json"), &second, &[]);
        assert_eq!(rerun["algorithm"], summary["algorithm"], "{name}");
        assert_eq!(rerun["without"], summary["without"], "{name}");
        for file in [
            "trajectory.csv",
            "events.jsonl",
            "coverage.csv",
            "config.json",
        ] {
            assert!(
                read(&first, file) == read(&second, file),
                "{name}: {file} differs on the rerun"
            );
        }
        let _ = fs::remove_dir_all(&first);
        let _ = fs::remove_dir_all(&second);
    }
}

#[test]
fn an_existing_directory_is_reused() {
    let dir = scratch("reused");
    fs::create_dir_all(&dir).expect("mkdir");
    fs::write(dir.join("events.jsonl"), "stale\n").expect("write");
    let world = shipped_worlds_dir().join("paper-528.json");
    let stdout = run_into(&world, &dir, &["--time-limit", "10"]);
    check_every_file(&dir, &stdout);
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn out_onto_a_file_is_refused_with_exit_code_2() {
    let dir = scratch("file");
    fs::create_dir_all(&dir).expect("mkdir");
    let file = dir.join("not-a-dir");
    fs::write(&file, "x").expect("write");
    let world = shipped_worlds_dir().join("paper-528.json");
    for out in [file.clone(), file.join("below")] {
        let output = run_trisearch([
            "run".as_ref(),
            world.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{}: {stderr}", out.display());
        assert!(stderr.contains("--out"), "{stderr}");
        assert!(stderr.contains(&out.display().to_string()), "{stderr}");
        assert!(output.stdout.is_empty(), "nothing run");
    }
    let output = run_trisearch(["run", "worlds/paper-528.json", "--out"]);
    assert_eq!(output.status.code(), Some(2), "--out needs a value");
    let _ = fs::remove_dir_all(&dir);
}

#[test]
fn a_crash_is_logged_and_the_crashed_robot_stands_still_in_the_trajectory() {
    let (first, second) = (scratch("before-crash"), scratch("crash"));
    let world = shipped_worlds_dir().join("paper-528.json");
    run_into(&world, &first, &["--time-limit", "20"]);
    let mut config: Value = serde_json::from_str(&read(&first, "config.json")).expect("config");
    config["faults"]["crashes"] = serde_json::json!([{"robot": 1, "at_s": 5.0}]);
    let crashing = first.join("crashing.json");
    fs::write(&crashing, config.to_string()).expect("write world");
    let stdout = run_into(&crashing, &second, &[]);
    let events = check_every_file(&second, &stdout);
    let crash = events
        .iter()
        .find(|e| e["kind"] == "fault")
        .unwrap_or_else(|| panic!("no fault in events.jsonl"));
    assert_eq!(crash["robot"], 1, "{crash}");
    assert_eq!(crash["fault"], "crash", "{crash}");
    assert_eq!(crash["time_s"], 5.0, "{crash}");
    // After the crash robot 1's true and believed poses no longer change.
    let rows = csv_rows(
        &read(&second, "trajectory.csv"),
        TRAJECTORY_HEADER,
        "trajectory",
    );
    let after: Vec<&Vec<String>> = rows
        .iter()
        .filter(|r| r[1] == "1" && number(&r[0], "time_s") >= 6.0)
        .collect();
    assert!(after.len() > 10);
    assert!(
        after.windows(2).all(|w| w[0][2..8] == w[1][2..8]),
        "robot 1 moved after it crashed"
    );
    let _ = fs::remove_dir_all(&first);
    let _ = fs::remove_dir_all(&second);
}

/// The replay's size budget (docs/outputs.md): a 15-robot, 30-minute run stays within a
/// few MB because the page is decimated.
const REPLAY_BUDGET_BYTES: u64 = 4 * 1024 * 1024;

#[test]
fn the_replay_of_15_robots_for_30_minutes_stays_within_its_budget() {
    let dir = scratch("budget");
    let world = shipped_worlds_dir().join("paper-528.json");
    let flags = [
        "--robots",
        "15",
        "--time-limit",
        "1800",
        "--algorithm",
        "wander",
    ];
    let stdout = run_into(&world, &dir, &flags);
    assert_eq!(
        stdout["sim_time_s"], 1800.0,
        "wander runs to the time limit"
    );
    let bytes = fs::metadata(dir.join("replay.html"))
        .expect("replay.html")
        .len();
    assert!(
        bytes <= REPLAY_BUDGET_BYTES,
        "replay.html is {bytes} bytes, over {REPLAY_BUDGET_BYTES}"
    );
    // trajectory.csv is not decimated: a row per robot per tick, t = 0 included.
    let rows = read(&dir, "trajectory.csv").lines().count() - 1;
    assert_eq!(rows, 15 * 18_001);
    let _ = fs::remove_dir_all(&dir);
}
