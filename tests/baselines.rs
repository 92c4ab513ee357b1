//! End to end: the comparison walks of Table III (`random-walk`, `levy`) on the open
//! 400 m² square of the paper's ref. [40], five robots, seeds 1–3. A walk never knows it is
//! done, so it runs to the time limit; its area coverage must grow over the run, its
//! potential field must keep it off the walls, and its tunables are checked like every
//! other input.

use e2e_support::{assert_refused, run_trisearch};
use serde_json::Value;

/// Simulated seconds per run: long enough for five robots to sense most of the square.
const TIME_LIMIT_S: &str = "900";

/// Robot–wall and robot–robot contacts of a run of five walking robots in 900 s: none, as
/// measured when this test was added in all six runs (the field stops a robot about
/// 0.47 m off a wall it meets head-on, docs/algorithm.md, "Baselines"; with the field's
/// gains at 0, seed 1 touches the walls 37 times walking at random and 45 times as levy).
const CONTACTS: u64 = 0;

/// `trisearch sweep` of `levy` on the open square, then `more`.
fn levy_sweep<'a>(more: &[&'a str]) -> Vec<&'a str> {
    [
        &["sweep", "worlds/open-400.json", "--algorithm", "levy"][..],
        more,
    ]
    .concat()
}

/// Runs trisearch with `args`, which must succeed; its stdout.
fn succeeded(args: &[&str]) -> Vec<u8> {
    let output = run_trisearch(args);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{args:?}: {stderr}");
    output.stdout
}

fn walk(algorithm: &str, seed: u64, out: &std::path::Path) -> Value {
    let (seed_text, out_text) = (seed.to_string(), out.display().to_string());
    let stdout = succeeded(&[
        "run",
        "worlds/open-400.json",
        "--algorithm",
        algorithm,
        "--robots",
        "5",
        "--seed",
        &seed_text,
        "--time-limit",
        TIME_LIMIT_S,
        "--json",
        "--quiet",
        "--out",
        &out_text,
    ]);
    serde_json::from_slice(&stdout)
        .unwrap_or_else(|e| panic!("{algorithm} seed {seed}: not JSON: {e}"))
}

/// The area coverage of coverage.csv, once a simulated second.
fn coverage_curve(out: &std::path::Path) -> Vec<f64> {
    let text = std::fs::read_to_string(out.join("coverage.csv"))
        .unwrap_or_else(|e| panic!("{}: {e}", out.display()));
    text.lines()
        .skip(1)
        .filter_map(|line| line.split(',').nth(1)?.parse().ok())
        .collect()
}

#[test]
fn walks_run_to_the_time_limit_covering_more_and_more_off_the_walls() {
    let dir = std::env::temp_dir().join(format!("trisearch-baselines-{}", std::process::id()));
    for algorithm in ["random-walk", "levy"] {
        for seed in 1..=3u64 {
            let out = dir.join(format!("{algorithm}-{seed}"));
            let summary = walk(algorithm, seed, &out);
            let context = format!("{algorithm} seed {seed}");
            assert_eq!(summary["outcome"], "time_limit", "{context}: {summary}");
            assert_eq!(summary["sim_time_s"], 900.0, "{context}");
            for kind in ["robot_wall", "robot_robot"] {
                let contacts = summary["collisions"][kind].as_u64().unwrap_or(u64::MAX);
                assert!(
                    contacts == CONTACTS,
                    "{context}: {contacts} {kind} contacts"
                );
            }
            let curve = coverage_curve(&out);
            assert!(
                curve.windows(2).all(|w| w[1] >= w[0]),
                "{context}: coverage never falls"
            );
            let at = |s: usize| curve.get(s).copied().unwrap_or(f64::NAN);
            assert!(
                at(60) < at(300) && at(300) < at(900),
                "{context}: coverage {} at 1 min, {} at 5 min, {} at 15 min",
                at(60),
                at(300),
                at(900)
            );
            // Whatever was not reached is censored at the run's end, not timed at it.
            let times = &summary["area_coverage_times_s"];
            if times["100"].is_null() {
                assert_eq!(times["censored_at_s"], 900.0, "{context}: {times}");
            }
            assert_eq!(
                summary["packets"]["sent"], 0,
                "{context}: explore walks are silent"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_misspelt_tunable_is_refused_naming_the_right_one() {
    assert_refused(
        &[
            "run",
            "worlds/open-400.json",
            "--algorithm",
            "levy",
            "--param",
            "alfa=1",
        ],
        "alpha",
    );
    assert_refused(
        &[
            "sweep",
            "worlds/open-400.json",
            "--algorithm",
            "levy,random-walk",
            "--param",
            "alpha=1,2",
            "--robots",
            "1",
            "--seeds",
            "1",
        ],
        "step_m",
    );
}

#[test]
fn a_sweep_over_alpha_gives_one_row_per_value() {
    let stdout = succeeded(&levy_sweep(&[
        "--param",
        "alpha=1,1.5,2",
        "--robots",
        "2",
        "--seeds",
        "1",
        "--time-limit",
        "60",
        "--format",
        "json",
        "--quiet",
    ]));
    let rows: Value = serde_json::from_slice(&stdout).unwrap_or(Value::Null);
    let labels: Vec<&str> = rows
        .as_array()
        .map(|rows| {
            rows.iter()
                .filter_map(|r| r["algorithm"].as_str())
                .collect()
        })
        .unwrap_or_default();
    assert_eq!(
        labels,
        [
            "levy with alpha=1",
            "levy with alpha=1.5",
            "levy with alpha=2"
        ]
    );
}

#[test]
fn the_same_seed_walks_the_same_way() {
    let dir = std::env::temp_dir().join(format!("trisearch-walk-seed-{}", std::process::id()));
    for algorithm in ["random-walk", "levy"] {
        let strip = |mut summary: Value| {
            for clock in ["wall_time_s", "real_time_factor"] {
                summary[clock] = Value::Null;
            }
            summary
        };
        let first = strip(walk(algorithm, 4, &dir.join("a")));
        let again = strip(walk(algorithm, 4, &dir.join("b")));
        let other = strip(walk(algorithm, 5, &dir.join("c")));
        assert_eq!(first, again, "{algorithm}: same seed, same run");
        assert_ne!(first["distance_m"], other["distance_m"], "{algorithm}");
        let trajectory = |run: &str| std::fs::read(dir.join(run).join("trajectory.csv")).ok();
        assert!(
            trajectory("a").is_some(),
            "{algorithm}: trajectory.csv written"
        );
        assert_eq!(
            trajectory("a"),
            trajectory("b"),
            "{algorithm}: same trajectories"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_slurm_script_passes_the_swept_values_on() {
    let out = std::env::temp_dir().join(format!("trisearch-walk-slurm-{}", std::process::id()));
    let out_text = out.display().to_string();
    let stdout = succeeded(&levy_sweep(&[
        "--param",
        "alpha=1,1.5",
        "--param",
        "min_step_m=2",
        "--robots",
        "1,5",
        "--seeds",
        "2",
        "--slurm",
        "2",
        "--out",
        &out_text,
    ]));
    let script = String::from_utf8_lossy(&stdout);
    assert!(
        script.contains("--param 'alpha=1,1.5' --param 'min_step_m=2'"),
        "{script}"
    );
}

#[test]
fn grid_rows_of_the_sweep_table_are_blank_for_an_algorithm_without_a_grid() {
    let stdout = succeeded(&[
        "sweep",
        "tests/stress-room.json",
        "--algorithm",
        "levy,trisearch",
        "--robots",
        "1",
        "--seeds",
        "1",
        "--time-limit",
        "20",
        "--quiet",
    ]);
    let text = String::from_utf8_lossy(&stdout);
    let (levy, trisearch) = text
        .split_once("**trisearch**")
        .unwrap_or_else(|| panic!("no trisearch table:\n{text}"));
    for row in ["| runs at 100 % |", "| one grid at the end of stage 1 |"] {
        let cell = |table: &str| {
            table
                .lines()
                .find(|l| l.starts_with(row))
                .unwrap_or_else(|| panic!("no row `{row}`:\n{table}"))
                .to_owned()
        };
        assert_eq!(cell(levy), format!("{row} — |"), "levy builds no grid");
        assert!(cell(trisearch).contains("/1 |"), "{}", cell(trisearch));
    }
}
