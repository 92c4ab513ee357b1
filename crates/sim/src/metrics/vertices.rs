//! Ground-truth vertex coverage (issue 5): the vertices of the team's final common grid that
//! lie in the free space with the robots' margin and that a robot can drive to from the
//! team's starts, which of them a robot's true position actually came within the arrival
//! tolerance of, and when. Also the number of distinct grids the team ended with, and patrol
//! idleness.
//!
//! "Can drive to" is reachability in the configuration space of a disc robot, not along
//! lattice edges: a door narrower than a grid side lets a robot into the room behind it even
//! though no lattice edge passes through the door. The free space is rasterised (see
//! [`PASSAGE_CELL_M`]), a cell is passable when a robot centred on it clears every wall by
//! [`PASSAGE_SLACK_M`], and the passable cells connected to the starts are flood-filled.
//!
//! Everything here uses the true geometry and the recorded true poses: the robots' own maps
//! never enter a ground-truth figure.

use std::collections::BTreeMap;
use std::f64::consts::FRAC_1_SQRT_2;

use trisearch_lattice::raster::EIGHT_MOVES;
use trisearch_lattice::{Frame2, Grid, VertexIndex};
use trisearch_world::geometry::{bounding_box, edges, point_segment_distance};
use trisearch_world::{Obstacle, Point, Pose, World};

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
    /// The vertices of `grid` (world coordinates) with clearance ≥ `margin_m` that a disc
    /// robot of `radius_m` can drive to from one of the world's start poses.
    ///
    /// Reachability is decided on a raster of the free space ([`PASSAGE_CELL_M`] cells over
    /// the region's bounding box): a cell is passable when the clearance of its centre is at
    /// least `radius_m` + [`PASSAGE_SLACK_M`] (exactly `world.clearance(centre)`, computed
    /// edge by edge only near the walls), and the passable cells 8-connected to the starts'
    /// cells (a diagonal step needs both orthogonal cells passable) are reached. A vertex
    /// counts when its clearance is ≥ `margin_m` and its cell was reached. When `margin_m`
    /// is below `radius_m` + slack + half a cell diagonal a free vertex may sit in a cell that
    /// is not passable; it then counts when a reached cell next to it sees it along a
    /// segment with `radius_m` of clearance. The margin the run uses
    /// ([`crate::scheduler::run::GROUND_TRUTH_MARGIN_BAND_M`] above the robots' free margin)
    /// never needs that.
    ///
    /// Deterministic; about 10 ms for a 40 × 18 m floor plan with 560 wall vertices.
    pub fn new(
        world: &World,
        grid: &Grid,
        margin_m: f64,
        radius_m: f64,
        tolerance_m: f64,
    ) -> VertexTruth {
        let mut passage = Passage::new(world, radius_m);
        passage.flood_from(world);
        let mut visits = BTreeMap::new();
        for v in candidate_vertices(grid, world) {
            let p = grid.point(v);
            let Some(cell) = passage.cell_of(p) else {
                continue;
            };
            let reached = match passage.state[cell] {
                REACHED => true,
                PASSABLE => false,
                // Only a margin below the passable clearance plus half a cell diagonal can
                // leave a free vertex in a blocked cell.
                _ => {
                    margin_m < passage.need_m + passage.half_diagonal_m()
                        && passage.neighbours_reaching(world, cell, p, radius_m)
                }
            };
            if reached && world.clearance(p) >= margin_m {
                visits.insert(v, Vec::new());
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

/// Side of the raster cells of the reachability flood fill, metres. Fine enough that a door
/// is judged to within a few centimetres (a passage wider than 2·(radius + slack) plus a cell
/// diagonal, 0.65 m for the Pioneer's 0.25 m, always has a connected chain of passable cells
/// through it; the 1 m doors of the Stage hospital pass easily) and coarse enough that
/// the raster of a 40 × 18 m floor plan (288 000 cells) costs a few milliseconds.
pub const PASSAGE_CELL_M: f64 = 0.05;

/// Clearance beyond the robot's radius a raster cell needs to be passable, metres. At least
/// half a cell diagonal (0.035 m), so that between two connected cells' centres the robot
/// never comes closer to a wall than its radius (clearance is 1-Lipschitz, and a point on a
/// step is within half a diagonal of a passable centre): the fill never goes through a gap
/// the robot cannot pass.
pub const PASSAGE_SLACK_M: f64 = 0.04;
const _: () = assert!(PASSAGE_SLACK_M >= PASSAGE_CELL_M * FRAC_1_SQRT_2);

/// Most raster cells; a larger region gets cells coarser than [`PASSAGE_CELL_M`] (and the
/// slack grows to half their diagonal) rather than gigabytes of raster.
const MAX_PASSAGE_CELLS: usize = 4_000_000;

/// When a start's own cell is not passable (a robot placed closer to a wall than radius +
/// slack), the fill starts from the passable cells within this distance that the start sees.
const SEED_RADIUS_M: f64 = 0.5;

const BLOCKED: u8 = 0;
const PASSABLE: u8 = 1;
const REACHED: u8 = 2;

/// The lattice vertices whose positions may lie in the region's bounding box (a superset),
/// in index order.
fn candidate_vertices(grid: &Grid, world: &World) -> Vec<VertexIndex> {
    let (min, max) = bounding_box(&world.region.vertices);
    let finite = [min.x, min.y, max.x, max.y].iter().all(|x| x.is_finite());
    if !(grid.is_valid() && finite) {
        return Vec::new();
    }
    let corners = [min, max, Point::new(min.x, max.y), Point::new(max.x, min.y)]
        .map(|p| grid.lattice_coords(p));
    let bound = |f: fn(f64, f64) -> f64, pick: fn(&(f64, f64)) -> f64, start: f64| {
        corners.iter().map(pick).fold(start, f)
    };
    let clamp = |x: f64| x.clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i32;
    let u_lo = clamp(bound(f64::min, |c| c.0, f64::INFINITY).floor());
    let u_hi = clamp(bound(f64::max, |c| c.0, f64::NEG_INFINITY).ceil());
    let v_lo = clamp(bound(f64::min, |c| c.1, f64::INFINITY).floor());
    let v_hi = clamp(bound(f64::max, |c| c.1, f64::NEG_INFINITY).ceil());
    let in_box = |p: Point| p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y;
    let mut found = Vec::new();
    for i in u_lo..=u_hi {
        for j in v_lo..=v_hi {
            let v = VertexIndex::new(i, j);
            if in_box(grid.point(v)) {
                found.push(v);
            }
        }
    }
    found
}

/// A raster of the free space over the region's bounding box: which cells a robot centred on
/// them fits in, and which of those the flood fill from the starts reached.
#[derive(Debug, Clone)]
struct Passage {
    /// Corner of cell (0, 0); cell (column, row) has its centre at
    /// `origin + ((column + ½)·cell, (row + ½)·cell)`.
    origin: Point,
    cell_m: f64,
    columns: usize,
    rows: usize,
    /// Clearance a cell centre needs to be passable: radius + slack.
    need_m: f64,
    /// Per cell, row-major: [`BLOCKED`], [`PASSABLE`] or [`REACHED`].
    state: Vec<u8>,
}

impl Passage {
    /// The raster for a robot of `radius_m`, every cell [`PASSABLE`] or [`BLOCKED`].
    ///
    /// Exactly `world.clearance(centre) >= need` per cell, without calling it per cell:
    /// inside tests by scanlines (the same crossing formula as `World::contains`), then
    /// point-to-edge distances only for the cells within `need` of an edge's bounding strip.
    fn new(world: &World, radius_m: f64) -> Passage {
        let (min, max) = bounding_box(&world.region.vertices);
        let (width, height) = (max.x - min.x, max.y - min.y);
        if !(width.is_finite() && height.is_finite() && width > 0.0 && height > 0.0) {
            return Passage {
                origin: Point::origin(),
                cell_m: PASSAGE_CELL_M,
                columns: 0,
                rows: 0,
                need_m: radius_m + PASSAGE_SLACK_M,
                state: Vec::new(),
            };
        }
        let mut cell_m = PASSAGE_CELL_M;
        let size = |cell_m: f64| {
            (
                ((width / cell_m).ceil() as usize).max(1),
                ((height / cell_m).ceil() as usize).max(1),
            )
        };
        while size(cell_m).0.saturating_mul(size(cell_m).1) > MAX_PASSAGE_CELLS {
            cell_m *= 2.0;
        }
        let (columns, rows) = size(cell_m);
        let need_m = radius_m + PASSAGE_SLACK_M.max(cell_m * FRAC_1_SQRT_2);
        let mut passage = Passage {
            origin: min,
            cell_m,
            columns,
            rows,
            need_m,
            state: vec![BLOCKED; columns * rows],
        };
        passage.fill_inside(world);
        for (a, b) in edges(&world.region.vertices) {
            passage.block_near_segment(a, b);
        }
        for obstacle in &world.obstacles {
            match obstacle {
                Obstacle::Polygon(polygon) => {
                    for (a, b) in edges(&polygon.vertices) {
                        passage.block_near_segment(a, b);
                    }
                }
                Obstacle::Circle { center, radius_m } => {
                    let reach = radius_m + need_m;
                    passage.for_cells_in_box(
                        Point::new(center.x - reach, center.y - reach),
                        Point::new(center.x + reach, center.y + reach),
                        |p| obstacle.contains(p) || obstacle.boundary_distance(p) < need_m,
                    );
                }
            }
        }
        passage
    }

    fn centre(&self, column: usize, row: usize) -> Point {
        Point::new(
            self.origin.x + (column as f64 + 0.5) * self.cell_m,
            self.origin.y + (row as f64 + 0.5) * self.cell_m,
        )
    }

    /// The cell holding p, if p lies on the raster.
    fn cell_of(&self, p: Point) -> Option<usize> {
        let column = ((p.x - self.origin.x) / self.cell_m).floor();
        let row = ((p.y - self.origin.y) / self.cell_m).floor();
        let on = |x: f64, n: usize| x >= 0.0 && x < n as f64;
        (on(column, self.columns) && on(row, self.rows))
            .then(|| row as usize * self.columns + column as usize)
    }

    fn half_diagonal_m(&self) -> f64 {
        self.cell_m * FRAC_1_SQRT_2
    }

    /// Marks the cells whose centres lie in the region and in no polygon obstacle
    /// [`PASSABLE`] (circles and clearances are applied afterwards), row by row.
    fn fill_inside(&mut self, world: &World) {
        let obstacles: Vec<&[Point]> = world
            .obstacles
            .iter()
            .filter_map(|o| match o {
                Obstacle::Polygon(polygon) => Some(polygon.vertices.as_slice()),
                Obstacle::Circle { .. } => None,
            })
            .collect();
        let mut crossings = Vec::new();
        for row in 0..self.rows {
            let base = row * self.columns;
            self.for_inside_columns(&world.region.vertices, row, &mut crossings, |state, c| {
                state[base + c] = PASSABLE;
            });
            for obstacle in &obstacles {
                self.for_inside_columns(obstacle, row, &mut crossings, |state, c| {
                    state[base + c] = BLOCKED;
                });
            }
        }
    }

    /// Calls `mark` for every column of `row` whose centre lies inside the polygon: an odd
    /// number of its edges cross the row to the right of the centre, each crossing computed
    /// exactly as `point_in_polygon` (and so `World::contains`) computes it.
    fn for_inside_columns(
        &mut self,
        vertices: &[Point],
        row: usize,
        crossings: &mut Vec<f64>,
        mut mark: impl FnMut(&mut [u8], usize),
    ) {
        let y = self.centre(0, row).y;
        crossings.clear();
        let n = vertices.len();
        let mut j = n.wrapping_sub(1);
        for i in 0..n {
            let (a, b) = (vertices[i], vertices[j]);
            if (a.y > y) != (b.y > y) {
                crossings.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
            }
            j = i;
        }
        let (Some(&first), Some(&last)) = (
            crossings.iter().min_by(|a, b| a.total_cmp(b)),
            crossings.iter().max_by(|a, b| a.total_cmp(b)),
        ) else {
            return;
        };
        crossings.sort_by(f64::total_cmp);
        // Left of every crossing the count is even (a closed polygon crosses a line an even
        // number of times), right of every crossing it is 0: only columns in between matter.
        let column_of = |x: f64| ((x - self.origin.x) / self.cell_m - 0.5).floor();
        let lo = column_of(first).max(0.0) as usize;
        let hi = (column_of(last) + 1.0).clamp(0.0, (self.columns - 1) as f64) as usize;
        let mut left = 0; // crossings at or left of the current centre
        for column in lo..=hi {
            let x = self.centre(column, row).x;
            while left < crossings.len() && crossings[left] <= x {
                left += 1;
            }
            if (crossings.len() - left) % 2 == 1 {
                mark(&mut self.state, column);
            }
        }
    }

    /// Blocks every passable cell whose centre lies closer than `need_m` to the segment ab.
    fn block_near_segment(&mut self, a: Point, b: Point) {
        let need_m = self.need_m;
        let (y_lo, y_hi) = (a.y.min(b.y) - need_m, a.y.max(b.y) + need_m);
        let Some((row_lo, row_hi)) = self.span(y_lo, y_hi, self.origin.y, self.rows) else {
            return;
        };
        let dy = b.y - a.y;
        for row in row_lo..=row_hi {
            let y = self.centre(0, row).y;
            // The part of ab within need of this row's height, then need either side of it:
            // every centre closer than need to ab has its nearest point of ab in that part.
            let (t_lo, t_hi) = if dy.abs() < 1e-12 {
                (0.0, 1.0)
            } else {
                let t0 = (y - need_m - a.y) / dy;
                let t1 = (y + need_m - a.y) / dy;
                (t0.min(t1).max(0.0), t0.max(t1).min(1.0))
            };
            if t_lo > t_hi {
                continue;
            }
            let (x0, x1) = (a.x + t_lo * (b.x - a.x), a.x + t_hi * (b.x - a.x));
            let Some((column_lo, column_hi)) = self.span(
                x0.min(x1) - need_m,
                x0.max(x1) + need_m,
                self.origin.x,
                self.columns,
            ) else {
                continue;
            };
            let base = row * self.columns;
            for column in column_lo..=column_hi {
                if self.state[base + column] == PASSABLE
                    && point_segment_distance(self.centre(column, row), a, b) < need_m
                {
                    self.state[base + column] = BLOCKED;
                }
            }
        }
    }

    /// Blocks every passable cell in the box whose centre `blocked` says so.
    fn for_cells_in_box(&mut self, min: Point, max: Point, blocked: impl Fn(Point) -> bool) {
        let (Some((row_lo, row_hi)), Some((column_lo, column_hi))) = (
            self.span(min.y, max.y, self.origin.y, self.rows),
            self.span(min.x, max.x, self.origin.x, self.columns),
        ) else {
            return;
        };
        for row in row_lo..=row_hi {
            for column in column_lo..=column_hi {
                let index = row * self.columns + column;
                if self.state[index] == PASSABLE && blocked(self.centre(column, row)) {
                    self.state[index] = BLOCKED;
                }
            }
        }
    }

    /// The cells (along one axis with `n` cells from `origin`) whose centres may lie in
    /// `[lo, hi]`, one cell wider either side against rounding; `None` when none can.
    fn span(&self, lo: f64, hi: f64, origin: f64, n: usize) -> Option<(usize, usize)> {
        let first = ((lo - origin) / self.cell_m - 0.5).floor() - 1.0;
        let last = ((hi - origin) / self.cell_m - 0.5).ceil() + 1.0;
        if n == 0 || !(first.is_finite() && last.is_finite()) || last < 0.0 || first >= n as f64 {
            return None;
        }
        Some((first.max(0.0) as usize, last.min((n - 1) as f64) as usize))
    }

    /// Flood-fills the passable cells from every start pose: the start's cell when passable,
    /// else the passable cells within [`SEED_RADIUS_M`] the start sees along a free segment.
    /// 8-connected, without cutting corners: a diagonal step needs both cells beside it
    /// passable too.
    fn flood_from(&mut self, world: &World) {
        let mut stack = Vec::new();
        for start in &world.robot_poses {
            let p = Point::new(start.x_m, start.y_m);
            match self.cell_of(p) {
                Some(cell) if self.state[cell] != BLOCKED => stack.push(cell),
                _ => {
                    let reach = SEED_RADIUS_M;
                    let (Some((row_lo, row_hi)), Some((column_lo, column_hi))) = (
                        self.span(p.y - reach, p.y + reach, self.origin.y, self.rows),
                        self.span(p.x - reach, p.x + reach, self.origin.x, self.columns),
                    ) else {
                        continue;
                    };
                    for row in row_lo..=row_hi {
                        for column in column_lo..=column_hi {
                            let centre = self.centre(column, row);
                            let cell = row * self.columns + column;
                            if self.state[cell] != BLOCKED
                                && (centre - p).norm() <= reach
                                && world.segment_free(p, centre, 0.0)
                            {
                                stack.push(cell);
                            }
                        }
                    }
                }
            }
        }
        for &cell in &stack {
            self.state[cell] = REACHED;
        }
        let columns = self.columns as isize;
        let passable = |state: &[u8], cell: isize| state[cell as usize] != BLOCKED;
        while let Some(cell) = stack.pop() {
            let (row, column) = (
                (cell / self.columns) as isize,
                (cell % self.columns) as isize,
            );
            for (dc, dr) in EIGHT_MOVES {
                let (dc, dr) = (dc as isize, dr as isize);
                let (c, r) = (column + dc, row + dr);
                if c < 0 || r < 0 || c >= columns || r >= self.rows as isize {
                    continue;
                }
                let next = r * columns + c;
                if self.state[next as usize] != PASSABLE {
                    continue;
                }
                if dc != 0
                    && dr != 0
                    && !(passable(&self.state, row * columns + c)
                        && passable(&self.state, r * columns + column))
                {
                    continue;
                }
                self.state[next as usize] = REACHED;
                stack.push(next as usize);
            }
        }
    }

    /// Whether a reached cell among the 8 around `cell` sees p along a segment with
    /// `radius_m` of clearance (for a free vertex in a cell that is not passable).
    fn neighbours_reaching(&self, world: &World, cell: usize, p: Point, radius_m: f64) -> bool {
        let (row, column) = (
            (cell / self.columns) as isize,
            (cell % self.columns) as isize,
        );
        (-1..=1).any(|dr| {
            (-1..=1).any(|dc| {
                let (c, r) = (column + dc, row + dr);
                c >= 0
                    && r >= 0
                    && c < self.columns as isize
                    && r < self.rows as isize
                    && self.state[r as usize * self.columns + c as usize] == REACHED
                    && world.segment_free(self.centre(c as usize, r as usize), p, radius_m)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use trisearch_world::Polygon;

    const RADIUS_M: f64 = 0.25;
    const TOLERANCE_M: f64 = 0.3;

    /// The margin `run` passes for the Pioneer's radius.
    fn run_margin_m(radius_m: f64) -> f64 {
        trisearch_control::search::free_margin_m(radius_m)
            + crate::scheduler::run::GROUND_TRUTH_MARGIN_BAND_M
    }

    fn pose(x_m: f64, y_m: f64) -> Pose {
        Pose {
            x_m,
            y_m,
            heading_rad: 0.0,
        }
    }

    fn polygon(points: &[(f64, f64)]) -> Polygon {
        Polygon {
            vertices: points.iter().map(|&(x, y)| Point::new(x, y)).collect(),
        }
    }

    fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Obstacle {
        Obstacle::Polygon(polygon(&[(x0, y0), (x1, y0), (x1, y1), (x0, y1)]))
    }

    /// Room A (x in 0..6) and room B (x in 6.2..12.2), 6 m high, split by a 0.2 m wall with
    /// a door of `door_m` centred at y = 3; one robot in room A.
    fn two_rooms(door_m: f64, obstacles: Vec<Obstacle>) -> World {
        let (lo, hi) = (3.0 - door_m / 2.0, 3.0 + door_m / 2.0);
        let region = polygon(&[
            (0.0, 0.0),
            (6.0, 0.0),
            (6.0, lo),
            (6.2, lo),
            (6.2, 0.0),
            (12.2, 0.0),
            (12.2, 6.0),
            (6.2, 6.0),
            (6.2, hi),
            (6.0, hi),
            (6.0, 6.0),
            (0.0, 6.0),
        ]);
        World::from_geometry("two-rooms", region, obstacles, vec![pose(2.0, 3.0)])
    }

    /// Side 1.5 m, rows at y = 1.3 + k·1.299: no row runs through the door (2.5..3.5).
    fn two_rooms_grid() -> Grid {
        Grid::new(Point::new(0.6, 1.3), 0.0, 1.5)
    }

    /// Every vertex with clearance ≥ margin for which `keep` holds, sorted.
    fn free_vertices(
        world: &World,
        grid: &Grid,
        margin_m: f64,
        keep: impl Fn(Point) -> bool,
    ) -> Vec<VertexIndex> {
        candidate_vertices(grid, world)
            .into_iter()
            .filter(|&v| world.clearance(grid.point(v)) >= margin_m && keep(grid.point(v)))
            .collect()
    }

    fn truth_vertices(truth: &VertexTruth) -> Vec<VertexIndex> {
        truth.visits.keys().copied().collect()
    }

    fn in_room_a(p: Point) -> bool {
        p.x < 6.0
    }

    fn in_room_b(p: Point) -> bool {
        p.x > 6.2
    }

    #[test]
    fn the_run_margin_keeps_every_free_vertex_in_a_passable_cell() {
        // A vertex with clearance ≥ margin has its cell centre within half a diagonal, so
        // with this the centre clears radius + slack and the vertex is judged by its cell.
        for radius_m in [0.1, 0.2, 0.25, 0.4, 1.0] {
            assert!(
                run_margin_m(radius_m)
                    >= radius_m + PASSAGE_SLACK_M + PASSAGE_CELL_M * FRAC_1_SQRT_2,
                "radius {radius_m}"
            );
        }
    }

    #[test]
    fn a_room_behind_a_door_narrower_than_a_grid_side_is_reachable() {
        let world = two_rooms(1.0, Vec::new());
        let grid = two_rooms_grid();
        let margin_m = run_margin_m(RADIUS_M);
        // No lattice edge from room A to room B is drivable: a search along lattice edges
        // would never leave room A.
        let candidates = candidate_vertices(&grid, &world);
        let mut crossing_edges = 0;
        for &v in &candidates {
            for n in v.neighbours() {
                let (a, b) = (grid.point(v), grid.point(n));
                if in_room_a(a) && in_room_b(b) {
                    crossing_edges += 1;
                    assert!(!world.segment_free(a, b, RADIUS_M), "{v:?} -> {n:?}");
                }
            }
        }
        assert!(crossing_edges > 0);

        let truth = VertexTruth::new(&world, &grid, margin_m, RADIUS_M, TOLERANCE_M);
        let in_b = free_vertices(&world, &grid, margin_m, in_room_b);
        assert!(in_b.len() >= 8, "{in_b:?}");
        assert!(!free_vertices(&world, &grid, margin_m, in_room_a).is_empty());
        assert_eq!(
            truth_vertices(&truth),
            free_vertices(&world, &grid, margin_m, |_| true)
        );
    }

    #[test]
    fn a_door_narrower_than_the_robot_with_slack_blocks() {
        let grid = two_rooms_grid();
        let margin_m = run_margin_m(RADIUS_M);
        let limit_m = 2.0 * (RADIUS_M + PASSAGE_SLACK_M);
        for door_m in [limit_m - 0.01, 0.5] {
            let world = two_rooms(door_m, Vec::new());
            let truth = VertexTruth::new(&world, &grid, margin_m, RADIUS_M, TOLERANCE_M);
            assert_eq!(
                truth_vertices(&truth),
                free_vertices(&world, &grid, margin_m, in_room_a),
                "door {door_m} m"
            );
        }
        // Wider than the limit by a cell diagonal: always found passable.
        let door_m = limit_m + PASSAGE_CELL_M * 2f64.sqrt();
        let world = two_rooms(door_m, Vec::new());
        let truth = VertexTruth::new(&world, &grid, margin_m, RADIUS_M, TOLERANCE_M);
        assert_eq!(
            truth_vertices(&truth),
            free_vertices(&world, &grid, margin_m, |_| true),
            "door {door_m} m"
        );
    }

    #[test]
    fn a_sealed_room_is_left_out() {
        // An obstacle plugging the door seals room B off.
        let world = two_rooms(1.0, vec![rectangle(5.9, 2.4, 6.3, 3.6)]);
        let grid = two_rooms_grid();
        let margin_m = run_margin_m(RADIUS_M);
        let truth = VertexTruth::new(&world, &grid, margin_m, RADIUS_M, TOLERANCE_M);
        assert!(!free_vertices(&world, &grid, margin_m, in_room_b).is_empty());
        assert_eq!(
            truth_vertices(&truth),
            free_vertices(&world, &grid, margin_m, in_room_a)
        );
    }

    /// A 12 m square room with a closed pen of four 0.2 m bars around (4..9)².
    fn pen_world(robots: Vec<Pose>) -> World {
        let bars = vec![
            rectangle(4.0, 4.0, 9.0, 4.2),
            rectangle(8.8, 4.0, 9.0, 9.0),
            rectangle(4.0, 8.8, 9.0, 9.0),
            rectangle(4.0, 4.0, 4.2, 9.0),
        ];
        let region = polygon(&[(0.0, 0.0), (12.0, 0.0), (12.0, 12.0), (0.0, 12.0)]);
        World::from_geometry("pen", region, bars, robots)
    }

    #[test]
    fn a_ring_of_obstacles_seals_its_inside_unless_a_robot_starts_there() {
        let grid = Grid::new(Point::new(0.3, 0.2), 0.35, 1.5);
        let margin_m = run_margin_m(RADIUS_M);
        let in_pen = |p: Point| (4.2..8.8).contains(&p.x) && (4.2..8.8).contains(&p.y);
        let outside = free_vertices(&pen_world(Vec::new()), &grid, margin_m, |p| !in_pen(p));
        let inside = free_vertices(&pen_world(Vec::new()), &grid, margin_m, in_pen);
        assert!(inside.len() >= 4, "{inside:?}");

        let world = pen_world(vec![pose(1.5, 1.5)]);
        let truth = VertexTruth::new(&world, &grid, margin_m, RADIUS_M, TOLERANCE_M);
        assert_eq!(truth_vertices(&truth), outside);

        // The fill starts from every robot: one inside the pen adds the pen.
        let world = pen_world(vec![pose(1.5, 1.5), pose(6.5, 6.5)]);
        let truth = VertexTruth::new(&world, &grid, margin_m, RADIUS_M, TOLERANCE_M);
        let mut both = [outside, inside].concat();
        both.sort();
        assert_eq!(truth_vertices(&truth), both);
    }

    fn square_room(robots: Vec<Pose>) -> World {
        let region = polygon(&[(0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)]);
        World::from_geometry("square", region, Vec::new(), robots)
    }

    #[test]
    fn a_vertex_closer_than_the_margin_to_a_wall_is_left_out() {
        let world = square_room(vec![pose(3.0, 3.0)]);
        // Vertex (0, 0) lies 0.4 m from the left wall: a robot can drive there, but the
        // margin (0.5 m) leaves it out; vertex (1, 0) at 1.9 m is in.
        let grid = Grid::new(Point::new(0.4, 3.0), 0.0, 1.5);
        let margin_m = run_margin_m(RADIUS_M);
        let near = VertexIndex::new(0, 0);
        let mut passage = Passage::new(&world, RADIUS_M);
        passage.flood_from(&world);
        let cell = passage.cell_of(grid.point(near));
        assert_eq!(cell.map(|c| passage.state[c]), Some(REACHED));
        let truth = VertexTruth::new(&world, &grid, margin_m, RADIUS_M, TOLERANCE_M);
        assert!(!truth.visits.contains_key(&near));
        assert!(truth.visits.contains_key(&VertexIndex::new(1, 0)));
        assert_eq!(
            truth_vertices(&truth),
            free_vertices(&world, &grid, margin_m, |_| true)
        );
    }

    #[test]
    fn with_a_small_margin_a_vertex_counts_when_the_robot_fits_on_it() {
        let world = square_room(vec![pose(3.0, 3.0)]);
        // 0.27 m from the wall: not a passable cell (0.29 m needed), but the robot fits.
        let fits = Grid::new(Point::new(0.27, 3.0), 0.0, 1.5);
        let truth = VertexTruth::new(&world, &fits, RADIUS_M, RADIUS_M, TOLERANCE_M);
        assert!(truth.visits.contains_key(&VertexIndex::new(0, 0)));
        // 0.2 m from the wall: clear of a 0.15 m margin, but the robot does not fit.
        let tight = Grid::new(Point::new(0.2, 3.0), 0.0, 1.5);
        let truth = VertexTruth::new(&world, &tight, 0.15, RADIUS_M, TOLERANCE_M);
        assert!(!truth.visits.contains_key(&VertexIndex::new(0, 0)));
        assert!(truth.visits.contains_key(&VertexIndex::new(1, 0)));
    }

    #[test]
    fn a_robot_started_near_a_wall_still_seeds_the_fill() {
        // 0.26 m from the wall: inside the radius + slack band, so its cell is blocked.
        let world = square_room(vec![pose(0.26, 3.0)]);
        let grid = Grid::new(Point::new(0.9, 0.8), 0.2, 1.5);
        let margin_m = run_margin_m(RADIUS_M);
        let passage = Passage::new(&world, RADIUS_M);
        let start = passage.cell_of(Point::new(0.26, 3.0));
        assert_eq!(start.map(|c| passage.state[c]), Some(BLOCKED));
        let truth = VertexTruth::new(&world, &grid, margin_m, RADIUS_M, TOLERANCE_M);
        let all = free_vertices(&world, &grid, margin_m, |_| true);
        assert!(all.len() >= 9);
        assert_eq!(truth_vertices(&truth), all);
    }

    #[test]
    fn the_raster_applies_the_clearance_rule_exactly_at_every_cell_centre() {
        // Slanted walls, a polygon obstacle across the region's edge, overlapping obstacles
        // and a circle.
        let region = polygon(&[
            (0.0, 0.0),
            (7.0, 0.6),
            (9.5, 3.1),
            (6.3, 7.7),
            (3.1, 5.2),
            (0.4, 6.9),
        ]);
        let obstacles = vec![
            Obstacle::Polygon(polygon(&[(6.5, -0.5), (7.5, -0.2), (7.3, 1.7)])),
            rectangle(2.0, 2.0, 3.1, 2.6),
            rectangle(2.8, 2.3, 3.5, 3.9),
            Obstacle::Circle {
                center: Point::new(6.1, 3.9),
                radius_m: 0.8,
            },
        ];
        let world = World::from_geometry("mixed", region, obstacles, vec![pose(1.0, 1.0)]);
        let passage = Passage::new(&world, RADIUS_M);
        let need_m = RADIUS_M + PASSAGE_SLACK_M;
        assert_eq!(passage.need_m, need_m);
        let mut passable = 0;
        for row in 0..passage.rows {
            for column in 0..passage.columns {
                let centre = passage.centre(column, row);
                let expected = world.clearance(centre) >= need_m;
                let state = passage.state[row * passage.columns + column];
                assert_eq!(
                    state == PASSABLE,
                    expected,
                    "cell ({column}, {row}) {centre:?}"
                );
                passable += usize::from(expected);
            }
        }
        assert!(passable > 5_000, "{passable}");
    }

    #[test]
    fn the_fill_does_not_cut_corners() {
        // A hand-made 3 × 2 raster: the start's cell (0, 0) touches (1, 1) only at a corner.
        let world = square_room(vec![pose(0.025, 0.025)]);
        let raster = |state: Vec<u8>| Passage {
            origin: Point::origin(),
            cell_m: PASSAGE_CELL_M,
            columns: 3,
            rows: 2,
            need_m: RADIUS_M + PASSAGE_SLACK_M,
            state,
        };
        let mut passage = raster(vec![
            PASSABLE, BLOCKED, BLOCKED, BLOCKED, PASSABLE, PASSABLE,
        ]);
        passage.flood_from(&world);
        assert_eq!(
            passage.state,
            [REACHED, BLOCKED, BLOCKED, BLOCKED, PASSABLE, PASSABLE]
        );
        // With a cell beside the diagonal passable, the robot gets round the corner.
        let mut passage = raster(vec![
            PASSABLE, PASSABLE, BLOCKED, BLOCKED, PASSABLE, PASSABLE,
        ]);
        passage.flood_from(&world);
        assert_eq!(
            passage.state,
            [REACHED, REACHED, BLOCKED, BLOCKED, REACHED, REACHED]
        );
    }

    #[test]
    fn the_vertex_set_is_deterministic() {
        let world = two_rooms(1.0, vec![rectangle(2.5, 1.0, 3.5, 2.0)]);
        let grid = Grid::new(Point::new(0.1, 0.2), 0.7, 1.5);
        let margin_m = run_margin_m(RADIUS_M);
        let first = VertexTruth::new(&world, &grid, margin_m, RADIUS_M, TOLERANCE_M);
        let second = VertexTruth::new(&world, &grid, margin_m, RADIUS_M, TOLERANCE_M);
        assert_eq!(truth_vertices(&first), truth_vertices(&second));
        assert!(first.total() > 10);
    }
}
