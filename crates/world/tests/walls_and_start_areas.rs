//! Walls with doors become the model's rectangles (so everything downstream sees ordinary
//! obstacles), and robots with a start area start in it; both survive being written back
//! with `World::to_file` and loaded again.

use trisearch_world::reach::Reach;
use trisearch_world::{Obstacle, Overrides, Point, World, parse_text};

/// Two 6 m × 6 m rooms split by a wall with a 1.2 m door at y = 3, and an L of walls in
/// the right room; the team starts in a disc in the left room.
const TWO_ROOMS: &str = r#"{
  "name": "two-rooms",
  "region": [[0, 0], [12, 0], [12, 6], [0, 6]],
  "obstacles": [
    {"wall": {"from": [6, 0], "to": [6, 6], "doors": [{"at": [6, 3], "width_m": 1.2}]}},
    {"walls": {"path": [[8, 6], [8, 4], [10, 4]], "thickness_m": 0.2}}
  ],
  "robots": {"count": 3, "start_area": {"center": [2, 3], "radius": 1.5}}
}"#;

fn load(text: &str) -> World {
    let (file, source) = parse_text(text, "w.json").unwrap_or_else(|d| panic!("{d}"));
    World::from_file_with_source(file, &source).unwrap_or_else(|d| panic!("{d}"))
}

fn refused(text: &str) -> String {
    let (file, source) = parse_text(text, "w.json").unwrap_or_else(|d| panic!("{d}"));
    match World::from_file_with_source(file, &source) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(d) => d.to_string(),
    }
}

#[test]
fn a_wall_with_a_door_is_two_rectangles_a_robot_drives_between() {
    let world = load(TWO_ROOMS);
    // Door: 2 pieces; the L: 2 stretches.
    assert_eq!(world.obstacles.len(), 4);
    assert!(
        world
            .obstacles
            .iter()
            .all(|o| matches!(o, Obstacle::Polygon(_)))
    );
    assert!(!world.contains(Point::new(6.0, 1.0)), "in the wall");
    assert!(
        !world.contains(Point::new(6.04, 3.61)),
        "the jamb, beyond the gap"
    );
    assert!(
        world.contains(Point::new(6.04, 3.59)),
        "the door, 1.2 m wide"
    );
    assert!(world.contains(Point::new(6.0, 3.0)), "in the door");
    assert!((world.clearance(Point::new(6.0, 3.0)) - 0.6).abs() < 1e-9);
    // The corner of the L is closed: its outer corner square is wall.
    assert!(!world.contains(Point::new(7.95, 3.95)));
    let reach = Reach::new(&world, world.robot.radius_m);
    assert!(
        reach.reaches(Point::new(10.0, 2.0)),
        "through the door into the right room"
    );
}

#[test]
fn without_a_door_the_right_room_is_out_of_reach() {
    let closed = TWO_ROOMS.replace(r#", "doors": [{"at": [6, 3], "width_m": 1.2}]"#, "");
    let world = load(&closed);
    let reach = Reach::new(&world, world.robot.radius_m);
    assert!(!reach.reaches(Point::new(10.0, 2.0)));
}

#[test]
fn randomly_placed_robots_start_in_their_start_area() {
    for seed in 1..=20 {
        let text = TWO_ROOMS.replace("\"robots\"", &format!("\"seed\": {seed}, \"robots\""));
        let world = load(&text);
        assert_eq!(world.robot_poses.len(), 3);
        for pose in &world.robot_poses {
            let distance = (Point::new(pose.x_m, pose.y_m) - Point::new(2.0, 3.0)).norm();
            assert!(
                distance < 1.5,
                "seed {seed}: a robot {distance} m from the centre"
            );
        }
    }
    let polygon = TWO_ROOMS.replace(
        r#"{"center": [2, 3], "radius": 1.5}"#,
        "[[9, 0.5], [11.5, 0.5], [11.5, 3.5], [9, 3.5]]",
    );
    let world = load(&polygon);
    for pose in &world.robot_poses {
        assert!(
            (9.0..=11.5).contains(&pose.x_m) && (0.5..=3.5).contains(&pose.y_m),
            "{pose:?}"
        );
    }
}

#[test]
fn the_robots_flag_keeps_the_start_area() {
    let (mut file, mut source) = parse_text(TWO_ROOMS, "w.json").unwrap_or_else(|d| panic!("{d}"));
    let overrides = Overrides {
        robots: Some(5),
        ..Overrides::default()
    };
    overrides.apply(&mut file, &mut source);
    assert!(file.robots.start_area.is_some());
    let world = World::from_file_with_source(file, &source).unwrap_or_else(|d| panic!("{d}"));
    assert_eq!(world.robot_poses.len(), 5);
    assert!(world.robot_poses.iter().all(|p| p.x_m < 3.5));
}

#[test]
fn a_world_with_walls_and_a_start_area_is_written_back_as_polygons_and_runs_the_same() {
    let world = load(TWO_ROOMS);
    let text = serde_json::to_string(&world.to_file()).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        !text.contains("\"wall"),
        "walls are written as the polygons they became: {text}"
    );
    assert!(text.contains("start_area"), "{text}");
    let again = load(&text);
    assert_eq!(again.obstacles, world.obstacles);
    assert_eq!(again.robot_poses, world.robot_poses);
    assert!((again.free_area_m2() - world.free_area_m2()).abs() < 1e-12);
}

#[test]
fn bad_doors_and_start_areas_say_what_is_wrong_and_by_how_much() {
    let off = TWO_ROOMS.replace("\"at\": [6, 3]", "\"at\": [6.5, 3]");
    let message = refused(&off);
    assert!(
        message
            .contains("obstacles[0].wall.doors[0].at: the door at [6.5, 3] is 0.5 m off the wall"),
        "{message}"
    );
    assert!(
        message.contains("within half its thickness (0.05 m)"),
        "{message}"
    );
    let corner = TWO_ROOMS.replace(
        r#""thickness_m": 0.2}"#,
        r#""thickness_m": 0.2, "doors": [{"at": [8, 4.2], "width_m": 1}]}"#,
    );
    let message = refused(&corner);
    assert!(message.contains("obstacles[1].walls.doors[0].at: the 1 m door at [8, 4.2] reaches over the corner at [8, 4]"), "{message}");
    assert!(
        message.contains("move it 0.4 m along the wall"),
        "{message}"
    );
    let outside = TWO_ROOMS.replace("\"center\": [2, 3]", "\"center\": [20, 3]");
    let message = refused(&outside);
    assert!(
        message.contains("robots.start_area: the start area lies wholly outside the region"),
        "{message}"
    );
}

#[test]
fn a_wall_counts_as_its_rectangles_in_the_obstacle_limit() {
    // A zigzag of 1001 stretches: one wall entry, 1001 rectangles, past the 1000 obstacles
    // a world written back as polygons could hold.
    let path: Vec<String> = (0..=1001)
        .map(|i| {
            format!(
                "[{}, {}]",
                1.0 + 0.01 * f64::from(i),
                if i % 2 == 0 { 1 } else { 2 }
            )
        })
        .collect();
    let text = format!(
        r#"{{"name": "zigzag", "region": [[0, 0], [20, 0], [20, 20], [0, 20]],
        "obstacles": [{{"walls": {{"path": [{}]}}}}], "robots": {{"count": 1}}}}"#,
        path.join(", ")
    );
    let message = refused(&text);
    assert!(
        message.contains("obstacles: 1001 obstacles (a wall counts once for each stretch and once more for each door); at most 1000 are allowed"),
        "{message}"
    );
}
