//! The worlds that ship (worlds/) and the external ones (../shared/worlds/) validate
//! through the binary, and the paper's worlds have the paper's areas.

use e2e_support::{all_worlds, repo_root, run_trisearch, shipped_worlds_dir};
use trisearch_world::{Obstacle, World};

#[test]
fn every_world_validates_with_an_ok_line() {
    let worlds = all_worlds();
    assert!(
        worlds.len() >= 7,
        "expected the 5 shipped and 2 external worlds, got {worlds:?}"
    );
    for world in &worlds {
        let output = run_trisearch([std::path::Path::new("validate"), world.as_path()]);
        let stdout = String::from_utf8_lossy(&output.stdout);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(
            output.status.code(),
            Some(0),
            "{} does not validate:\n{stdout}{stderr}",
            world.display()
        );
        let name = world
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default();
        let line = stdout.trim_end();
        assert!(
            line.starts_with(&format!("ok {name}: free area "))
                && line.ends_with(" required grid vertices (on robot 0's starting grid)"),
            "{}: unexpected summary `{line}`",
            world.display()
        );
        assert_eq!(
            stdout.lines().count(),
            1,
            "{}: one line expected",
            world.display()
        );
    }
}

#[test]
fn validating_several_files_reports_each_and_fails_if_one_is_bad() {
    let good = shipped_worlds_dir().join("open-400.json");
    let bad = repo_root().join("tests/bad-worlds/robots-zero.json");
    let output = run_trisearch([
        std::ffi::OsStr::new("validate"),
        good.as_os_str(),
        bad.as_os_str(),
    ]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stdout}{stderr}");
    assert!(
        stdout.contains("ok open-400: free area 400.0 m², 0 obstacles, 5 robots"),
        "{stdout}"
    );
    assert!(
        stderr.contains("robots.count: at least 1 robot"),
        "{stderr}"
    );
}

fn load(name: &str) -> World {
    let path = shipped_worlds_dir().join(format!("{name}.json"));
    trisearch_world::load(&path).unwrap_or_else(|d| panic!("{}:\n{d}", path.display()))
}

#[test]
fn paper_528_has_the_papers_free_area_and_parameters() {
    let world = load("paper-528");
    let area = world.free_area_m2();
    assert!(
        (area - 528.0).abs() <= 5.0,
        "free area {area} m², the paper says about 528"
    );
    assert_eq!(world.robot_count(), 3);
    assert_eq!(world.grid_side_m, 2.0);
    assert_eq!(world.comm_range_m, 10.0);
    assert_eq!(world.max_speed_m_s, 0.4);
    // r_s defaults to r/√3 (paper, Sect. 2).
    assert!((world.sensing_range_m - 2.0 / 3f64.sqrt()).abs() < 1e-12);
    // Non-convex: some vertex turns clockwise.
    let v = &world.region.vertices;
    let n = v.len();
    let reflex = (0..n)
        .any(|i| trisearch_world::geometry::orient(v[i], v[(i + 1) % n], v[(i + 2) % n]) < 0.0);
    assert!(
        reflex,
        "paper-528 should be non-convex like the paper's Fig. 1"
    );
}

#[test]
fn paper_variants_share_the_outline() {
    let base = load("paper-528");
    let obstacles = load("paper-obstacles");
    let targets = load("paper-targets");
    assert_eq!(obstacles.region, base.region);
    assert_eq!(targets.region, base.region);
    assert_eq!(obstacles.obstacles.len(), 3);
    let circles = obstacles
        .obstacles
        .iter()
        .filter(|o| matches!(o, Obstacle::Circle { .. }))
        .count();
    assert!(
        (1..3).contains(&circles),
        "three obstacles of different shapes"
    );
    assert_eq!(targets.targets.len(), 3);
    assert_eq!(targets.mission, trisearch_world::Mission::Targets);
}

#[test]
fn experiment_16_is_the_real_robot_arena() {
    let world = load("experiment-16");
    let area = world.free_area_m2();
    assert!(
        (area - 16.5).abs() <= 0.5,
        "free area {area} m², the paper says about 16.5"
    );
    assert_eq!(world.obstacles.len(), 1);
    let obstacle = world.obstacle_area_inside_m2(0);
    assert!(
        (obstacle - 0.8).abs() <= 0.05,
        "obstacle {obstacle} m², the paper says about 0.8"
    );
    assert_eq!(world.grid_side_m, 1.0);
    assert_eq!(world.robot_count(), 3);
}

#[test]
fn open_400_is_a_20_m_square() {
    let world = load("open-400");
    assert!((world.free_area_m2() - 400.0).abs() < 1e-6);
    assert!(world.obstacles.is_empty());
}

#[test]
fn lab_rooms_is_three_rooms_off_an_l_corridor_written_with_walls() {
    let world = load("lab-rooms");
    let area = world.free_area_m2();
    assert!((150.0..=300.0).contains(&area), "free area {area} m²");
    // Three wall entries: the corridor's L with two doors (4 rectangles), the wall between
    // rooms A and B (1), room C's closed outline with one door (5).
    assert_eq!(world.obstacles.len(), 10);
    // The team starts in the corridor's south leg (its start area).
    assert_eq!(world.robot_count(), 3);
    for pose in &world.robot_poses {
        assert!(
            pose.y_m < 1.6 && pose.x_m < 8.0,
            "{pose:?} outside the start area"
        );
    }
    // Every room is reachable through its door.
    let reach = trisearch_world::reach::Reach::new(&world, world.robot.radius_m);
    for (room, centre) in [("A", (5.5, 11.0)), ("B", (5.5, 5.0)), ("C", (12.5, 8.0))] {
        let p = trisearch_world::Point::new(centre.0, centre.1);
        assert!(reach.reaches(p), "room {room} is out of reach");
    }
}
