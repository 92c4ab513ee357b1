//! The free-space queries and random placement, on the shipped worlds and on hand-made
//! ones whose answers are known.

use trisearch_world::spec::{RobotsSpec, WorldFile};
use trisearch_world::{Mission, Overrides, Point, World, parse_str, parse_text};

fn world_text(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../worlds")
        .join(format!("{name}.json"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn file(name: &str) -> WorldFile {
    parse_str(&world_text(name), name).unwrap_or_else(|d| panic!("{d}"))
}

fn world(name: &str) -> World {
    World::from_file(file(name)).unwrap_or_else(|d| panic!("{d}"))
}

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

#[test]
fn contains_and_clearance_in_a_square_with_a_disc() {
    let text = r#"{"name": "t", "region": [[0, 0], [0, 10], [10, 10], [10, 0]],
        "obstacles": [{"circle": {"center": [5, 5], "radius": 1}}], "robots": {"count": 1}}"#;
    let world = World::from_file(parse_str(text, "t").unwrap_or_else(|d| panic!("{d}")))
        .unwrap_or_else(|d| panic!("{d}"));
    // The clockwise region came out counter-clockwise.
    assert!(trisearch_world::geometry::signed_area(&world.region.vertices) > 0.0);
    assert!(world.contains(p(1.0, 1.0)));
    assert!(!world.contains(p(5.0, 5.5)), "inside the disc");
    assert!(!world.contains(p(11.0, 5.0)), "outside the region");
    assert!((world.clearance(p(1.0, 2.0)) - 1.0).abs() < 1e-12);
    assert!(
        (world.clearance(p(5.0, 7.0)) - 1.0).abs() < 1e-12,
        "1 m above the disc"
    );
    assert_eq!(world.clearance(p(5.0, 5.0)), 0.0);
    assert!(world.segment_free(p(1.0, 1.0), p(9.0, 1.0), 0.5));
    assert!(
        !world.segment_free(p(1.0, 1.0), p(9.0, 1.0), 1.5),
        "passes 1 m from the wall"
    );
    assert!(
        !world.segment_free(p(1.0, 5.0), p(9.0, 5.0), 0.0),
        "through the disc"
    );
    assert!(
        world.segment_free(p(1.0, 3.5), p(9.0, 3.5), 0.4),
        "0.5 m below the disc"
    );
    assert!(!world.segment_free(p(1.0, 3.5), p(9.0, 3.5), 0.6));
    assert!(
        !world.segment_free(p(1.0, 1.0), p(12.0, 1.0), 0.0),
        "ends outside"
    );
    let expected = 100.0 - std::f64::consts::PI;
    assert!((world.free_area_m2() - expected).abs() < 1e-3 * expected);
}

#[test]
fn free_area_agrees_with_a_raster_count_within_half_a_percent() {
    for (name, cell) in [("paper-obstacles", 0.1), ("experiment-16", 0.02)] {
        let world = world(name);
        let (min, max) = world.region.bounding_box();
        let mut free_cells = 0u64;
        let mut y = min.y + cell / 2.0;
        while y < max.y {
            let mut x = min.x + cell / 2.0;
            while x < max.x {
                if world.contains(p(x, y)) {
                    free_cells += 1;
                }
                x += cell;
            }
            y += cell;
        }
        let raster = free_cells as f64 * cell * cell;
        let exact = world.free_area_m2();
        assert!(
            (raster - exact).abs() < 0.005 * exact,
            "{name}: scan-line {exact} m² vs raster {raster} m²"
        );
    }
}

#[test]
fn random_placement_is_deterministic_and_keeps_clearance() {
    for seed in [1u64, 2, 3, 42, 1234, u64::MAX] {
        for name in ["paper-528", "experiment-16", "open-400"] {
            let mut f = file(name);
            f.seed = Some(seed);
            f.robots = RobotsSpec::random(8);
            let a = World::from_file(f.clone()).unwrap_or_else(|d| panic!("seed {seed}: {d}"));
            let b = World::from_file(f).unwrap_or_else(|d| panic!("seed {seed}: {d}"));
            assert_eq!(
                a.robot_poses, b.robot_poses,
                "{name}, seed {seed}: not deterministic"
            );
            let radius = a.robot.radius_m;
            for (i, pose) in a.robot_poses.iter().enumerate() {
                let here = p(pose.x_m, pose.y_m);
                assert!(
                    a.clearance(here) >= radius,
                    "{name}, seed {seed}: robot {i} touches a wall"
                );
                for other in &a.robot_poses[..i] {
                    let d = (p(other.x_m, other.y_m) - here).norm();
                    assert!(
                        d >= 2.0 * radius,
                        "{name}, seed {seed}: robots overlap ({d} m)"
                    );
                }
            }
        }
    }
}

#[test]
fn different_seeds_place_differently() {
    let mut f = file("open-400");
    f.seed = Some(1);
    let a = World::from_file(f.clone()).unwrap_or_else(|d| panic!("{d}"));
    f.seed = Some(2);
    let b = World::from_file(f).unwrap_or_else(|d| panic!("{d}"));
    assert_ne!(a.robot_poses, b.robot_poses);
}

#[test]
fn overrides_replace_values_and_are_validated() {
    let text = world_text("open-400");
    let (mut f, mut source) = parse_text(&text, "open-400.json").unwrap_or_else(|d| panic!("{d}"));
    let overrides = Overrides {
        robots: Some(12),
        seed: Some(7),
        time_limit_s: Some(60.0),
        mission: Some(Mission::Patrol),
        ..Overrides::default()
    };
    overrides.apply(&mut f, &mut source);
    let world = World::from_file_with_source(f, &source).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(world.robot_count(), 12);
    assert_eq!(world.seed, 7);
    assert_eq!(world.time_limit_s, 60.0);
    assert_eq!(world.mission, Mission::Patrol);

    let (mut f, mut source) = parse_text(&text, "open-400.json").unwrap_or_else(|d| panic!("{d}"));
    let zero = Overrides {
        robots: Some(0),
        ..Overrides::default()
    };
    zero.apply(&mut f, &mut source);
    let error = World::from_file_with_source(f, &source)
        .map(|_| ())
        .expect_err("0 robots must be refused");
    let d = &error.items[0];
    assert_eq!((d.json_path.as_str(), d.line), ("robots.count", None));
    assert!(d.message.ends_with("(set by --robots 0)"), "{}", d.message);
}

#[test]
fn a_world_built_in_code_reports_paths_without_positions() {
    let mut f = file("open-400");
    f.grid_side_m = Some(-2.0);
    f.region.truncate(2);
    let error = World::from_file(f)
        .map(|_| ())
        .expect_err("must be refused");
    let paths: Vec<&str> = error.iter().map(|d| d.json_path.as_str()).collect();
    assert_eq!(paths, ["grid_side_m", "region"], "{error}");
    assert!(
        error
            .iter()
            .all(|d| d.line.is_none() && d.file == "open-400")
    );
}

#[test]
fn every_problem_is_reported_not_only_the_first() {
    let text = r#"{
  "name": "many",
  "region": [[0, 0], [10, 0], [10, 10], [0, 10]],
  "obstacles": [{"circle": {"center": [50, 50], "radius": 1}}],
  "robots": {"poses": [[20, 20, 0], [5, 5, 0], [5.1, 5, 0]]},
  "targets": [[-1, -1]],
  "grid_side_m": 0,
  "comm_range_m": -1
}"#;
    let (f, source) = parse_text(text, "many.json").unwrap_or_else(|d| panic!("{d}"));
    let error = World::from_file_with_source(f, &source)
        .map(|_| ())
        .expect_err("must be refused");
    let rendered = error.to_string();
    for wanted in [
        "many.json:4:17: obstacles[0]: the obstacle lies wholly outside the region",
        "many.json:5:24: robots.poses[0]: pose (20, 20) is outside the region",
        "many.json:5:48: robots.poses[2]: robot 2 overlaps robot 1",
        "many.json:6:15: targets[0]: target (-1, -1) is outside the region",
        "many.json:7:18: grid_side_m: grid side r must be > 0 m (got 0)",
        "many.json:8:19: comm_range_m: communication range r_c must be > 0 m and ≤ 1000000 m (got -1)",
    ] {
        assert!(
            rendered.contains(wanted),
            "missing `{wanted}` in:\n{rendered}"
        );
    }
    assert_eq!(error.len(), 6, "{rendered}");
}

/// lab-rooms' start area holds 15 robots only near the densest packing, where one pass of
/// random placement can jam; every seed of a 15-robot sweep must be placed.
#[test]
fn a_crowded_start_area_is_placed_at_every_seed() {
    let text = world_text("lab-rooms").replace("\"count\": 3", "\"count\": 15");
    for seed in 1u64..=20 {
        let mut f = parse_str(&text, "lab-rooms").unwrap_or_else(|d| panic!("{d}"));
        f.seed = Some(seed);
        let world = World::from_file(f).unwrap_or_else(|d| panic!("seed {seed}: {d}"));
        assert_eq!(world.robot_poses.len(), 15, "seed {seed}");
        let spacing = trisearch_world::placement::spacing_m(world.robot.radius_m);
        for (i, a) in world.robot_poses.iter().enumerate() {
            assert!(
                (0.4..=8.0).contains(&a.x_m) && (0.4..=1.6).contains(&a.y_m),
                "seed {seed}: robot {i} outside the start area"
            );
            for b in &world.robot_poses[..i] {
                let d = (p(a.x_m, a.y_m) - p(b.x_m, b.y_m)).norm();
                assert!(d >= spacing - 1e-9, "seed {seed}: robots {d} m apart");
            }
        }
    }
}
