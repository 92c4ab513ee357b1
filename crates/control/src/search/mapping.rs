//! Map making at a vertex (Sect. 4.1, Fig. 5): which nearby vertices of the common grid are
//! free, from the sonar.
//!
//! The robot keeps the rays of its last few seconds (sensor position, direction, range, in
//! its odometry frame) and the hit points of the whole run in 0.5 m buckets. A candidate
//! vertex within the detection radius is
//! - blocked when a hit lies within the margin of the vertex (the paper's margin), or within
//!   the edge margin (radius plus a little) of the segment from the robot's vertex to it (so
//!   the robot can drive there straight; the segment needs less clearance than the vertex,
//!   as the ground truth's lattice edges do, otherwise vertices past a corner or a door
//!   jamb are never mapped),
//! - free when it is not blocked and some ray passed near it and reached at least the
//!   margin beyond it (evidence that the space there is empty, which also excludes vertices
//!   outside the area: the boundary stops every ray before them),
//! - unknown otherwise (the robot rotates in place to fill the gaps between transducers).
//!
//! Echoes from other robots are dropped using the range-and-bearing readings, so robots
//! never block vertices.

use std::collections::{BTreeMap, VecDeque};

use nalgebra::{Point2, Vector2};
use trisearch_lattice::{Grid, VertexIndex, normalize_angle};

use crate::observation::{NeighbourReading, OdometryPose, SonarReading};
use crate::search::navigation::NavMap;

/// Side of a hit bucket, metres.
const CELL_M: f64 = 0.5;
/// Hits within this distance of a sensed robot (centre) are that robot, not a wall.
pub const ROBOT_ECHO_EXTRA_M: f64 = 0.35;
/// A hit this close to one already kept is the same spot.
const DUPLICATE_HIT_M: f64 = 0.03;
/// Most hit buckets kept (0.5 m each: 16 384 m² along walls). Past it the quarter of the
/// buckets farthest from the newest hit are forgotten, so that the memory is bounded
/// whatever the odometry believes (a wrong estimate running off leaves new buckets behind
/// it every tick).
pub const MAX_HIT_BUCKETS: usize = 65_536;

#[derive(Debug, Clone, Copy)]
struct Ray {
    origin: Point2<f64>,
    direction: Vector2<f64>,
    /// Free length along the ray from its origin.
    free_m: f64,
}

/// The rays of one tick: each starts `reach_m` from `centre`, and none is free for longer
/// than `longest_free_m`.
#[derive(Debug, Clone)]
struct RayGroup {
    tick: u64,
    centre: Point2<f64>,
    reach_m: f64,
    longest_free_m: f64,
    rays: Vec<Ray>,
}

/// Slack on the bound of [`RayGroup::may_evidence`], far above the rounding of the ray
/// test's few operations on lengths of metres.
const BOUND_SLACK_M: f64 = 1e-6;

impl RayGroup {
    /// False only when no ray of the group can evidence `v` (see [`Ray::evidences`]): a
    /// ray that does runs at least sqrt(D² − w²) along itself to pass within w of v, where
    /// D ≥ |v − centre| − reach is the distance from its origin, and must be free for the
    /// margin beyond. Lets a survey skip a tick's rays with one test instead of sixteen.
    fn may_evidence(&self, v: Point2<f64>, margin_m: f64, width_m: f64) -> bool {
        let from_origin_m = ((v - self.centre).norm() - self.reach_m).max(0.0);
        let along_m = (from_origin_m * from_origin_m - width_m * width_m)
            .max(0.0)
            .sqrt();
        along_m + margin_m <= self.longest_free_m + BOUND_SLACK_M
    }
}

impl Ray {
    /// Whether the ray passed within `width_m` of `v` and was free for `margin_m` beyond.
    fn evidences(&self, v: Point2<f64>, margin_m: f64, width_m: f64) -> bool {
        let d = v - self.origin;
        let t = d.dot(&self.direction);
        t > 0.0 && t + margin_m <= self.free_m && (d - self.direction * t).norm() <= width_m
    }
}

/// What the sonar says about one candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Free,
    Blocked,
    Unknown,
    /// Clear of hits, but the straight segment to it passes too close to one (a door jamb,
    /// a corner); `seen`: a ray showed it empty. `paper` counts it blocked, `trisearch`
    /// looks for a way round on its raster.
    Occluded {
        seen: bool,
    },
}

/// Rays and hits.
#[derive(Debug, Clone, Default)]
pub struct Mapper {
    rays: VecDeque<RayGroup>,
    hits: BTreeMap<(i32, i32), VecDeque<Point2<f64>>>,
}

fn cell_of(p: Point2<f64>) -> (i32, i32) {
    let c = |x: f64| (x / CELL_M).floor().clamp(-1e6, 1e6) as i32;
    (c(p.x), c(p.y))
}

fn point_segment_distance(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm()
}

impl Mapper {
    /// Records one tick of sonar readings taken at `pose`.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        tick: u64,
        pose: &OdometryPose,
        sonar: &[SonarReading],
        neighbours: &[NeighbourReading],
        radius_m: f64,
        max_range_m: f64,
        memory_ticks: u64,
        hits_per_cell: usize,
        mut nav: Option<&mut NavMap>,
    ) {
        while self
            .rays
            .front()
            .is_some_and(|g| g.tick + memory_ticks < tick)
        {
            self.rays.pop_front();
        }
        let centre = Point2::new(pose.x_m, pose.y_m);
        let robots: Vec<Point2<f64>> = neighbours
            .iter()
            .filter(|n| n.range_m.is_finite() && n.bearing_rad.is_finite())
            .map(|n| {
                let a = pose.heading_rad + n.bearing_rad;
                centre + Vector2::new(a.cos(), a.sin()) * n.range_m
            })
            .collect();
        let mut group = RayGroup {
            tick,
            centre,
            reach_m: radius_m,
            longest_free_m: 0.0,
            rays: Vec::with_capacity(sonar.len()),
        };
        for reading in sonar {
            if !(reading.range_m.is_finite() && reading.bearing_rad.is_finite()) {
                continue;
            }
            let a = pose.heading_rad + reading.bearing_rad;
            let direction = Vector2::new(a.cos(), a.sin());
            let origin = centre + direction * radius_m;
            let echo = reading.range_m < max_range_m - 1e-6;
            let hit = origin + direction * reading.range_m;
            let robot_echo = robots
                .iter()
                .any(|r| (hit - r).norm() < radius_m + ROBOT_ECHO_EXTRA_M);
            // An echo off a robot says nothing about the space behind it; it still proves
            // the space before it empty.
            let free_m = reading.range_m.max(0.0);
            group.longest_free_m = group.longest_free_m.max(free_m);
            group.rays.push(Ray {
                origin,
                direction,
                free_m,
            });
            if echo && !robot_echo {
                self.keep_hit(hit, hits_per_cell, nav.as_deref_mut());
            }
        }
        if !group.rays.is_empty() {
            self.rays.push_back(group);
        }
    }

    /// Keeps an echo's hit point in its cell's bucket (and on the raster, if any), the
    /// oldest of a full bucket forgotten.
    fn keep_hit(&mut self, hit: Point2<f64>, hits_per_cell: usize, mut nav: Option<&mut NavMap>) {
        let cell = cell_of(hit);
        if self.hits.len() >= MAX_HIT_BUCKETS && !self.hits.contains_key(&cell) {
            self.forget_far(cell, nav.as_deref_mut());
        }
        let bucket = self.hits.entry(cell).or_default();
        // The same spot seen again adds nothing, and would push the other spots of the
        // cell out of the bucket (a robot standing still sees one point of a wall many
        // times; holes in a wall would open paths through it).
        if bucket.iter().any(|h| (h - hit).norm() < DUPLICATE_HIT_M) {
            return;
        }
        if bucket.len() >= hits_per_cell.max(1)
            && let Some(old) = bucket.pop_front()
            && let Some(nav) = nav.as_deref_mut()
        {
            nav.stamp(old, -1);
        }
        bucket.push_back(hit);
        if let Some(nav) = nav {
            nav.stamp(hit, 1);
        }
    }

    /// Forgets the quarter of the hit buckets farthest from `cell`, and their hits on the
    /// navigation raster (a batch, so that the sort is paid once per MAX_HIT_BUCKETS / 4
    /// new buckets).
    fn forget_far(&mut self, cell: (i32, i32), mut nav: Option<&mut NavMap>) {
        let far = |k: &(i32, i32)| {
            let (dx, dy) = (i64::from(k.0 - cell.0), i64::from(k.1 - cell.1));
            dx * dx + dy * dy
        };
        let mut keys: Vec<(i32, i32)> = self.hits.keys().copied().collect();
        // Farthest first; ties in key order, so forgetting stays deterministic.
        keys.sort_by_key(|k| (std::cmp::Reverse(far(k)), *k));
        for key in keys.iter().take(MAX_HIT_BUCKETS / 4) {
            if let Some(bucket) = self.hits.remove(key)
                && let Some(nav) = nav.as_deref_mut()
            {
                for hit in bucket {
                    nav.stamp(hit, -1);
                }
            }
        }
    }

    /// Hit buckets held (for the memory bound's tests).
    pub fn bucket_count(&self) -> usize {
        self.hits.len()
    }

    /// Whether a recorded hit lies within `distance_m` of segment a–b (a point when a = b).
    pub fn hit_near_segment(&self, a: Point2<f64>, b: Point2<f64>, distance_m: f64) -> bool {
        // A margin derived from a tiny robot's radius can be negative (or NaN): no hit is
        // nearer than that, and the window below would be inverted (a BTreeMap range with
        // its start after its end panics).
        if distance_m.is_nan() || distance_m <= 0.0 {
            return false;
        }
        let lo = Point2::new(a.x.min(b.x) - distance_m, a.y.min(b.y) - distance_m);
        let hi = Point2::new(a.x.max(b.x) + distance_m, a.y.max(b.y) + distance_m);
        let (c0, c1) = (cell_of(lo), cell_of(hi));
        (c0.0..=c1.0).any(|cx| {
            self.hits
                .range((cx, c0.1)..=(cx, c1.1))
                .flat_map(|(_, bucket)| bucket)
                .any(|h| point_segment_distance(*h, a, b) < distance_m)
        })
    }

    /// The verdict on vertex `candidate` seen from a robot standing at `from`: the vertex
    /// needs `margin_m` from every hit, the segment to it `edge_margin_m`.
    pub fn verdict(
        &self,
        grid: &Grid,
        from: Point2<f64>,
        candidate: VertexIndex,
        margin_m: f64,
        edge_margin_m: f64,
        evidence_width_m: f64,
    ) -> Verdict {
        let v = grid.point(candidate);
        if self.hit_near_segment(v, v, margin_m) {
            return Verdict::Blocked;
        }
        let occluded = self.hit_near_segment(from, v, edge_margin_m);
        let evidenced = self.rays.iter().any(|group| {
            group.may_evidence(v, margin_m, evidence_width_m)
                && group
                    .rays
                    .iter()
                    .any(|ray| ray.evidences(v, margin_m, evidence_width_m))
        });
        match (evidenced, occluded) {
            (true, false) => Verdict::Free,
            (seen, true) => Verdict::Occluded { seen },
            (false, false) => Verdict::Unknown,
        }
    }

    /// Verdicts on every vertex within `radius_m` of the point `from` (a vertex the robot
    /// stands on, or where it is while driving), except those `skip` names.
    #[allow(clippy::too_many_arguments)]
    pub fn survey(
        &self,
        grid: &Grid,
        from: Point2<f64>,
        radius_m: f64,
        margin_m: f64,
        edge_margin_m: f64,
        evidence_width_m: f64,
        skip: impl Fn(VertexIndex) -> bool,
    ) -> Vec<(VertexIndex, Verdict)> {
        grid.vertices_within(from, radius_m)
            .into_iter()
            .filter(|c| !skip(*c))
            .map(|c| {
                let verdict =
                    self.verdict(grid, from, c, margin_m, edge_margin_m, evidence_width_m);
                (c, verdict)
            })
            .collect()
    }
}

/// The heading that points one transducer of the ring exactly at `direction_rad` (odometry
/// frame), choosing the transducer that needs the least rotation from `heading_rad`.
///
/// The ring has gaps of up to 40° between transducers (and none straight ahead), so a
/// vertex two sides away can fall between two beams for good when the robot only looks
/// from one heading; aiming one beam at it settles it: the beam either passes it (free)
/// or echoes off what is in the way (blocked).
pub fn aim_heading(heading_rad: f64, direction_rad: f64, sonar: &[SonarReading]) -> f64 {
    sonar
        .iter()
        .filter(|s| s.bearing_rad.is_finite())
        .map(|s| {
            let turn = normalize_angle(direction_rad - s.bearing_rad - heading_rad);
            (turn.abs(), heading_rad + turn)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map_or(direction_rad, |(_, h)| normalize_angle(h))
}

/// Clearance beyond the robot's radius a segment to a candidate needs from every hit (the
/// vertex itself needs the full free margin): the sonar's noise plus a little.
pub const EDGE_MARGIN_EXTRA_M: f64 = 0.05;

/// Aimed looks per vertex arrival (one per one-step neighbour at most).
pub const LOOKS_PER_VERTEX: usize = 6;

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64;

    /// A tick's rays skipped by the group bound never hold the evidence a ray-by-ray test
    /// would find: the bound only saves work. Random rings and candidates, many seeds.
    #[test]
    fn skipping_a_tick_of_rays_never_loses_evidence() {
        let mut skipped = 0;
        for seed in 0..200u64 {
            let mut rng = Pcg64::seed_from_u64(seed);
            let centre = Point2::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
            let reach_m = rng.random_range(0.0..0.5);
            let rays: Vec<Ray> = (0..16)
                .map(|_| {
                    let a: f64 = rng.random_range(-3.2..3.2);
                    let direction = Vector2::new(a.cos(), a.sin());
                    Ray {
                        origin: centre + direction * reach_m,
                        direction,
                        free_m: rng.random_range(0.0..5.0),
                    }
                })
                .collect();
            let group = RayGroup {
                tick: 0,
                centre,
                reach_m,
                longest_free_m: rays.iter().map(|r| r.free_m).fold(0.0, f64::max),
                rays,
            };
            for _ in 0..200 {
                let v = Point2::new(rng.random_range(-8.0..8.0), rng.random_range(-8.0..8.0));
                let (margin_m, width_m) = (rng.random_range(0.0..0.8), rng.random_range(0.0..0.6));
                let evidenced = group.rays.iter().any(|r| r.evidences(v, margin_m, width_m));
                let may = group.may_evidence(v, margin_m, width_m);
                assert!(
                    may || !evidenced,
                    "seed {seed}: v {v:?}, margin {margin_m}, width {width_m}"
                );
                skipped += usize::from(!may);
            }
        }
        assert!(skipped > 1000, "the bound skips something: {skipped}");
    }

    #[test]
    fn a_non_positive_distance_finds_no_hit_and_does_not_panic() {
        // A tiny robot's margins come out negative; the window around the segment is then
        // inverted (here across the bucket boundary at y = 0.5).
        let mut mapper = Mapper::default();
        let p = Point2::new(0.2, 0.5);
        mapper.hits.entry(cell_of(p)).or_default().push_back(p);
        assert!(!mapper.hit_near_segment(p, p, -0.05));
        assert!(!mapper.hit_near_segment(p, p, f64::NAN));
        assert!(mapper.hit_near_segment(p, p, 0.05));
    }

    #[test]
    fn hits_of_a_belief_running_off_are_bounded() {
        // An odometry estimate that jumps 7 m a tick leaves a new bucket per echo: the
        // buckets, and the raster chunks their hits stamp, stay under their caps.
        let mut mapper = Mapper::default();
        let mut nav = NavMap::new(0.25);
        let sonar: Vec<SonarReading> = (0..16)
            .map(|k| SonarReading {
                bearing_rad: f64::from(k) * 0.39,
                range_m: 1.0,
            })
            .collect();
        for tick in 0..(MAX_HIT_BUCKETS as u64 / 8) {
            let pose = OdometryPose {
                x_m: tick as f64 * 7.0,
                y_m: (tick % 97) as f64 * 7.0,
                heading_rad: 0.0,
            };
            mapper.record(tick, &pose, &sonar, &[], 0.25, 5.0, 30, 8, Some(&mut nav));
        }
        assert!(mapper.bucket_count() > MAX_HIT_BUCKETS / 2);
        assert!(mapper.bucket_count() <= MAX_HIT_BUCKETS);
        assert!(nav.chunk_count() <= crate::search::navigation::MAX_CHUNKS);
    }
}
