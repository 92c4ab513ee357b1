//! Walls as obstacles: a wall along a path of points, some thickness centred on the path,
//! with door gaps cut into it, becomes rectangles. The simulator and the ground truth see
//! only those rectangles (polygon obstacles), so they need to know nothing about walls.
//!
//! Every straight stretch is squared off half the thickness beyond both of its points:
//! at a corner the two stretches then overlap in a square that holds the disc of half the
//! thickness round the corner, so the wall is at least its thickness everywhere and no
//! corner leaves a gap, whatever its angle. At a door the wall ends flush with the gap, so
//! a door `width_m` wide is exactly that wide.

use crate::geometry::point_segment_distance;
use crate::model::{Point, Polygon};

/// Where a point lies relative to a wall path: the nearest straight stretch, how far along
/// it (metres from its first point) and how far from the centre line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OnWall {
    /// Index of the stretch: from `path[segment]` to `path[segment + 1]`.
    pub segment: usize,
    /// Distance along the stretch of the point's projection, metres, within 0 … length.
    pub along_m: f64,
    /// Distance from the centre line, metres.
    pub off_m: f64,
}

/// A gap cut into one stretch, from `start_m` to `end_m` along it (0 ≤ start < end ≤ length).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gap {
    pub segment: usize,
    pub start_m: f64,
    pub end_m: f64,
}

/// Length of the stretch from `path[segment]`, metres.
pub fn segment_length_m(path: &[Point], segment: usize) -> f64 {
    (path[segment + 1] - path[segment]).norm()
}

/// The stretch nearest to p (the first of equals, so a point on a corner belongs to the
/// stretch that ends there). `path` has at least 2 points, consecutive ones distinct.
pub fn locate(path: &[Point], p: Point) -> OnWall {
    let mut best = OnWall {
        segment: 0,
        along_m: 0.0,
        off_m: f64::INFINITY,
    };
    for (segment, pair) in path.windows(2).enumerate() {
        let (a, b) = (pair[0], pair[1]);
        let off_m = point_segment_distance(p, a, b);
        if off_m < best.off_m {
            let length_m = (b - a).norm();
            let along_m = ((p - a).dot(&(b - a)) / length_m).clamp(0.0, length_m);
            best = OnWall {
                segment,
                along_m,
                off_m,
            };
        }
    }
    best
}

/// The rectangle covering the stretch a→b from `start_m` to `end_m` along it (which may
/// reach beyond a and b), `thickness_m` wide and centred on the line; counter-clockwise.
pub fn stretch_rectangle(
    a: Point,
    b: Point,
    start_m: f64,
    end_m: f64,
    thickness_m: f64,
) -> Polygon {
    let along = (b - a) / (b - a).norm();
    let across = nalgebra::Vector2::new(-along.y, along.x) * (thickness_m / 2.0);
    let start = a + along * start_m;
    let end = a + along * end_m;
    Polygon {
        vertices: vec![start - across, end - across, end + across, start + across],
    }
}

/// Every rectangle of a wall path: each stretch from half the thickness before its first
/// point to half the thickness beyond its last, minus its gaps. `gaps` are valid (within
/// their stretch, apart from each other); their order does not matter.
pub fn pieces(path: &[Point], thickness_m: f64, gaps: &[Gap]) -> Vec<Polygon> {
    let half_m = thickness_m / 2.0;
    let mut rectangles = Vec::new();
    for (segment, pair) in path.windows(2).enumerate() {
        let (a, b) = (pair[0], pair[1]);
        let mut cuts: Vec<(f64, f64)> = gaps
            .iter()
            .filter(|g| g.segment == segment)
            .map(|g| (g.start_m, g.end_m))
            .collect();
        cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut from_m = -half_m;
        for (start_m, end_m) in cuts {
            rectangles.push(stretch_rectangle(a, b, from_m, start_m, thickness_m));
            from_m = end_m;
        }
        let length_m = (b - a).norm();
        rectangles.push(stretch_rectangle(
            a,
            b,
            from_m,
            length_m + half_m,
            thickness_m,
        ));
    }
    rectangles
}

/// How many rectangles a wall of `points` points with `doors` doors becomes, at most (each
/// door splits one stretch in two), for the limits on obstacles and vertices.
pub fn piece_count(points: usize, doors: usize) -> usize {
    points.saturating_sub(1) + doors
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::signed_area;
    use crate::model::Obstacle;

    fn points(list: &[(f64, f64)]) -> Vec<Point> {
        list.iter().map(|&(x, y)| Point::new(x, y)).collect()
    }

    fn covered(rectangles: &[Polygon], p: Point) -> bool {
        rectangles
            .iter()
            .any(|r| Obstacle::Polygon(r.clone()).contains(p))
    }

    #[test]
    fn a_straight_wall_is_one_rectangle_centred_on_its_line_with_square_caps() {
        let rectangles = pieces(&points(&[(0.0, 0.0), (4.0, 0.0)]), 0.2, &[]);
        assert_eq!(rectangles.len(), 1);
        let r = &rectangles[0];
        assert!(signed_area(&r.vertices) > 0.0, "counter-clockwise");
        assert!((r.area_m2() - 4.2 * 0.2).abs() < 1e-12);
        let (min, max) = r.bounding_box();
        assert!((min - Point::new(-0.1, -0.1)).norm() < 1e-12, "{min}");
        assert!((max - Point::new(4.1, 0.1)).norm() < 1e-12, "{max}");
    }

    #[test]
    fn a_door_is_a_gap_exactly_its_width_with_the_wall_flush_on_both_sides() {
        let gap = Gap {
            segment: 0,
            start_m: 1.4,
            end_m: 2.6,
        };
        let rectangles = pieces(&points(&[(0.0, 0.0), (4.0, 0.0)]), 0.1, &[gap]);
        assert_eq!(rectangles.len(), 2);
        assert!(covered(&rectangles, Point::new(1.39, 0.0)));
        assert!(!covered(&rectangles, Point::new(1.41, 0.0)));
        assert!(!covered(&rectangles, Point::new(2.59, 0.04)));
        assert!(covered(&rectangles, Point::new(2.61, 0.0)));
    }

    #[test]
    fn corners_close_at_any_angle() {
        // A right angle and a sharp 30° turn: every point within half the thickness of a
        // corner is inside the wall.
        for turn_deg in [90.0f64, 150.0, 30.0] {
            let turn = turn_deg.to_radians();
            let corner = Point::new(3.0, 0.0);
            let end = corner + nalgebra::Vector2::new(turn.cos(), turn.sin()) * 3.0;
            let rectangles = pieces(&[Point::new(0.0, 0.0), corner, end], 0.2, &[]);
            for k in 0..72 {
                let angle = f64::from(k) * 5f64.to_radians();
                let p = corner + nalgebra::Vector2::new(angle.cos(), angle.sin()) * 0.099;
                assert!(covered(&rectangles, p), "turn {turn_deg}°: gap at {p}");
            }
        }
    }

    #[test]
    fn locate_finds_the_nearest_stretch_and_the_distance_along_and_off_it() {
        let path = points(&[(0.0, 0.0), (4.0, 0.0), (4.0, 3.0)]);
        let on = locate(&path, Point::new(4.03, 1.0));
        assert_eq!(on.segment, 1);
        assert!((on.along_m - 1.0).abs() < 1e-12);
        assert!((on.off_m - 0.03).abs() < 1e-12);
        assert_eq!(
            locate(&path, Point::new(4.0, 0.0)).segment,
            0,
            "a corner belongs to the stretch ending there"
        );
    }
}
