//! The many descriptions of one physical lattice, and moving between them.
//!
//! `T[q, θ]` equals `T[q + i·a + j·b, θ + k·60°]` for all integers i, j, k. The consensus of
//! stage 1 (rule (1)) averages q and θ over neighbours, which is only meaningful once each
//! received value is replaced by its representative nearest to one's own
//! ([`crate::angle_representative_near`], [`Grid::origin_representative_near`]). Vertex
//! names depend on the description, so this module also maps indices between equivalent
//! descriptions exactly ([`IndexMap`]) and defines a canonical description per frame.

use nalgebra::Point2;

use crate::angle::{canonical_angle, lattice_angle_difference, symmetry_steps_toward};
use crate::grid::Grid;
use crate::index::{DIRECTIONS, VertexIndex};

impl Grid {
    /// The lattice-equivalent origin `q + i·a + j·b` nearest to `reference`.
    ///
    /// Every vertex is an equally good q, so this is simply the vertex nearest to the
    /// reference; in rule (1) the reference is the receiver's own q_i.
    pub fn origin_representative_near(&self, reference: Point2<f64>) -> Point2<f64> {
        self.nearest_point(reference)
    }

    /// The same lattice with its origin moved to the vertex nearest to `reference`.
    pub fn with_origin_near(&self, reference: Point2<f64>) -> Grid {
        Grid {
            origin: self.origin_representative_near(reference),
            ..*self
        }
    }

    /// The same lattice with θ replaced by its representative θ + k·60° nearest to
    /// `reference_rad`.
    pub fn with_angle_near(&self, reference_rad: f64) -> Grid {
        Grid {
            angle_rad: crate::angle::angle_representative_near(self.angle_rad, reference_rad),
            ..*self
        }
    }

    /// The canonical description of this lattice in the current frame: θ reduced to
    /// [0°, 60°) and q the vertex nearest to the frame's origin.
    ///
    /// Two descriptions of the same lattice in the same frame have equal canonical forms up
    /// to rounding, except when the frame origin lies (almost) on a Voronoi edge or θ is
    /// (almost) a multiple of 60°, where the reduction jumps. Compare grids with
    /// [`Grid::same_lattice`] and translate names with [`Grid::index_map_to`], which have no
    /// such discontinuity. Note that "canonical" is per frame: robots with different
    /// odometry frames get different canonical forms of the same physical grid, so vertex
    /// names are made common by converting through the measured relative pose
    /// ([`crate::Frame2`], [`Grid::transformed`]) and an [`IndexMap`].
    pub fn canonical(&self) -> Grid {
        let angle_rad = canonical_angle(self.angle_rad);
        Grid {
            origin: self.origin_representative_near(Point2::origin()),
            angle_rad,
            side_m: self.side_m,
        }
    }

    /// The same lattice re-described with its origin at the vertex nearest to `origin_near`
    /// and its angle the representative nearest to `angle_near_rad`, together with the
    /// exact map from the old vertex names to the new ones.
    ///
    /// This is how a robot adopts a neighbour's naming after stage 1: convert the
    /// neighbour's grid into one's own frame ([`Grid::transformed`] with
    /// [`crate::odometry_frame_from_neighbour`]) and re-express one's own grid near its
    /// origin and angle. Because both the origin and the angle snap to one's own lattice,
    /// measurement errors below r/2 and 30° do not change the result, and the same vertex
    /// gets the same name on both robots. The neighbour should send its grid with the
    /// origin near itself ([`Grid::with_origin_near`] its own position), so that an angle
    /// error of the relative pose has a short lever arm. Apply the map to one's topological map with
    /// [`crate::TopoMap::reindexed`].
    pub fn reexpressed_near(
        &self,
        origin_near: Point2<f64>,
        angle_near_rad: f64,
    ) -> (Grid, IndexMap) {
        let new_origin = self.nearest_vertex(origin_near);
        let steps = symmetry_steps_toward(self.angle_rad, angle_near_rad);
        let grid = Grid {
            origin: self.point(new_origin),
            angle_rad: self.angle_rad + steps as f64 * crate::angle::SYMMETRY_RAD,
            side_m: self.side_m,
        };
        // The old `a` points at θ_new − steps·60°, i.e. along the new direction −steps.
        let rotation_sixths = (-steps).rem_euclid(6) as u8;
        let rotate = IndexMap {
            rotation_sixths,
            offset: VertexIndex::ORIGIN,
        };
        let map = IndexMap {
            rotation_sixths,
            offset: rotate.apply(VertexIndex::ORIGIN.minus(new_origin)),
        };
        (grid, map)
    }

    /// Whether `other` describes (within tolerance) the same vertex set as `self`: equal
    /// sides within `tol_m`, angles equal modulo 60° within `tol_rad`, and `other`'s origin
    /// within `tol_m` of a vertex of `self`.
    ///
    /// The tolerances are about the descriptions, not the far field: a small angle error
    /// displaces vertices far from the origins proportionally to their distance.
    pub fn same_lattice(&self, other: &Grid, tol_m: f64, tol_rad: f64) -> bool {
        (self.side_m - other.side_m).abs() <= tol_m
            && lattice_angle_difference(self.angle_rad, other.angle_rad) <= tol_rad
            && (self.nearest_point(other.origin) - other.origin).norm() <= tol_m
    }

    /// The exact map from this description's vertex names to `other`'s, when both describe
    /// the same lattice (see [`Grid::same_lattice`]); `None` otherwise.
    ///
    /// Unlike calling `other.nearest_vertex(self.point(idx))` per vertex, the map is integer
    /// arithmetic, so it does not drift for vertices far from the origins.
    pub fn index_map_to(&self, other: &Grid, tol_m: f64, tol_rad: f64) -> Option<IndexMap> {
        if !self.same_lattice(other, tol_m, tol_rad) {
            return None;
        }
        // self's a points along other's direction m, i.e. at θ_other + m·60°.
        let steps = symmetry_steps_toward(other.angle_rad, self.angle_rad);
        let rotation_sixths = steps.rem_euclid(6) as u8;
        Some(IndexMap {
            rotation_sixths,
            offset: other.nearest_vertex(self.origin),
        })
    }
}

/// Re-expresses vertex `idx` of description `from` as a vertex name of description `to`
/// (same physical lattice); `None` if they are not the same lattice within tolerance.
pub fn reindex(
    from: &Grid,
    to: &Grid,
    idx: VertexIndex,
    tol_m: f64,
    tol_rad: f64,
) -> Option<VertexIndex> {
    from.index_map_to(to, tol_m, tol_rad).map(|m| m.apply(idx))
}

/// An exact change of vertex names between two descriptions of one lattice: a rotation by a
/// multiple of 60° of the index plane followed by a shift.
///
/// `apply(idx) = offset + i·D[m] + j·D[m+1]` where `D` is [`DIRECTIONS`] and `m` the
/// rotation, because the source's `a` and `b` are the target's directions m and m+1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct IndexMap {
    /// m in 0..6: the source's `a` is the target's unit step at angle θ_target + m·60°.
    pub rotation_sixths: u8,
    /// The target's name for the source's origin.
    pub offset: VertexIndex,
}

impl IndexMap {
    /// The map that changes nothing.
    pub const IDENTITY: IndexMap = IndexMap {
        rotation_sixths: 0,
        offset: VertexIndex::ORIGIN,
    };

    fn rotate(rotation_sixths: u8, idx: VertexIndex) -> VertexIndex {
        let m = usize::from(rotation_sixths % 6);
        let (da, db) = (DIRECTIONS[m], DIRECTIONS[(m + 1) % 6]);
        // Direction components are in {−1, 0, 1}; saturating keeps i32::MIN from panicking.
        VertexIndex::new(
            idx.i
                .saturating_mul(da.i)
                .saturating_add(idx.j.saturating_mul(db.i)),
            idx.i
                .saturating_mul(da.j)
                .saturating_add(idx.j.saturating_mul(db.j)),
        )
    }

    /// The target name of source vertex `idx`.
    pub fn apply(&self, idx: VertexIndex) -> VertexIndex {
        Self::rotate(self.rotation_sixths, idx).offset(self.offset)
    }

    /// The map back from the target's names to the source's.
    pub fn inverse(&self) -> IndexMap {
        let back = (6 - self.rotation_sixths % 6) % 6;
        let shifted = Self::rotate(back, self.offset);
        IndexMap {
            rotation_sixths: back,
            offset: VertexIndex::ORIGIN.minus(shifted),
        }
    }

    /// `self` followed by `next`: source names of `self` to target names of `next`.
    pub fn then(&self, next: &IndexMap) -> IndexMap {
        IndexMap {
            rotation_sixths: (self.rotation_sixths % 6 + next.rotation_sixths % 6) % 6,
            offset: next.apply(self.offset),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::SYMMETRY_RAD;

    #[test]
    fn rotating_by_sixty_degrees_maps_a_to_b() {
        let g = Grid::new(Point2::new(0.2, 0.1), 0.3, 1.0);
        let rotated = Grid {
            angle_rad: g.angle_rad + SYMMETRY_RAD,
            ..g
        };
        let m = g.index_map_to(&rotated, 1e-9, 1e-9);
        assert_eq!(
            m,
            Some(IndexMap {
                rotation_sixths: 5,
                offset: VertexIndex::ORIGIN
            })
        );
        let m = m.unwrap_or(IndexMap::IDENTITY);
        // g's b is the rotated grid's a: index (0, 1) of g is (1, 0) of `rotated`.
        assert_eq!(m.apply(VertexIndex::new(0, 1)), VertexIndex::new(1, 0));
    }

    #[test]
    fn reexpressing_renames_exactly() {
        let g = Grid::new(Point2::new(0.2, 0.1), 0.3, 1.0);
        let (h, m) = g.reexpressed_near(Point2::new(5.0, -3.0), 0.3 + 2.0 * SYMMETRY_RAD + 0.1);
        assert!((h.angle_rad - (0.3 + 2.0 * SYMMETRY_RAD)).abs() < 1e-12);
        assert!(h.same_lattice(&g, 1e-9, 1e-9));
        for idx in [
            VertexIndex::new(0, 0),
            VertexIndex::new(3, -2),
            VertexIndex::new(-7, 11),
        ] {
            assert!((h.point(m.apply(idx)) - g.point(idx)).norm() < 1e-9);
        }
        assert_eq!(
            m.apply(g.nearest_vertex(Point2::new(5.0, -3.0))),
            VertexIndex::ORIGIN
        );
    }

    #[test]
    fn different_lattices_have_no_index_map() {
        let g = Grid::new(Point2::origin(), 0.0, 1.0);
        let shifted = Grid::new(Point2::new(0.5, 0.0), 0.0, 1.0);
        let turned = Grid::new(Point2::origin(), 0.2, 1.0);
        let larger = Grid::new(Point2::origin(), 0.0, 1.2);
        for other in [shifted, turned, larger] {
            assert!(!g.same_lattice(&other, 1e-3, 1e-3));
            assert!(g.index_map_to(&other, 1e-3, 1e-3).is_none());
        }
    }

    #[test]
    fn inverse_and_then_are_consistent() {
        let m = IndexMap {
            rotation_sixths: 2,
            offset: VertexIndex::new(3, -7),
        };
        let v = VertexIndex::new(-4, 9);
        assert_eq!(m.inverse().apply(m.apply(v)), v);
        assert_eq!(m.then(&m.inverse()), IndexMap::IDENTITY);
    }
}
