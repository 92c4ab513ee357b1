//! Random start poses for `{"robots": {"count": n}}`: uniform in the free space, with
//! clearance from walls and between robots, deterministic from the world seed through a
//! portable PCG stream (never `StdRng`, whose algorithm may change between releases).
//!
//! The team starts connected: every robot after the first is drawn until it lies within
//! `comm_range_m` of one already placed, so the radio graph of the start poses is connected.
//! The paper assumes a connected team (Assumption 2.2); a random team that starts split
//! would make stage 1 end on several grids by construction. Explicit `poses` may be split.
//!
//! With a start area (`{"count": n, "start_area": ...}`) the centres are drawn in the area
//! instead (the bodies may overhang its edge), under the same rules and from the same stream.

use std::collections::HashMap;

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::model::{Point, Pose, StartArea, World};

/// Gap kept between a placed robot's body and any wall, metres, so that it can turn.
pub const WALL_GAP_M: f64 = 0.1;
/// Gap kept between two placed robots' bodies, metres.
pub const ROBOT_GAP_M: f64 = 0.3;
/// Largest team placed at random; larger teams are refused before trying.
pub const MAX_ROBOTS: u32 = 10_000;

/// Why random placement failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlacementFailure {
    /// The most robots one round placed.
    pub placed: usize,
    /// Draws per round.
    pub attempts: usize,
    pub rounds: usize,
}

/// Passes random placement makes, each from an empty area with the stream's next draws.
/// Why: random sequential placement jams well below the densest packing, and whether it
/// jams depends on its first few draws, so a fresh pass often succeeds where one failed.
/// A team that the first pass places gets the same poses as with a single pass.
pub const PLACEMENT_ROUNDS: usize = 8;

/// Random draws allowed for a team of `count`.
pub fn attempt_budget(count: usize) -> usize {
    1_000 + 200 * count
}

/// Centre-to-centre distance kept between placed robots of `radius_m`.
pub fn spacing_m(radius_m: f64) -> f64 {
    2.0 * radius_m + ROBOT_GAP_M
}

/// Free area `count` robots need at the very least: one hexagonal-packing cell each. A
/// team needing more cannot fit, and is refused without drawing.
pub fn min_area_m2(count: usize, radius_m: f64) -> f64 {
    let spacing = spacing_m(radius_m);
    count as f64 * 3f64.sqrt() / 2.0 * spacing * spacing
}

/// Placed robots bucketed in square cells of the spacing, so that checking a candidate
/// against the others looks at 9 cells instead of the whole team.
struct Buckets {
    cell_m: f64,
    cells: HashMap<(i64, i64), Vec<Point>>,
}

impl Buckets {
    fn key(&self, p: Point) -> (i64, i64) {
        (
            (p.x / self.cell_m).floor() as i64,
            (p.y / self.cell_m).floor() as i64,
        )
    }

    fn far_from_all(&self, p: Point, spacing: f64) -> bool {
        let (i, j) = self.key(p);
        (i - 1..=i + 1).all(|a| {
            (j - 1..=j + 1).all(|b| {
                self.cells
                    .get(&(a, b))
                    .is_none_or(|points| points.iter().all(|q| (q - p).norm() >= spacing))
            })
        })
    }

    fn insert(&mut self, p: Point) {
        let key = self.key(p);
        self.cells.entry(key).or_default().push(p);
    }
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The placement stream of a seed: its own purpose constant keeps it apart from the
/// simulator's streams drawn from the same seed.
fn placement_rng(seed: u64) -> Pcg64 {
    const PURPOSE_PLACEMENT: u64 = 0x706c_6163_656d_656e; // "placemen"
    Pcg64::seed_from_u64(splitmix64(splitmix64(seed) ^ PURPOSE_PLACEMENT))
}

/// Draws `count` poses in `world`'s free space for robots of `radius_m`. The world's
/// `robot_poses` are ignored.
pub fn place_random(
    world: &World,
    count: usize,
    radius_m: f64,
    seed: u64,
) -> Result<Vec<Pose>, PlacementFailure> {
    place_random_in(world, None, count, radius_m, seed)
}

/// Where candidates are drawn: uniformly in a box, kept when inside the area (if any).
struct Candidates<'a> {
    min: Point,
    max: Point,
    area: Option<&'a StartArea>,
}

impl<'a> Candidates<'a> {
    /// The region's bounding box, or the part of it the start area's box covers (so that
    /// no draw is wasted where the region is not).
    fn new(world: &World, area: Option<&'a StartArea>) -> Self {
        let (mut min, mut max) = world.region.bounding_box();
        if let Some(area) = area {
            let (amin, amax) = area.bounding_box();
            min = Point::new(min.x.max(amin.x), min.y.max(amin.y));
            max = Point::new(max.x.min(amax.x), max.y.min(amax.y));
        }
        Self { min, max, area }
    }

    fn draw(&self, rng: &mut Pcg64) -> (Point, f64) {
        let x = self.min.x + rng.random::<f64>() * (self.max.x - self.min.x);
        let y = self.min.y + rng.random::<f64>() * (self.max.y - self.min.y);
        let heading = (rng.random::<f64>() * 2.0 - 1.0) * std::f64::consts::PI;
        (Point::new(x, y), heading)
    }

    fn admits(&self, p: Point) -> bool {
        self.area.is_none_or(|area| area.contains(p))
    }
}

/// Draws `count` poses for robots of `radius_m` in `world`'s free space, their centres in
/// `area` when one is given. The world's `robot_poses` are ignored.
pub fn place_random_in(
    world: &World,
    area: Option<&StartArea>,
    count: usize,
    radius_m: f64,
    seed: u64,
) -> Result<Vec<Pose>, PlacementFailure> {
    let mut rng = placement_rng(seed);
    let candidates = Candidates::new(world, area);
    let budget = attempt_budget(count);
    let mut most_placed = 0;
    for _ in 0..PLACEMENT_ROUNDS {
        match one_round(world, &candidates, count, radius_m, budget, &mut rng) {
            Ok(poses) => return Ok(poses),
            Err(placed) => most_placed = most_placed.max(placed),
        }
    }
    Err(PlacementFailure {
        placed: most_placed,
        attempts: budget,
        rounds: PLACEMENT_ROUNDS,
    })
}

/// One pass of random sequential placement from an empty area: `count` poses, or how many
/// were placed when `budget` draws ran out.
fn one_round(
    world: &World,
    candidates: &Candidates<'_>,
    count: usize,
    radius_m: f64,
    budget: usize,
    rng: &mut Pcg64,
) -> Result<Vec<Pose>, usize> {
    let wall_clearance = radius_m + WALL_GAP_M;
    let spacing = spacing_m(radius_m);
    let mut poses: Vec<Pose> = Vec::with_capacity(count);
    let mut buckets = Buckets {
        cell_m: spacing,
        cells: HashMap::new(),
    };
    for _ in 0..budget {
        if poses.len() == count {
            break;
        }
        let (p, heading) = candidates.draw(rng);
        let far_from_walls = candidates.admits(p) && world.clearance(p) >= wall_clearance;
        let in_range_of_team = poses.is_empty()
            || poses
                .iter()
                .any(|q| (Point::new(q.x_m, q.y_m) - p).norm() <= world.comm_range_m);
        if far_from_walls && buckets.far_from_all(p, spacing) && in_range_of_team {
            buckets.insert(p);
            poses.push(Pose {
                x_m: p.x,
                y_m: p.y,
                heading_rad: heading,
            });
        }
    }
    if poses.len() == count {
        Ok(poses)
    } else {
        Err(poses.len())
    }
}

/// Most robots of `radius_m` whose centres could lie in `area` at all: discs of half the
/// spacing round the centres are disjoint and lie in the area's convex hull grown by half
/// the spacing, so their total area is at most that one's. A necessary bound (it ignores
/// walls), so a team above it is refused without drawing, and no team below it is.
pub fn max_team_in(area: &StartArea, radius_m: f64) -> usize {
    let half_m = spacing_m(radius_m) / 2.0;
    let grown_m2 = match area {
        StartArea::Circle { radius_m, .. } => std::f64::consts::PI * (radius_m + half_m).powi(2),
        StartArea::Polygon(polygon) => {
            let hull = crate::geometry::convex_hull(&polygon.vertices);
            let perimeter_m: f64 = crate::geometry::edges(&hull)
                .map(|(a, b)| (b - a).norm())
                .sum();
            crate::geometry::signed_area(&hull).abs()
                + perimeter_m * half_m
                + std::f64::consts::PI * half_m * half_m
        }
    };
    (grown_m2 / (std::f64::consts::PI * half_m * half_m)).floor() as usize
}
