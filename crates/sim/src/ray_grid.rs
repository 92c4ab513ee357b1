//! Fast exact ray casts for the sonar: walls and obstacles bucketed once into a uniform grid,
//! robots found through a grid of their positions rebuilt each tick, and exact f64
//! ray–segment and ray–disc tests on the few candidates near each robot.
//!
//! Why not rapier's query pipeline: each of its ray casts is a generic BVH traversal over
//! every collider with a filter callback per leaf, about 0.8 µs a ray with a thousand robots;
//! sixteen per robot would cost 13 ms a tick on their own, twice the budget. Gathering the
//! candidates once per robot and testing them directly costs a fraction of that and returns
//! the same distances (a test cross-checks it against rapier's casts).

use trisearch_world::{Obstacle, Point, Polygon, World};

use crate::neighbour_grid::NeighbourGrid;

/// Static geometry cells, metres: small enough that a robot's sonar box touches a few
/// dozen cells, large enough that an edge spans few.
const STATIC_CELL_M: f64 = 2.5;
/// The most static cells along one axis.
const MAX_STATIC_CELLS_PER_AXIS: usize = 1024;

#[derive(Debug, Clone, Copy)]
struct Segment {
    a: [f64; 2],
    b: [f64; 2],
}

#[derive(Debug, Clone, Copy)]
struct Disc {
    c: [f64; 2],
    r: f64,
}

/// A primitive in the static grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Item {
    Segment(u32),
    Disc(u32),
}

/// The walls and obstacles in a uniform grid.
#[derive(Debug, Clone)]
pub struct StaticGrid {
    segments: Vec<Segment>,
    discs: Vec<Disc>,
    origin: [f64; 2],
    cell_m: f64,
    nx: usize,
    ny: usize,
    starts: Vec<u32>,
    items: Vec<Item>,
}

fn edges(polygon: &Polygon) -> impl Iterator<Item = Segment> + '_ {
    let n = polygon.vertices.len();
    (0..n).map(move |i| {
        let (a, b) = (polygon.vertices[i], polygon.vertices[(i + 1) % n]);
        Segment {
            a: [a.x, a.y],
            b: [b.x, b.y],
        }
    })
}

impl StaticGrid {
    /// The grid of a world's region boundary and obstacles.
    pub fn new(world: &World) -> StaticGrid {
        let mut segments: Vec<Segment> = edges(&world.region).collect();
        let mut discs = Vec::new();
        for obstacle in &world.obstacles {
            match obstacle {
                Obstacle::Polygon(p) => segments.extend(edges(p)),
                Obstacle::Circle { center, radius_m } => discs.push(Disc {
                    c: [center.x, center.y],
                    r: *radius_m,
                }),
            }
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        let mut grow = |x: f64, y: f64| {
            lo = [lo[0].min(x), lo[1].min(y)];
            hi = [hi[0].max(x), hi[1].max(y)];
        };
        for s in &segments {
            grow(s.a[0], s.a[1]);
            grow(s.b[0], s.b[1]);
        }
        for d in &discs {
            grow(d.c[0] - d.r, d.c[1] - d.r);
            grow(d.c[0] + d.r, d.c[1] + d.r);
        }
        if !(lo[0].is_finite() && lo[1].is_finite() && hi[0].is_finite() && hi[1].is_finite()) {
            lo = [0.0; 2];
            hi = [0.0; 2];
        }
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let cell_m = STATIC_CELL_M.max(extent / MAX_STATIC_CELLS_PER_AXIS as f64);
        let nx = ((hi[0] - lo[0]) / cell_m) as usize + 1;
        let ny = ((hi[1] - lo[1]) / cell_m) as usize + 1;
        let mut grid = StaticGrid {
            segments,
            discs,
            origin: lo,
            cell_m,
            nx,
            ny,
            starts: Vec::new(),
            items: Vec::new(),
        };
        grid.bucket();
        grid
    }

    /// The cells overlapped by a box, as inclusive index ranges, or None when it misses.
    fn cells(&self, lo: [f64; 2], hi: [f64; 2]) -> Option<([usize; 2], [usize; 2])> {
        let index = |v: f64, o: f64, n: usize| {
            (((v - o) / self.cell_m).floor().max(0.0) as usize).min(n - 1)
        };
        if hi[0] < self.origin[0]
            || hi[1] < self.origin[1]
            || lo[0] > self.origin[0] + self.cell_m * self.nx as f64
            || lo[1] > self.origin[1] + self.cell_m * self.ny as f64
        {
            return None;
        }
        Some((
            [
                index(lo[0], self.origin[0], self.nx),
                index(lo[1], self.origin[1], self.ny),
            ],
            [
                index(hi[0], self.origin[0], self.nx),
                index(hi[1], self.origin[1], self.ny),
            ],
        ))
    }

    fn item_box(&self, item: Item) -> ([f64; 2], [f64; 2]) {
        match item {
            Item::Segment(i) => {
                let s = self.segments[i as usize];
                (
                    [s.a[0].min(s.b[0]), s.a[1].min(s.b[1])],
                    [s.a[0].max(s.b[0]), s.a[1].max(s.b[1])],
                )
            }
            Item::Disc(i) => {
                let d = self.discs[i as usize];
                ([d.c[0] - d.r, d.c[1] - d.r], [d.c[0] + d.r, d.c[1] + d.r])
            }
        }
    }

    /// Buckets every primitive into the cells its bounding box overlaps (a counting sort).
    fn bucket(&mut self) {
        let all: Vec<Item> = (0..self.segments.len() as u32)
            .map(Item::Segment)
            .chain((0..self.discs.len() as u32).map(Item::Disc))
            .collect();
        let cells = self.nx * self.ny;
        let mut counts = vec![0u32; cells + 1];
        for &item in &all {
            let (lo, hi) = self.item_box(item);
            if let Some((a, b)) = self.cells(lo, hi) {
                for y in a[1]..=b[1] {
                    for x in a[0]..=b[0] {
                        counts[y * self.nx + x + 1] += 1;
                    }
                }
            }
        }
        for c in 0..cells {
            counts[c + 1] += counts[c];
        }
        let mut fill = counts.clone();
        let mut items = vec![Item::Segment(0); counts[cells] as usize];
        for &item in &all {
            let (lo, hi) = self.item_box(item);
            if let Some((a, b)) = self.cells(lo, hi) {
                for y in a[1]..=b[1] {
                    for x in a[0]..=b[0] {
                        let slot = &mut fill[y * self.nx + x];
                        items[*slot as usize] = item;
                        *slot += 1;
                    }
                }
            }
        }
        self.starts = counts;
        self.items = items;
    }

    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    pub fn disc_count(&self) -> usize {
        self.discs.len()
    }
}

/// Per-robot candidate lists, reused from robot to robot.
#[derive(Debug, Clone, Default)]
pub struct RayCandidates {
    segments: Vec<Segment>,
    discs: Vec<Disc>,
    /// Stamp per static primitive: the query that last gathered it, to skip duplicates from
    /// neighbouring cells.
    segment_stamp: Vec<u32>,
    disc_stamp: Vec<u32>,
    stamp: u32,
    robots: Vec<u32>,
}

impl RayCandidates {
    /// Gathers everything that rays from the surface of a robot of radius `radius_m` at
    /// `centre`, no longer than `max_m`, could hit: walls, obstacles and the other robots
    /// (discs of radius `radius_m` at `positions`, found with `robot_grid`, built with a cell
    /// of at least `max_m + 2·radius_m`).
    #[allow(clippy::too_many_arguments)]
    pub fn gather(
        &mut self,
        grid: &StaticGrid,
        robot_grid: &NeighbourGrid,
        robot: usize,
        positions: &[Point],
        radius_m: f64,
        max_m: f64,
    ) {
        self.segments.clear();
        self.discs.clear();
        if self.segment_stamp.len() != grid.segments.len() {
            self.segment_stamp = vec![0; grid.segments.len()];
            self.disc_stamp = vec![0; grid.discs.len()];
            self.stamp = 0;
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.segment_stamp.fill(0);
            self.disc_stamp.fill(0);
            self.stamp = 1;
        }
        let Some(&centre) = positions.get(robot) else {
            return;
        };
        let reach_m = radius_m + max_m;
        let reach2_m2 = reach_m * reach_m;
        let (cx, cy) = (centre.x, centre.y);
        if let Some((a, b)) = grid.cells([cx - reach_m, cy - reach_m], [cx + reach_m, cy + reach_m])
        {
            for y in a[1]..=b[1] {
                for x in a[0]..=b[0] {
                    let c = y * grid.nx + x;
                    for &item in &grid.items[grid.starts[c] as usize..grid.starts[c + 1] as usize] {
                        match item {
                            Item::Segment(i) => {
                                let stamp = &mut self.segment_stamp[i as usize];
                                if *stamp != self.stamp {
                                    *stamp = self.stamp;
                                    let s = grid.segments[i as usize];
                                    if point_segment_distance2([cx, cy], s) <= reach2_m2 {
                                        self.segments.push(s);
                                    }
                                }
                            }
                            Item::Disc(i) => {
                                let stamp = &mut self.disc_stamp[i as usize];
                                if *stamp != self.stamp {
                                    *stamp = self.stamp;
                                    let d = grid.discs[i as usize];
                                    let (dx, dy) = (d.c[0] - cx, d.c[1] - cy);
                                    let r = reach_m + d.r;
                                    if dx * dx + dy * dy <= r * r {
                                        self.discs.push(d);
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        robot_grid.within(robot, reach_m + radius_m, positions, &mut self.robots);
        for &j in &self.robots {
            let p = positions[j as usize];
            self.discs.push(Disc {
                c: [p.x, p.y],
                r: radius_m,
            });
        }
    }

    /// Distance from `origin` along the unit vector `dir` to the nearest gathered surface,
    /// if one lies within `max_m`. A ray starting inside a disc hits at 0, as a solid cast.
    pub fn cast(&self, origin: [f64; 2], dir: [f64; 2], max_m: f64) -> Option<f64> {
        let mut best = max_m;
        let mut hit = false;
        for s in &self.segments {
            if let Some(t) = ray_segment(origin, dir, s)
                && t <= best
            {
                best = t;
                hit = true;
            }
        }
        for d in &self.discs {
            if let Some(t) = ray_disc(origin, dir, d)
                && t <= best
            {
                best = t;
                hit = true;
            }
        }
        hit.then_some(best)
    }
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn ray_segment(o: [f64; 2], d: [f64; 2], s: &Segment) -> Option<f64> {
    let e = [s.b[0] - s.a[0], s.b[1] - s.a[1]];
    let denom = cross(d, e);
    if denom == 0.0 {
        // Parallel: a ray grazing along an edge meets its corner edges instead.
        return None;
    }
    let ao = [s.a[0] - o[0], s.a[1] - o[1]];
    let t = cross(ao, e) / denom;
    let u = cross(ao, d) / denom;
    (t >= 0.0 && (0.0..=1.0).contains(&u)).then_some(t)
}

fn ray_disc(o: [f64; 2], d: [f64; 2], disc: &Disc) -> Option<f64> {
    let f = [o[0] - disc.c[0], o[1] - disc.c[1]];
    let c = f[0] * f[0] + f[1] * f[1] - disc.r * disc.r;
    if c <= 0.0 {
        return Some(0.0);
    }
    let b = f[0] * d[0] + f[1] * d[1];
    if b >= 0.0 {
        return None;
    }
    let disc2 = b * b - c;
    (disc2 >= 0.0).then(|| -b - disc2.sqrt())
}

/// Squared distance from a point to a segment.
fn point_segment_distance2(p: [f64; 2], s: Segment) -> f64 {
    let e = [s.b[0] - s.a[0], s.b[1] - s.a[1]];
    let len2 = e[0] * e[0] + e[1] * e[1];
    let t = if len2 > 0.0 {
        (((p[0] - s.a[0]) * e[0] + (p[1] - s.a[1]) * e[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (dx, dy) = (s.a[0] + t * e[0] - p[0], s.a[1] + t * e[1] - p[1]);
    dx * dx + dy * dy
}
