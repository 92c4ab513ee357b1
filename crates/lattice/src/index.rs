//! Integer vertex names of a triangular lattice and its combinatorics (neighbours, steps),
//! independent of any metric placement: `VertexIndex { i, j }` names `q + i·a + j·b`.

/// The integer name of a lattice vertex: the vertex `q + i·a + j·b` of a [`crate::Grid`].
///
/// After stage 1 every robot holds the same physical grid, so a vertex is named by this
/// pair in map packets (see [`crate::codec`]). The derived order (by `i`, then `j`) is the
/// deterministic order of every map iteration and tie-break in this crate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct VertexIndex {
    pub i: i32,
    pub j: i32,
}

/// The six unit steps of the lattice in counter-clockwise order, starting along `a`:
/// `a`, `b`, `b − a`, `−a`, `−b`, `a − b`, i.e. at θ, θ+60°, …, θ+300°.
///
/// Entry `m` is the direction at angle θ + m·60°; [`crate::IndexMap`] relies on this.
pub const DIRECTIONS: [VertexIndex; 6] = [
    VertexIndex::new(1, 0),
    VertexIndex::new(0, 1),
    VertexIndex::new(-1, 1),
    VertexIndex::new(-1, 0),
    VertexIndex::new(0, -1),
    VertexIndex::new(1, -1),
];

impl VertexIndex {
    /// The vertex `q + i·a + j·b`.
    pub const fn new(i: i32, j: i32) -> Self {
        Self { i, j }
    }

    /// The origin vertex `q` itself.
    pub const ORIGIN: VertexIndex = VertexIndex::new(0, 0);

    /// Component-wise sum. Saturates at the `i32` range so that no input can make it panic;
    /// indices that large are far outside any map a robot can hold.
    pub fn offset(self, step: VertexIndex) -> VertexIndex {
        VertexIndex::new(self.i.saturating_add(step.i), self.j.saturating_add(step.j))
    }

    /// Component-wise difference `self − other`, saturating like [`VertexIndex::offset`].
    pub fn minus(self, other: VertexIndex) -> VertexIndex {
        VertexIndex::new(
            self.i.saturating_sub(other.i),
            self.j.saturating_sub(other.j),
        )
    }

    /// The six neighbours at distance r, in the fixed order of [`DIRECTIONS`].
    pub fn neighbours(self) -> [VertexIndex; 6] {
        DIRECTIONS.map(|d| self.offset(d))
    }

    /// Whether `other` is one of the six neighbours of `self`.
    pub fn is_neighbour(self, other: VertexIndex) -> bool {
        self.steps_to(other) == 1
    }

    /// Number of lattice edges on a shortest path between the two vertices on the full
    /// (obstacle-free) lattice: the hexagonal distance `(|di| + |dj| + |di + dj|) / 2`.
    pub fn steps_to(self, other: VertexIndex) -> u64 {
        let di = i64::from(other.i) - i64::from(self.i);
        let dj = i64::from(other.j) - i64::from(self.j);
        (di.unsigned_abs() + dj.unsigned_abs() + (di + dj).unsigned_abs()) / 2
    }

    /// Squared Euclidean distance in units of r²: `di² + di·dj + dj²` (since a·b = r²/2).
    ///
    /// Exact in integers, which makes it a good tie-break key.
    pub fn norm2_to(self, other: VertexIndex) -> i128 {
        let di = i128::from(other.i) - i128::from(self.i);
        let dj = i128::from(other.j) - i128::from(self.j);
        di * di + di * dj + dj * dj
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbours_are_one_step_and_distinct() {
        let c = VertexIndex::new(3, -2);
        let n = c.neighbours();
        for (k, v) in n.iter().enumerate() {
            assert_eq!(c.steps_to(*v), 1);
            assert_eq!(c.norm2_to(*v), 1);
            for w in &n[k + 1..] {
                assert_ne!(v, w);
            }
        }
    }

    #[test]
    fn steps_match_known_values() {
        let o = VertexIndex::ORIGIN;
        assert_eq!(o.steps_to(VertexIndex::new(1, 1)), 2);
        assert_eq!(o.steps_to(VertexIndex::new(-1, 1)), 1);
        assert_eq!(o.steps_to(VertexIndex::new(3, -1)), 3);
        assert_eq!(o.steps_to(VertexIndex::new(2, -5)), 5);
    }

    #[test]
    fn offset_saturates_instead_of_overflowing() {
        let v = VertexIndex::new(i32::MAX, i32::MIN);
        assert_eq!(v.offset(VertexIndex::new(1, -1)), v);
    }
}
