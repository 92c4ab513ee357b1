//! Canonical vertex names across the team: the lowest robot id's naming spreads by gossip.
//!
//! Each robot's naming has an anchor (the id it came from). A robot that hears a settled
//! neighbour with a lower anchor re-expresses its own grid so that the vertex the
//! neighbour calls `origin_name` gets that name ([`Grid::reexpressed_near`]: the origin and
//! angle snap to the own lattice, so measurement errors below r/2 and 30° do not change
//! names) and renames its map ([`TopoMap::reindexed`]). If the neighbour's lattice is a
//! different one (a robot that finished stage 1 alone), the robot adopts that lattice and
//! starts its map afresh: its old vertex names mean nothing on the new lattice.

use trisearch_lattice::{Grid, IndexMap, TopoMap, VertexIndex};

use crate::search::consensus::{Neighbour, grid_from_named_origin};

/// What adopting a neighbour's naming did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Adoption {
    /// Same lattice: names changed by this exact map; the map was renamed.
    Renamed(IndexMap),
    /// Another lattice: the grid changed and the map was cleared.
    NewLattice,
}

/// Adopts `neighbour`'s naming into `grid` and `map`.
pub fn adopt(
    grid: &mut Grid,
    map: &mut TopoMap,
    neighbour: &Neighbour,
    tol_m: f64,
    tol_rad: f64,
) -> Adoption {
    let theirs = neighbour.grid_in_my_frame();
    if grid.same_lattice(&theirs, tol_m, tol_rad) {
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

/// A vertex name under the renaming (for the current target and path).
pub fn rename(adoption: &Adoption, idx: VertexIndex) -> Option<VertexIndex> {
    match adoption {
        Adoption::Renamed(map) => Some(map.apply(idx)),
        Adoption::NewLattice => None,
    }
}
