//! Ground-truth vertex coverage (issue 5): the vertices of the team's final common grid that
//! lie in the free space with the robots' margin and are reachable from their starts, which of
//! them a robot's true position actually came within the arrival tolerance of, and when.
//! Also the number of distinct grids the team ended with, and patrol idleness.
//!
//! Everything here uses the true geometry and the recorded true poses: the robots' own maps
//! never enter a ground-truth figure.

use std::collections::{BTreeMap, VecDeque};

use trisearch_lattice::{Frame2, Grid, VertexIndex};
use trisearch_world::{Point, Pose, World};

use crate::recorder::Recorder;

/// Two grids (in world coordinates) count as the same when their lattices agree this well,
/// as a fraction of the side and in radians.
const SAME_GRID_TOLERANCE_SIDE_FRACTION: f64 = 0.25;
const SAME_GRID_TOLERANCE_RAD: f64 = 0.1;

/// A robot's grid, reported in its odometry frame, expressed in world coordinates through its
/// true start pose (the odometry frame's origin and x-axis).
pub fn grid_in_world(grid: &Grid, start: &Pose) -> Grid {
    grid.transformed(&Frame2::from_pose(start.x_m, start.y_m, start.heading_rad))
}

/// Groups world-frame grids into distinct lattices; returns the groups' members (robot
/// indices into `grids`), largest group first, ties by lowest member.
pub fn distinct_grids(grids: &[(usize, Grid)]) -> Vec<Vec<usize>> {
    let mut groups: Vec<(Grid, Vec<usize>)> = Vec::new();
    for (robot, grid) in grids {
        let tol_m = SAME_GRID_TOLERANCE_SIDE_FRACTION * grid.side_m;
        match groups
            .iter_mut()
            .find(|(g, _)| g.same_lattice(grid, tol_m, SAME_GRID_TOLERANCE_RAD))
        {
            Some((_, members)) => members.push(*robot),
            None => groups.push((*grid, vec![*robot])),
        }
    }
    let mut members: Vec<Vec<usize>> = groups.into_iter().map(|(_, m)| m).collect();
    members.sort_by(|a, b| b.len().cmp(&a.len()).then(a[0].cmp(&b[0])));
    members
}

/// The ground-truth vertex set of one grid and its visits.
#[derive(Debug, Clone)]
pub struct VertexTruth {
    grid: Grid,
    /// Reachable free vertices and, per vertex, the times a robot arrived at it.
    visits: BTreeMap<VertexIndex, Vec<f64>>,
    tolerance_m: f64,
}

impl VertexTruth {
    /// The vertices of `grid` (world coordinates) with clearance ≥ `margin_m`, reachable
    /// from the vertices nearest the robots' start poses along lattice edges a robot of
    /// `radius_m` can drive.
    pub fn new(
        world: &World,
        grid: &Grid,
        margin_m: f64,
        radius_m: f64,
        tolerance_m: f64,
    ) -> VertexTruth {
        let free = |v: VertexIndex| world.clearance(grid.point(v)) >= margin_m;
        let mut visits = BTreeMap::new();
        let mut queue = VecDeque::new();
        for start in &world.robot_poses {
            let p = Point::new(start.x_m, start.y_m);
            // The search starts from every free vertex around a robot's start that it can
            // drive to in a straight line (the nearest one may lie in a wall corner).
            for v in grid.vertices_within(p, 1.5 * grid.side_m) {
                if free(v)
                    && world.segment_free(p, grid.point(v), radius_m * 0.5)
                    && visits.insert(v, Vec::new()).is_none()
                {
                    queue.push_back(v);
                }
            }
        }
        while let Some(v) = queue.pop_front() {
            for n in v.neighbours() {
                if visits.contains_key(&n) || !free(n) {
                    continue;
                }
                if world.segment_free(grid.point(v), grid.point(n), radius_m) {
                    visits.insert(n, Vec::new());
                    queue.push_back(n);
                }
            }
        }
        VertexTruth {
            grid: *grid,
            visits,
            tolerance_m,
        }
    }

    /// Records every arrival (entering the tolerance disc of a vertex) in a recorded run.
    pub fn replay(&mut self, recorder: &Recorder, tick_s: f64) {
        let robots = recorder.robot_count();
        let mut at_vertex: Vec<Option<VertexIndex>> = vec![None; robots];
        for (k, &tick) in recorder.ticks().iter().enumerate() {
            let Some(sample) = recorder.sample(k) else {
                continue;
            };
            let t_s = tick as f64 * tick_s;
            for (robot, pose) in sample.iter().enumerate() {
                let p = Point::new(f64::from(pose[0]), f64::from(pose[1]));
                let v = self.grid.nearest_vertex(p);
                let near = (self.grid.point(v) - p).norm() <= self.tolerance_m;
                let now = near.then_some(v);
                if now.is_some()
                    && now != at_vertex[robot]
                    && let Some(times) = self.visits.get_mut(&v)
                {
                    times.push(t_s);
                }
                at_vertex[robot] = now;
            }
        }
        for times in self.visits.values_mut() {
            times.sort_by(f64::total_cmp);
        }
    }

    pub fn total(&self) -> usize {
        self.visits.len()
    }

    pub fn visited(&self) -> usize {
        self.visits.values().filter(|t| !t.is_empty()).count()
    }

    pub fn coverage(&self) -> f64 {
        if self.visits.is_empty() {
            0.0
        } else {
            self.visited() as f64 / self.total() as f64
        }
    }

    /// When the last vertex was first visited, if all were.
    pub fn complete_time_s(&self) -> Option<f64> {
        self.visits
            .values()
            .map(|t| t.first().copied())
            .try_fold(0.0f64, |latest, first| first.map(|f| latest.max(f)))
            .filter(|_| !self.visits.is_empty())
    }

    /// Patrol idleness: per vertex the gaps between consecutive visits, and from the last
    /// visit to `end_s`; returns (mean gap over all vertices, worst gap), counting a vertex
    /// never visited as idle for the whole run.
    pub fn idleness_s(&self, end_s: f64) -> (f64, f64) {
        let mut gaps = Vec::new();
        for times in self.visits.values() {
            let mut previous = 0.0;
            for &t in times {
                gaps.push(t - previous);
                previous = t;
            }
            gaps.push(end_s - previous);
        }
        let worst = gaps.iter().copied().fold(0.0, f64::max);
        let mean = if gaps.is_empty() {
            0.0
        } else {
            gaps.iter().sum::<f64>() / gaps.len() as f64
        };
        (mean, worst)
    }

    /// World positions of the vertices no robot stood on, in index order.
    pub fn missed(&self) -> Vec<Point> {
        self.visits
            .iter()
            .filter(|(_, times)| times.is_empty())
            .map(|(v, _)| self.grid.point(*v))
            .collect()
    }

    pub fn grid(&self) -> &Grid {
        &self.grid
    }
}
