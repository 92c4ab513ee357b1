//! Areas of the free space by scan-line integration: along each horizontal line the region,
//! the obstacles and their overlaps are unions of intervals, so the free length is exact
//! and obstacles may cross the boundary or overlap each other without special cases.
//! Between consecutive vertex heights the free length is piecewise linear, so midpoint
//! sums on a fine subdivision are accurate to far better than 0.1 %.

use crate::model::{Obstacle, Point};

/// Sub-intervals per region height; the cost is this times the number of edges.
const SLICES: usize = 4000;

/// An interval [start, end] of x.
type Interval = (f64, f64);

/// Where a horizontal line at `y` is inside a polygon (even-odd), sorted and disjoint.
fn polygon_intervals(vertices: &[Point], y: f64, out: &mut Vec<Interval>) {
    let mut crossings: Vec<f64> = Vec::new();
    let n = vertices.len();
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        if (a.y > y) != (b.y > y) {
            crossings.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
        }
    }
    crossings.sort_by(f64::total_cmp);
    out.extend(crossings.chunks_exact(2).map(|pair| (pair[0], pair[1])));
}

fn obstacle_intervals(obstacle: &Obstacle, y: f64, out: &mut Vec<Interval>) {
    match obstacle {
        Obstacle::Polygon(polygon) => polygon_intervals(&polygon.vertices, y, out),
        Obstacle::Circle { center, radius_m } => {
            let dy = y - center.y;
            let half2 = radius_m * radius_m - dy * dy;
            if half2 > 0.0 {
                let half = half2.sqrt();
                out.push((center.x - half, center.x + half));
            }
        }
    }
}

/// Sorts and merges overlapping intervals.
fn union(mut intervals: Vec<Interval>) -> Vec<Interval> {
    intervals.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut merged: Vec<Interval> = Vec::with_capacity(intervals.len());
    for (start, end) in intervals {
        match merged.last_mut() {
            Some(last) if start <= last.1 => last.1 = last.1.max(end),
            _ => merged.push((start, end)),
        }
    }
    merged
}

/// Total length of the intersection of two sorted, disjoint interval lists.
fn intersection_length(a: &[Interval], b: &[Interval]) -> f64 {
    let (mut i, mut j, mut total) = (0, 0, 0.0);
    while i < a.len() && j < b.len() {
        let start = a[i].0.max(b[j].0);
        let end = a[i].1.min(b[j].1);
        if end > start {
            total += end - start;
        }
        if a[i].1 < b[j].1 {
            i += 1;
        } else {
            j += 1;
        }
    }
    total
}

fn length(intervals: &[Interval]) -> f64 {
    intervals.iter().map(|(s, e)| e - s).sum()
}

/// ∫ f(y) dy over [y_min, y_max], with the heights where f has kinks as `critical`.
fn integrate(y_min: f64, y_max: f64, mut critical: Vec<f64>, mut f: impl FnMut(f64) -> f64) -> f64 {
    let height = y_max - y_min;
    if height.is_nan() || height <= 0.0 {
        return 0.0;
    }
    critical.retain(|y| *y > y_min && *y < y_max);
    critical.push(y_min);
    critical.push(y_max);
    critical.sort_by(f64::total_cmp);
    critical.dedup();
    let step = height / SLICES as f64;
    let mut total = 0.0;
    for pair in critical.windows(2) {
        let (y0, y1) = (pair[0], pair[1]);
        let pieces = ((y1 - y0) / step).ceil().max(1.0) as usize;
        let h = (y1 - y0) / pieces as f64;
        for k in 0..pieces {
            total += f(y0 + (k as f64 + 0.5) * h) * h;
        }
    }
    total
}

fn critical_heights(obstacle: &Obstacle, out: &mut Vec<f64>) {
    match obstacle {
        Obstacle::Polygon(polygon) => out.extend(polygon.vertices.iter().map(|p| p.y)),
        Obstacle::Circle { center, radius_m } => {
            out.push(center.y - radius_m);
            out.push(center.y + radius_m);
        }
    }
}

fn y_range(vertices: &[Point]) -> (f64, f64) {
    vertices
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.y), hi.max(p.y))
        })
}

/// ∫ measure(region ∩ line, ∪ obstacles ∩ line) dy over the region's height.
fn scan(
    region: &[Point],
    obstacles: &[Obstacle],
    measure: impl Fn(&[Interval], &[Interval]) -> f64,
) -> f64 {
    let (y_min, y_max) = y_range(region);
    let mut critical: Vec<f64> = region.iter().map(|p| p.y).collect();
    for obstacle in obstacles {
        critical_heights(obstacle, &mut critical);
    }
    let mut inside = Vec::new();
    integrate(y_min, y_max, critical, |y| {
        inside.clear();
        polygon_intervals(region, y, &mut inside);
        let mut blocked = Vec::new();
        for obstacle in obstacles {
            obstacle_intervals(obstacle, y, &mut blocked);
        }
        measure(&inside, &union(blocked))
    })
}

/// Area of the region minus the union of the obstacles, m².
pub fn free_area_m2(region: &[Point], obstacles: &[Obstacle]) -> f64 {
    scan(region, obstacles, |inside, blocked| {
        length(inside) - intersection_length(inside, blocked)
    })
}

/// Area of the part of one obstacle that lies inside the region, m².
pub fn area_inside_m2(region: &[Point], obstacle: &Obstacle) -> f64 {
    scan(region, std::slice::from_ref(obstacle), intersection_length)
}

/// The intersection of two sorted, disjoint interval lists.
fn intersection(a: &[Interval], b: &[Interval]) -> Vec<Interval> {
    let (mut i, mut j, mut out) = (0, 0, Vec::new());
    while i < a.len() && j < b.len() {
        let start = a[i].0.max(b[j].0);
        let end = a[i].1.min(b[j].1);
        if end > start {
            out.push((start, end));
        }
        if a[i].1 < b[j].1 {
            i += 1;
        } else {
            j += 1;
        }
    }
    out
}

/// Free area (region minus the obstacles) inside `within` (a start area), m². Integrated
/// over `within`'s height, so a small area in a large region is measured as finely as the
/// region itself would be.
pub fn free_area_within_m2(region: &[Point], obstacles: &[Obstacle], within: &Obstacle) -> f64 {
    let mut heights = Vec::new();
    critical_heights(within, &mut heights);
    let (region_min, region_max) = y_range(region);
    let within_min = heights.iter().copied().fold(f64::INFINITY, f64::min);
    let within_max = heights.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut critical: Vec<f64> = region.iter().map(|p| p.y).collect();
    critical.extend(heights);
    for obstacle in obstacles {
        critical_heights(obstacle, &mut critical);
    }
    let (mut inside, mut area_part, mut blocked) = (Vec::new(), Vec::new(), Vec::new());
    integrate(
        region_min.max(within_min),
        region_max.min(within_max),
        critical,
        |y| {
            inside.clear();
            polygon_intervals(region, y, &mut inside);
            area_part.clear();
            obstacle_intervals(within, y, &mut area_part);
            let both = intersection(&inside, &union(area_part.clone()));
            blocked.clear();
            for obstacle in obstacles {
                obstacle_intervals(obstacle, y, &mut blocked);
            }
            length(&both) - intersection_length(&both, &union(blocked.clone()))
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Polygon;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point> {
        vec![p(x0, y0), p(x1, y0), p(x1, y1), p(x0, y1)]
    }

    #[test]
    fn square_without_obstacles_is_exact() {
        let area = free_area_m2(&rect(0.0, 0.0, 20.0, 20.0), &[]);
        assert!((area - 400.0).abs() < 1e-9, "{area}");
    }

    #[test]
    fn overlapping_and_crossing_obstacles_are_counted_once() {
        let region = rect(0.0, 0.0, 10.0, 10.0);
        let obstacles = vec![
            // 2 × 2 m, half outside the region: 2 m² inside.
            Obstacle::Polygon(Polygon {
                vertices: rect(-1.0, 4.0, 1.0, 6.0),
            }),
            // Two 2 × 2 m squares overlapping by 1 m²: 7 m².
            Obstacle::Polygon(Polygon {
                vertices: rect(4.0, 4.0, 6.0, 6.0),
            }),
            Obstacle::Polygon(Polygon {
                vertices: rect(5.0, 5.0, 7.0, 7.0),
            }),
            // A disc of radius 1 wholly inside: π m².
            Obstacle::Circle {
                center: p(8.0, 2.0),
                radius_m: 1.0,
            },
        ];
        let expected = 100.0 - 2.0 - 7.0 - std::f64::consts::PI;
        let area = free_area_m2(&region, &obstacles);
        assert!(
            (area - expected).abs() < 1e-3 * expected,
            "{area} vs {expected}"
        );
        let inside = area_inside_m2(&region, &obstacles[0]);
        assert!((inside - 2.0).abs() < 1e-9, "{inside}");
    }

    #[test]
    fn free_area_within_a_start_area_leaves_out_the_region_outside_and_the_obstacles() {
        let region = rect(0.0, 0.0, 10.0, 10.0);
        let obstacles = vec![Obstacle::Polygon(Polygon {
            vertices: rect(1.0, 1.0, 2.0, 2.0),
        })];
        // A 4 × 4 square half outside the region, holding the 1 m² obstacle: 8 − 1 m².
        let square = Obstacle::Polygon(Polygon {
            vertices: rect(-2.0, 0.0, 2.0, 4.0),
        });
        let area = free_area_within_m2(&region, &obstacles, &square);
        assert!((area - 7.0).abs() < 1e-9, "{area}");
        // A small disc far from everything: its own area, finely integrated.
        let disc = Obstacle::Circle {
            center: p(7.0, 7.0),
            radius_m: 0.5,
        };
        let area = free_area_within_m2(&region, &obstacles, &disc);
        let expected = std::f64::consts::PI * 0.25;
        assert!((area - expected).abs() < 1e-4, "{area} vs {expected}");
    }

    #[test]
    fn non_convex_region() {
        // An L: 4 × 4 minus the 2 × 2 upper-right quarter.
        let region = vec![
            p(0.0, 0.0),
            p(4.0, 0.0),
            p(4.0, 2.0),
            p(2.0, 2.0),
            p(2.0, 4.0),
            p(0.0, 4.0),
        ];
        let area = free_area_m2(&region, &[]);
        assert!((area - 12.0).abs() < 1e-9, "{area}");
    }
}
