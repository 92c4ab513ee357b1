//! What one robot knows of the area it and its team have sensed, from its sonar alone: a
//! raster in its odometry frame whose cells are *seen* (a sonar ring showed them empty) and
//! *covered* (they were also within the sensing range r_s of the robot, or a neighbour said
//! so). A seen cell that is not covered is a hole in the search. So is a cell at the edge of
//! what the own sonar has seen that no own view came within r_s of (a *frontier* cell): the
//! sonar's front beams are 20° apart, so down a dead-end corridor a ring sees 2 m at most,
//! and the corridor's far end is never seen, let alone covered, unless someone drives on.
//!
//! The view of one sonar ring is the star-shaped polygon through its echo points (a ray
//! with no echo ends at the sonar's reach): between two neighbouring transducers the
//! boundary is the chord through their end points, which follows a straight wall exactly.
//! Where the two ranges differ a lot (a door jamb or a corner between the beams, behind
//! which the chord would cut) or the beams are far apart, the shorter range bounds the
//! whole sector instead: what is claimed seen must have been in sight.

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use nalgebra::{Point2, Vector2};

/// Side of a raster cell, metres (about the ground truth's r_s/6 on the paper's grid).
pub const CELL_M: f64 = 0.2;
const CHUNK: i32 = 16;
/// A cell counts as in view when its centre lies this far inside the view's boundary.
const INSIDE_M: f64 = 0.05;
/// Two neighbouring ranges differ "a lot" beyond this ratio or this difference.
const JUMP_RATIO: f64 = 1.6;
const JUMP_M: f64 = 0.8;
/// Neighbouring transducers farther apart than this leave their sector to the shorter.
const WIDE_SECTOR_RAD: f64 = 50.0 * std::f64::consts::PI / 180.0;

const SEEN: u16 = 1;
/// One bit per quarter of a cell: the quarter's centre was within range. A cell is covered
/// when all four are, so a cell straddling the edge of a sensing disc stays a hole.
const QUARTERS: [u16; 4] = [2, 4, 8, 16];
const COVERED: u16 = 2 | 4 | 8 | 16;
/// Covered by this robot's own view (what it tells its neighbours).
const OWN: u16 = 32;
/// Given up: a visit meant to cover it did not.
const DROPPED: u16 = 64;
/// Within r_s of one of the own views' centres, whether in view or not.
const NEAR: u16 = 128;
/// Shown empty by the own sonar (not only covered by a neighbour's word).
const OWN_SEEN: u16 = 256;
/// The quarters' centres, from the cell's centre.
const QUARTER_OFFSETS_M: [(f64, f64); 4] = [
    (-CELL_M / 4.0, -CELL_M / 4.0),
    (CELL_M / 4.0, -CELL_M / 4.0),
    (-CELL_M / 4.0, CELL_M / 4.0),
    (CELL_M / 4.0, CELL_M / 4.0),
];

pub type Cell = (i32, i32);

pub fn cell_of(p: Point2<f64>) -> Cell {
    let c = |x: f64| (x / CELL_M).floor().clamp(-1e8, 1e8) as i32;
    (c(p.x), c(p.y))
}

pub fn centre(c: Cell) -> Point2<f64> {
    Point2::new(
        (f64::from(c.0) + 0.5) * CELL_M,
        (f64::from(c.1) + 0.5) * CELL_M,
    )
}

/// One ray of a sonar ring, from the robot's centre: its direction in the odometry frame
/// and how far from the centre the space was shown empty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewRay {
    pub angle_rad: f64,
    pub reach_m: f64,
}

/// The seen and covered cells.
#[derive(Debug, Clone, Default)]
pub struct SightMap {
    chunks: BTreeMap<Cell, Box<[u16]>>,
    /// Cells this robot covered and has not told its neighbours yet.
    untold: Vec<Cell>,
    /// Counts changes of the holes (a cell seen, covered or dropped).
    version: u64,
}

impl SightMap {
    pub fn version(&self) -> u64 {
        self.version
    }

    fn flags(&self, c: Cell) -> u16 {
        let key = (c.0.div_euclid(CHUNK), c.1.div_euclid(CHUNK));
        self.chunks.get(&key).map_or(0, |chunk| chunk[index(c)])
    }

    fn set(&mut self, c: Cell, flags: u16) -> bool {
        let key = (c.0.div_euclid(CHUNK), c.1.div_euclid(CHUNK));
        let chunk = self
            .chunks
            .entry(key)
            .or_insert_with(|| vec![0u16; (CHUNK * CHUNK) as usize].into_boxed_slice());
        let cell = &mut chunk[index(c)];
        let fresh = *cell & flags != flags;
        if fresh {
            *cell |= flags;
            self.version += 1;
        }
        fresh
    }

    pub fn seen(&self, p: Point2<f64>) -> bool {
        self.flags(cell_of(p)) & SEEN != 0
    }

    pub fn covered(&self, p: Point2<f64>) -> bool {
        self.flags(cell_of(p)) & COVERED == COVERED
    }

    /// Marks what one sonar ring taken from `centre_at` shows: every cell inside the view
    /// is seen, and each quarter of it inside the view and within `covered_m` of the
    /// centre is covered; every cell within `covered_m` of the centre is near.
    pub fn mark_view(&mut self, centre_at: Point2<f64>, rays: &[ViewRay], covered_m: f64) {
        let Some(view) = View::new(rays) else {
            return;
        };
        let reach_cells = (view.max_reach_m.max(covered_m) / CELL_M).ceil() as i32 + 1;
        let (cx, cy) = cell_of(centre_at);
        let ys = (cy - reach_cells, cy + reach_cells);
        let mut changes = Vec::new();
        for x in cx - reach_cells..=cx + reach_cells {
            self.column_changes(x, ys, centre_at, &view, covered_m, &mut changes);
        }
        // In the order the cells were met (column by column), as the untold cells are sent.
        for (c, flags) in changes {
            self.mark_own(c, flags);
        }
    }

    /// The flags one view adds to the cells of column `x` from `ys.0` to `ys.1`. A cell
    /// that already holds every flag the view could give it is skipped before its boundary
    /// is computed: once an area is searched, most of a view is such cells.
    fn column_changes(
        &self,
        x: i32,
        ys: (i32, i32),
        centre_at: Point2<f64>,
        view: &View,
        covered_m: f64,
        changes: &mut Vec<(Cell, u16)>,
    ) {
        let mut chunk: Option<(Cell, Option<&[u16]>)> = None;
        for y in ys.0..=ys.1 {
            let d = centre((x, y)) - centre_at;
            let rho = d.norm();
            let near = if rho <= covered_m { NEAR } else { 0 };
            if rho > view.max_reach_m && near == 0 {
                continue;
            }
            let key = (x.div_euclid(CHUNK), y.div_euclid(CHUNK));
            if chunk.is_none_or(|(k, _)| k != key) {
                chunk = Some((key, self.chunks.get(&key).map(|c| &c[..])));
            }
            let before = chunk.and_then(|(_, c)| c).map_or(0, |c| c[index((x, y))]);
            let mut flags = SEEN | OWN_SEEN | near;
            if rho <= covered_m + CELL_M {
                flags |= View::quarters_within(d, covered_m);
            }
            if before & flags == flags {
                continue;
            }
            if rho > view.boundary_m(d.y.atan2(d.x)) - INSIDE_M {
                flags = near;
            }
            if before & flags != flags {
                changes.push(((x, y), flags));
            }
        }
    }

    fn mark_own(&mut self, c: Cell, flags: u16) {
        let before = self.flags(c);
        self.set(c, flags);
        let now = before | flags;
        if now & COVERED == COVERED && before & COVERED != COVERED && flags & COVERED != 0 {
            self.set(c, OWN);
            self.untold.push(c);
        }
    }

    /// A neighbour covered the cell holding `p`.
    pub fn mark_covered_by_team(&mut self, p: Point2<f64>) {
        self.set(cell_of(p), SEEN | COVERED);
    }

    /// Gives up the holes (frontier cells included) within `radius_m` of `p` that `keep`
    /// does not keep.
    pub fn drop_holes_near(
        &mut self,
        p: Point2<f64>,
        radius_m: f64,
        keep: impl Fn(Point2<f64>) -> bool,
    ) {
        for c in self.holes_near(p, radius_m) {
            if !keep(centre(c)) {
                self.set(c, DROPPED);
            }
        }
    }

    /// The holes (seen, not covered, not given up) and frontier cells within `radius_m` of
    /// `p`.
    pub fn holes_near(&self, p: Point2<f64>, radius_m: f64) -> Vec<Cell> {
        let reach = (radius_m / CELL_M).ceil() as i32 + 1;
        let (cx, cy) = cell_of(p);
        let mut found = Vec::new();
        for x in cx - reach..=cx + reach {
            for y in cy - reach..=cy + reach {
                let c = (x, y);
                if (is_hole(self.flags(c)) || self.is_frontier(c))
                    && (centre(c) - p).norm() <= radius_m
                {
                    found.push(c);
                }
            }
        }
        found
    }

    /// Whether `c` is a frontier cell: not seen, not near an own view, not given up, next
    /// to a cell the own sonar showed empty.
    fn is_frontier(&self, c: Cell) -> bool {
        self.flags(c) & (SEEN | NEAR | DROPPED) == 0
            && neighbours4(c).any(|n| self.flags(n) & OWN_SEEN != 0)
    }

    /// Every frontier cell, in cell order: the neighbours of the cells the own sonar
    /// showed empty that are not seen, not near an own view and not given up. A
    /// neighbour in the same chunk is read from it directly (a map lookup per cell was a
    /// tenth of a `trisearch-holes` run).
    pub fn frontier(&self) -> Vec<Cell> {
        let mut found = Vec::new();
        for (key, chunk) in &self.chunks {
            let origin = (key.0 * CHUNK, key.1 * CHUNK);
            for (k, flags) in chunk.iter().enumerate() {
                if flags & OWN_SEEN == 0 {
                    continue;
                }
                let k = k as i32;
                let c = (origin.0 + k % CHUNK, origin.1 + k / CHUNK);
                for n in neighbours4(c) {
                    let inside = (0..CHUNK).contains(&(n.0 - origin.0))
                        && (0..CHUNK).contains(&(n.1 - origin.1));
                    let flags = if inside {
                        chunk[index(n)]
                    } else {
                        self.flags(n)
                    };
                    if flags & (SEEN | NEAR | DROPPED) == 0 {
                        found.push(n);
                    }
                }
            }
        }
        found.sort_unstable();
        found.dedup();
        found
    }

    /// Every hole, in cell order.
    pub fn holes(&self) -> Vec<Cell> {
        self.cells_where(is_hole)
    }

    /// Every cell the own views covered, in cell order.
    pub fn own_covered_cells(&self) -> Vec<Cell> {
        self.cells_where(|flags| flags & OWN != 0)
    }

    fn cells_where(&self, keep: impl Fn(u16) -> bool) -> Vec<Cell> {
        let mut found = Vec::new();
        for (key, chunk) in &self.chunks {
            for (k, flags) in chunk.iter().enumerate() {
                if keep(*flags) {
                    let k = k as i32;
                    found.push((key.0 * CHUNK + k % CHUNK, key.1 * CHUNK + k / CHUNK));
                }
            }
        }
        found.sort_unstable();
        found
    }

    /// The cells covered by the own view since the last call.
    pub fn take_untold(&mut self) -> Vec<Cell> {
        std::mem::take(&mut self.untold)
    }
}

/// Side of a cell of [`Echoes`], metres.
const ECHO_CELL_M: f64 = 0.1;

/// The robot's own sonar echoes, for sight lines: a line of sight is clear when it passes
/// no cell next to an echo (one cell either side, so that the gaps between the echoes
/// along a wall do not let a line through).
#[derive(Debug, Clone, Default)]
pub struct Echoes {
    cells: std::collections::BTreeSet<Cell>,
    /// Counts the cells added.
    version: u64,
}

impl Echoes {
    fn cell(p: Point2<f64>) -> Cell {
        let c = |x: f64| (x / ECHO_CELL_M).floor().clamp(-1e8, 1e8) as i32;
        (c(p.x), c(p.y))
    }

    pub fn record(&mut self, hit: Point2<f64>) {
        if hit.x.is_finite() && hit.y.is_finite() {
            let (x, y) = Echoes::cell(hit);
            for dx in -1..=1 {
                for dy in -1..=1 {
                    if self.cells.insert((x + dx, y + dy)) {
                        self.version += 1;
                    }
                }
            }
        }
    }

    pub fn version(&self) -> u64 {
        self.version
    }

    /// Whether `p` lies next to an echo (in a cell of one, or one cell beside it).
    pub fn next_to(&self, p: Point2<f64>) -> bool {
        self.cells.contains(&Echoes::cell(p))
    }

    /// Whether the line from `from` to `to` passes no echo, short of its last `end_m`
    /// (the end may lie next to a wall).
    pub fn clear(&self, from: Point2<f64>, to: Point2<f64>, end_m: f64) -> bool {
        let d = to - from;
        let length_m = d.norm();
        let free_m = length_m - end_m;
        if free_m <= 0.0 {
            return true;
        }
        let step_m = ECHO_CELL_M / 2.0;
        let steps = (free_m / step_m).ceil() as usize;
        (0..=steps).all(|k| {
            let t = (k as f64 * step_m).min(free_m) / length_m;
            !self.cells.contains(&Echoes::cell(from + d * t))
        })
    }
}

fn neighbours4(c: Cell) -> impl Iterator<Item = Cell> {
    [(1, 0), (-1, 0), (0, 1), (0, -1)]
        .into_iter()
        .map(move |(dx, dy)| (c.0 + dx, c.1 + dy))
}

fn is_hole(flags: u16) -> bool {
    flags & SEEN != 0 && flags & COVERED != COVERED && flags & DROPPED == 0
}

fn index(c: Cell) -> usize {
    (c.1.rem_euclid(CHUNK) * CHUNK + c.0.rem_euclid(CHUNK)) as usize
}

/// A sonar ring as a star-shaped polygon around the robot's centre.
struct View {
    /// Rays by angle in [0, 2π).
    rays: Vec<ViewRay>,
    max_reach_m: f64,
}

impl View {
    fn new(rays: &[ViewRay]) -> Option<View> {
        let mut rays: Vec<ViewRay> = rays
            .iter()
            .filter(|r| r.angle_rad.is_finite() && r.reach_m.is_finite() && r.reach_m > 0.0)
            .map(|r| ViewRay {
                angle_rad: r.angle_rad.rem_euclid(TAU),
                reach_m: r.reach_m,
            })
            .collect();
        if rays.len() < 3 {
            return None;
        }
        rays.sort_by(|a, b| a.angle_rad.total_cmp(&b.angle_rad));
        let max_reach_m = rays.iter().map(|r| r.reach_m).fold(0.0, f64::max);
        Some(View { rays, max_reach_m })
    }

    /// The quarter bits of the cell (whose centre is in view) at `d` from the centre
    /// whose quarter centres lie within `covered_m`. Sight is judged at the cell's centre
    /// only: a cell on a wall has quarters beyond it, which no robot can ever see and which
    /// hold no free space, and would stay a hole for ever.
    fn quarters_within(d: Vector2<f64>, covered_m: f64) -> u16 {
        QUARTERS
            .iter()
            .zip(QUARTER_OFFSETS_M)
            .filter(|(_, (ox, oy))| (d + Vector2::new(*ox, *oy)).norm() <= covered_m)
            .fold(0, |bits, (bit, _)| bits | bit)
    }

    /// How far from the centre the view reaches in direction `angle_rad`.
    fn boundary_m(&self, angle_rad: f64) -> f64 {
        let a = angle_rad.rem_euclid(TAU);
        let n = self.rays.len();
        let after = self.rays.partition_point(|r| r.angle_rad <= a) % n;
        let before = (after + n - 1) % n;
        let (r0, r1) = (self.rays[before], self.rays[after]);
        let span = (r1.angle_rad - r0.angle_rad).rem_euclid(TAU);
        let (short, long) = (r0.reach_m.min(r1.reach_m), r0.reach_m.max(r1.reach_m));
        if span > WIDE_SECTOR_RAD || long > short * JUMP_RATIO || long - short > JUMP_M {
            return short;
        }
        let e0 = direction(r0.angle_rad) * r0.reach_m;
        let e1 = direction(r1.angle_rad) * r1.reach_m;
        let edge = e1 - e0;
        let u = direction(a);
        let denominator = cross(u, edge);
        if denominator.abs() < 1e-12 {
            return short;
        }
        (cross(e0, edge) / denominator).clamp(0.0, long)
    }
}

fn direction(angle_rad: f64) -> Vector2<f64> {
    Vector2::new(angle_rad.cos(), angle_rad.sin())
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ring of `n` evenly spaced rays, each reaching `reach(angle)`.
    fn ring(n: usize, reach: impl Fn(f64) -> f64) -> Vec<ViewRay> {
        (0..n)
            .map(|k| {
                let angle_rad = TAU * k as f64 / n as f64;
                ViewRay {
                    angle_rad,
                    reach_m: reach(angle_rad),
                }
            })
            .collect()
    }

    /// The frontier by its definition: the neighbours of own-seen cells that
    /// `is_frontier` accepts, looked up one by one.
    fn frontier_by_definition(map: &SightMap) -> Vec<Cell> {
        let mut found: Vec<Cell> = map
            .cells_where(|flags| flags & OWN_SEEN != 0)
            .into_iter()
            .flat_map(neighbours4)
            .filter(|c| map.is_frontier(*c))
            .collect();
        found.sort_unstable();
        found.dedup();
        found
    }

    #[test]
    fn the_frontier_read_chunk_by_chunk_is_the_frontier_by_definition() {
        use rand::{RngExt, SeedableRng};
        for seed in 1..=20u64 {
            let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
            let mut map = SightMap::default();
            for _ in 0..rng.random_range(1..12) {
                let at = Point2::new(rng.random_range(-6.0..6.0), rng.random_range(-6.0..6.0));
                let reach: Vec<f64> = (0..16).map(|_| rng.random_range(0.3..4.0)).collect();
                map.mark_view(
                    at,
                    &ring(16, |a| reach[(a / TAU * 16.0) as usize % 16]),
                    1.15,
                );
                if rng.random_bool(0.3) {
                    map.mark_covered_by_team(at + nalgebra::Vector2::new(1.0, 0.5));
                }
            }
            let expected = frontier_by_definition(&map);
            assert!(!expected.is_empty(), "seed {seed}: no frontier to compare");
            assert_eq!(map.frontier(), expected, "seed {seed}");
        }
    }

    #[test]
    fn a_straight_wall_bounds_the_view_along_its_line() {
        // A wall along x = 1: rays towards +x end on it, the others reach 3 m.
        let rays = ring(16, |a| if a.cos() > 0.35 { 1.0 / a.cos() } else { 3.0 });
        let mut map = SightMap::default();
        map.mark_view(Point2::origin(), &rays, 1.15);
        assert!(map.seen(Point2::new(0.85, 0.3)), "just before the wall");
        assert!(map.covered(Point2::new(0.85, 0.3)));
        assert!(!map.seen(Point2::new(1.1, 0.3)), "behind the wall");
        assert!(map.seen(Point2::new(-2.5, 0.1)), "far, free");
        assert!(!map.covered(Point2::new(-2.5, 0.1)), "beyond r_s");
        assert_eq!(map.holes_near(Point2::new(-2.5, 0.1), 0.1).len(), 1);
    }

    #[test]
    fn nothing_behind_a_jamb_between_two_beams_is_claimed() {
        // One beam stops at 0.6 m on a jamb, its neighbour runs on 3 m past it: the chord
        // between their ends would cut behind the jamb.
        let rays = ring(16, |a| if a.abs() < 0.1 { 0.6 } else { 3.0 });
        let mut map = SightMap::default();
        map.mark_view(Point2::origin(), &rays, 1.15);
        let behind = Point2::new(1.2, 0.25);
        assert!(
            !map.seen(behind),
            "the sector is bounded by the jamb's range"
        );
    }

    #[test]
    fn the_own_covered_cells_are_told_once_and_team_cover_fills_holes() {
        let rays = ring(16, |_| 3.0);
        let mut map = SightMap::default();
        map.mark_view(Point2::origin(), &rays, 1.15);
        let told = map.take_untold();
        assert!(told.len() > 50, "{} cells", told.len());
        map.mark_view(Point2::origin(), &rays, 1.15);
        assert!(map.take_untold().is_empty(), "nothing new");
        let hole = Point2::new(2.1, 0.1);
        assert_eq!(map.holes_near(hole, 0.05).len(), 1);
        map.mark_covered_by_team(hole);
        assert!(map.holes_near(hole, 0.05).is_empty());
        assert!(
            map.take_untold().is_empty(),
            "what others covered is theirs to tell"
        );
    }

    #[test]
    fn dropped_holes_stay_dropped_and_kept_ones_stay_holes() {
        let rays = ring(16, |_| 3.0);
        let mut map = SightMap::default();
        map.mark_view(Point2::origin(), &rays, 1.15);
        let before = map.holes().len();
        let p = Point2::new(2.0, 0.0);
        map.drop_holes_near(p, 0.5, |c| c.y > 0.0);
        let after = map.holes().len();
        assert!(after < before);
        assert!(map.holes_near(p, 0.5).iter().all(|c| centre(*c).y > 0.0));
        let v = map.version();
        map.drop_holes_near(p, 0.5, |_| true);
        assert_eq!(map.version(), v, "keeping all changes nothing");
    }

    #[test]
    fn a_sight_line_through_a_wall_of_sparse_echoes_is_not_clear() {
        let mut echoes = Echoes::default();
        // Echoes every 0.25 m along x = 1.
        for k in -8..=8 {
            echoes.record(Point2::new(1.0, f64::from(k) * 0.25));
        }
        let from = Point2::new(0.0, 0.1);
        assert!(
            !echoes.clear(from, Point2::new(2.0, 0.2), 0.2),
            "through it"
        );
        assert!(echoes.clear(from, Point2::new(0.95, 0.2), 0.2), "up to it");
        assert!(echoes.clear(from, Point2::new(0.0, 1.5), 0.2), "along it");
    }

    /// A Pioneer ring (beams at ±10°, ±30°, ±50°, ±90° front and back) on the axis of a
    /// corridor 0.7 m wide along x: every beam ends on a side wall.
    fn corridor_rays() -> Vec<ViewRay> {
        [10.0f64, 30.0, 50.0, 90.0]
            .iter()
            .flat_map(|a| [*a, -*a, 180.0 - *a, *a - 180.0])
            .map(|deg| {
                let angle_rad = deg.to_radians();
                ViewRay {
                    angle_rad,
                    reach_m: (0.35 / angle_rad.sin().abs()).min(5.0),
                }
            })
            .collect()
    }

    #[test]
    fn a_corridor_beyond_the_front_beams_is_a_frontier_until_someone_drives_on() {
        let mut map = SightMap::default();
        map.mark_view(Point2::new(0.0, 0.1), &corridor_rays(), 1.075);
        // The ±10° beams meet the walls 2 m ahead: nothing beyond is seen, and no hole.
        let ahead = Point2::new(2.1, 0.1);
        assert!(!map.seen(ahead) && map.holes().iter().all(|c| centre(*c).x < 2.0));
        assert!(
            map.frontier().contains(&cell_of(ahead)),
            "{:?}",
            map.frontier()
        );
        assert!(
            !map.holes_near(ahead, 0.05).is_empty(),
            "a frontier cell is a hole"
        );
        // Beside the robot, beyond the side wall, is no frontier: it was within r_s.
        let behind_wall = Point2::new(0.1, 0.5);
        assert!(!map.seen(behind_wall));
        assert!(!map.frontier().contains(&cell_of(behind_wall)));
        // Driving on 1.5 m pushes the frontier on.
        map.mark_view(Point2::new(1.5, 0.1), &corridor_rays(), 1.075);
        assert!(map.seen(ahead) && !map.frontier().contains(&cell_of(ahead)));
        assert!(map.frontier().contains(&cell_of(Point2::new(3.5, 0.1))));
    }

    #[test]
    fn what_only_a_neighbour_covered_makes_no_frontier() {
        let mut map = SightMap::default();
        map.mark_covered_by_team(Point2::new(5.1, 5.1));
        assert!(map.frontier().is_empty());
    }

    #[test]
    fn too_few_rays_show_nothing() {
        let mut map = SightMap::default();
        map.mark_view(
            Point2::origin(),
            &[ViewRay {
                angle_rad: 0.0,
                reach_m: 2.0,
            }],
            1.0,
        );
        assert!(map.holes().is_empty() && !map.seen(Point2::origin()));
    }
}
