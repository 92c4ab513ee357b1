//! Douglas–Peucker simplification of closed rings (Douglas and Peucker, 1973): a run of
//! vertices is replaced by the segment between its ends when every vertex of the run lies
//! within the tolerance of that segment; otherwise the run is split at its farthest vertex.
//! Every vertex of the result is a vertex of the input, and every input vertex lies within
//! the tolerance of the result. Simplicity is not preserved by the method itself: the
//! importer checks it afterwards (`crossings`) and simplifies less where it broke.

use trisearch_world::Point;
use trisearch_world::geometry::point_segment_distance;

/// `ring` (implicitly closed, no repeated vertex) simplified to `tolerance_m`. The ring is
/// split at its first vertex and at the vertex farthest from it, which are both kept.
/// Tolerance 0 keeps every vertex that is not on a straight line with its neighbours.
pub fn simplify_ring(ring: &[Point], tolerance_m: f64) -> Vec<Point> {
    let n = ring.len();
    if n <= 3 {
        return ring.to_vec();
    }
    let far = (1..n)
        .max_by(|&a, &b| {
            let (da, db) = ((ring[a] - ring[0]).norm(), (ring[b] - ring[0]).norm());
            da.total_cmp(&db)
        })
        .unwrap_or(n / 2);
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[far] = true;
    // Index n stands for vertex 0 again, closing the second half.
    let at = |k: usize| ring[k % n];
    let mut runs = vec![(0, far), (far, n)];
    while let Some((first, last)) = runs.pop() {
        let farthest = (first + 1..last)
            .map(|k| (k, point_segment_distance(at(k), at(first), at(last))))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((k, distance_m)) = farthest
            && distance_m > tolerance_m
        {
            keep[k] = true;
            runs.push((first, k));
            runs.push((k, last));
        }
    }
    ring.iter()
        .zip(keep)
        .filter_map(|(&p, kept)| kept.then_some(p))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    /// The triangle (0, 0), (1, 0), (1, 1) with its diagonal drawn as a staircase of
    /// 5 cm steps.
    fn staircase() -> Vec<Point> {
        let mut ring = vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0)];
        for k in (0..20).rev() {
            let x = f64::from(k) * 0.05;
            ring.push(p(x, x + 0.05));
            ring.push(p(x, x));
        }
        ring.pop();
        ring
    }

    #[test]
    fn a_staircase_becomes_its_diagonal_within_the_tolerance() {
        let ring = staircase();
        let simple = simplify_ring(&ring, 0.05);
        assert_eq!(simple.len(), 3, "{simple:?}");
        for &v in &ring {
            let near = (0..simple.len()).any(|k| {
                point_segment_distance(v, simple[k], simple[(k + 1) % simple.len()]) <= 0.05
            });
            assert!(near, "{v:?} is farther than the tolerance from the result");
        }
    }

    #[test]
    fn tolerance_zero_only_drops_vertices_on_straight_lines() {
        let ring = vec![
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(2.0, 0.0),
            p(2.0, 1.0),
            p(0.0, 1.0),
        ];
        let simple = simplify_ring(&ring, 0.0);
        assert_eq!(
            simple,
            vec![p(0.0, 0.0), p(2.0, 0.0), p(2.0, 1.0), p(0.0, 1.0)]
        );
        let stairs = staircase();
        assert_eq!(simplify_ring(&stairs, 0.0).len(), stairs.len());
    }
}
