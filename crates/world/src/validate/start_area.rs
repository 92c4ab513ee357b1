//! `robots.start_area`: a polygon or a circle the randomly placed robots start in. It must
//! be a valid shape, have some free space inside the region, be able to hold the team, and
//! then the team is placed in it as anywhere else (placement.rs).

use crate::area;
use crate::diagnostics::Problem;
use crate::model::{Obstacle, Point, Pose, StartArea, World};
use crate::placement::{self, ROBOT_GAP_M, WALL_GAP_M};
use crate::spec::StartAreaSpec;
use crate::validate::robots::where_is;
use crate::validate::shapes;

const PATH: &str = "robots.start_area";

/// Below this a start area's free part counts as none, m² (as an obstacle's area).
const MIN_FREE_M2: f64 = 1e-6;

/// `count` robots placed in the start area, or none after reporting why not.
pub(crate) fn place(
    spec: &StartAreaSpec,
    count: usize,
    world: &World,
    owners: &[usize],
    radius_m: f64,
    problems: &mut Vec<Problem>,
) -> Vec<Pose> {
    let Some(area) = shape(spec, problems) else {
        return Vec::new();
    };
    let Some(free_m2) = free_part(&area, world, owners, problems) else {
        return Vec::new();
    };
    let most = placement::max_team_in(&area, radius_m);
    if count > most {
        problems.push(Problem::new(
            PATH,
            format!(
                "the start area cannot hold {count} robots of radius {radius_m} m: keeping {} m between centres (two radii + {ROBOT_GAP_M} m), at most {most} could fit in it even if all of it were free; enlarge it or use fewer robots",
                placement::spacing_m(radius_m)
            ),
        ));
        return Vec::new();
    }
    match placement::place_random_in(world, Some(&area), count, radius_m, world.seed) {
        Ok(poses) => poses,
        Err(failure) => {
            problems.push(Problem::new(
                PATH,
                format!(
                    "cannot place {count} robots of radius {radius_m} m in the start area ({free_m2:.1} m² of it free) with {WALL_GAP_M} m from walls, {ROBOT_GAP_M} m between robots and each within comm_range_m ({} m) of another: at most {} placed in each of {} passes of {} random tries (seed {}); enlarge the start area or use fewer robots",
                    world.comm_range_m, failure.placed, failure.rounds, failure.attempts, world.seed
                ),
            ));
            Vec::new()
        }
    }
}

/// The area as a shape, checked as a region polygon or a circle obstacle is.
fn shape(spec: &StartAreaSpec, problems: &mut Vec<Problem>) -> Option<StartArea> {
    match spec {
        StartAreaSpec::Polygon(points) => {
            shapes::polygon(PATH, "the start area", points, problems).map(Obstacle::Polygon)
        }
        StartAreaSpec::Circle(circle) => shapes::circle(PATH, circle, problems),
    }
}

/// The area's free part, m², when it has one: inside the region and not all in obstacles.
fn free_part(
    area: &StartArea,
    world: &World,
    owners: &[usize],
    problems: &mut Vec<Problem>,
) -> Option<f64> {
    let in_region_m2 = area::area_inside_m2(&world.region.vertices, area);
    if in_region_m2 < MIN_FREE_M2 {
        problems.push(Problem::new(
            PATH,
            "the start area lies wholly outside the region; robots must start in the free space: move it inside (it may cross the boundary)",
        ));
        return None;
    }
    let free_m2 = area::free_area_within_m2(&world.region.vertices, &world.obstacles, area);
    if free_m2 < MIN_FREE_M2 {
        let inside = reference_point(area)
            .and_then(|p| where_is(world, owners, p))
            .filter(|place| place.starts_with("inside"))
            .unwrap_or_else(|| "inside the obstacles".to_owned());
        problems.push(Problem::new(
            PATH,
            format!("the start area lies wholly {inside}: no part of it is free space, and robots must start in the free space"),
        ));
        return None;
    }
    Some(free_m2)
}

/// A point inside the area, to say which obstacle covers it: a disc's centre, a polygon's
/// vertex average or, when that lies outside it (a concave polygon), a point halfway
/// between it and a vertex.
fn reference_point(area: &StartArea) -> Option<Point> {
    match area {
        Obstacle::Circle { center, .. } => Some(*center),
        Obstacle::Polygon(polygon) => {
            let n = polygon.vertices.len() as f64;
            let sum = polygon
                .vertices
                .iter()
                .fold(nalgebra::Vector2::zeros(), |s, p| s + p.coords);
            let average = Point::from(sum / n);
            std::iter::once(average)
                .chain(polygon.vertices.iter().map(|v| v + (average - v) * 0.5))
                .find(|p| polygon.contains(*p))
        }
    }
}
