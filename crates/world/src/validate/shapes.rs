//! The region and the obstacles: vertex counts, finite coordinates, positive area,
//! simplicity, circles, and whether an obstacle has area inside the region. Valid polygons
//! come out counter-clockwise.

use crate::area;
use crate::diagnostics::Problem;
use crate::geometry::{NotSimple, check_simple, signed_area};
use crate::limits::MAX_POLYGON_VERTICES;
use crate::model::{Obstacle, Point, Polygon};
use crate::spans::{child_index, child_key};
use crate::spec::{CircleSpec, PointSpec};

/// Below this a polygon's area counts as zero, m² (a 1 mm × 1 mm square).
const MIN_AREA_M2: f64 = 1e-6;

/// Smallest circle obstacle radius, metres: its area (3.1 mm²) is above [`MIN_AREA_M2`].
pub(crate) const MIN_CIRCLE_RADIUS_M: f64 = 0.001;

/// Largest coordinate or radius accepted, metres: far beyond any search area, and small
/// enough that areas and distances never overflow.
pub(crate) const MAX_COORD_M: f64 = 1e6;

pub(crate) fn coordinate_ok(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_COORD_M
}

/// Whether every vertex has finite coordinates within the format's bound; a problem for
/// each that has not.
fn coordinates_ok(path: &str, points: &[PointSpec], problems: &mut Vec<Problem>) -> bool {
    let mut finite = true;
    for (i, [x, y]) in points.iter().enumerate() {
        if !(coordinate_ok(*x) && coordinate_ok(*y)) {
            problems.push(Problem::new(
                child_index(path, i),
                format!(
                    "vertex coordinates must be finite numbers within ±{MAX_COORD_M} m (got [{x}, {y}])"
                ),
            ));
            finite = false;
        }
    }
    finite
}

/// Checks a polygon at `path` (`region`, `obstacles[2].polygon`); `what` names it in
/// messages. Returns it counter-clockwise when valid.
pub(crate) fn polygon(
    path: &str,
    what: &str,
    points: &[PointSpec],
    problems: &mut Vec<Problem>,
) -> Option<Polygon> {
    if points.len() < 3 {
        problems.push(Problem::new(
            path,
            format!(
                "{what} needs at least 3 vertices [x, y] (got {})",
                points.len()
            ),
        ));
        return None;
    }
    if points.len() > MAX_POLYGON_VERTICES {
        // Simplicity is checked pairwise: the limit bounds validation time.
        problems.push(Problem::new(
            path,
            format!(
                "{what} has {} vertices; at most {MAX_POLYGON_VERTICES} are allowed",
                points.len()
            ),
        ));
        return None;
    }
    if !coordinates_ok(path, points, problems) {
        return None;
    }
    let mut vertices: Vec<Point> = points.iter().map(|[x, y]| Point::new(*x, *y)).collect();
    let area = signed_area(&vertices);
    if area.abs() < MIN_AREA_M2 {
        problems.push(Problem::new(
            path,
            format!("{what} has zero area (its vertices are collinear or coincide); it must enclose an area"),
        ));
        return None;
    }
    match check_simple(&vertices) {
        Ok(()) => {}
        Err(NotSimple::RepeatedVertex { index }) => {
            problems.push(Problem::new(
                child_index(path, index),
                format!("vertex {index} repeats the one before it (a zero-length edge); remove it"),
            ));
            return None;
        }
        Err(NotSimple::Crossing { first, second }) => {
            let n = vertices.len();
            problems.push(Problem::new(
                child_index(path, first),
                format!(
                    "{what} is self-intersecting: edge {first}→{} meets edge {second}→{}; it must be a simple polygon whose edges meet only at shared vertices",
                    (first + 1) % n,
                    (second + 1) % n
                ),
            ));
            return None;
        }
    }
    if area < 0.0 {
        vertices.reverse();
    }
    Some(Polygon { vertices })
}

/// Checks a circle at `path` (`obstacles[2].circle`, `robots.start_area`).
pub(crate) fn circle(
    path: &str,
    circle: &CircleSpec,
    problems: &mut Vec<Problem>,
) -> Option<Obstacle> {
    let [x, y] = circle.center;
    let mut ok = true;
    if !(coordinate_ok(x) && coordinate_ok(y)) {
        problems.push(Problem::new(
            child_key(path, "center"),
            format!(
                "centre coordinates must be finite numbers within ±{MAX_COORD_M} m (got [{x}, {y}])"
            ),
        ));
        ok = false;
    }
    let radius = circle.radius;
    if !(coordinate_ok(radius) && radius > 0.0) {
        problems.push(Problem::new(
            child_key(path, "radius"),
            format!("radius must be a finite number > 0 m and ≤ {MAX_COORD_M} m (got {radius})"),
        ));
        ok = false;
    } else if radius < MIN_CIRCLE_RADIUS_M {
        // Its area would count as none, and it would be called "outside".
        problems.push(Problem::new(
                    child_key(path, "radius"),
                    format!(
                        "radius {radius} m is too small: a circle obstacle needs a radius ≥ {MIN_CIRCLE_RADIUS_M} m"
                    ),
                ));
        ok = false;
    }
    ok.then(|| Obstacle::Circle {
        center: Point::new(x, y),
        radius_m: radius,
    })
}

/// Whether an obstacle has some area inside the region.
pub(crate) fn has_area_inside(region: &Polygon, obstacle: &Obstacle) -> bool {
    let (min, max) = obstacle.bounding_box();
    let (rmin, rmax) = region.bounding_box();
    let boxes_apart = max.x <= rmin.x || min.x >= rmax.x || max.y <= rmin.y || min.y >= rmax.y;
    !boxes_apart && area::area_inside_m2(&region.vertices, obstacle) >= MIN_AREA_M2
}
