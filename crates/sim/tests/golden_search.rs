//! Golden digests of whole search runs: the trajectories of `trisearch` and `paper` on every
//! mission, pinned across commits, so that a restructuring of the controllers that should
//! change nothing provably changes nothing.
//!
//! A digest covers every recorded true pose of every robot (`Recorder::digest`), the
//! outcome and the tick the run ended on. When a commit changes behaviour on purpose, run
//! `cargo test -p trisearch-sim --test golden_search`, copy the digests printed by the
//! failing assertion into `GOLDEN` and say in the commit message which runs moved and why.

use std::path::Path;

use trisearch_control::algorithm;
use trisearch_sim::scheduler::{RunOptions, RunReport, run};
use trisearch_world::{Mission, Overrides, World};

/// One pinned run: world file (under worlds/), algorithm, mission, robots, seed, time limit.
struct Case {
    world: &'static str,
    algorithm: &'static str,
    mission: Mission,
    robots: u32,
    seed: u64,
    time_limit_s: f64,
}

const fn case(
    world: &'static str,
    algorithm: &'static str,
    mission: Mission,
    robots: u32,
    seed: u64,
    time_limit_s: f64,
) -> Case {
    Case {
        world,
        algorithm,
        mission,
        robots,
        seed,
        time_limit_s,
    }
}

/// Small worlds and short limits keep this cheap in a debug build; between them the runs
/// cross both stages, every mission, walls and doors, and a run that ends by itself.
const CASES: [Case; 10] = [
    case("experiment-16", "trisearch", Mission::Explore, 3, 1, 150.0),
    case("experiment-16", "paper", Mission::Explore, 3, 2, 150.0),
    case("room-corridor", "trisearch", Mission::Explore, 2, 1, 600.0),
    case("room-corridor", "paper", Mission::Explore, 2, 1, 600.0),
    case("paper-528", "trisearch", Mission::Explore, 8, 4, 150.0),
    case("paper-528", "paper", Mission::Explore, 8, 4, 150.0),
    case("paper-targets", "trisearch", Mission::Targets, 3, 1, 600.0),
    case("paper-targets", "paper", Mission::Targets, 3, 1, 600.0),
    case("experiment-16", "trisearch", Mission::Patrol, 2, 3, 120.0),
    case("experiment-16", "paper", Mission::Patrol, 2, 3, 120.0),
];

/// The pinned fingerprint of each case in `CASES`, in order.
const GOLDEN: [&str; 10] = [
    "FinishedIncomplete tick 724 trajectory 0xe24a5e71e938938d",
    "FinishedIncomplete tick 362 trajectory 0x0463e85278a00a7b",
    "FinishedIncomplete tick 907 trajectory 0x1fbe6483c295d599",
    "FinishedIncomplete tick 1173 trajectory 0x368e19cd3073497a",
    "TimeLimit tick 1500 trajectory 0xa6557cb479d77da0",
    "TimeLimit tick 1500 trajectory 0xd53e6daeed60b0f2",
    "TargetsFound tick 1455 trajectory 0x63c087322c2a647d",
    "TargetsFound tick 3593 trajectory 0xd4193b5aca572c0e",
    "TimeLimit tick 1200 trajectory 0xc7be1e51a32914e7",
    "TimeLimit tick 1200 trajectory 0x7b2f6f66ade22636",
];

fn world_of(case: &Case) -> World {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../worlds")
        .join(format!("{}.json", case.world));
    let overrides = Overrides {
        robots: Some(case.robots),
        seed: Some(case.seed),
        time_limit_s: Some(case.time_limit_s),
        mission: Some(case.mission),
        ..Overrides::default()
    };
    trisearch_world::load_with(&path, &overrides).unwrap_or_else(|e| panic!("{e}"))
}

fn fingerprint(report: &RunReport) -> String {
    format!(
        "{:?} tick {} trajectory {:#018x}",
        report.outcome,
        report.ticks,
        report.recorder.digest()
    )
}

fn label(case: &Case) -> String {
    format!(
        "{} {} {:?} robots={} seed={} limit={} s",
        case.world, case.algorithm, case.mission, case.robots, case.seed, case.time_limit_s
    )
}

/// `trisearch` with every piece dropped is the core alone, which is `paper`: the same
/// trajectories, mission by mission. (Fails if the core checks a variant or a piece's
/// default is not the paper's behaviour.)
#[test]
fn trisearch_without_every_piece_is_paper() {
    let trisearch = algorithm("trisearch").expect("registered algorithm");
    let every: Vec<String> = (trisearch.pieces)().into_iter().map(String::from).collect();
    let bare = trisearch
        .without(&every)
        .expect("every piece can be dropped");
    for case in CASES.iter().filter(|c| c.algorithm == "paper") {
        let world = world_of(case);
        let paper = run(
            &world,
            &RunOptions::new(algorithm("paper").expect("registered")),
        )
        .expect("run");
        let core = run(&world, &RunOptions::new(bare)).expect("run");
        assert_eq!(fingerprint(&core), fingerprint(&paper), "{}", label(case));
    }
}

#[test]
fn search_runs_match_their_golden_digests() {
    let mut moved = Vec::new();
    for (case, golden) in CASES.iter().zip(GOLDEN) {
        let algorithm = algorithm(case.algorithm).expect("registered algorithm");
        let report = run(&world_of(case), &RunOptions::new(algorithm)).expect("run");
        let got = fingerprint(&report);
        if got != golden {
            moved.push(format!("{}: {got:?} (pinned {golden:?})", label(case)));
        }
    }
    assert!(
        moved.is_empty(),
        "runs whose behaviour moved:\n{}",
        moved.join("\n")
    );
}
