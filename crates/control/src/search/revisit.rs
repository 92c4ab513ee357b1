//! trisearch: a robot goes back to a vertex it visited when its grid has since moved away
//! from where it stood.
//!
//! A visit is measured against the robot's grid at that moment. Early in stage 2 that grid
//! can still be a degree off the team's (a part of the team that settled on its own and
//! took the common naming later, a frame estimate from a few samples), so a vertex 30 m
//! out was stood on half a metre from where the team's grid has it; the stage-2 alignment
//! then moves the grid, but the visit stays in the shared map. Each robot remembers where it
//! stood for each of its own visits and, when the vertex has moved more than a fraction of
//! a side from there, goes back to it (a target of its own, not shared: the map's join
//! cannot undo a visit, and nobody else needs to know).
//!
//! A vertex is owed at most once: a visit made again for a debt holds from then on,
//! however the grid moves on. The alignment keeps turning a grid by tenths of a degree
//! while robots with different odometry errors meet, so without the bound a robot far
//! from the grid's origin would go back again and again, long after its map was done.
//!
//! A visit the grid moved away from still holds when the robot's own path passed the
//! vertex's new place at some other time: the ground truth credits a vertex that a robot's
//! centre came near at any time, not only on the trip that was meant for it. So the robot
//! also keeps its path ([`Trace`]), and a vertex is owed only when neither where it stood
//! for it nor any point of its path is near where the grid has it now.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::Point2;
use trisearch_lattice::{Grid, IndexMap, VertexIndex};

/// A visit counts as made when the vertex is within this fraction of a side of where the
/// robot stood (the odometry drifts meanwhile, and the ground truth only credits a visit
/// with the vertex under the robot's body).
pub const STOOD_FRACTION: f64 = 0.2;

/// Points of the path closer than this to one already kept are not kept (bounds the trace
/// by the area driven over, whatever the mission's length), metres.
const TRACE_SPACING_M: f64 = 0.1;
/// Side of the trace's hash cells, metres.
const TRACE_CELL_M: f64 = 0.5;

/// The robot's own visits and the ones it owes again.
#[derive(Debug, Clone, Default)]
pub struct OwnVisits {
    /// Where the robot stood (own odometry frame) for each vertex it visited itself.
    stood: BTreeMap<VertexIndex, Point2<f64>>,
    /// Vertices whose visit no longer holds on the current grid.
    owed: BTreeSet<VertexIndex>,
    /// Vertices whose debt was paid by standing on them again: never owed twice.
    repaid: BTreeSet<VertexIndex>,
    trace: Trace,
}

/// Where the robot has been (own odometry frame), a point per [`TRACE_SPACING_M`], hashed
/// by cell.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    cells: BTreeMap<(i32, i32), Vec<Point2<f64>>>,
}

impl Trace {
    fn cell(p: Point2<f64>) -> (i32, i32) {
        let at = |q: f64| (q / TRACE_CELL_M).floor().clamp(-1e9, 1e9) as i32;
        (at(p.x), at(p.y))
    }

    /// Keeps `p` unless a kept point is within the spacing.
    pub fn pass(&mut self, p: Point2<f64>) {
        if !(p.x.is_finite() && p.y.is_finite()) || self.near(p, TRACE_SPACING_M).is_some() {
            return;
        }
        self.cells.entry(Self::cell(p)).or_default().push(p);
    }

    /// A kept point within `radius_m` of `p` (the first found), if any.
    pub fn near(&self, p: Point2<f64>, radius_m: f64) -> Option<Point2<f64>> {
        let (cx, cy) = Self::cell(p);
        let reach = (radius_m / TRACE_CELL_M).ceil().clamp(0.0, 1e3) as i32;
        (cx - reach..=cx + reach).find_map(|x| {
            (cy - reach..=cy + reach).find_map(|y| {
                self.cells
                    .get(&(x, y))?
                    .iter()
                    .find(|q| (*q - p).norm() <= radius_m)
                    .copied()
            })
        })
    }

    #[cfg(test)]
    fn len(&self) -> usize {
        self.cells.values().map(Vec::len).sum()
    }
}

impl OwnVisits {
    /// The robot stood at `at` for vertex `v`: any debt on it is paid.
    pub fn record(&mut self, v: VertexIndex, at: Point2<f64>) {
        self.stood.insert(v, at);
        if self.owed.remove(&v) {
            self.repaid.insert(v);
        }
    }

    /// The robot passed `p` (own odometry frame).
    pub fn pass(&mut self, p: Point2<f64>) {
        self.trace.pass(p);
    }

    /// Moves every visit whose vertex on `grid` is now farther than the fraction of a side
    /// from where the robot stood into the owed set. With `path_under_m` (the robot's
    /// radius: the vertex lay under its body, the paper's visit), also no closer than that
    /// to every point of its path; a visit the path did pass over counts as made there
    /// from now on, and a debt it passed over is paid.
    pub fn check(&mut self, grid: &Grid, path_under_m: Option<f64>) {
        let limit_m = STOOD_FRACTION * grid.side_m;
        for (v, at) in &mut self.stood {
            if self.repaid.contains(v) {
                continue;
            }
            let p = grid.point(*v);
            if (p - *at).norm() <= limit_m {
                continue;
            }
            let passed = path_under_m.and_then(|m| self.trace.near(p, m.min(limit_m)));
            match passed {
                Some(passed) => {
                    *at = passed;
                    self.owed.remove(v);
                }
                None => {
                    self.owed.insert(*v);
                }
            }
        }
    }

    pub fn owes(&self, v: VertexIndex) -> bool {
        self.owed.contains(&v)
    }

    pub fn owed(&self) -> impl Iterator<Item = VertexIndex> + '_ {
        self.owed.iter().copied()
    }

    /// Gives up on an owed vertex (it could not be reached again).
    pub fn forgive(&mut self, v: VertexIndex) {
        self.owed.remove(&v);
        self.stood.remove(&v);
    }

    /// Gives up on every owed vertex.
    pub fn forgive_all(&mut self) {
        for v in std::mem::take(&mut self.owed) {
            self.stood.remove(&v);
        }
    }

    /// The names changed by `rename` (same lattice, new naming).
    pub fn renamed(&mut self, rename: &IndexMap) {
        self.stood = self
            .stood
            .iter()
            .map(|(v, at)| (rename.apply(*v), *at))
            .collect();
        self.owed = self.owed.iter().map(|v| rename.apply(*v)).collect();
        self.repaid = self.repaid.iter().map(|v| rename.apply(*v)).collect();
    }

    /// A new lattice: the old visits mean nothing on it.
    pub fn clear(&mut self) {
        self.stood.clear();
        self.owed.clear();
        self.repaid.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A Pioneer 3DX's radius.
    const RADIUS_M: Option<f64> = Some(0.25);

    #[test]
    fn a_visit_is_owed_again_once_the_grid_moved_away_from_where_the_robot_stood() {
        let side_m = 2.0;
        let before = Grid::new(Point2::new(0.0, 0.0), 0.0, side_m);
        let v = VertexIndex::new(15, 0);
        let near = VertexIndex::new(1, 0);
        let mut visits = OwnVisits::default();
        visits.record(v, before.point(v));
        visits.record(near, before.point(near));
        visits.check(&before, None);
        assert!(!visits.owes(v));
        // One degree about the origin: 30 m out the vertex moves by 0.52 m, 2 m out by
        // 3.5 cm.
        let after = Grid::new(Point2::new(0.0, 0.0), 1f64.to_radians(), side_m);
        visits.check(&after, None);
        assert!(visits.owes(v));
        assert!(!visits.owes(near));
        assert_eq!(visits.owed().collect::<Vec<_>>(), vec![v]);
        // Standing on it again pays the debt.
        visits.record(v, after.point(v));
        visits.check(&after, None);
        assert!(!visits.owes(v));
    }

    #[test]
    fn a_repaid_visit_is_never_owed_again_however_the_grid_moves_on() {
        let side_m = 2.0;
        let turned = |deg: f64| Grid::new(Point2::new(0.0, 0.0), deg.to_radians(), side_m);
        let (v, w) = (VertexIndex::new(15, 0), VertexIndex::new(0, 15));
        let mut visits = OwnVisits::default();
        visits.record(v, turned(0.0).point(v));
        visits.record(w, turned(0.0).point(w));
        visits.check(&turned(1.0), None);
        assert!(visits.owes(v) && visits.owes(w));
        visits.record(v, turned(1.0).point(v));
        for deg in [2.0, 0.0, -1.0] {
            visits.check(&turned(deg), None);
            assert!(!visits.owes(v), "repaid at 1°, owed again at {deg}°");
        }
        assert!(visits.owes(w), "never repaid: still owed");
    }

    #[test]
    fn a_visit_holds_where_the_path_passed_the_vertex_s_new_place() {
        let side_m = 2.0;
        let before = Grid::new(Point2::new(0.0, 0.0), 0.0, side_m);
        let after = Grid::new(Point2::new(0.0, 0.0), 1f64.to_radians(), side_m);
        let v = VertexIndex::new(15, 0);
        let mut visits = OwnVisits::default();
        visits.record(v, before.point(v));
        // The path crossed the place where the turned grid has the vertex, 0.2 m off it.
        visits.pass(after.point(v) + nalgebra::Vector2::new(0.0, 0.2));
        visits.check(&after, RADIUS_M);
        assert!(!visits.owes(v), "passed with the vertex under the body");
        // Farther than the radius: owed.
        let mut far = OwnVisits::default();
        far.record(v, before.point(v));
        far.pass(after.point(v) + nalgebra::Vector2::new(0.0, 0.3));
        far.check(&after, RADIUS_M);
        assert!(far.owes(v));
        // Passing there later pays it at the next check.
        far.pass(after.point(v));
        far.check(&after, RADIUS_M);
        assert!(!far.owes(v));
        // Without the path, only standing there pays.
        let mut stood_only = OwnVisits::default();
        stood_only.record(v, before.point(v));
        stood_only.pass(after.point(v));
        stood_only.check(&after, None);
        assert!(stood_only.owes(v));
    }

    #[test]
    fn the_trace_keeps_a_point_per_spacing_whatever_the_time_spent() {
        let mut trace = Trace::default();
        for lap in 0..50 {
            for k in 0..=100 {
                let x = f64::from(k) * 0.01 + f64::from(lap) * 1e-4;
                trace.pass(Point2::new(x, 0.0));
            }
        }
        // One metre driven fifty times: about one point a spacing.
        assert!((10..=12).contains(&trace.len()), "{} points", trace.len());
        assert!(trace.near(Point2::new(0.55, 0.05), 0.1).is_some());
        assert!(trace.near(Point2::new(0.55, 0.3), 0.1).is_none());
    }

    #[test]
    fn renaming_carries_the_debts_over() {
        let grid = Grid::new(Point2::new(0.0, 0.0), 0.0, 2.0);
        let v = VertexIndex::new(3, -2);
        let mut visits = OwnVisits::default();
        visits.record(v, grid.point(v) + nalgebra::Vector2::new(0.5, 0.0));
        visits.check(&grid, None);
        let rename = IndexMap {
            rotation_sixths: 0,
            offset: VertexIndex::new(10, 10),
        };
        visits.renamed(&rename);
        assert!(visits.owes(rename.apply(v)));
        assert!(!visits.owes(v));
        visits.forgive(rename.apply(v));
        assert_eq!(visits.owed().count(), 0);
    }
}
