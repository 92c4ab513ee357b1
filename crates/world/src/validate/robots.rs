//! The team: a count placed at random, or explicit poses that must be in the free space,
//! clear of walls by the robot's radius and not overlapping each other.

use crate::diagnostics::Problem;
use crate::model::{Point, Pose, World};
use crate::placement::{self, MAX_ROBOTS, ROBOT_GAP_M, WALL_GAP_M};
use crate::spans::child_index;
use crate::spec::{RobotsSpec, StartAreaSpec};
use crate::validate::start_area;

/// The team as validation reads `robots`.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Team<'a> {
    /// `count` robots placed at random, in the start area if there is one.
    Random {
        count: u32,
        start_area: Option<&'a StartAreaSpec>,
    },
    /// Explicit start poses.
    Poses(&'a [[f64; 3]]),
}

/// Which team `robots` asks for: exactly one of `count` and `poses`, and a start area
/// only with a count.
pub(crate) fn team<'a>(spec: &'a RobotsSpec, problems: &mut Vec<Problem>) -> Option<Team<'a>> {
    match (spec.count, &spec.poses) {
        (Some(_), Some(_)) => {
            problems.push(Problem::new(
                "robots",
                "give exactly one of `count`, `poses`, not both: `count` robots are placed at random, `poses` places each robot itself",
            ));
            None
        }
        (None, None) => {
            problems.push(Problem::new(
                "robots",
                "give exactly one of `count`, `poses`: {\"count\": 3} places 3 robots at random, {\"poses\": [[x, y, heading_deg], ...]} places each robot itself",
            ));
            None
        }
        (Some(count), None) => Some(Team::Random {
            count,
            start_area: spec.start_area.as_ref(),
        }),
        (None, Some(poses)) => {
            if spec.start_area.is_some() {
                problems.push(Problem::new(
                    "robots.start_area",
                    "a start area is where robots placed at random start, so it goes with `count`; explicit `poses` need none: remove one of the two",
                ));
            }
            Some(Team::Poses(poses))
        }
    }
}

/// The team size, when it is valid on its own.
pub(crate) fn count(team: Team<'_>, problems: &mut Vec<Problem>) -> Option<usize> {
    match team {
        Team::Random { count: 0, .. } => {
            problems.push(Problem::new(
                "robots.count",
                "at least 1 robot is needed (got 0)",
            ));
            None
        }
        Team::Random { count, .. } if count > MAX_ROBOTS => {
            problems.push(Problem::new(
                "robots.count",
                format!("at most {MAX_ROBOTS} robots can be placed at random (got {count})"),
            ));
            None
        }
        Team::Random { count, .. } => Some(count as usize),
        Team::Poses([]) => {
            problems.push(Problem::new(
                "robots.poses",
                "give at least one pose [x, y, heading_deg]",
            ));
            None
        }
        Team::Poses(poses) if poses.len() > MAX_ROBOTS as usize => {
            problems.push(Problem::new(
                "robots.poses",
                format!(
                    "{} poses; at most {MAX_ROBOTS} robots are allowed",
                    poses.len()
                ),
            ));
            None
        }
        Team::Poses(poses) => Some(poses.len()),
    }
}

/// Which part of the world a point is in, for messages; `owners` maps the model's
/// obstacles to the file's (a wall is several).
pub(crate) fn where_is(world: &World, owners: &[usize], p: Point) -> Option<String> {
    if !world.region.contains(p) {
        return Some("outside the region".to_owned());
    }
    world
        .obstacles
        .iter()
        .position(|o| o.contains(p))
        .map(|i| format!("inside obstacles[{}]", owners.get(i).copied().unwrap_or(i)))
}

/// Start poses: drawn from the seed for a count (in the start area if there is one),
/// checked for explicit poses.
pub(crate) fn resolve(
    team: Team<'_>,
    world: &World,
    owners: &[usize],
    radius_m: f64,
    problems: &mut Vec<Problem>,
) -> Vec<Pose> {
    match team {
        Team::Random {
            count,
            start_area: None,
        } => random_anywhere(count as usize, world, radius_m, problems),
        Team::Random {
            count,
            start_area: Some(area),
        } => start_area::place(area, count as usize, world, owners, radius_m, problems),
        Team::Poses(poses) => explicit(poses, world, owners, radius_m, problems),
    }
}

/// `count` robots anywhere in the free space.
fn random_anywhere(
    count: usize,
    world: &World,
    radius_m: f64,
    problems: &mut Vec<Problem>,
) -> Vec<Pose> {
    let needed_m2 = placement::min_area_m2(count, radius_m);
    let free_m2 = world.free_area_m2();
    if needed_m2 > free_m2 {
        problems.push(Problem::new(
            "robots.count",
            format!(
                "{count} robots of radius {radius_m} m cannot fit: keeping {ROBOT_GAP_M} m between them they need at least {needed_m2:.1} m², the free space has {free_m2:.1} m²; use fewer robots"
            ),
        ));
        return Vec::new();
    }
    match placement::place_random(world, count, radius_m, world.seed) {
        Ok(poses) => poses,
        Err(failure) => {
            problems.push(Problem::new(
                "robots.count",
                format!(
                    "cannot place {count} robots of radius {radius_m} m in the free space ({:.1} m²) with {WALL_GAP_M} m from walls, {ROBOT_GAP_M} m between robots and each within comm_range_m ({} m) of another: at most {} placed in each of {} passes of {} random tries (seed {}); use fewer robots or give explicit `poses`",
                    free_m2,
                    world.comm_range_m,
                    failure.placed,
                    failure.rounds,
                    failure.attempts,
                    world.seed
                ),
            ));
            Vec::new()
        }
    }
}

/// Explicit poses: in the free space, clear of walls by the radius, not overlapping.
fn explicit(
    poses: &[[f64; 3]],
    world: &World,
    owners: &[usize],
    radius_m: f64,
    problems: &mut Vec<Problem>,
) -> Vec<Pose> {
    let mut resolved = Vec::with_capacity(poses.len());
    for (i, [x, y, heading_deg]) in poses.iter().enumerate() {
        let path = child_index("robots.poses", i);
        if !(x.is_finite() && y.is_finite() && heading_deg.is_finite()) {
            problems.push(Problem::new(
                &path,
                format!("pose values must be finite numbers (got [{x}, {y}, {heading_deg}])"),
            ));
            continue;
        }
        let p = Point::new(*x, *y);
        if let Some(place) = where_is(world, owners, p) {
            problems.push(Problem::new(
                &path,
                format!("pose ({x}, {y}) is {place}; robots must start in the free space"),
            ));
        } else {
            let clearance = world.clearance(p);
            if clearance < radius_m {
                problems.push(Problem::new(
                    &path,
                    format!(
                        "pose ({x}, {y}) is {clearance:.3} m from the nearest wall, closer than the robot radius {radius_m} m: the body would overlap the wall"
                    ),
                ));
            }
        }
        for (j, [ox, oy, _]) in poses.iter().enumerate().take(i) {
            let distance = (Point::new(*ox, *oy) - p).norm();
            if distance < 2.0 * radius_m {
                problems.push(Problem::new(
                    &path,
                    format!(
                        "robot {i} overlaps robot {j} (robots.poses[{j}]): centres {distance:.3} m apart, at least {} m (two radii) needed",
                        2.0 * radius_m
                    ),
                ));
            }
        }
        resolved.push(Pose {
            x_m: *x,
            y_m: *y,
            heading_rad: heading_deg.to_radians(),
        });
    }
    resolved
}

/// Targets must lie in the free space.
pub(crate) fn targets(
    points: &[[f64; 2]],
    world: &World,
    owners: &[usize],
    problems: &mut Vec<Problem>,
) -> Vec<Point> {
    let mut resolved = Vec::with_capacity(points.len());
    for (i, [x, y]) in points.iter().enumerate() {
        let path = child_index("targets", i);
        if !(x.is_finite() && y.is_finite()) {
            problems.push(Problem::new(
                &path,
                format!("target coordinates must be finite numbers (got [{x}, {y}])"),
            ));
            continue;
        }
        let p = Point::new(*x, *y);
        if let Some(place) = where_is(world, owners, p) {
            problems.push(Problem::new(
                &path,
                format!("target ({x}, {y}) is {place}; targets must lie in the free space"),
            ));
        }
        resolved.push(p);
    }
    resolved
}

/// Every target must be searchable: some robot position reachable from the starts must see
/// it within the sensing range (else no team could ever find it, and a `targets` run would
/// only ever end at the time limit). Needs the resolved start poses.
pub(crate) fn check_targets_searchable(world: &World, problems: &mut Vec<Problem>) {
    if world.targets.is_empty() || world.robot_poses.is_empty() {
        return;
    }
    let reach = crate::reach::Reach::new(world, world.robot.radius_m);
    let range_m = world.sensing_range_m;
    let sight = crate::sight::Sight::new(world);
    let offsets = reach.offsets_within(range_m);
    for (i, p) in world.targets.iter().enumerate() {
        let searchable = crate::searchable::Searchable::point_is_searchable;
        if world.contains(*p) && !searchable(&reach, &sight, &offsets, range_m, *p) {
            problems.push(Problem::new(
                child_index("targets", i),
                format!(
                    "target ({}, {}) cannot be found: no robot can come within r_s = {range_m:.2} m of it in line of sight (it lies where no robot of radius {} m can reach or see, e.g. a sealed room or a gap narrower than the robot); move it or widen the way in",
                    p.x, p.y, world.robot.radius_m
                ),
            ));
        }
    }
}
