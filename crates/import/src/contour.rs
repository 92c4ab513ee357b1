//! Boundary tracing along pixel edges ("crack following"): every edge between a kept pixel
//! and one that is not (or the outside of the map) is directed with the kept pixel on its
//! left, and the edges are chained corner to corner into closed rings. The rings enclose
//! exactly the kept pixels (their area is the pixel count times the pixel area); only
//! the corners where the boundary turns are kept. With no saddle in the kept pixels
//! (`components::remove_saddles`) every corner is passed at most once, so each ring is
//! simple and no two rings share a point.

use crate::error::ImportError;
use crate::raster::Raster;

/// A ring of pixel corners (i, j), corner (0, 0) at the lower-left of the map; the
/// kept pixels on its left, so the outer ring runs counter-clockwise and a hole clockwise.
pub type Ring = Vec<(u32, u32)>;

/// The outer boundary and the holes of one 4-connected set of pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Contours {
    pub outer: Ring,
    pub holes: Vec<Ring>,
}

/// Unit steps by direction: east, north, west, south.
const STEPS: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];
const NONE: u8 = u8::MAX;

/// Traces the boundary of `kept`, a 4-connected set of pixels with no saddle.
pub fn trace(kept: &Raster) -> Result<Contours, ImportError> {
    let corners_wide = kept.width() + 1;
    let mut out_step = boundary_steps(kept)?;
    let mut outer = None;
    let mut holes = Vec::new();
    for start in 0..out_step.len() {
        if out_step[start] == NONE {
            continue;
        }
        let ring = follow(&mut out_step, start, corners_wide)?;
        if twice_signed_area(&ring) > 0 {
            if outer.replace(ring).is_some() {
                return Err(ImportError::Internal(
                    "the kept free space has two outer boundaries".into(),
                ));
            }
        } else {
            holes.push(ring);
        }
    }
    let outer =
        outer.ok_or_else(|| ImportError::Internal("the kept free space has no boundary".into()))?;
    Ok(Contours { outer, holes })
}

/// For every pixel corner, the direction of the boundary edge leaving it (or NONE).
fn boundary_steps(kept: &Raster) -> Result<Vec<u8>, ImportError> {
    let corners_wide = kept.width() + 1;
    let mut out_step = vec![NONE; corners_wide * (kept.height() + 1)];
    let corner = |i: usize, j: usize| j * corners_wide + i;
    for j in 0..kept.height() {
        for i in 0..kept.width() {
            let (a, b) = (i as isize, j as isize);
            if !kept.get(a, b) {
                continue;
            }
            // Each side with no kept neighbour, as (start corner, direction).
            let sides = [
                (!kept.get(a, b - 1), corner(i, j), 0u8),
                (!kept.get(a + 1, b), corner(i + 1, j), 1),
                (!kept.get(a, b + 1), corner(i + 1, j + 1), 2),
                (!kept.get(a - 1, b), corner(i, j + 1), 3),
            ];
            for (open, start, direction) in sides {
                if !open {
                    continue;
                }
                if out_step[start] != NONE {
                    return Err(ImportError::Internal(
                        "a saddle was left in the kept free space".into(),
                    ));
                }
                out_step[start] = direction;
            }
        }
    }
    Ok(out_step)
}

/// Follows the boundary from corner `start` back to it, consuming its edges, and returns
/// the corners where it turns.
fn follow(out_step: &mut [u8], start: usize, corners_wide: usize) -> Result<Ring, ImportError> {
    let first = out_step[start];
    let mut ring = Vec::new();
    let mut corner = start;
    let mut previous = NONE;
    loop {
        let direction = out_step[corner];
        if direction == NONE {
            return Err(ImportError::Internal("a boundary does not close".into()));
        }
        out_step[corner] = NONE;
        let (i, j) = (
            (corner % corners_wide) as i64,
            (corner / corners_wide) as i64,
        );
        if direction != previous {
            ring.push((i as u32, j as u32));
        }
        previous = direction;
        let (di, dj) = STEPS[usize::from(direction)];
        corner = ((j + dj) as usize) * corners_wide + (i + di) as usize;
        if corner == start {
            break;
        }
    }
    // The start is no turn when the last edge runs on the way the first one leaves.
    if previous == first {
        ring.remove(0);
    }
    Ok(ring)
}

/// Twice the signed area of a ring of corners, in pixel units.
pub fn twice_signed_area(ring: &Ring) -> i64 {
    let n = ring.len();
    (0..n)
        .map(|k| {
            let (a, b) = (ring[k], ring[(k + 1) % n]);
            i64::from(a.0) * i64::from(b.1) - i64::from(b.0) * i64::from(a.1)
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_traces_to_its_four_corners_counter_clockwise() {
        let kept = Raster::from_rows(&["...", ".#.", "..."]);
        let contours = trace(&kept).expect("traced");
        assert_eq!(contours.outer, vec![(1, 1), (2, 1), (2, 2), (1, 2)]);
        assert!(contours.holes.is_empty());
    }

    #[test]
    fn a_ring_of_pixels_has_one_hole_and_areas_count_pixels() {
        let kept = Raster::from_rows(&["####", "#..#", "#..#", "####"]);
        let contours = trace(&kept).expect("traced");
        assert_eq!(twice_signed_area(&contours.outer), 2 * 16);
        assert_eq!(contours.holes.len(), 1);
        assert_eq!(twice_signed_area(&contours.holes[0]), -2 * 4);
    }

    #[test]
    fn an_l_shape_keeps_only_its_six_turns() {
        let kept = Raster::from_rows(&["#..", "#..", "###"]);
        let contours = trace(&kept).expect("traced");
        assert_eq!(contours.outer.len(), 6);
        assert_eq!(twice_signed_area(&contours.outer), 2 * 5);
    }

    #[test]
    fn a_saddle_is_refused_not_traced_wrong() {
        let kept = Raster::from_rows(&["#.", ".#"]);
        assert!(matches!(trace(&kept), Err(ImportError::Internal(_))));
    }
}
