//! Limits on sizes and scales (docs/world-format.md, "Limits"): how many of everything a
//! file lists, and the grid and ranges measured against the robot and the area. A world
//! past one of them could validate and then abort, hang or search nothing.

use crate::diagnostics::Problem;
use crate::limits::{
    MAX_GRID_VERTICES, MAX_OBSTACLES, MAX_ROBOT_SECONDS, MAX_TARGETS, MAX_TOTAL_VERTICES,
};
use crate::model::World;
use crate::spec::{ObstacleSpec, WorldFile, defaults};
use crate::validate::numbers::show;

/// Checks the list sizes; false when one is past its limit, for then the per-element
/// checks would themselves take too long and are skipped.
pub(crate) fn check_lists(
    file: &WorldFile,
    robot_count: Option<usize>,
    problems: &mut Vec<Problem>,
) -> bool {
    let before = problems.len();
    // A wall counts as the rectangles it becomes: the model's obstacles are what every
    // query loops over, and a world written back (World::to_file) lists them.
    let obstacles: usize = file.obstacles.iter().map(|o| model_size(o).0).sum();
    if obstacles > MAX_OBSTACLES {
        let walls = if obstacles > file.obstacles.len() {
            " (a wall counts once for each stretch and once more for each door)"
        } else {
            ""
        };
        problems.push(Problem::new(
            "obstacles",
            format!("{obstacles} obstacles{walls}; at most {MAX_OBSTACLES} are allowed"),
        ));
    }
    let polygon_vertices: usize = file.obstacles.iter().map(|o| model_size(o).1).sum();
    let total = file.region.len() + polygon_vertices;
    if total > MAX_TOTAL_VERTICES {
        problems.push(Problem::new(
            "region",
            format!(
                "the region and the obstacle polygons have {total} vertices together (4 for each rectangle of a wall); at most {MAX_TOTAL_VERTICES} are allowed"
            ),
        ));
    }
    let targets = file.targets.len();
    if targets > MAX_TARGETS {
        problems.push(Problem::new(
            "targets",
            format!("{targets} targets; at most {MAX_TARGETS} are allowed"),
        ));
    }
    let limit_s = file.time_limit_s.unwrap_or(defaults::TIME_LIMIT_S);
    if let Some(count) = robot_count
        && limit_s.is_finite()
        && count as f64 * limit_s > MAX_ROBOT_SECONDS
    {
        problems.push(Problem::new(
            "time_limit_s",
            format!(
                "{count} robots for {limit_s} s is {} robot-seconds; at most {MAX_ROBOT_SECONDS} are allowed (the recorded trajectories grow with it): use fewer robots or a shorter time limit",
                count as f64 * limit_s
            ),
        ));
    }
    problems.len() == before
}

/// How many obstacles and polygon vertices a file's obstacle is in the model.
fn model_size(obstacle: &ObstacleSpec) -> (usize, usize) {
    let wall = |points: usize, doors: usize| {
        let pieces = crate::walls::piece_count(points, doors);
        (pieces, 4 * pieces)
    };
    match obstacle {
        ObstacleSpec::Polygon(points) => (1, points.len()),
        ObstacleSpec::Circle(_) => (1, 0),
        ObstacleSpec::Wall(spec) => wall(2, spec.doors.len()),
        ObstacleSpec::Walls(spec) => wall(spec.path.len(), spec.doors.len()),
    }
}

/// The grid side and the communication range against the robot and the area; needs a
/// valid region, obstacles and robot radius.
pub(crate) fn check_scales(world: &World, free_area_m2: f64, problems: &mut Vec<Problem>) {
    let r = world.grid_side_m;
    let diameter_m = 2.0 * world.robot.radius_m;
    if !(r.is_finite() && r > 0.0) {
        return;
    }
    let shown = show(r);
    if r < diameter_m {
        problems.push(Problem::new(
            "grid_side_m",
            format!(
                "grid side r {shown} m is below the robot's diameter {diameter_m} m: a robot on a vertex would cover its neighbours and no lattice edge could be driven; use r ≥ {diameter_m} m"
            ),
        ));
    }
    let (lo, hi) = world.region.bounding_box();
    let extent_m = (hi - lo).norm();
    if r > extent_m {
        problems.push(Problem::new(
            "grid_side_m",
            format!(
                "grid side r {shown} m is longer than the region's extent {extent_m:.3} m (its bounding box's diagonal): at most one vertex could fit; use r ≤ {extent_m:.3} m"
            ),
        ));
    }
    let cell_m2 = 3f64.sqrt() / 2.0 * r * r;
    let vertices = free_area_m2 / cell_m2;
    if vertices > MAX_GRID_VERTICES as f64 {
        problems.push(Problem::new(
            "grid_side_m",
            format!(
                "grid side r {shown} m makes about {} grid vertices in {free_area_m2:.1} m² of free space; at most {MAX_GRID_VERTICES} are allowed (every robot's map holds them): use r ≥ {:.3} m",
                show(vertices.round()),
                (free_area_m2 / (MAX_GRID_VERTICES as f64 * 3f64.sqrt() / 2.0)).sqrt()
            ),
        ));
    }
    let comm_m = world.comm_range_m;
    if comm_m.is_finite() && comm_m > 0.0 && comm_m < diameter_m {
        problems.push(Problem::new(
            "comm_range_m",
            format!(
                "communication range r_c {} m is below the robot's diameter {diameter_m} m: no two robots could ever hear each other; use r_c ≥ {diameter_m} m",
                show(comm_m)
            ),
        ));
    }
}
