//! Canonical vertex names across the team: the lowest robot id's naming spreads by gossip.
//!
//! Each robot's naming has an anchor (the id it came from). A robot that hears a settled
//! neighbour with a lower anchor re-expresses its own grid so that the vertex the
//! neighbour calls `origin_name` gets that name ([`Grid::reexpressed_near`]: the origin and
//! angle snap to the own lattice, so measurement errors below r/2 and 30° do not change
//! names) and renames its map ([`TopoMap::reindexed`]). If the neighbour's lattice is a
//! different one (a robot that finished stage 1 alone), the robot adopts that lattice and
//! starts its map afresh: its old vertex names mean nothing on the new lattice. trisearch
//! also takes the neighbour's lattice as a new one when it matches at the neighbour but is
//! off where the robot is by more than stage-2 alignment closes (`Search::maybe_adopt`).

use trisearch_lattice::{Grid, IndexMap, TopoMap, VertexIndex, normalize_angle};

use crate::search::consensus::{Neighbour, grid_from_named_origin};

/// What adopting a neighbour's naming did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Adoption {
    /// Same lattice: names changed by this exact map; the map was renamed.
    Renamed(IndexMap),
    /// Another lattice: the grid changed and the map was cleared.
    NewLattice,
}

/// Adopts `neighbour`'s naming into `grid` and `map`. `keep_own` says whether the own
/// lattice may be kept when it is the neighbour's within the tolerances at the neighbour's
/// origin; when false the neighbour's lattice is taken as a new one.
pub fn adopt(
    grid: &mut Grid,
    map: &mut TopoMap,
    neighbour: &Neighbour,
    tol_m: f64,
    tol_rad: f64,
    keep_own: bool,
) -> Adoption {
    let theirs = neighbour.grid_in_my_frame();
    if keep_own && grid.same_lattice(&theirs, tol_m, tol_rad) {
        let (snapped, rename) = grid.reexpressed_near(theirs.origin, theirs.angle_rad);
        // `snapped` names the neighbour's origin vertex (0, 0); it should be `origin_name`.
        let name = neighbour.origin_name;
        let rename = IndexMap {
            rotation_sixths: rename.rotation_sixths,
            offset: rename.offset.offset(name),
        };
        *grid = grid_from_named_origin(&snapped, name);
        *map = map.reindexed(&rename);
        Adoption::Renamed(rename)
    } else {
        *grid = grid_from_named_origin(&theirs, neighbour.origin_name);
        *map = TopoMap::new();
        Adoption::NewLattice
    }
}

/// `mine` moved a fraction `weight` of the way towards `theirs`, a grid with the same names:
/// the angle by that fraction of the angle gap, and vertex `near` (the one by the robot)
/// by that fraction of the gap between the two grids' positions of it. None when the grids
/// are farther apart than `tol_m` at `near` or `tol_rad` in angle (not the same naming).
pub fn aligned_towards(
    mine: &Grid,
    theirs: &Grid,
    near: VertexIndex,
    weight: f64,
    tol_m: f64,
    tol_rad: f64,
) -> Option<Grid> {
    let gap = theirs.point(near) - mine.point(near);
    let turn_rad = normalize_angle(theirs.angle_rad - mine.angle_rad);
    if gap.norm() > tol_m || turn_rad.abs() > tol_rad {
        return None;
    }
    let goal = mine.point(near) + gap * weight;
    let rotated = Grid::new(mine.origin, mine.angle_rad + turn_rad * weight, mine.side_m);
    let shift = goal - rotated.point(near);
    Some(Grid::new(
        rotated.origin + shift,
        rotated.angle_rad,
        mine.side_m,
    ))
}

/// A vertex name under the renaming (for the current target and path).
pub fn rename(adoption: &Adoption, idx: VertexIndex) -> Option<VertexIndex> {
    match adoption {
        Adoption::Renamed(map) => Some(map.apply(idx)),
        Adoption::NewLattice => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    #[test]
    fn alignment_closes_a_fraction_of_the_gap_and_keeps_the_names() {
        let theirs = Grid::new(Point2::new(0.0, 0.0), 0.2, 2.0);
        let mine = Grid::new(Point2::new(0.3, -0.1), 0.2 + 1.5f64.to_radians(), 2.0);
        let near = VertexIndex::new(6, 3);
        let mut grid = mine;
        let mut gaps = Vec::new();
        for _ in 0..40 {
            grid = aligned_towards(&grid, &theirs, near, 0.1, 0.4, 6f64.to_radians())
                .expect("same naming");
            gaps.push((theirs.point(near) - grid.point(near)).norm());
        }
        // 0.9^40 ≈ 1.5 % of the gap is left, at the vertex and in angle, and the gap
        // shrinks every step.
        assert!(gaps.windows(2).all(|w| w[1] < w[0]), "{gaps:?}");
        let start_gap = (theirs.point(near) - mine.point(near)).norm();
        assert!(gaps[39] < 0.02 * start_gap, "{gaps:?}");
        assert!((grid.angle_rad - theirs.angle_rad).abs() < 0.02 * 1.5f64.to_radians());
        // A point near `near` still names the same vertex in both grids.
        assert_eq!(grid.nearest_vertex(theirs.point(near)), near);
    }

    #[test]
    fn grids_too_far_apart_are_not_aligned() {
        let theirs = Grid::new(Point2::new(0.0, 0.0), 0.0, 2.0);
        let near = VertexIndex::new(1, 1);
        let shifted = Grid::new(Point2::new(0.5, 0.0), 0.0, 2.0);
        assert_eq!(
            aligned_towards(&shifted, &theirs, near, 0.1, 0.4, 0.1),
            None
        );
        let turned = Grid::new(Point2::new(0.0, 0.0), 0.2, 2.0);
        assert_eq!(aligned_towards(&turned, &theirs, near, 0.1, 0.4, 0.1), None);
    }
}
