//! Graph queries over the topological map for choosing and reaching targets: rule (4)'s
//! "nearest unvisited vertex" by straight-line distance (the paper) or by path length over
//! the known map (trisearch), and shortest routes along lattice edges.
//!
//! The graph: the map's vertices that pass the caller's `passable` filter, joined to their
//! six lattice neighbours (edge length r). All edges being equally long, breadth-first
//! search is optimal and needs no priority queue; each query is O(map size).

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use nalgebra::Point2;

use crate::grid::Grid;
use crate::index::VertexIndex;
use crate::map::{TopoMap, VertexRecord};

/// A route found by [`nearest_by_path`]: the chosen vertex and the way there.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    /// The vertex reached.
    pub target: VertexIndex,
    /// The vertices from the start to `target`, both included.
    pub path: Vec<VertexIndex>,
    /// Length of `path` along lattice edges, `(path.len() − 1)·r`.
    pub length_m: f64,
}

/// A fixed (not per-process random) hasher for the sparse search table: its order is never
/// observed, and a fixed function keeps the cost the same on every run.
#[derive(Default)]
struct IndexHasher(u64);

impl Hasher for IndexHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u64(u64::from(*b));
        }
    }
    fn write_i32(&mut self, v: i32) {
        self.write_u64(u64::from(v as u32));
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(29) ^ v).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}

/// The search's view of the graph: the map's records and the BFS tree.
trait SearchTable<'m> {
    /// The record of `v`, `None` for a vertex outside the map.
    fn record(&self, v: VertexIndex) -> Option<&'m VertexRecord>;
    /// Puts `v` into the tree below `parent` if it is a map vertex, not reached yet, and
    /// `passable`; returns whether it did.
    fn enter(
        &mut self,
        v: VertexIndex,
        parent: VertexIndex,
        passable: &impl Fn(VertexIndex) -> bool,
    ) -> bool;
    fn parent(&self, v: VertexIndex) -> Option<VertexIndex>;
}

/// For compact maps (the usual case): flat arrays over the bounding box of the map and the
/// start, padded by one so every neighbour of a vertex inside is addressable. Array look-ups
/// instead of tree and hash look-ups make the search several times faster.
struct DenseTable<'m> {
    i0: i64,
    j0: i64,
    width: i64,
    height: i64,
    records: Vec<Option<&'m VertexRecord>>,
    /// The parent's cell, or `NONE` when not reached.
    parent: Vec<u32>,
}

const NONE: u32 = u32::MAX;

impl<'m> DenseTable<'m> {
    /// The table for `map` and the start, or `None` when its bounding box has more than
    /// 4096 + 32 cells per map vertex (then [`SparseTable`] is cheaper).
    fn new(map: &'m TopoMap, from: VertexIndex) -> Option<Self> {
        let (mut i_lo, mut i_hi, mut j_lo, mut j_hi) = (from.i, from.i, from.j, from.j);
        for (v, _) in map.iter() {
            i_lo = i_lo.min(v.i);
            i_hi = i_hi.max(v.i);
            j_lo = j_lo.min(v.j);
            j_hi = j_hi.max(v.j);
        }
        let width = i64::from(i_hi) - i64::from(i_lo) + 3;
        let height = i64::from(j_hi) - i64::from(j_lo) + 3;
        let cells = width.checked_mul(height)?;
        let budget = 4096 + 32 * i64::try_from(map.len()).ok()?;
        if cells > budget || cells >= i64::from(NONE) {
            return None;
        }
        let cells = usize::try_from(cells).ok()?;
        let mut table = DenseTable {
            i0: i64::from(i_lo) - 1,
            j0: i64::from(j_lo) - 1,
            width,
            height,
            records: vec![None; cells],
            parent: vec![NONE; cells],
        };
        for (v, r) in map.iter() {
            if let Some(c) = table.cell(v) {
                table.records[c] = Some(r);
            }
        }
        Some(table)
    }

    fn cell(&self, v: VertexIndex) -> Option<usize> {
        let (x, y) = (i64::from(v.i) - self.i0, i64::from(v.j) - self.j0);
        if (0..self.width).contains(&x) && (0..self.height).contains(&y) {
            usize::try_from(x + y * self.width).ok()
        } else {
            None
        }
    }

    fn vertex(&self, cell: u32) -> VertexIndex {
        let c = i64::from(cell);
        // Cells come from `cell`, so the coordinates are back within i32.
        VertexIndex::new(
            (self.i0 + c % self.width) as i32,
            (self.j0 + c / self.width) as i32,
        )
    }
}

impl<'m> SearchTable<'m> for DenseTable<'m> {
    fn record(&self, v: VertexIndex) -> Option<&'m VertexRecord> {
        self.cell(v).and_then(|c| self.records[c])
    }
    fn enter(
        &mut self,
        v: VertexIndex,
        parent: VertexIndex,
        passable: &impl Fn(VertexIndex) -> bool,
    ) -> bool {
        let (Some(c), Some(p)) = (self.cell(v), self.cell(parent)) else {
            return false;
        };
        if self.records[c].is_none() || self.parent[c] != NONE || !passable(v) {
            return false;
        }
        // p < cells < NONE, checked in `new`.
        self.parent[c] = p as u32;
        true
    }
    fn parent(&self, v: VertexIndex) -> Option<VertexIndex> {
        let c = self.cell(v)?;
        let p = self.parent[c];
        (p != NONE).then(|| self.vertex(p))
    }
}

/// For maps whose bounding box is mostly empty (far-apart fragments): a hash table.
struct SparseTable<'m> {
    map: &'m TopoMap,
    parents: HashMap<VertexIndex, VertexIndex, BuildHasherDefault<IndexHasher>>,
}

impl<'m> SparseTable<'m> {
    fn new(map: &'m TopoMap) -> Self {
        Self {
            map,
            parents: HashMap::default(),
        }
    }
}

impl<'m> SearchTable<'m> for SparseTable<'m> {
    fn record(&self, v: VertexIndex) -> Option<&'m VertexRecord> {
        self.map.get(v)
    }
    fn enter(
        &mut self,
        v: VertexIndex,
        parent: VertexIndex,
        passable: &impl Fn(VertexIndex) -> bool,
    ) -> bool {
        if self.parents.contains_key(&v) || !self.map.contains(v) || !passable(v) {
            return false;
        }
        self.parents.insert(v, parent);
        true
    }
    fn parent(&self, v: VertexIndex) -> Option<VertexIndex> {
        self.parents.get(&v).copied()
    }
}

/// Breadth-first search from `from`, one layer (equal edge count) at a time, stopping at
/// the first layer that holds a goal. Among goals of that layer it picks the one nearest
/// to `from` in straight line, then the smallest index: a deterministic tie-break that
/// also prefers the more direct of equally long routes.
fn bfs_to_goal(
    map: &TopoMap,
    from: VertexIndex,
    passable: impl Fn(VertexIndex) -> bool,
    is_goal: impl Fn(VertexIndex, Option<&VertexRecord>) -> bool,
) -> Option<Vec<VertexIndex>> {
    match DenseTable::new(map, from) {
        Some(table) => bfs_with(table, from, passable, is_goal),
        None => bfs_with(SparseTable::new(map), from, passable, is_goal),
    }
}

fn bfs_with<'m>(
    mut table: impl SearchTable<'m>,
    from: VertexIndex,
    passable: impl Fn(VertexIndex) -> bool,
    is_goal: impl Fn(VertexIndex, Option<&VertexRecord>) -> bool,
) -> Option<Vec<VertexIndex>> {
    // `from` is the root whether or not it is in the map or passable.
    table.enter(from, from, &|_| true);
    let mut layer = vec![from];
    let mut next = Vec::new();
    while !layer.is_empty() {
        let found = layer
            .iter()
            .copied()
            .filter(|v| is_goal(*v, table.record(*v)))
            .min_by_key(|v| (from.norm2_to(*v), *v));
        if let Some(goal) = found {
            return Some(unwind(&table, from, goal));
        }
        for v in &layer {
            for n in v.neighbours() {
                if table.enter(n, *v, &passable) {
                    next.push(n);
                }
            }
        }
        std::mem::swap(&mut layer, &mut next);
        next.clear();
    }
    None
}

fn unwind<'m>(
    table: &impl SearchTable<'m>,
    from: VertexIndex,
    goal: VertexIndex,
) -> Vec<VertexIndex> {
    let mut path = vec![goal];
    let mut at = goal;
    while at != from {
        match table.parent(at) {
            Some(p) if p != at => {
                at = p;
                path.push(at);
            }
            // Every reached vertex has a parent chain to `from`; stop rather than loop.
            _ => break,
        }
    }
    path.reverse();
    path
}

/// A shortest path along lattice edges from `from` to `to` through map vertices accepted
/// by `passable`, both ends included; `None` if `to` cannot be reached.
///
/// `from` itself need not be in the map or passable (a robot may stand anywhere); every
/// other vertex of the path is. Among equally short paths the result is deterministic.
pub fn shortest_path(
    map: &TopoMap,
    from: VertexIndex,
    to: VertexIndex,
    passable: impl Fn(VertexIndex) -> bool,
) -> Option<Vec<VertexIndex>> {
    if to != from && !(map.contains(to) && passable(to)) {
        return None;
    }
    bfs_to_goal(map, from, passable, |v, _| v == to)
}

/// The map vertex accepted by `goal` with the shortest path from `from` (rule (4) with
/// path length as the distance), with that path; `None` if no goal is reachable.
///
/// Paths follow lattice edges through vertices accepted by `passable` (see
/// [`shortest_path`]); a goal must be passable to be reached, except `from` itself, which
/// is a goal at length 0 when it is in the map and `goal` accepts it.
pub fn nearest_by_path(
    grid: &Grid,
    map: &TopoMap,
    from: VertexIndex,
    passable: impl Fn(VertexIndex) -> bool,
    goal: impl Fn(VertexIndex, &VertexRecord) -> bool,
) -> Option<Route> {
    let path = bfs_to_goal(map, from, passable, |v, r| r.is_some_and(|r| goal(v, r)))?;
    let target = *path.last()?;
    Some(Route {
        target,
        length_m: grid.side_m * (path.len() - 1) as f64,
        path,
    })
}

/// The map vertex accepted by `goal` nearest to `from` in straight line, with its
/// distance: rule (4) exactly as the paper states it. Ties go to the smaller index.
pub fn nearest_by_straight_line(
    grid: &Grid,
    map: &TopoMap,
    from: Point2<f64>,
    goal: impl Fn(VertexIndex, &VertexRecord) -> bool,
) -> Option<(VertexIndex, f64)> {
    map.iter()
        .filter(|(idx, r)| goal(*idx, r))
        .map(|(idx, _)| (idx, grid.distance_to_vertex_m(from, idx)))
        .min_by(|a, b| a.1.total_cmp(&b.1).then_with(|| a.0.cmp(&b.0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::VertexState;

    fn line_map(n: i32) -> TopoMap {
        TopoMap::from_entries((0..n).map(|i| (VertexIndex::new(i, 0), VertexRecord::DETECTED)))
    }

    #[test]
    fn far_apart_fragments_use_the_sparse_table_and_still_work() {
        let mut map = line_map(4);
        map.insert_detected(VertexIndex::new(100_000, -100_000));
        assert!(DenseTable::new(&map, VertexIndex::ORIGIN).is_none());
        let path = shortest_path(&map, VertexIndex::new(0, 0), VertexIndex::new(3, 0), |_| {
            true
        });
        assert_eq!(path.map(|p| p.len()), Some(4));
        let far = shortest_path(
            &map,
            VertexIndex::ORIGIN,
            VertexIndex::new(100_000, -100_000),
            |_| true,
        );
        assert_eq!(far, None);
    }

    proptest::proptest! {
        #[test]
        fn dense_and_sparse_tables_agree(
            cells in proptest::collection::vec(0u8..4, 81),
            si in -4i32..=4, sj in -4i32..=4,
        ) {
            let map = TopoMap::from_entries(cells.iter().enumerate().filter(|(_, k)| **k > 0).map(
                |(n, k)| {
                    let v = VertexIndex::new(n as i32 % 9 - 4, n as i32 / 9 - 4);
                    let r = if *k == 3 { VertexRecord::DETECTED } else { VertexRecord::visited(1) };
                    (v, r)
                },
            ));
            let from = VertexIndex::new(si, sj);
            let goal = |_: VertexIndex, r: Option<&VertexRecord>| {
                r.is_some_and(|r| r.state() == VertexState::Detected)
            };
            let passable = |v: VertexIndex| (v.i + v.j) % 5 != 0;
            let dense = DenseTable::new(&map, from);
            proptest::prop_assert!(dense.is_some());
            let sparse = SparseTable::new(&map);
            if let Some(dense) = dense {
                proptest::prop_assert_eq!(
                    bfs_with(dense, from, passable, goal),
                    bfs_with(sparse, from, passable, goal)
                );
            }
        }
    }

    #[test]
    fn path_along_a_corridor() {
        let map = line_map(5);
        let path = shortest_path(&map, VertexIndex::new(0, 0), VertexIndex::new(4, 0), |_| {
            true
        });
        assert_eq!(path.map(|p| p.len()), Some(5));
        let blocked = shortest_path(&map, VertexIndex::new(0, 0), VertexIndex::new(4, 0), |v| {
            v != VertexIndex::new(2, 0)
        });
        assert_eq!(blocked, None);
        assert_eq!(
            shortest_path(&map, VertexIndex::new(0, 0), VertexIndex::new(0, 0), |_| {
                false
            }),
            Some(vec![VertexIndex::new(0, 0)])
        );
    }

    #[test]
    fn nearest_by_path_differs_from_straight_line_around_a_wall() {
        // Two parallel corridors (rows j = 0 and j = 2, not adjacent) joined at their right
        // ends by (4, 1). The robot stands in the upper one; the left end of the lower one
        // is nearer in a straight line but much farther along the corridors.
        let grid = Grid::new(Point2::origin(), 0.0, 1.0);
        let mut map = TopoMap::new();
        for i in 0..6 {
            map.mark_visited(VertexIndex::new(i, 0), 1);
            map.mark_visited(VertexIndex::new(i - 2, 2), 1);
        }
        map.mark_visited(VertexIndex::new(4, 1), 1);
        map.insert_detected(VertexIndex::new(-3, 2));
        map.insert_detected(VertexIndex::new(-1, 0));
        let unvisited = |_: VertexIndex, r: &VertexRecord| r.state() == VertexState::Detected;
        let start = VertexIndex::new(0, 2);
        let (straight, distance_m) =
            nearest_by_straight_line(&grid, &map, grid.point(start), unvisited).expect("some");
        assert_eq!(straight, VertexIndex::new(-1, 0));
        assert!((distance_m - 7f64.sqrt()).abs() < 1e-12);
        let route = nearest_by_path(&grid, &map, start, |_| true, unvisited).expect("some");
        assert_eq!(route.target, VertexIndex::new(-3, 2));
        assert_eq!(route.length_m, 3.0);
        assert_eq!(route.path.first(), Some(&start));
        // Through the corridors the lower target is 10 edges away.
        let around = shortest_path(&map, start, VertexIndex::new(-1, 0), |_| true);
        assert_eq!(around.map(|p| p.len()), Some(11));
    }
}
