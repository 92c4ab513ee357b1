//! Plane geometry on points, segments and simple polygons: the primitives under validation
//! and the free-space queries. Plain f64, no tolerance games: callers decide what is
//! "too close".

use crate::model::{Obstacle, Point, Polygon};

/// z of the cross product (b - a) × (c - a): > 0 when a, b, c turn counter-clockwise.
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Whether p, known to be collinear with segment ab, lies within its bounding box.
fn on_collinear_segment(a: Point, b: Point, p: Point) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether the closed segments ab and cd share at least one point (touching counts).
pub fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    let d1 = orient(c, d, a);
    let d2 = orient(c, d, b);
    let d3 = orient(a, b, c);
    let d4 = orient(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_collinear_segment(c, d, a))
        || (d2 == 0.0 && on_collinear_segment(c, d, b))
        || (d3 == 0.0 && on_collinear_segment(a, b, c))
        || (d4 == 0.0 && on_collinear_segment(a, b, d))
}

/// Distance from p to the closed segment ab.
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 == 0.0 {
        return (p - a).norm();
    }
    let t = ((p - a).dot(&ab) / len2).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

/// Distance between the closed segments ab and cd (0 when they intersect).
pub fn segment_segment_distance(a: Point, b: Point, c: Point, d: Point) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// Signed area by the shoelace formula: > 0 for counter-clockwise vertices.
pub fn signed_area(vertices: &[Point]) -> f64 {
    let n = vertices.len();
    let mut twice = 0.0;
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        twice += a.x * b.y - b.x * a.y;
    }
    twice / 2.0
}

/// Even-odd point-in-polygon test (points exactly on an edge may go either way).
pub fn point_in_polygon(p: Point, vertices: &[Point]) -> bool {
    let n = vertices.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[j];
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// The edges of an implicitly closed polygon, as (start, end) pairs.
pub fn edges(vertices: &[Point]) -> impl Iterator<Item = (Point, Point)> + '_ {
    let n = vertices.len();
    (0..n).map(move |i| (vertices[i], vertices[(i + 1) % n]))
}

/// The convex hull of points, counter-clockwise, without collinear points (Andrew's
/// monotone chain); fewer than 3 points for degenerate input.
pub fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut sorted: Vec<Point> = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() < 3 {
        return sorted;
    }
    let mut hull: Vec<Point> = Vec::with_capacity(sorted.len() + 1);
    for pass in [
        &sorted[..],
        &sorted.iter().rev().copied().collect::<Vec<_>>()[..],
    ] {
        let base = hull.len();
        for &p in pass {
            while hull.len() >= base + 2
                && orient(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        // The last point of a pass is the first of the next.
        hull.pop();
    }
    hull
}

/// Why a vertex list is not a simple polygon.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NotSimple {
    /// Vertex `index` repeats the one before it (a zero-length edge).
    RepeatedVertex { index: usize },
    /// Edge `first` (from vertex `first` to the next) meets non-adjacent edge `second`, or
    /// folds back over its neighbour.
    Crossing { first: usize, second: usize },
}

/// Checks that consecutive vertices differ and that no two edges meet except adjacent
/// edges at their shared vertex. O(n²) pair tests behind a bounding-box filter: a few
/// milliseconds for the largest shipped region (560 vertices).
pub fn check_simple(vertices: &[Point]) -> Result<(), NotSimple> {
    let n = vertices.len();
    for i in 0..n {
        if vertices[i] == vertices[(i + 1) % n] {
            return Err(NotSimple::RepeatedVertex { index: (i + 1) % n });
        }
    }
    let boxes: Vec<[f64; 4]> = edges(vertices)
        .map(|(a, b)| [a.x.min(b.x), a.x.max(b.x), a.y.min(b.y), a.y.max(b.y)])
        .collect();
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        for j in (i + 1)..n {
            let (c, d) = (vertices[j], vertices[(j + 1) % n]);
            let (bi, bj) = (boxes[i], boxes[j]);
            if bi[1] < bj[0] || bj[1] < bi[0] || bi[3] < bj[2] || bj[3] < bi[2] {
                continue;
            }
            let adjacent_next = j == i + 1;
            let adjacent_prev = i == 0 && j == n - 1;
            if adjacent_next || adjacent_prev {
                // Adjacent edges share one vertex; they are only bad when they overlap
                // along a line (the polygon folds back on itself).
                let (shared, other_a, other_b) = if adjacent_next { (b, a, d) } else { (a, b, c) };
                let collinear = orient(shared, other_a, other_b) == 0.0;
                let folds_back = (other_a - shared).dot(&(other_b - shared)) > 0.0;
                if collinear && folds_back {
                    return Err(NotSimple::Crossing {
                        first: i,
                        second: j,
                    });
                }
                continue;
            }
            if segments_intersect(a, b, c, d) {
                return Err(NotSimple::Crossing {
                    first: i,
                    second: j,
                });
            }
        }
    }
    Ok(())
}

impl Polygon {
    /// Area in m² (positive whatever the winding).
    pub fn area_m2(&self) -> f64 {
        signed_area(&self.vertices).abs()
    }

    /// Whether p is inside (boundary points may go either way).
    pub fn contains(&self, p: Point) -> bool {
        point_in_polygon(p, &self.vertices)
    }

    /// Distance from p to the boundary.
    pub fn boundary_distance(&self, p: Point) -> f64 {
        edges(&self.vertices)
            .map(|(a, b)| point_segment_distance(p, a, b))
            .fold(f64::INFINITY, f64::min)
    }

    /// Axis-aligned bounding box `(min, max)`.
    pub fn bounding_box(&self) -> (Point, Point) {
        bounding_box(&self.vertices)
    }
}

/// Axis-aligned bounding box of points `(min, max)`; infinite for no points.
pub fn bounding_box(points: &[Point]) -> (Point, Point) {
    let mut min = Point::new(f64::INFINITY, f64::INFINITY);
    let mut max = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in points {
        min.x = min.x.min(p.x);
        min.y = min.y.min(p.y);
        max.x = max.x.max(p.x);
        max.y = max.y.max(p.y);
    }
    (min, max)
}

impl Obstacle {
    /// Whether p is inside the obstacle.
    pub fn contains(&self, p: Point) -> bool {
        match self {
            Obstacle::Polygon(polygon) => polygon.contains(p),
            Obstacle::Circle { center, radius_m } => (p - center).norm() < *radius_m,
        }
    }

    /// Distance from p to the obstacle's boundary.
    pub fn boundary_distance(&self, p: Point) -> f64 {
        match self {
            Obstacle::Polygon(polygon) => polygon.boundary_distance(p),
            Obstacle::Circle { center, radius_m } => ((p - center).norm() - radius_m).abs(),
        }
    }

    /// Area of the whole obstacle in m² (also the part outside the region, if any).
    pub fn area_m2(&self) -> f64 {
        match self {
            Obstacle::Polygon(polygon) => polygon.area_m2(),
            Obstacle::Circle { radius_m, .. } => std::f64::consts::PI * radius_m * radius_m,
        }
    }

    /// Axis-aligned bounding box `(min, max)`.
    pub fn bounding_box(&self) -> (Point, Point) {
        match self {
            Obstacle::Polygon(polygon) => polygon.bounding_box(),
            Obstacle::Circle { center, radius_m } => (
                Point::new(center.x - radius_m, center.y - radius_m),
                Point::new(center.x + radius_m, center.y + radius_m),
            ),
        }
    }

    /// Distance from the segment ab to the obstacle's boundary, 0 when it crosses it.
    pub fn segment_boundary_distance(&self, a: Point, b: Point) -> f64 {
        match self {
            Obstacle::Polygon(polygon) => edges(&polygon.vertices)
                .map(|(c, d)| segment_segment_distance(a, b, c, d))
                .fold(f64::INFINITY, f64::min),
            Obstacle::Circle { center, radius_m } => {
                let nearest = point_segment_distance(*center, a, b);
                let farthest = (a - center).norm().max((b - center).norm());
                if nearest <= *radius_m && farthest >= *radius_m {
                    0.0
                } else if farthest < *radius_m {
                    radius_m - farthest
                } else {
                    nearest - radius_m
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    fn square() -> Vec<Point> {
        vec![p(0.0, 0.0), p(2.0, 0.0), p(2.0, 2.0), p(0.0, 2.0)]
    }

    #[test]
    fn area_and_orientation() {
        assert_eq!(signed_area(&square()), 4.0);
        let mut cw = square();
        cw.reverse();
        assert_eq!(signed_area(&cw), -4.0);
    }

    #[test]
    fn intersections_including_touching() {
        assert!(segments_intersect(
            p(0.0, 0.0),
            p(2.0, 2.0),
            p(0.0, 2.0),
            p(2.0, 0.0)
        ));
        assert!(segments_intersect(
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(1.0, 0.0),
            p(1.0, 5.0)
        ));
        assert!(segments_intersect(
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(1.0, 0.0),
            p(3.0, 0.0)
        ));
        assert!(!segments_intersect(
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(3.0, 0.0),
            p(4.0, 0.0)
        ));
        assert!(!segments_intersect(
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(0.0, 1.0),
            p(2.0, 1.0)
        ));
    }

    #[test]
    fn simple_polygons_pass_and_bowties_fail() {
        assert_eq!(check_simple(&square()), Ok(()));
        let bowtie = vec![p(0.0, 0.0), p(2.0, 2.0), p(2.0, 0.0), p(0.0, 2.0)];
        assert!(matches!(
            check_simple(&bowtie),
            Err(NotSimple::Crossing { .. })
        ));
        let repeated = vec![p(0.0, 0.0), p(2.0, 0.0), p(2.0, 0.0), p(0.0, 2.0)];
        assert_eq!(
            check_simple(&repeated),
            Err(NotSimple::RepeatedVertex { index: 2 })
        );
        let spike = vec![
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 2.0),
            p(2.0, 1.0),
            p(0.0, 2.0),
        ];
        assert!(check_simple(&spike).is_err());
    }

    #[test]
    fn point_queries() {
        assert!(point_in_polygon(p(1.0, 1.0), &square()));
        assert!(!point_in_polygon(p(3.0, 1.0), &square()));
        assert_eq!(
            point_segment_distance(p(1.0, 1.0), p(0.0, 0.0), p(2.0, 0.0)),
            1.0
        );
        assert_eq!(
            point_segment_distance(p(-3.0, 4.0), p(0.0, 0.0), p(2.0, 0.0)),
            5.0
        );
    }

    #[test]
    fn circle_segment_distance() {
        let disc = Obstacle::Circle {
            center: p(0.0, 0.0),
            radius_m: 1.0,
        };
        assert_eq!(
            disc.segment_boundary_distance(p(-2.0, 2.0), p(2.0, 2.0)),
            1.0
        );
        assert_eq!(
            disc.segment_boundary_distance(p(-2.0, 0.0), p(2.0, 0.0)),
            0.0
        );
        assert_eq!(
            disc.segment_boundary_distance(p(0.0, 0.0), p(0.5, 0.0)),
            0.5
        );
    }
}
