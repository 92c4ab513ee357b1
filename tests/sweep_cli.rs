//! `trisearch sweep --out`, `--resume`, `--shard`, `trisearch merge` and `--slurm` through
//! the built binary (issue 16): the outputs do not depend on `--jobs`, on sharding or on
//! an interruption, and bad flags exit 2 with a message naming what is wrong.
//! tests/slurm/run.sh submits the `--slurm` script to a real Slurm.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use e2e_support::{assert_refused as refused, repo_root, run_trisearch, trisearch_bin};

/// The files a sweep leaves that must not depend on how it was carried out.
const RESULTS: [&str; 6] = [
    "runs.csv",
    "table.md",
    "table.csv",
    "plot.svg",
    "coverage.svg",
    "sweep.json",
];

/// A small, fast sweep: 2 algorithms × 2 team sizes × 2 seeds.
const SMALL: [&str; 6] = [
    "worlds/experiment-16.json",
    "--robots",
    "1,2",
    "--seeds",
    "2",
    "--quiet",
];

/// A fresh scratch directory for one test (removed first if an earlier run left it).
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trisearch-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

fn sweep(flags: &[&str], out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["sweep"];
    args.extend(flags);
    args.extend(["--out", out.to_str().unwrap_or_default()]);
    args.extend(extra);
    run_trisearch(&args)
}

fn succeeded(output: &Output, what: &str) {
    assert_eq!(
        output.status.code(),
        Some(0),
        "{what}:\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every result file of `a` equals `b`'s, byte for byte.
fn same_results(a: &Path, b: &Path) {
    for file in RESULTS {
        assert!(
            read(&a.join(file)) == read(&b.join(file)),
            "{file} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

/// The cells of one CSV line (RFC 4180 quoting, as runs.csv writes it).
fn csv_cells(line: &str) -> Vec<String> {
    let (mut cells, mut cell, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => cells.push(std::mem::take(&mut cell)),
            _ => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

#[test]
fn runs_csv_has_every_summary_key_and_does_not_depend_on_jobs() {
    let dir = scratch("jobs");
    let (one, two) = (dir.join("one"), dir.join("two"));
    succeeded(&sweep(&SMALL, &one, &["--jobs", "1"]), "--jobs 1");
    succeeded(&sweep(&SMALL, &two, &["--jobs", "2"]), "--jobs 2");
    same_results(&one, &two);

    let csv = read(&one.join("runs.csv"));
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 8, "{csv}");
    let header = csv_cells(lines[0]);
    for key in [
        "world",
        "seed",
        "robots",
        "algorithm",
        "outcome",
        "sim_time_s",
        "area_coverage",
    ] {
        assert!(
            header.iter().any(|h| h == key),
            "no column {key}: {header:?}"
        );
    }
    for key in [
        "collisions.robot_wall",
        "packets.dropped_by_cause.corrupted",
        "area_coverage_times_s.99.9",
    ] {
        assert!(
            header.iter().any(|h| h == key),
            "no dotted column {key}: {header:?}"
        );
    }
    for left_out in [
        "wall_time_s",
        "real_time_factor",
        "config",
        "area_coverage_curve",
    ] {
        assert!(
            !header.iter().any(|h| h == left_out),
            "{left_out} must stay out: {header:?}"
        );
    }
    // Rows in plan order: algorithm, then team size, then seed.
    let column = |name: &str| header.iter().position(|h| h == name).unwrap_or(usize::MAX);
    let keys: Vec<(String, String, String)> = lines[1..]
        .iter()
        .map(|line| {
            let cells = csv_cells(line);
            assert_eq!(cells.len(), header.len(), "{line}");
            let cell = |name: &str| cells.get(column(name)).cloned().unwrap_or_default();
            (cell("algorithm"), cell("robots"), cell("seed"))
        })
        .collect();
    let expected: Vec<(String, String, String)> = ["trisearch", "paper"]
        .iter()
        .flat_map(|a| ["1", "2"].map(move |n| (a, n)))
        .flat_map(|(a, n)| ["1", "2"].map(move |s| (a.to_string(), n.to_string(), s.to_string())))
        .collect();
    assert_eq!(keys, expected);
    row_equals_run_json(&header, &csv_cells(lines[6]));
    coverage_svg_has_a_curve_per_algorithm_and_team(&read(&one.join("coverage.svg")), 2 * 2);
    let _ = std::fs::remove_dir_all(&dir);
}

/// coverage.svg draws one mean curve (201 points, rising from 0 % and never falling:
/// area once sensed stays sensed) for each algorithm and team size.
fn coverage_svg_has_a_curve_per_algorithm_and_team(svg: &str, curves: usize) {
    let drawn: Vec<Vec<f64>> = svg
        .lines()
        .filter_map(|line| line.strip_prefix("<polyline points=\""))
        .filter_map(|rest| rest.split('"').next())
        .map(|points| {
            points
                .split(' ')
                .filter_map(|p| p.split(',').nth(1)?.parse::<f64>().ok())
                .collect::<Vec<f64>>()
        })
        .filter(|ys| ys.len() == 201)
        .collect();
    assert_eq!(drawn.len(), curves, "{svg}");
    for ys in &drawn {
        // SVG y grows downwards: a coverage that never falls is a y that never grows.
        assert!(ys.windows(2).all(|w| w[1] <= w[0] + 1e-9), "{ys:?}");
        assert!(ys[200] < ys[0], "the coverage rose: {ys:?}");
    }
}

/// The row of paper, 1 robot, seed 2 holds what `run --json` says of that run.
fn row_equals_run_json(header: &[String], row: &[String]) {
    let output = run_trisearch([
        "run",
        "worlds/experiment-16.json",
        "--robots",
        "1",
        "--seed",
        "2",
        "--algorithm",
        "paper",
        "--json",
    ]);
    succeeded(&output, "run --json");
    let summary: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap_or_default();
    for key in [
        "sim_time_s",
        "area_coverage",
        "vertices_visited",
        "outcome",
        "distance_m",
    ] {
        let cell = &row[header.iter().position(|h| h == key).unwrap_or(0)];
        let value = &summary[key];
        let expected = value.as_str().map_or(value.to_string(), str::to_owned);
        assert_eq!(cell, &expected, "{key}");
    }
}

#[test]
fn shards_merged_equal_the_unsharded_sweep() {
    let dir = scratch("shards");
    let whole = dir.join("whole");
    succeeded(&sweep(&SMALL, &whole, &[]), "unsharded");
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let out = dir.join(format!("shard-{k}"));
        succeeded(&sweep(&SMALL, &out, &["--shard", &shard]), &shard);
        let rows = read(&out.join("runs.csv")).lines().count() - 1;
        // Run i goes to shard i mod 3 + 1: 8 runs make 3, 3 and 2.
        assert_eq!(rows, if k == 3 { 2 } else { 3 }, "shard {shard}");
    }
    let merged = dir.join("merged");
    let shard = |k: u32| dir.join(format!("shard-{k}")).display().to_string();
    let output = run_trisearch([
        "merge".to_owned(),
        shard(3),
        shard(1),
        shard(2),
        "--out".to_owned(),
        merged.display().to_string(),
    ]);
    succeeded(&output, "merge");
    same_results(&whole, &merged);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A sweep slow enough to be stopped between runs: 6 runs of about half a second each.
const SLOW: [&str; 10] = [
    "worlds/paper-528.json",
    "--robots",
    "2",
    "--seeds",
    "6",
    "--algorithm",
    "trisearch",
    "--time-limit",
    "240",
    "--quiet",
];

fn journal_lines(dir: &Path) -> usize {
    std::fs::read_to_string(dir.join("runs.jsonl")).map_or(0, |t| t.lines().count())
}

#[test]
fn a_sweep_killed_half_way_and_resumed_equals_an_uninterrupted_one() {
    let dir = scratch("killed");
    let (whole, killed) = (dir.join("whole"), dir.join("killed"));
    let mut args: Vec<&str> = vec!["sweep"];
    args.extend(SLOW);
    args.extend(["--jobs", "1", "--out", killed.to_str().unwrap_or_default()]);
    let mut child = Command::new(trisearch_bin())
        .args(&args)
        .current_dir(repo_root())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start trisearch: {e}"));
    // Stop it (SIGKILL, like a job killed at its time limit) once two runs are recorded.
    let deadline = Instant::now() + Duration::from_secs(120);
    while journal_lines(&killed) < 2 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
    }
    // Meanwhile a second sweep into the same directory is refused, not interleaved.
    let mut second: Vec<&str> = vec!["sweep"];
    second.extend(SLOW);
    second.extend(["--out", killed.to_str().unwrap_or_default(), "--resume"]);
    refused(&second, "another trisearch is writing into it");
    child
        .kill()
        .unwrap_or_else(|e| panic!("cannot kill the sweep: {e}"));
    let _ = child.wait();
    let done = journal_lines(&killed);
    assert!(
        (2..6).contains(&done),
        "the sweep was not stopped half-way: {done} of 6 runs recorded"
    );
    assert!(
        !killed.join("runs.csv").exists(),
        "runs.csv written before the sweep ended"
    );
    let journal = read(&killed.join("runs.jsonl"));
    // The whole lines only (a line the kill cut short is dropped and its run done again).
    let before = &journal[..journal.rfind('\n').map_or(0, |end| end + 1)];

    let output = sweep(&SLOW, &killed, &["--jobs", "2", "--resume"]);
    succeeded(&output, "--resume");
    let after = read(&killed.join("runs.jsonl"));
    // Finished runs were kept as they were, not done again.
    assert!(
        after.starts_with(before),
        "the journal's first runs changed"
    );
    assert_eq!(
        after.lines().count(),
        6,
        "lines of runs.jsonl after --resume"
    );

    succeeded(&sweep(&SLOW, &whole, &["--jobs", "1"]), "uninterrupted");
    same_results(&whole, &killed);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_journal_line_cut_short_is_done_again() {
    let dir = scratch("cut");
    let (whole, cut) = (dir.join("whole"), dir.join("cut"));
    succeeded(&sweep(&SMALL, &whole, &[]), "whole");
    // As if killed while writing the fourth line: three lines and half of the fourth.
    std::fs::create_dir_all(&cut).unwrap_or_else(|e| panic!("{e}"));
    std::fs::copy(whole.join("sweep.json"), cut.join("sweep.json"))
        .unwrap_or_else(|e| panic!("{e}"));
    let journal = read(&whole.join("runs.jsonl"));
    let lines: Vec<&str> = journal.lines().collect();
    let text = format!(
        "{}\n{}\n{}\n{}",
        lines[0],
        lines[1],
        lines[2],
        &lines[3][..lines[3].len() / 2]
    );
    std::fs::write(cut.join("runs.jsonl"), text).unwrap_or_else(|e| panic!("{e}"));

    let mut flags = SMALL.to_vec();
    flags.retain(|f| *f != "--quiet");
    let output = sweep(&flags, &cut, &["--resume"]);
    succeeded(&output, "--resume");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("line 4 was cut short"), "{stderr}");
    assert!(stderr.contains("3 of 8 runs already done"), "{stderr}");
    assert_eq!(journal_lines(&cut), 8);
    same_results(&whole, &cut);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_sweep_flags_exit_2_with_a_message() {
    let dir = scratch("flags");
    let out = dir.join("out");
    let out = out.to_str().unwrap_or_default();
    let world = "worlds/experiment-16.json";
    for (shard, expected) in [
        ("3/2", "K counts from 1 to N (2)"),
        ("0/4", "K counts from 1 to N (4)"),
        ("1/0", "N must be at least 1"),
        ("two", "expected K/N"),
    ] {
        refused(&["sweep", world, "--out", out, "--shard", shard], expected);
    }
    refused(
        &[
            "sweep",
            world,
            "--robots",
            "1",
            "--seeds",
            "1",
            "--algorithm",
            "paper",
            "--out",
            out,
            "--shard",
            "1/2",
        ],
        "2 shards for 1 runs",
    );
    refused(
        &["sweep", world, "--resume"],
        "--resume continues the sweep in an output directory",
    );
    refused(
        &["sweep", world, "--shard", "1/2"],
        "give the shard's directory with --out DIR",
    );
    refused(&["sweep", world, "--slurm", "2"], "--slurm needs --out DIR");
    refused(
        &[
            "sweep",
            world,
            "--out",
            out,
            "--slurm",
            "2",
            "--slurm-option",
            "partition=short",
        ],
        "is not an sbatch option",
    );
    let file = dir.join("a-file");
    std::fs::write(&file, "not a directory").unwrap_or_else(|e| panic!("{e}"));
    refused(
        &["sweep", world, "--out", file.to_str().unwrap_or_default()],
        "this is a file, not a directory",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_directory_of_another_sweep_is_neither_overwritten_nor_resumed() {
    let dir = scratch("other");
    let out = dir.join("out");
    succeeded(&sweep(&SMALL, &out, &[]), "first");
    let out = out.to_str().unwrap_or_default();
    let mut again = vec!["sweep"];
    again.extend(SMALL);
    again.extend(["--out", out]);
    refused(&again, "already holds a sweep");
    let mut other = vec![
        "sweep",
        "worlds/experiment-16.json",
        "--robots",
        "1,2",
        "--seeds",
        "3",
    ];
    other.extend(["--quiet", "--out", out, "--resume"]);
    refused(&other, "`seeds` (3 asked for, 2 in the directory)");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merge_refuses_shards_that_do_not_make_one_whole_sweep() {
    let dir = scratch("merge");
    let shard = |name: &str, flags: &[&str], k: &str| {
        let out = dir.join(name);
        succeeded(&sweep(flags, &out, &["--shard", k]), name);
        out.display().to_string()
    };
    let mut three_seeds = SMALL.to_vec();
    three_seeds[4] = "3";
    let first = shard("first", &SMALL, "1/2");
    let second = shard("second", &SMALL, "2/2");
    let foreign = shard("foreign", &three_seeds, "2/2");
    let other_n = shard("other-n", &SMALL, "2/3");
    let out = dir.join("merged").display().to_string();
    let merge = |shards: &[&str], expected: &str| {
        let mut args = vec!["merge"];
        args.extend(shards);
        args.extend(["--out", &out]);
        refused(&args, expected);
    };
    merge(
        &[&first, &foreign],
        "are shards of different sweeps: `runs` (8 in",
    );
    merge(&[&first, &foreign], "`seeds` (2 in");
    merge(&[&first], "shard 2/2 missing");
    merge(&[&first, &first, &second], "shard 1/2 is given twice");
    merge(&[&first, &other_n], "the shards of one sweep share N");
    let whole = dir.join("whole");
    succeeded(&sweep(&SMALL, &whole, &[]), "whole");
    merge(
        &[&first, &whole.display().to_string()],
        "holds a whole sweep, not a shard",
    );
    // A shard whose journal lacks a run is not finished.
    let journal = PathBuf::from(&second).join("runs.jsonl");
    let text = read(&journal);
    let kept: Vec<&str> = text.lines().skip(1).collect();
    std::fs::write(&journal, kept.join("\n") + "\n").unwrap_or_else(|e| panic!("{e}"));
    merge(&[&first, &second], "has finished 3 of its 4 runs");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_slurm_script_is_valid_bash_with_absolute_paths_and_the_users_options() {
    let dir = scratch("slurm");
    let out = dir.join("out");
    let output = run_trisearch([
        "sweep",
        "worlds/experiment-16.json",
        "--robots",
        "1-3",
        "--seeds",
        "3",
        "--slurm",
        "3",
        "--out",
        out.to_str().unwrap_or_default(),
        "--slurm-option=--partition=short",
        "--slurm-option",
        "--cpus-per-task=4",
    ]);
    succeeded(&output, "--slurm");
    let script = String::from_utf8_lossy(&output.stdout).to_string();
    let world = repo_root().join("worlds/experiment-16.json");
    let world = world.canonicalize().unwrap_or(world);
    for wanted in [
        "--array=1-3".to_owned(),
        "--dependency=afterok:".to_owned(),
        "#SBATCH --partition=short".to_owned(),
        "#SBATCH --cpus-per-task=4".to_owned(),
        format!("'{}'", world.display()),
        format!(
            "'{}'",
            trisearch_bin()
                .canonicalize()
                .unwrap_or_else(|_| trisearch_bin())
                .display()
        ),
        "--shard \"${SLURM_ARRAY_TASK_ID}/3\"".to_owned(),
        "--resume".to_owned(),
        format!(
            "merge '{0}/shard-1' '{0}/shard-2' '{0}/shard-3' --out '{0}'",
            out.display()
        ),
    ] {
        assert!(script.contains(&wanted), "`{wanted}` not in:\n{script}");
    }
    assert!(
        !script.contains("--cpus-per-task=2"),
        "the user's option replaces ours:\n{script}"
    );
    assert!(!out.exists(), "--slurm must only print, not run");
    let file = dir.join("job.sh");
    std::fs::write(&file, &script).unwrap_or_else(|e| panic!("{e}"));
    let syntax = Command::new("bash").arg("-n").arg(&file).output();
    let syntax = syntax.unwrap_or_else(|e| panic!("cannot run bash: {e}"));
    succeeded(&syntax, "bash -n on the job script");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--ablate` runs the full `trisearch` and one variant per piece, each its own rows; a
/// dropped piece really is dropped (the run with every piece but one equals the named
/// variant's figures for `--without`).
#[test]
fn ablate_runs_trisearch_whole_and_without_each_piece() {
    let common = [
        "sweep",
        "worlds/experiment-16.json",
        "--robots",
        "2",
        "--seeds",
        "1",
        "--time-limit",
        "20",
        "--format",
        "json",
        "--quiet",
    ];
    let rows = |extra: &[&str]| -> Vec<serde_json::Value> {
        let args: Vec<&str> = common.iter().chain(extra).copied().collect();
        let output = run_trisearch(&args);
        succeeded(&output, "sweep");
        serde_json::from_slice(&output.stdout).expect("a JSON list of runs")
    };
    let ablated = rows(&["--algorithm", "trisearch", "--ablate"]);
    let names: Vec<&str> = ablated
        .iter()
        .map(|r| r["algorithm"].as_str().unwrap_or(""))
        .collect();
    assert_eq!(
        names.len(),
        26,
        "trisearch whole and without each of its 25 pieces: {names:?}"
    );
    assert_eq!(names[0], "trisearch");
    assert!(names.contains(&"trisearch without intents"), "{names:?}");
    let alone = rows(&["--algorithm", "trisearch", "--without", "intents"]);
    assert_eq!(alone[0]["algorithm"], "trisearch without intents");
    let in_ablation = ablated
        .iter()
        .find(|r| r["algorithm"] == "trisearch without intents")
        .expect("the intents row");
    assert_eq!(&alone[0], in_ablation);
}

#[test]
fn bad_piece_names_exit_2() {
    refused(
        &["sweep", "worlds/experiment-16.json", "--without", "nope"],
        "`nope` is not a piece of `trisearch`",
    );
    refused(
        &[
            "sweep",
            "worlds/experiment-16.json",
            "--algorithm",
            "paper",
            "--without",
            "intents",
        ],
        "--without works with `trisearch` only",
    );
}

/// A sweep with `A without P` beside `A` writes ablation.md: one row per variant, the
/// differences paired by seed; a sweep without such variants writes none.
#[test]
fn a_sweep_with_dropped_pieces_writes_the_ablation_table() {
    let flags = [
        "worlds/experiment-16.json",
        "--robots",
        "2",
        "--seeds",
        "2",
        "--time-limit",
        "20",
        "--algorithm",
        "trisearch",
        "--quiet",
    ];
    let ablated = scratch("ablation");
    succeeded(&sweep(&flags, &ablated, &["--ablate"]), "ablate");
    let table = read(&ablated.join("ablation.md"));
    let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| `")).collect();
    assert_eq!(rows.len(), 25, "a row per dropped piece:\n{table}");
    assert!(
        table.contains("| (none: `trisearch`) |") && table.contains("| `intents` | "),
        "{table}"
    );
    assert!(
        rows.iter().all(|r| r.contains("(Δ ")),
        "every dropped piece against the whole, seed by seed:\n{table}"
    );
    let plain = scratch("no-ablation");
    succeeded(&sweep(&flags, &plain, &[]), "plain sweep");
    assert!(
        !plain.join("ablation.md").exists(),
        "no variants, no ablation.md"
    );
    let _ = std::fs::remove_dir_all(&ablated);
    let _ = std::fs::remove_dir_all(&plain);
}
