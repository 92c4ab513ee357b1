//! Simplification that keeps the traced guarantees: every ring is simplified to the
//! tolerance, and the rings that then break simplicity or placement (`crossings`) are
//! simplified again with half the tolerance, down to the traced ring itself, which never
//! breaks them.

use trisearch_world::Point;

use crate::crossings::troubled;
use crate::error::ImportError;
use crate::simplify::simplify_ring;

/// Halvings of the tolerance before a ring in trouble falls back to its traced corners.
const MAX_HALVINGS: usize = 8;

/// The rings simplified, and how many of them needed a smaller tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct Simplified {
    pub rings: Vec<Vec<Point>>,
    pub tightened: usize,
}

/// Simplifies `traced` (ring 0 the region, the others islands in it) to `tolerance_m`,
/// less where needed.
pub fn simplify_keeping_topology(
    traced: &[Vec<Point>],
    tolerance_m: f64,
) -> Result<Simplified, ImportError> {
    let mut tolerances = vec![tolerance_m; traced.len()];
    let mut rings: Vec<Vec<Point>> = traced
        .iter()
        .map(|ring| simplify_ring(ring, tolerance_m))
        .collect();
    let mut tightened = vec![false; traced.len()];
    for round in 0..=MAX_HALVINGS + 1 {
        let flags = troubled(&rings);
        if !flags.contains(&true) {
            return Ok(Simplified {
                rings,
                tightened: tightened.iter().filter(|&&t| t).count(),
            });
        }
        for (k, _) in flags.iter().enumerate().filter(|(_, flag)| **flag) {
            tolerances[k] = if round < MAX_HALVINGS {
                tolerances[k] / 2.0
            } else {
                0.0
            };
            rings[k] = simplify_ring(&traced[k], tolerances[k]);
            tightened[k] = true;
        }
    }
    Err(ImportError::Internal(
        "the traced contours are not simple polygons apart from each other".into(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    /// A 4 m square region whose top edge peaks 7 cm up at x = 2 over an island that
    /// reaches 3 cm above y = 4: simplified at 10 cm, the peak goes and the top edge cuts
    /// the island; at 5 cm it stays.
    #[test]
    fn a_ring_that_would_cut_an_island_is_simplified_less() {
        let region = vec![
            p(0.0, 0.0),
            p(4.0, 0.0),
            p(4.0, 4.0),
            p(2.0, 4.07),
            p(0.0, 4.0),
        ];
        let island = vec![p(1.9, 3.5), p(2.1, 3.5), p(2.1, 4.03), p(1.9, 4.03)];
        let traced = vec![region, island];
        assert!(
            troubled(&traced).iter().all(|t| !t),
            "the traced rings are fine"
        );
        let plain: Vec<Vec<Point>> = traced.iter().map(|r| simplify_ring(r, 0.1)).collect();
        assert!(troubled(&plain)[0], "plain simplification cuts the island");
        let simplified = simplify_keeping_topology(&traced, 0.1).expect("repaired");
        assert!(troubled(&simplified.rings).iter().all(|t| !t));
        assert_eq!(simplified.tightened, 2);
        assert_eq!(simplified.rings[0].len(), 5, "the peak is kept");
    }
}
