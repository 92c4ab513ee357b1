//! `trisearch`'s metric navigation layer: a robot-private raster of its own sonar hits,
//! inflated by the robot's radius and a little, on which it plans the way to the nearest
//! unvisited vertex and checks that a vertex it saw (through a door, past a corner) can be
//! driven to.
//!
//! Why: the paper moves between vertices in straight lines, and the map graph knows only
//! lattice edges. Where doors and passages are narrower than a grid side (the Stage
//! hospital: 1 m doors, 1.5 m side), no lattice edge passes through them, so rooms behind
//! them are never reached. A real robot plans on what its sonar has shown; so does this
//! one. Space never seen counts as passable (optimistic planning): a wall found on the
//! way shows up in the raster and the next re-plan goes around it.
//!
//! The shared map stays the paper's topological one; this raster is never sent.
//!
//! Planning cost (docs/benchmarks.md, "Controller cost"): each search is an A* toward the
//! goals over a dense window of the raster (`goal_bound`), which finds exactly the ways
//! the Dijkstra search it replaced found (`same_as_dijkstra` checks it), and a search that
//! found no goal is not repeated while nothing it depends on changed (`unreachable_memo`);
//! asked again toward the same goals, a search first floods from the goals, which finds a
//! walled-off pocket in a few cells (`Search::goals_walled_in`).

use std::cell::RefCell;
use std::collections::BTreeMap;

use nalgebra::Point2;
use trisearch_lattice::raster::{EIGHT_MOVES, cuts_corner};

use crate::search::bucket_queue::BucketQueue;
use driven::RecentWay;
use goal_bound::GoalBound;
use route_memo::{RouteKey, RouteMemo};
use unreachable_memo::{Query, UnreachableMemo};

mod driven;
mod goal_bound;
mod route_memo;
#[cfg(test)]
mod same_as_dijkstra;
mod unreachable_memo;

/// Side of a raster cell. Small enough that a 1 m door keeps a passable lane for a
/// 0.25 m robot (the inflated jambs leave 0.4 m), large enough that a search over a
/// 40 × 18 m floor stays within a few milliseconds.
pub const CELL_M: f64 = 0.1;
/// Cells per chunk side (chunks are allocated where hits land).
const CHUNK: i32 = 32;
/// Planning window beyond the hits, the robot and the goals.
const WINDOW_MARGIN_M: f64 = 1.0;
/// The planning window reaches at most this many cells from the robot each way (51.2 m:
/// every shipped world fits from any start). The window is dense, so without a cap a
/// belief gone far astray (odometry noise × 10⁹) would size it by the distance between
/// the robot's hits and its estimate, not by the world, and overflow or abort.
pub const MAX_WINDOW_REACH_CELLS: i32 = 512;
/// Most raster chunks kept (2 KiB each: 8 MiB, the walls within ~200 m of a robot). Past
/// it the chunks farthest from the newest hit are forgotten: memory is bounded whatever
/// the robot believes, and what it forgets is what it is least likely to plan through.
pub const MAX_CHUNKS: usize = 4096;
/// Largest inflation radius, metres (the largest robot radius a world may give).
const MAX_INFLATE_M: f64 = 5.0;
/// Cost units of a straight and a diagonal step (≈ 10 × √2).
const STEP: u32 = 10;
const DIAGONAL: u32 = 14;

type Cell = (i32, i32);

fn cell_of(p: Point2<f64>) -> Cell {
    (floor_cell(p.x / CELL_M), floor_cell(p.y / CELL_M))
}

/// `q.floor().clamp(-1e8, 1e8) as i32` (NaN gives 0), without the libm call `floor` is on
/// this target (it ran in every sample of the smoothing's line tests). The bounds are
/// integers, so clamping first and flooring after is the same; truncation toward zero is
/// one too high exactly for negative non-integers.
fn floor_cell(q: f64) -> i32 {
    let q = q.clamp(-1e8, 1e8);
    let t = q as i32;
    if f64::from(t) > q { t - 1 } else { t }
}

fn centre(c: Cell) -> Point2<f64> {
    Point2::new(
        (f64::from(c.0) + 0.5) * CELL_M,
        (f64::from(c.1) + 0.5) * CELL_M,
    )
}

/// The inflated hit raster: per cell, how many recorded hits lie within the inflation
/// radius of its centre (a cell is blocked when some do), and the way the robot drove
/// lately, which a way is looked for over only when the hits alone show none.
#[derive(Debug, Clone)]
pub struct NavMap {
    inflate_m: f64,
    chunks: BTreeMap<Cell, Box<[u16]>>,
    recent_way: RecentWay,
    /// Bounding box of the cells ever stamped.
    bounds: Option<(Cell, Cell)>,
    /// Counts the changes of what a search sees: a cell turning blocked or free, the
    /// bounds growing or chunks forgotten.
    version: u64,
    unreachable: RefCell<UnreachableMemo>,
    last_route: RefCell<RouteMemo>,
}

/// A way to a goal: waypoints after the start (the last one the goal itself) and the
/// length driven along them.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    pub goal: usize,
    pub waypoints: Vec<Point2<f64>>,
    pub length_m: f64,
}

impl NavMap {
    /// A raster whose hits block every cell centre closer than `inflate_m`.
    pub fn new(inflate_m: f64) -> NavMap {
        NavMap {
            // NaN goes to 0 too; the cap keeps the stamp's square loop small.
            inflate_m: inflate_m.clamp(0.0, MAX_INFLATE_M).max(0.0),
            chunks: BTreeMap::new(),
            recent_way: RecentWay::default(),
            bounds: None,
            version: 0,
            unreachable: RefCell::new(UnreachableMemo::default()),
            last_route: RefCell::new(RouteMemo::default()),
        }
    }

    /// Adds (`delta` = 1) or removes (`delta` = -1) one hit.
    pub fn stamp(&mut self, hit: Point2<f64>, delta: i32) {
        if !(hit.x.is_finite() && hit.y.is_finite()) {
            return;
        }
        let reach = (self.inflate_m / CELL_M).ceil() as i32 + 1;
        let c = cell_of(hit);
        let inflate_m = self.inflate_m;
        let NavMap {
            chunks,
            bounds,
            version,
            ..
        } = self;
        // The chunk of the last cell, looked up again only when the chunk changes: a
        // stamp covers up to a hundred cells in a few chunks.
        let mut current: Option<(Cell, &mut Box<[u16]>)> = None;
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                let cell = (c.0 + dx, c.1 + dy);
                if (centre(cell) - hit).norm() > inflate_m {
                    continue;
                }
                let key = (cell.0.div_euclid(CHUNK), cell.1.div_euclid(CHUNK));
                if current.as_ref().is_none_or(|(k, _)| *k != key) {
                    current = None;
                    if !chunks.contains_key(&key) {
                        if delta < 0 {
                            // A hit whose chunk was forgotten: nothing to remove.
                            continue;
                        }
                        make_room(chunks, bounds, version, key);
                    }
                    let chunk = chunks
                        .entry(key)
                        .or_insert_with(|| vec![0u16; (CHUNK * CHUNK) as usize].into_boxed_slice());
                    current = Some((key, chunk));
                }
                let Some((_, chunk)) = current.as_mut() else {
                    continue;
                };
                let k = (cell.1.rem_euclid(CHUNK) * CHUNK + cell.0.rem_euclid(CHUNK)) as usize;
                let was_blocked = chunk[k] > 0;
                chunk[k] = if delta >= 0 {
                    chunk[k].saturating_add(1)
                } else {
                    chunk[k].saturating_sub(1)
                };
                let grown = Some(match *bounds {
                    None => (cell, cell),
                    Some((lo, hi)) => (
                        (lo.0.min(cell.0), lo.1.min(cell.1)),
                        (hi.0.max(cell.0), hi.1.max(cell.1)),
                    ),
                });
                if was_blocked != (chunk[k] > 0) || grown != *bounds {
                    *version += 1;
                }
                *bounds = grown;
            }
        }
    }

    /// The robot's centre is at `p` (the hits' frame) at `tick`: the way it drove is a
    /// way out when the hits show none (see `driven`). Not a change a search on the hits
    /// sees, so the version stays.
    pub fn drive(&mut self, tick: u64, p: Point2<f64>) {
        self.recent_way.drive(tick, p);
    }

    /// Changes of what a search over the raster sees, so far.
    pub fn version(&self) -> u64 {
        self.version
    }

    /// Chunks held (for the memory bound's tests).
    pub fn chunk_count(&self) -> usize {
        self.chunks.len()
    }

    fn blocked_cell(&self, cell: Cell) -> bool {
        let key = (cell.0.div_euclid(CHUNK), cell.1.div_euclid(CHUNK));
        self.chunks.get(&key).is_some_and(|chunk| {
            chunk[(cell.1.rem_euclid(CHUNK) * CHUNK + cell.0.rem_euclid(CHUNK)) as usize] > 0
        })
    }

    /// The [`BLOCKED`] flags of the cells from `lo` to `hi` (corners included), row by
    /// row, with a blocked border one cell wide around them.
    fn blocked_window(&self, lo: Cell, hi: Cell) -> Vec<u8> {
        let stride = hi.0 - lo.0 + 3;
        let rows = hi.1 - lo.1 + 3;
        let mut blocked = vec![0u8; (stride as usize) * (rows as usize)];
        for y in 0..rows {
            blocked[(y * stride) as usize] = BLOCKED;
            blocked[(y * stride + stride - 1) as usize] = BLOCKED;
        }
        blocked[..stride as usize].fill(BLOCKED);
        blocked[((rows - 1) * stride) as usize..].fill(BLOCKED);
        // Chunk by chunk: cells outside every chunk were never stamped.
        let (k_lo, k_hi) = (
            (lo.0.div_euclid(CHUNK), lo.1.div_euclid(CHUNK)),
            (hi.0.div_euclid(CHUNK), hi.1.div_euclid(CHUNK)),
        );
        for kx in k_lo.0..=k_hi.0 {
            for (key, chunk) in self.chunks.range((kx, k_lo.1)..=(kx, k_hi.1)) {
                let (x0, y0) = (key.0 * CHUNK, key.1 * CHUNK);
                let (x_from, x_to) = (x0.max(lo.0), (x0 + CHUNK).min(hi.0 + 1));
                for cy in y0.max(lo.1)..(y0 + CHUNK).min(hi.1 + 1) {
                    let src = ((cy - y0) * CHUNK + x_from - x0) as usize;
                    let counts = &chunk[src..src + (x_to - x_from) as usize];
                    let dst = ((cy - lo.1 + 1) * stride + x_from - lo.0 + 1) as usize;
                    // A row at a time, so that the compiler can vectorise it.
                    for (flag, count) in blocked[dst..dst + counts.len()].iter_mut().zip(counts) {
                        *flag = BLOCKED * u8::from(*count > 0);
                    }
                }
            }
        }
        blocked
    }

    /// Whether a hit lies within the inflation radius of `p` (to a cell).
    pub fn blocked(&self, p: Point2<f64>) -> bool {
        self.blocked_cell(cell_of(p))
    }

    /// The nearest of `goals` along the raster from `start`, and the way there; None when
    /// none is reachable within `max_length_m`.
    pub fn nearest(
        &self,
        start: Point2<f64>,
        goals: &[Point2<f64>],
        max_length_m: f64,
    ) -> Option<Route> {
        self.nearest_by(start, goals, max_length_m, 0.0, |_| 0)
    }

    /// Among the goals at most `slack_m` farther along the raster than the nearest, the one
    /// with the lowest `rank` (then the nearer, then the lower index), and the way there.
    pub fn nearest_by(
        &self,
        start: Point2<f64>,
        goals: &[Point2<f64>],
        max_length_m: f64,
        slack_m: f64,
        rank: impl Fn(usize) -> u32,
    ) -> Option<Route> {
        let key = RouteKey::new(self.version, start, goals, max_length_m, slack_m, &rank);
        if let Some(route) = self.last_route.borrow().get(&key) {
            return Some(route);
        }
        let query = self.query(start, goals, max_length_m);
        if let Some((search, reached)) =
            self.on_hits(start, goals, max_length_m, Some(slack_m), query)
        {
            let route = best_route(&search, &reached, goals, &rank)?;
            self.last_route.borrow_mut().remember(key, route.clone());
            return Some(route);
        }
        // Not remembered: the way driven changes every tick, the version does not.
        let (search, reached) = self.over_the_way_driven(start, goals, max_length_m, slack_m)?;
        best_route(&search, &reached, goals, &rank)
    }

    /// A search on the hits alone: the goals reached (goal, window cell). One that reaches
    /// none is remembered and not run again while the raster is unchanged.
    fn on_hits(
        &self,
        start: Point2<f64>,
        goals: &[Point2<f64>],
        max_length_m: f64,
        slack_m: Option<f64>,
        query: Query,
    ) -> Option<(Search, Vec<(usize, usize)>)> {
        if self.known_unreachable(&query) {
            return None;
        }
        let mut search = self.search(start, goals, max_length_m, &query);
        let reached = search.run(max_length_m, slack_m);
        if reached.is_empty() {
            self.unreachable
                .borrow_mut()
                .remember(query, search.walls_only, search.flags);
            return None;
        }
        Some((search, reached))
    }

    /// The same search with the cells of the way driven lately open: the way the robot
    /// came in is a way out, whatever the hits say now.
    fn over_the_way_driven(
        &self,
        start: Point2<f64>,
        goals: &[Point2<f64>],
        max_length_m: f64,
        slack_m: f64,
    ) -> Option<(Search, Vec<(usize, usize)>)> {
        let mut search = Search::new(self, start, goals, max_length_m);
        if !search.open_all(self.recent_way.cells()) {
            return None;
        }
        let reached = search.run(max_length_m, Some(slack_m));
        (!reached.is_empty()).then_some((search, reached))
    }

    /// For every goal, whether it is reachable from `start` within `max_length_m`, on the
    /// hits alone: map making vouches for a vertex with what the sonar shows, and the way
    /// driven is only a way out for the planner.
    pub fn reachable(
        &self,
        start: Point2<f64>,
        goals: &[Point2<f64>],
        max_length_m: f64,
    ) -> Vec<bool> {
        let mut reached = vec![false; goals.len()];
        let query = self.query(start, goals, max_length_m);
        if let Some((_, found)) = self.on_hits(start, goals, max_length_m, None, query) {
            for (goal, _) in found {
                reached[goal] = true;
            }
        }
        reached
    }

    /// What decides whether a search from `start` reaches any of `goals`.
    fn query(&self, start: Point2<f64>, goals: &[Point2<f64>], max_length_m: f64) -> Query {
        Query {
            version: self.version,
            start: cell_of(start),
            goals: goals.iter().map(|g| cell_of(*g)).collect(),
            max_length_m,
            window: window(self.bounds, cell_of(start), goals, max_length_m),
        }
    }

    /// A search for `query`; it floods from the goals first when the last search that
    /// failed had the same goals (a vertex seen through a wall, asked for again and
    /// again), and only then: elsewhere the flood would mostly be spent in vain.
    fn search(
        &self,
        start: Point2<f64>,
        goals: &[Point2<f64>],
        max_length_m: f64,
        query: &Query,
    ) -> Search {
        let mut search = Search::new(self, start, goals, max_length_m);
        search.flood_first = self.unreachable.borrow().failed_toward(&query.goals);
        search
    }

    fn known_unreachable(&self, query: &Query) -> bool {
        let s = query.start;
        let escape = escape_cells(self.inflate_m);
        self.unreachable.borrow().knows(query, || {
            (-escape..=escape)
                .all(|dy| (-escape..=escape).all(|dx| !self.blocked_cell((s.0 + dx, s.1 + dy))))
        })
    }
}

/// Among the goals a search reached, the lowest (rank, cost, goal), and the way there.
fn best_route(
    search: &Search,
    reached: &[(usize, usize)],
    goals: &[Point2<f64>],
    rank: &impl Fn(usize) -> u32,
) -> Option<Route> {
    let &(goal, end) = reached
        .iter()
        .min_by_key(|(g, k)| (rank(*g), search.cost[*k], *g))?;
    Some(search.route(goals, goal, &search.chain(end), search.cost[end]))
}

/// Before a new chunk at `key` of a raster's `chunks`: at [`MAX_CHUNKS`], forgets the
/// quarter of the chunks farthest from it (a batch, so that the sort is paid once per
/// MAX_CHUNKS / 4 new chunks), and shrinks the bounds to the chunks kept.
fn make_room(
    chunks: &mut BTreeMap<Cell, Box<[u16]>>,
    bounds: &mut Option<(Cell, Cell)>,
    version: &mut u64,
    key: Cell,
) {
    if chunks.len() < MAX_CHUNKS {
        return;
    }
    let far = |k: &Cell| {
        let (dx, dy) = (i64::from(k.0 - key.0), i64::from(k.1 - key.1));
        dx * dx + dy * dy
    };
    let mut keys: Vec<Cell> = chunks.keys().copied().collect();
    // Farthest first; ties in key order, so forgetting stays deterministic.
    keys.sort_by_key(|k| (std::cmp::Reverse(far(k)), *k));
    for k in keys.iter().take(MAX_CHUNKS / 4) {
        chunks.remove(k);
    }
    *version += 1;
    *bounds = chunks.keys().fold(None, |bounds, k| {
        let (lo, hi) = (
            (k.0 * CHUNK, k.1 * CHUNK),
            (k.0 * CHUNK + CHUNK - 1, k.1 * CHUNK + CHUNK - 1),
        );
        Some(match bounds {
            None => (lo, hi),
            Some((a, b)) => (
                (a.0.min(lo.0), a.1.min(lo.1)),
                (b.0.max(hi.0), b.1.max(hi.1)),
            ),
        })
    });
}

/// The planning window's corners (cells): the hits' `bounds`, the start cell `s` and the
/// goals, plus a margin, but no farther from the start than a search of `max_length_m`
/// may go.
fn window(
    bounds: Option<(Cell, Cell)>,
    s: Cell,
    goals: &[Point2<f64>],
    max_length_m: f64,
) -> (Cell, Cell) {
    let margin = (WINDOW_MARGIN_M / CELL_M).ceil() as i32;
    let (mut lo, mut hi) = bounds.unwrap_or((s, s));
    for c in goals.iter().map(|p| cell_of(*p)).chain(std::iter::once(s)) {
        lo = (lo.0.min(c.0), lo.1.min(c.1));
        hi = (hi.0.max(c.0), hi.1.max(c.1));
    }
    // NaN and negative lengths give a window of the start's neighbours only.
    let reach = (max_length_m / CELL_M)
        .ceil()
        .clamp(0.0, f64::from(MAX_WINDOW_REACH_CELLS)) as i32
        + 1;
    (
        (
            (lo.0 - margin).max(s.0 - reach),
            (lo.1 - margin).max(s.1 - reach),
        ),
        (
            (hi.0 + margin).min(s.0 + reach),
            (hi.1 + margin).min(s.1 + reach),
        ),
    )
}

/// How many cells around its start a search opens each way (see [`Search::new`]).
fn escape_cells(inflate_m: f64) -> i32 {
    (inflate_m / CELL_M).ceil() as i32 + 1
}

/// A window cell's flags: blocked (the border around the window is too).
const BLOCKED: u8 = 1;
/// Popped by the search, with its final cost.
const CLOSED: u8 = 2;
/// Some goal lies in the cell (`Search::goal_at` says which).
const GOAL: u8 = 4;
/// Reached from a goal by [`Search::goals_walled_in`].
const FLOODED: u8 = 8;
/// Most cells [`Search::goals_walled_in`] floods before it gives up: a pocket around a
/// vertex seen through a wall is a few dozen.
const FLOOD_LIMIT: usize = 4096;

/// A raster move as steps of a window index (see [`Search::moves`]).
struct Move {
    step: isize,
    cost: u32,
    beside: [isize; 2],
    dxy: (i32, i32),
}

/// One A* search over a dense window of the raster; see [`Search::run`].
///
/// Cells are indexed row by row over the window and a one-cell blocked border around it
/// (so that a step never needs a bounds test); `xy` gives window coordinates.
struct Search {
    lo: Cell,
    width: i32,
    height: i32,
    /// Row length of the bordered window.
    stride: i32,
    flags: Vec<u8>,
    cost: Vec<u32>,
    bound: GoalBound,
    start: usize,
    start_point: Point2<f64>,
    /// Goal indices by window cell.
    goal_at: BTreeMap<usize, Vec<usize>>,
    /// After [`Search::run`]: the A* search ran and left no cell out for the length
    /// bound, so walls alone ended it and it popped its start's whole region.
    walls_only: bool,
    /// Whether [`Search::run`] tries [`Search::goals_walled_in`] first.
    flood_first: bool,
}

impl Search {
    /// The window: the hits, the start and the goals, plus a margin, but no farther from
    /// the start than the search may go.
    fn new(nav: &NavMap, start: Point2<f64>, goals: &[Point2<f64>], max_length_m: f64) -> Search {
        let s = cell_of(start);
        let (lo, hi) = window(nav.bounds, s, goals, max_length_m);
        let (width, height) = (hi.0 - lo.0 + 1, hi.1 - lo.1 + 1);
        let mut search = Search {
            lo,
            width,
            height,
            stride: width + 2,
            flags: nav.blocked_window(lo, hi),
            cost: vec![u32::MAX; ((width + 2) as usize) * ((height + 2) as usize)],
            bound: GoalBound::new(&[], STEP, DIAGONAL),
            start: 0,
            start_point: start,
            goal_at: BTreeMap::new(),
            walls_only: false,
            flood_first: false,
        };
        search.start = search.index(s.0 - lo.0, s.1 - lo.1);
        // A robot may stand closer to a wall than the inflation (pushed by another robot,
        // or a corner): the blocked cells right around it are passable so that it can
        // leave.
        let escape = escape_cells(nav.inflate_m);
        for dy in -escape..=escape {
            for dx in -escape..=escape {
                search.open(s.0 + dx - lo.0, s.1 + dy - lo.1);
            }
        }
        let mut goal_cells = Vec::new();
        for (i, g) in goals.iter().enumerate() {
            let (x, y) = (cell_of(*g).0 - lo.0, cell_of(*g).1 - lo.1);
            if search.inside(x, y) {
                let k = search.index(x, y);
                search.goal_at.entry(k).or_default().push(i);
                search.flags[k] |= GOAL;
                goal_cells.push((x, y));
                // Map making vouched for a goal vertex's clearance with the full margin;
                // hits smeared by odometry drift must not wall it in.
                search.open(x, y);
            }
        }
        search.bound = GoalBound::new(&goal_cells, STEP, DIAGONAL);
        search
    }

    fn inside(&self, x: i32, y: i32) -> bool {
        (0..self.width).contains(&x) && (0..self.height).contains(&y)
    }

    /// The index of window cell (x, y), from -1 to width (height) with the border.
    fn index(&self, x: i32, y: i32) -> usize {
        ((y + 1) * self.stride + x + 1) as usize
    }

    fn xy(&self, k: usize) -> (i32, i32) {
        ((k as i32) % self.stride - 1, (k as i32) / self.stride - 1)
    }

    /// Unblocks the given cells (window cells, outside the window ignored); whether any
    /// of them was blocked.
    fn open_all(&mut self, cells: impl IntoIterator<Item = Cell>) -> bool {
        let mut opened = false;
        for (x, y) in cells {
            let (x, y) = (x - self.lo.0, y - self.lo.1);
            opened |= !self.free(x, y) && self.inside(x, y);
            self.open(x, y);
        }
        opened
    }

    /// Unblocks window cell (x, y), if it is inside the window.
    fn open(&mut self, x: i32, y: i32) {
        if self.inside(x, y) {
            let k = self.index(x, y);
            self.flags[k] &= !BLOCKED;
        }
    }

    fn free(&self, x: i32, y: i32) -> bool {
        self.inside(x, y) && self.flags[self.index(x, y)] & BLOCKED == 0
    }

    /// The eight moves as index steps: the step, its cost, the steps to the two cells a
    /// diagonal move must not cut between (a straight move: its own step twice), and the
    /// move itself.
    fn moves(&self) -> [Move; 8] {
        EIGHT_MOVES.map(|(dx, dy)| {
            let (sx, sy) = (dx as isize, (dy * self.stride) as isize);
            let diagonal = dx != 0 && dy != 0;
            Move {
                step: sx + sy,
                cost: if diagonal { DIAGONAL } else { STEP },
                beside: if diagonal { [sx, sy] } else { [sx + sy; 2] },
                dxy: (dx, dy),
            }
        })
    }

    /// A* from the start toward the nearest goal, with the consistent [`GoalBound`]; returns
    /// the goals reached (goal index, window cell) in order of cost; with `slack_m`, only
    /// those within that much of the first.
    ///
    /// It finds what a Dijkstra search over the same window finds (the same goals at the
    /// same costs): it stops only once every cell whose cost plus bound is within the
    /// limit has been popped, each with its final cost, so [`Search::chain`] rebuilds the
    /// very way Dijkstra's parents gave. Only the cells no goal within the limit can be
    /// reached through are skipped: most of the window, when the goal is near.
    fn run(&mut self, max_length_m: f64, slack_m: Option<f64>) -> Vec<(usize, usize)> {
        let to_cost = |m: f64| (m / CELL_M * f64::from(STEP)).min(f64::from(u32::MAX - 1)) as u32;
        let mut max_cost = to_cost(max_length_m);
        let mut reached = Vec::new();
        if self.bound.is_empty() {
            return reached;
        }
        if self.flood_first && self.goals_walled_in() {
            return reached;
        }
        let moves = self.moves();
        let mut queue = BucketQueue::unordered(2 * DIAGONAL);
        self.cost[self.start] = 0;
        let (sx, sy) = self.xy(self.start);
        queue.push(self.bound.at(sx, sy), self.start as u32);
        let mut left_out = false;
        while let Some((f, k)) = queue.pop() {
            if f > max_cost {
                left_out = true;
                break;
            }
            let k = k as usize;
            if self.flags[k] & CLOSED != 0 {
                continue;
            }
            self.flags[k] |= CLOSED;
            let c = self.cost[k];
            if self.flags[k] & GOAL != 0
                && let Some(goals) = self.goal_at.get(&k)
            {
                if let Some(slack_m) = slack_m
                    && reached.is_empty()
                {
                    max_cost = max_cost.min(c.saturating_add(to_cost(slack_m)));
                }
                reached.extend(goals.iter().map(|g| (*g, k)));
            }
            let (x, y) = self.xy(k);
            for m in &moves {
                let nk = k.wrapping_add_signed(m.step);
                let nc = c + m.cost;
                if self.flags[nk] & BLOCKED != 0
                    || nc >= self.cost[nk]
                    || self.flags[k.wrapping_add_signed(m.beside[0])] & BLOCKED != 0
                    || self.flags[k.wrapping_add_signed(m.beside[1])] & BLOCKED != 0
                {
                    continue;
                }
                let nf = nc.saturating_add(self.bound.at(x + m.dxy.0, y + m.dxy.1));
                if nf <= max_cost {
                    self.cost[nk] = nc;
                    queue.push(nf, nk as u32);
                } else {
                    left_out = true;
                }
            }
        }
        self.walls_only = !left_out;
        reached
    }

    /// Whether the goals lie in a region of at most [`FLOOD_LIMIT`] cells that the start
    /// is not in: then no way to them exists at any length. The A* search would explore
    /// everything reachable from the start to find that out, the whole floor, again at
    /// every choice while a vertex seen through a wall stays wanted; flooding from the
    /// goals finds it out in a few cells. A move is allowed back exactly when it is
    /// allowed forth (the same two cells beside a diagonal), so the regions are the same.
    fn goals_walled_in(&mut self) -> bool {
        let moves = self.moves();
        let mut stack: Vec<usize> = self.goal_at.keys().copied().collect();
        for &k in &stack {
            self.flags[k] |= FLOODED;
        }
        let mut flooded = 0;
        while let Some(k) = stack.pop() {
            flooded += 1;
            if k == self.start || flooded > FLOOD_LIMIT {
                return false;
            }
            for m in &moves {
                let nk = k.wrapping_add_signed(m.step);
                if self.flags[nk] & (BLOCKED | FLOODED) != 0
                    || self.flags[k.wrapping_add_signed(m.beside[0])] & BLOCKED != 0
                    || self.flags[k.wrapping_add_signed(m.beside[1])] & BLOCKED != 0
                {
                    continue;
                }
                self.flags[nk] |= FLOODED;
                stack.push(nk);
            }
        }
        true
    }

    /// The window cells from the start to `end`, start first: from each cell back to the
    /// neighbour it is cheapest reached from, the lowest (cost, cell) among ties. That is
    /// the parent a Dijkstra search in (cost, cell) order gives (the first popped neighbour
    /// that reaches the cell at its final cost), computed from the final costs alone, so
    /// it does not depend on the order in which the A* search popped the cells.
    fn chain(&self, end: usize) -> Vec<usize> {
        let mut chain = vec![end];
        let mut k = end;
        while k != self.start {
            let (x, y) = self.xy(k);
            let mut best: Option<(u32, usize)> = None;
            for (dx, dy) in EIGHT_MOVES {
                // The neighbour (px, py) and the move (dx, dy) from it to k.
                let (px, py) = (x - dx, y - dy);
                if !self.free(px, py) {
                    continue;
                }
                let pk = self.index(px, py);
                let step = if dx != 0 && dy != 0 { DIAGONAL } else { STEP };
                let pc = self.cost[pk];
                if pc == u32::MAX
                    || pc + step != self.cost[k]
                    || cuts_corner(|x, y| self.free(x, y), px, py, dx, dy)
                {
                    continue;
                }
                if best.is_none_or(|b| (pc, pk) < b) {
                    best = Some((pc, pk));
                }
            }
            let Some((_, parent)) = best else { break };
            k = parent;
            chain.push(k);
        }
        chain.reverse();
        chain
    }

    fn point(&self, k: usize) -> Point2<f64> {
        let (x, y) = self.xy(k);
        centre((self.lo.0 + x, self.lo.1 + y))
    }

    /// Whether the straight segment between two points crosses only free cells.
    fn line_free(&self, a: Point2<f64>, b: Point2<f64>) -> bool {
        let steps = ((b - a).norm() / (0.5 * CELL_M)).ceil().max(1.0) as i32;
        let ab = b - a;
        (0..=steps).all(|i| {
            let p = a + ab * (f64::from(i) / f64::from(steps));
            let c = cell_of(p);
            self.free(c.0 - self.lo.0, c.1 - self.lo.1)
        })
    }

    /// The route to `goals[goal]` along `chain` (start first), which costs `cost`.
    fn route(&self, goals: &[Point2<f64>], goal: usize, chain: &[usize], cost: u32) -> Route {
        let length_m = f64::from(cost) / f64::from(STEP) * CELL_M;
        let mut waypoints = self.smoothed(chain);
        waypoints.push(goals[goal]);
        Route {
            goal,
            waypoints,
            length_m: length_m.max((goals[goal] - self.start_point).norm()),
        }
    }

    /// A cell chain from the start, pulled taut into straight legs (waypoints after the
    /// start, without the goal point itself).
    fn smoothed(&self, chain: &[usize]) -> Vec<Point2<f64>> {
        let mut waypoints = Vec::new();
        let mut from = self.start_point;
        let mut i = 1;
        while i < chain.len() {
            // Walk on while the straight leg from `from` stays free.
            let mut j = i;
            while j + 1 < chain.len() && self.line_free(from, self.point(chain[j + 1])) {
                j += 1;
            }
            if j + 1 == chain.len() {
                break;
            }
            let p = self.point(chain[j]);
            waypoints.push(p);
            from = p;
            i = j + 1;
        }
        waypoints
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wall along x = 5 from y = -20 to 20 with a door of half-width `door_half_m`
    /// around y = 0 (long enough that going round its ends never pays).
    fn wall_with_door(door_half_m: f64) -> NavMap {
        let mut nav = NavMap::new(0.3);
        let mut y: f64 = -20.0;
        while y <= 20.0 {
            if y.abs() > door_half_m {
                nav.stamp(Point2::new(5.0, y), 1);
            }
            y += 0.05;
        }
        nav
    }

    #[test]
    fn a_route_goes_through_a_door_not_through_the_wall() {
        let nav = wall_with_door(0.5);
        let start = Point2::new(3.0, 3.0);
        let goal = Point2::new(7.0, 3.0);
        let route = nav.nearest(start, &[goal], 50.0).expect("reachable");
        assert_eq!(route.goal, 0);
        assert_eq!(route.waypoints.last(), Some(&goal));
        // Straight would be 4 m; through the door it is about 2 × √(2² + 3²) ≈ 7.2 m.
        assert!(
            route.length_m > 6.5 && route.length_m < 8.5,
            "{}",
            route.length_m
        );
        // Some waypoint lies in the doorway, and every leg keeps clear of the wall.
        assert!(
            route
                .waypoints
                .iter()
                .any(|p| (p.x - 5.0).abs() < 0.6 && p.y.abs() < 0.5),
            "{:?}",
            route.waypoints
        );
    }

    #[test]
    fn a_door_narrower_than_the_robot_blocks() {
        let nav = wall_with_door(0.25);
        let reach = nav.reachable(Point2::new(3.0, 0.0), &[Point2::new(7.0, 0.0)], 12.0);
        assert_eq!(reach, vec![false]);
    }

    /// Drives the robot's centre from x = 3 to x = 7 m along y, a position a tick.
    fn drive_across(nav: &mut NavMap, y: f64, first_tick: u64) -> u64 {
        let mut tick = first_tick;
        let mut x = 3.0;
        while x <= 7.0 {
            nav.drive(tick, Point2::new(x, y));
            x += 0.07;
            tick += 1;
        }
        tick
    }

    #[test]
    fn a_door_the_robot_drove_through_lately_is_a_way_out_when_hits_close_it() {
        let (inside, outside) = (Point2::new(3.0, 0.0), Point2::new(7.0, 0.0));
        let mut nav = wall_with_door(0.5);
        let tick = drive_across(&mut nav, 0.02, 0);
        // The jambs seen again from elsewhere, a few centimetres off: shut on the hits.
        nav.stamp(Point2::new(5.0, 0.28), 1);
        nav.stamp(Point2::new(5.0, -0.28), 1);
        assert_eq!(nav.reachable(inside, &[outside], 12.0), vec![false]);
        let route = nav
            .nearest(inside, &[outside], 12.0)
            .expect("the way it came");
        assert!(route.length_m < 4.5, "{route:?}");
        // Two minutes on, the stretch through the door is forgotten.
        nav.drive(tick + driven::KEEP_TICKS, inside);
        assert!(nav.nearest(inside, &[outside], 12.0).is_none());
    }

    #[test]
    fn the_way_driven_is_taken_only_when_the_hits_show_no_other() {
        let (inside, outside) = (Point2::new(3.0, 3.0), Point2::new(7.0, 3.0));
        // A stretch of the way that crosses the wall 3 m from the door: the belief
        // drifted since, and the wall was seen there afterwards.
        let mut nav = wall_with_door(0.5);
        drive_across(&mut nav, 3.0, 0);
        let route = nav
            .nearest(inside, &[outside], 50.0)
            .expect("through the door");
        assert!(route.length_m > 6.5, "{route:?}");
        // With the door shut as well, the way driven is all that is left.
        let mut shut = wall_with_door(0.0);
        drive_across(&mut shut, 3.0, 0);
        let route = shut
            .nearest(inside, &[outside], 12.0)
            .expect("the way driven");
        assert!(route.length_m < 4.5, "{route:?}");
    }

    #[test]
    fn removing_hits_reopens_the_cells() {
        let mut nav = NavMap::new(0.3);
        let hit = Point2::new(1.0, 1.0);
        nav.stamp(hit, 1);
        nav.stamp(hit, 1);
        assert!(nav.blocked(Point2::new(1.2, 1.0)));
        assert!(!nav.blocked(Point2::new(1.45, 1.0)));
        nav.stamp(hit, -1);
        assert!(nav.blocked(hit));
        nav.stamp(hit, -1);
        assert!(!nav.blocked(hit));
    }

    #[test]
    fn nearest_picks_the_shorter_way_not_the_closer_point() {
        let nav = wall_with_door(0.5);
        let start = Point2::new(4.0, 4.0);
        // Behind the wall, 2 m away in a straight line, but 9+ m around; the other goal is
        // 4 m away on this side.
        let behind = Point2::new(6.0, 4.0);
        let same_side = Point2::new(0.0, 4.0);
        let route = nav
            .nearest(start, &[behind, same_side], 50.0)
            .expect("reachable");
        assert_eq!(route.goal, 1);
        assert_eq!(route.waypoints, vec![same_side]);
    }

    #[test]
    fn a_hit_far_from_the_robot_does_not_size_the_window() {
        // A belief 10⁶ m off (odometry noise × 10⁹): the old window spanned the hit and the
        // robot, 10⁷ cells a side, and overflowed or aborted allocating it.
        let mut nav = NavMap::new(0.3);
        nav.stamp(Point2::new(1e6, -1e6), 1);
        nav.stamp(Point2::new(-1e12, 1e300), 1);
        let goals = [Point2::new(2.0, 0.0), Point2::new(1e6, 0.0)];
        assert_eq!(
            nav.reachable(Point2::origin(), &goals, 1e300),
            vec![true, false]
        );
        assert!(nav.nearest(Point2::origin(), &goals, f64::NAN).is_none());
        assert!(nav.nearest(Point2::origin(), &goals, -1.0).is_none());
    }

    #[test]
    fn the_chunks_are_capped_and_the_nearest_kept() {
        let mut nav = NavMap::new(0.3);
        for i in 0..(MAX_CHUNKS as i32 * 2) {
            nav.stamp(Point2::new(f64::from(i) * 10.0, 0.0), 1);
        }
        assert!(nav.chunk_count() <= MAX_CHUNKS, "{}", nav.chunk_count());
        let newest = Point2::new(f64::from(MAX_CHUNKS as i32 * 2 - 1) * 10.0, 0.0);
        assert!(nav.blocked(newest));
        assert!(!nav.blocked(Point2::new(0.0, 0.0)));
        // Removing a forgotten hit allocates nothing.
        let before = nav.chunk_count();
        nav.stamp(Point2::new(0.0, 0.0), -1);
        assert_eq!(nav.chunk_count(), before);
    }

    /// Hits on a circle of radius 2 m round the origin, every 0.05 m, except the arc
    /// within `door_rad` of the +x axis.
    fn ring_hits(door_rad: f64) -> Vec<Point2<f64>> {
        (0..252)
            .map(|i| f64::from(i) * 0.05 / 2.0)
            .filter(|a| a.sin().atan2(a.cos()).abs() > door_rad)
            .map(|a| Point2::new(2.0 * a.cos(), 2.0 * a.sin()))
            .collect()
    }

    #[test]
    fn nothing_reachable_is_remembered_only_while_the_raster_is_unchanged() {
        let mut nav = NavMap::new(0.3);
        for hit in ring_hits(0.0) {
            nav.stamp(hit, 1);
        }
        let (start, goal) = (Point2::new(0.1, 0.0), Point2::new(4.0, 0.0));
        assert!(nav.nearest(start, &[goal], 30.0).is_none());
        assert_eq!(nav.reachable(start, &[goal], 30.0), vec![false]);
        assert!(
            nav.nearest(start, &[goal], 20.0).is_none(),
            "a shorter bound"
        );
        // Open a door 1.2 m wide: the hits removed must undo the remembered answer.
        let closed = ring_hits(0.0);
        let open = ring_hits(0.3);
        for hit in closed.iter().filter(|h| !open.contains(h)) {
            nav.stamp(*hit, -1);
        }
        assert_eq!(nav.reachable(start, &[goal], 30.0), vec![true]);
        assert!(nav.nearest(start, &[goal], 30.0).is_some());
        // And closing it again is seen too.
        for hit in closed.iter().filter(|h| !open.contains(h)) {
            nav.stamp(*hit, 1);
        }
        assert!(nav.nearest(start, &[goal], 30.0).is_none());
        // A longer bound is searched again (it may reach farther).
        nav.stamp(Point2::new(1.0, 40.0), 1);
        let far = Point2::new(0.0, 3.0);
        assert!(nav.nearest(Point2::new(0.0, 2.6), &[far], 0.1).is_none());
        assert!(nav.nearest(Point2::new(0.0, 2.6), &[far], 1.0).is_some());
    }

    #[test]
    fn a_route_is_given_again_only_for_the_same_question_on_the_same_raster() {
        let mut nav = wall_with_door(0.5);
        let (start, goal) = (Point2::new(3.0, 3.0), Point2::new(7.0, 3.0));
        let through_the_door = nav.nearest(start, &[goal], 50.0).expect("reachable");
        assert_eq!(
            nav.nearest(start, &[goal], 50.0),
            Some(through_the_door.clone())
        );
        // Another start is another question.
        let elsewhere = nav.nearest(Point2::new(3.0, -3.0), &[goal], 50.0);
        assert_ne!(elsewhere, Some(through_the_door.clone()));
        assert_eq!(nav.nearest(start, &[goal], 50.0), Some(through_the_door));
        // The door closes: the same question gets a new answer (round the wall's end).
        let mut y = -0.5;
        while y <= 0.5 {
            nav.stamp(Point2::new(5.0, y), 1);
            y += 0.05;
        }
        let round = nav.nearest(start, &[goal], 50.0).expect("round the wall");
        assert!(round.length_m > 30.0, "{}", round.length_m);
    }

    #[test]
    fn cells_are_floored_like_f64_floor() {
        let values = [
            0.0,
            -0.0,
            0.05,
            0.1,
            -0.1,
            -0.05,
            1.0,
            -1.0,
            2.99999,
            -2.99999,
            1e7,
            -1e7,
            1e10,
            -1e10,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            12.3,
            -12.3,
        ];
        for v in values {
            let expected = (v / CELL_M).floor().clamp(-1e8, 1e8) as i32;
            assert_eq!(cell_of(Point2::new(v, -v)).0, expected, "{v}");
            let expected = (-v / CELL_M).floor().clamp(-1e8, 1e8) as i32;
            assert_eq!(cell_of(Point2::new(v, -v)).1, expected, "{v}");
        }
    }

    #[test]
    fn the_length_bound_is_respected() {
        let nav = NavMap::new(0.3);
        let reach = nav.reachable(
            Point2::origin(),
            &[Point2::new(2.0, 0.0), Point2::new(6.0, 0.0)],
            4.0,
        );
        assert_eq!(reach, vec![true, false]);
    }
}
