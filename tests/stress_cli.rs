//! `trisearch stress` through the built binary (issue 17): `--quick` on a room small enough
//! for the search to reach the acceptance coverage passes its checks; a permanent partition
//! is reported as incomplete-by-design with its cause, not as a failed check; a controller
//! that drops every packet it receives fails the map-convergence check, and the replay
//! command it prints repeats the failing run exactly; the stage-1 consensus of a team is
//! checked from its telemetry and holds, on late links too; over a link losing nearly
//! everything a team is still no slower than its robots alone.

use std::process::Output;

use e2e_support::{assert_refused, run_trisearch};

const ROOM: &str = "tests/stress-room.json";

fn text(output: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn stress(extra: &[&str]) -> Output {
    let mut args = vec!["stress", ROOM, "--event-at", "30", "--quiet"];
    args.extend_from_slice(extra);
    run_trisearch(args)
}

/// Fails, naming the seeds, when a campaign's output reports any of `checks` failed;
/// returns its stdout.
fn assert_none_failed(output: &Output, seeds: &str, checks: &[&str]) -> String {
    let (stdout, stderr) = text(output);
    for check in checks {
        assert!(
            !stdout.contains(check),
            "{seeds}, `{check}` in:\n{stdout}\n{stderr}"
        );
    }
    stdout
}

/// The line `run SCENARIO seed S: …` of an output (outcome, time, trajectory digest).
fn run_line<'a>(stdout: &'a str, scenario: &str, seed: u64) -> &'a str {
    let start = format!("run {scenario} seed {seed}:");
    stdout
        .lines()
        .find(|l| l.starts_with(&start))
        .unwrap_or_else(|| panic!("no `{start}` line in:\n{stdout}"))
}

#[test]
fn quick_campaign_passes_its_checks_and_writes_its_files() {
    let dir = std::env::temp_dir().join(format!("trisearch-stress-{}", std::process::id()));
    let out = dir.to_string_lossy().into_owned();
    let output = stress(&["--robots", "1", "--quick", "--out", &out]);
    let (stdout, stderr) = text(&output);
    assert_eq!(output.status.code(), Some(0), "{stdout}\n{stderr}");
    assert!(stdout.contains("checks: 0 failed"), "{stdout}");
    // One robot crashing is everyone crashing: reported with its cause, not checked.
    assert!(
        stdout.contains("not expected: every robot crashed"),
        "{stdout}"
    );
    assert!(
        run_line(&stdout, "crash-one", 1).contains("stopped"),
        "{stdout}"
    );
    for seed in 1..=2 {
        assert!(
            run_line(&stdout, "no-loss", seed).contains(": complete after"),
            "seed {seed}:\n{stdout}"
        );
    }
    for file in ["stress.csv", "stress.md", "loss.svg"] {
        let path = dir.join(file);
        let content =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            content.contains("radio-cut") || content.contains("<svg"),
            "{file}:\n{content}"
        );
    }
    let csv = std::fs::read_to_string(dir.join("stress.csv")).unwrap_or_default();
    assert_eq!(
        csv.lines().count(),
        1 + 5,
        "a header and one row per scenario run:\n{csv}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The stage-1 columns of stress.csv, per scenario: θ outside the initial range (°) and
/// the disagreement's growth (°, m).
fn consensus_columns(csv: &str) -> Vec<(String, [f64; 3])> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name} in stress.csv:\n{csv}"))
    };
    let at = [
        column("stage_1_angle_outside_max_deg"),
        column("stage_1_angle_growth_max_deg"),
        column("stage_1_origin_growth_max_m"),
    ];
    lines
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            let value = |i: usize| {
                cells[i]
                    .parse::<f64>()
                    .unwrap_or_else(|_| panic!("no number in column {i} of `{line}`"))
            };
            (cells[0].to_owned(), at.map(value))
        })
        .collect()
}

#[test]
fn the_stage_1_consensus_is_checked_from_the_telemetry_and_holds_in_a_team() {
    let dir = std::env::temp_dir().join(format!("trisearch-consensus-{}", std::process::id()));
    let out = dir.to_string_lossy().into_owned();
    let output = stress(&[
        "--robots",
        "3",
        "--only",
        "no-loss,loss-50,blackout-stage-1",
        "--seeds",
        "1..3",
        "--out",
        &out,
    ]);
    let (stdout, stderr) = text(&output);
    // 3 σ of one frame measurement (docs/reliability.md): bearing σ 1°, range σ 2 cm, at
    // the room's 20 m radio range.
    assert!(
        stdout.contains("stage-1 tolerances 4.24° and 1.11 m"),
        "the report states the tolerances it checks with:\n{stdout}\n{stderr}"
    );
    assert!(
        !stdout.contains("FAILED stage-1"),
        "seeds 1-3: the consensus left its range or diverged:\n{stdout}"
    );
    let csv = std::fs::read_to_string(dir.join("stress.csv")).unwrap_or_default();
    let rows = consensus_columns(&csv);
    assert_eq!(rows.len(), 3, "{csv}");
    for (scenario, [outside_deg, growth_deg, growth_m]) in rows {
        assert!(
            outside_deg <= 4.24 && growth_deg <= 4.24 && growth_m <= 1.11,
            "{scenario}, seeds 1-3: {outside_deg}° outside, growth {growth_deg}° / {growth_m} m"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Rule (1) on links that deliver 1 s and 5 s late: the rounds stretch to the delay, so
/// the disagreement still never grows (without that, robots averaged their own value with
/// neighbours' two rounds old and overshot: 10.9° of growth here at 1 s), and the team
/// still agrees and beats the radio cut (without that, 5 s outlived the history that pairs
/// a beacon with the own measurements: no frame samples, stage 1 at its 120 s cap, three
/// grids, 221 s against the radio cut's 119 s).
#[test]
fn late_links_keep_the_consensus_and_talking_still_pays() {
    let output = stress(&[
        "--robots",
        "3",
        "--only",
        "latency-1s,latency-5s,radio-cut",
        "--seeds",
        "1..3",
    ]);
    let stdout = assert_none_failed(
        &output,
        "seeds 1-3",
        &[
            "FAILED stage-1",
            "FAILED talking never hurts",
            "FAILED no panic",
        ],
    );
    let late = stdout
        .lines()
        .find(|l| l.starts_with("| `latency-5s` |"))
        .unwrap_or_else(|| panic!("no latency-5s row in:\n{stdout}"));
    let stage1_median_s: f64 = late
        .split('|')
        .nth(7)
        .and_then(|c| c.trim().parse().ok())
        .unwrap_or_else(|| panic!("no stage-1 median in {late}"));
    assert!(
        stage1_median_s < 120.0,
        "seeds 1-3: stage 1 ran to its cap with 5 s latency: {late}"
    );
}

/// Over a radio that loses nearly everything the team must still be no slower than each
/// robot alone. Map changes go out once, so over such a link the few entries that arrive
/// give each robot the others' detections without their visits, unless the maps are
/// streamed (`stream-on-lossy-links`; the measurements are in docs/reliability.md).
#[test]
fn over_a_link_losing_nearly_everything_talking_still_does_not_hurt() {
    let output = run_trisearch([
        "stress",
        "worlds/paper-528.json",
        "--robots",
        "5",
        "--only",
        "loss-90,loss-97,radio-cut",
        "--seeds",
        "1..5",
        "--quiet",
    ]);
    let stdout = assert_none_failed(
        &output,
        "seeds 1-5",
        &[
            "FAILED talking never hurts",
            "FAILED no panic",
            "FAILED ends by itself",
        ],
    );
    // The checks ran, over every run asked for.
    assert!(stdout.contains("\nchecks: "), "{stdout}");
    for scenario in ["loss-90", "loss-97", "radio-cut"] {
        for seed in 1..=5 {
            run_line(&stdout, scenario, seed);
        }
    }
}

#[test]
fn a_permanent_partition_is_incomplete_by_design_not_a_failed_check() {
    let output = stress(&[
        "--robots",
        "2",
        "--only",
        "partition-permanent",
        "--seeds",
        "1..2",
    ]);
    let (stdout, stderr) = text(&output);
    assert!(
        stdout
            .contains("not expected: permanent partition: the halves never hear each other again"),
        "{stdout}"
    );
    assert!(
        !stdout.contains("scenario partition-permanent"),
        "checked although exempt:\n{stdout}"
    );
    assert_eq!(output.status.code(), Some(0), "{stdout}\n{stderr}");
}

#[test]
fn a_controller_that_never_listens_fails_with_a_replay_command_that_repeats_the_run() {
    let args = [
        "--robots",
        "2",
        "--only",
        "partition-heals",
        "--seeds",
        "1..2",
    ];
    let honest = text(&stress(
        &[&args[..], &["--algorithm", "trisearch"]].concat(),
    ))
    .0;
    assert!(
        !honest.contains("FAILED maps converge after the heal"),
        "the honest controller's maps must converge:\n{honest}"
    );
    let output = stress(&[&args[..], &["--algorithm", "broken-deaf"]].concat());
    let (stdout, stderr) = text(&output);
    assert_eq!(output.status.code(), Some(1), "{stdout}\n{stderr}");
    let failed = stdout
        .lines()
        .position(|l| {
            l.starts_with(
                "FAILED maps converge after the heal — scenario partition-heals seeds 1..1",
            )
        })
        .unwrap_or_else(|| panic!("no convergence failure for seed 1:\n{stdout}"));
    let replay = stdout.lines().nth(failed + 1).unwrap_or_default();
    let command = replay
        .trim()
        .strip_prefix("replay: trisearch ")
        .unwrap_or_else(|| panic!("no replay command after the failure:\n{stdout}"));
    assert!(
        command.contains("--only partition-heals --seeds 1..1"),
        "{command}"
    );
    let again = run_trisearch(command.split(' ').chain(["--quiet"]));
    let (again_out, again_err) = text(&again);
    assert_eq!(again.status.code(), Some(1), "{again_out}\n{again_err}");
    assert!(
        again_out
            .contains("FAILED maps converge after the heal — scenario partition-heals seeds 1..1"),
        "{again_out}"
    );
    assert_eq!(
        run_line(&again_out, "partition-heals", 1),
        run_line(&stdout, "partition-heals", 1),
        "the replay is not the same run"
    );
}

#[test]
fn bad_flags_are_refused_with_what_is_allowed() {
    assert_refused(
        &["stress", ROOM, "--only", "meteor"],
        "`meteor` is not a scenario; the scenarios are: no-loss",
    );
    assert_refused(&["stress", ROOM, "--seeds", "5..2"], "empty range");
    assert_refused(
        &["stress", ROOM, "--seeds", "0"],
        "0 seeds would run nothing",
    );
    assert_refused(
        &["stress", ROOM, "--robots", "1", "--only", "partition-heals"],
        "need at least 2 robots",
    );
}
