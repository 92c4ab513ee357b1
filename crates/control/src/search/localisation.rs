//! Localisation from the robot's own sonar: the believed pose is kept consistent with the
//! walls the robot recorded earlier, by matching each new ring of echoes against them.
//!
//! Wheel odometry drifts without bound (MobileSim's default: 0.75 % per update in x, y
//! and heading), but walls stay put. Every echo is recorded at the believed pose; after
//! [`REFERENCE_AGE_TICKS`] it joins the *reference*, the echo points kept in 10 cm
//! buckets. When the robot comes back to walls it recorded long enough ago, a few rounds
//! of point-to-point ICP pair each new echo with the nearest reference point (pairs
//! farther apart than [`PAIR_M`] are left out: another surface, or a robot) and solve
//! for the rigid motion that brings the pairs together; the belief moves part of the way
//! there. Along a straight wall the nearest reference point lies straight across, so a
//! corridor's unconstrained axis gets no spurious shift. Matching only
//! against old echoes is what makes it a correction: the echoes of the last seconds were
//! placed with the same drift as the pose, so they would agree with any belief.
//!
//! The correction is a rigid transform applied to the odometry: `believed = T ∘ odometry`.
//! Nothing of the simulator's truth is used.

use std::collections::{HashMap, VecDeque};

use nalgebra::{Point2, Vector2};
use trisearch_lattice::normalize_angle;

use crate::observation::{NeighbourReading, OdometryPose, SonarReading};
use crate::search::mapping::ROBOT_ECHO_EXTRA_M;

/// Side of a reference bucket.
const CELL_M: f64 = 0.1;
/// Reference points kept per bucket (a point this close to a kept one adds nothing).
const POINTS_PER_CELL: usize = 6;
const DUPLICATE_M: f64 = 0.02;
/// An echo joins the reference this long after it was recorded (30 s at 10 Hz).
pub const REFERENCE_AGE_TICKS: u64 = 300;
/// A match is tried after the robot moved this far or turned this much since the last.
const MATCH_STEP_M: f64 = 0.25;
const MATCH_TURN_RAD: f64 = 0.3;
/// An echo and a reference point farther apart than this are no pair.
const PAIR_M: f64 = 0.15;
/// ICP rounds per match.
const ROUNDS: usize = 3;
/// Fewer pairs than this say too little to move the belief.
const MIN_PAIRS: usize = 6;
/// Part of the match's correction applied: single rings are noisy, and a wall recorded
/// with a worse belief than the present one pulls the wrong way (0.3 measured worse:
/// docs/algorithm.md, "Localisation").
const GAIN: f64 = 0.1;
/// A match that asks for more than this is no match (another room's wall).
const MAX_TURN_RAD: f64 = 0.05;
const MAX_SHIFT_M: f64 = 0.15;
/// A fit whose pairs stay farther apart than this on average is no fit.
const MAX_RESIDUAL_M: f64 = 0.03;
/// Below this spread ratio (see [`spread_ratio`]) the echoes lie on one line.
const MIN_SPREAD_RATIO: f64 = 0.05;
/// Echoes farther than this are not used (their angle error grows with range).
const MAX_ECHO_M: f64 = 3.0;
/// Most reference buckets kept (13 km of wall, under 20 MiB). Past it no echo joins a new
/// bucket, so that the memory is bounded whatever the belief does.
pub const MAX_REFERENCE_CELLS: usize = 1 << 17;

/// The rigid correction from odometry to belief.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Correction {
    angle_rad: f64,
    shift: Vector2<f64>,
}

impl Correction {
    const NONE: Correction = Correction {
        angle_rad: 0.0,
        shift: Vector2::new(0.0, 0.0),
    };

    fn apply(&self, pose: &OdometryPose) -> OdometryPose {
        let p = rotate(Vector2::new(pose.x_m, pose.y_m), self.angle_rad) + self.shift;
        OdometryPose {
            x_m: p.x,
            y_m: p.y,
            heading_rad: normalize_angle(pose.heading_rad + self.angle_rad),
        }
    }

    /// This correction followed by turning `angle_rad` about `pivot` and shifting by `shift`.
    fn then(&self, pivot: Point2<f64>, angle_rad: f64, shift: Vector2<f64>) -> Correction {
        let pivot_v = pivot.coords;
        Correction {
            angle_rad: normalize_angle(self.angle_rad + angle_rad),
            shift: rotate(self.shift - pivot_v, angle_rad) + pivot_v + shift,
        }
    }
}

/// The scan matcher and its reference of old echoes.
#[derive(Debug, Clone)]
pub struct ScanMatcher {
    radius_m: f64,
    max_range_m: f64,
    correction: Correction,
    /// Bucket → the reference points in it.
    reference: HashMap<(i32, i32), Vec<Point2<f64>>>,
    /// Echoes waiting to join the reference, with their tick.
    pending: VecDeque<(u64, Point2<f64>)>,
    last_match: Option<OdometryPose>,
}

impl ScanMatcher {
    pub fn new(radius_m: f64, max_range_m: f64) -> ScanMatcher {
        ScanMatcher {
            radius_m,
            max_range_m,
            correction: Correction::NONE,
            reference: HashMap::new(),
            pending: VecDeque::new(),
            last_match: None,
        }
    }

    /// Reference buckets held (for the memory bound's test).
    pub fn reference_len(&self) -> usize {
        self.reference.len()
    }

    /// The pose to believe this tick, given the odometry's; records the ring's echoes.
    pub fn update(
        &mut self,
        tick: u64,
        odometry: &OdometryPose,
        sonar: &[SonarReading],
        neighbours: &[NeighbourReading],
    ) -> OdometryPose {
        if !(odometry.x_m.is_finite() && odometry.y_m.is_finite()) {
            return *odometry;
        }
        self.age_pending(tick);
        let believed = self.correction.apply(odometry);
        let echoes = self.echoes_in_body(sonar, neighbours);
        let believed = if self.due(&believed) {
            self.last_match = Some(believed);
            self.rematch(odometry, &believed, &echoes)
        } else {
            believed
        };
        for e in &echoes {
            self.pending.push_back((tick, to_world(&believed, *e)));
        }
        believed
    }

    fn due(&self, believed: &OdometryPose) -> bool {
        self.last_match.is_none_or(|last| {
            let moved = Vector2::new(believed.x_m - last.x_m, believed.y_m - last.y_m).norm();
            let turned = normalize_angle(believed.heading_rad - last.heading_rad).abs();
            moved >= MATCH_STEP_M || turned >= MATCH_TURN_RAD
        })
    }

    /// Moves the correction part of the way to the best match, and the belief with it.
    fn rematch(
        &mut self,
        odometry: &OdometryPose,
        believed: &OdometryPose,
        echoes: &[Vector2<f64>],
    ) -> OdometryPose {
        let Some((angle_rad, shift)) = self.best_correction(believed, echoes) else {
            return *believed;
        };
        let pivot = Point2::new(believed.x_m, believed.y_m);
        self.correction = self.correction.then(pivot, GAIN * angle_rad, GAIN * shift);
        self.correction.apply(odometry)
    }

    /// The correction (turn about the robot, then shift) that ICP finds, if enough echoes
    /// pair with the reference and it is small enough to be a correction.
    fn best_correction(
        &self,
        believed: &OdometryPose,
        echoes: &[Vector2<f64>],
    ) -> Option<(f64, Vector2<f64>)> {
        if self.reference.is_empty() || echoes.len() < MIN_PAIRS {
            return None;
        }
        let pivot = Point2::new(believed.x_m, believed.y_m);
        let mut points: Vec<Point2<f64>> = echoes.iter().map(|e| to_world(believed, *e)).collect();
        let (mut angle_rad, mut shift) = (0.0, Vector2::zeros());
        for _ in 0..ROUNDS {
            let pairs: Vec<(Point2<f64>, Point2<f64>)> = points
                .iter()
                .filter_map(|p| self.nearest(*p).map(|q| (*p, q)))
                .collect();
            if pairs.len() < MIN_PAIRS {
                return None;
            }
            if spread_ratio(&pairs) < MIN_SPREAD_RATIO {
                return None;
            }
            let (a, t) = rigid_fit(&pairs, pivot);
            angle_rad += a;
            shift = rotate(shift, a) + t;
            points = points
                .iter()
                .map(|p| pivot + rotate(p - pivot, a) + t)
                .collect();
        }
        let fitted: Vec<f64> = points
            .iter()
            .filter_map(|p| self.nearest(*p).map(|q| (q - p).norm()))
            .collect();
        let residual_m = fitted.iter().sum::<f64>() / fitted.len().max(1) as f64;
        (fitted.len() >= MIN_PAIRS
            && residual_m <= MAX_RESIDUAL_M
            && angle_rad.abs() <= MAX_TURN_RAD
            && shift.norm() <= MAX_SHIFT_M)
            .then_some((angle_rad, shift))
    }

    /// The reference point nearest `p`, within [`PAIR_M`].
    fn nearest(&self, p: Point2<f64>) -> Option<Point2<f64>> {
        let (cx, cy) = cell_of(p);
        let reach = (PAIR_M / CELL_M).ceil() as i32;
        let mut best: Option<(f64, Point2<f64>)> = None;
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                for q in self
                    .reference
                    .get(&(cx + dx, cy + dy))
                    .into_iter()
                    .flatten()
                {
                    let d = (q - p).norm();
                    if d <= PAIR_M && best.is_none_or(|(b, _)| d < b) {
                        best = Some((d, *q));
                    }
                }
            }
        }
        best.map(|(_, q)| q)
    }

    /// The ring's wall echoes in the body frame (robots' echoes and far ones left out).
    fn echoes_in_body(
        &self,
        sonar: &[SonarReading],
        neighbours: &[NeighbourReading],
    ) -> Vec<Vector2<f64>> {
        let robots: Vec<Vector2<f64>> = neighbours
            .iter()
            .filter(|n| n.range_m.is_finite() && n.bearing_rad.is_finite())
            .map(|n| direction(n.bearing_rad) * n.range_m)
            .collect();
        sonar
            .iter()
            .filter(|s| s.range_m.is_finite() && s.bearing_rad.is_finite())
            .filter(|s| s.range_m < self.max_range_m.min(MAX_ECHO_M) - 1e-6)
            .map(|s| direction(s.bearing_rad) * (self.radius_m + s.range_m))
            // Echoes this close to a sensed robot's centre are that robot (as in map making).
            .filter(|e| {
                robots
                    .iter()
                    .all(|r| (e - r).norm() >= self.radius_m + ROBOT_ECHO_EXTRA_M)
            })
            .collect()
    }

    /// Echoes old enough join the reference.
    fn age_pending(&mut self, tick: u64) {
        while let Some((t, p)) = self.pending.front().copied() {
            if t + REFERENCE_AGE_TICKS > tick {
                break;
            }
            self.pending.pop_front();
            let cell = cell_of(p);
            if self.reference.len() >= MAX_REFERENCE_CELLS && !self.reference.contains_key(&cell) {
                continue;
            }
            let bucket = self.reference.entry(cell).or_default();
            if bucket.len() < POINTS_PER_CELL && bucket.iter().all(|q| (q - p).norm() > DUPLICATE_M)
            {
                bucket.push(p);
            }
        }
    }
}

/// The rotation about `pivot` (then the shift) that best brings each pair's first point
/// onto its second, in the least-squares sense (the closed form of 2-D Procrustes).
fn rigid_fit(pairs: &[(Point2<f64>, Point2<f64>)], pivot: Point2<f64>) -> (f64, Vector2<f64>) {
    let n = pairs.len() as f64;
    let mean_from = pairs.iter().map(|(p, _)| p - pivot).sum::<Vector2<f64>>() / n;
    let mean_to = pairs.iter().map(|(_, q)| q - pivot).sum::<Vector2<f64>>() / n;
    let (mut sin_sum, mut cos_sum) = (0.0, 0.0);
    for (p, q) in pairs {
        let a = p - pivot - mean_from;
        let b = q - pivot - mean_to;
        cos_sum += a.dot(&b);
        sin_sum += a.x * b.y - a.y * b.x;
    }
    let angle_rad = sin_sum.atan2(cos_sum);
    (angle_rad, mean_to - rotate(mean_from, angle_rad))
}

/// The smaller over the larger spread of the pairs' points (their covariance's
/// eigenvalues): near 0 when every echo lies on one straight wall, which fixes neither
/// the heading well nor the shift along the wall.
fn spread_ratio(pairs: &[(Point2<f64>, Point2<f64>)]) -> f64 {
    let n = pairs.len() as f64;
    let mean = pairs.iter().map(|(p, _)| p.coords).sum::<Vector2<f64>>() / n;
    let (mut xx, mut xy, mut yy) = (0.0, 0.0, 0.0);
    for (p, _) in pairs {
        let d = p.coords - mean;
        xx += d.x * d.x;
        xy += d.x * d.y;
        yy += d.y * d.y;
    }
    let half_trace = 0.5 * (xx + yy);
    let root = (0.25 * (xx - yy) * (xx - yy) + xy * xy).sqrt();
    let (small, large) = (half_trace - root, half_trace + root);
    if large <= 0.0 { 0.0 } else { small / large }
}

fn rotate(v: Vector2<f64>, angle_rad: f64) -> Vector2<f64> {
    let (s, c) = angle_rad.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

fn direction(angle_rad: f64) -> Vector2<f64> {
    Vector2::new(angle_rad.cos(), angle_rad.sin())
}

fn to_world(pose: &OdometryPose, body: Vector2<f64>) -> Point2<f64> {
    let (s, c) = pose.heading_rad.sin_cos();
    Point2::new(
        pose.x_m + c * body.x - s * body.y,
        pose.y_m + s * body.x + c * body.y,
    )
}

fn cell_of(p: Point2<f64>) -> (i32, i32) {
    (
        (p.x / CELL_M).floor().clamp(-1e9, 1e9) as i32,
        (p.y / CELL_M).floor().clamp(-1e9, 1e9) as i32,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::search::synthetic_room::{BEARINGS_DEG, MAX_RANGE_M, RADIUS_M, ring, room};

    /// The true pose at tick `k` of a slow loop round the middle of the room.
    fn loop_pose(k: u64) -> OdometryPose {
        let a = k as f64 * 0.01;
        OdometryPose {
            x_m: 3.0 + 1.5 * a.cos(),
            y_m: 2.0 + 1.0 * a.sin(),
            heading_rad: normalize_angle(a + std::f64::consts::FRAC_PI_2),
        }
    }

    fn error_m(a: &OdometryPose, b: &OdometryPose) -> f64 {
        Vector2::new(a.x_m - b.x_m, a.y_m - b.y_m).norm()
    }

    /// Odometry that lies by `angle_rad` about the origin and by `shift` from tick
    /// `from_tick` on.
    fn lying(truth: &OdometryPose, angle_rad: f64, shift: Vector2<f64>) -> OdometryPose {
        Correction { angle_rad, shift }.apply(truth)
    }

    #[test]
    fn a_belief_knocked_off_returns_to_the_walls_recorded_earlier() {
        let walls = room();
        let mut matcher = ScanMatcher::new(RADIUS_M, MAX_RANGE_M);
        let lie = (0.02, Vector2::new(0.1, 0.08));
        let start = 2 * REFERENCE_AGE_TICKS;
        let mut believed = loop_pose(0);
        for k in 0..start + 1500 {
            let truth = loop_pose(k);
            let odometry = if k < start {
                truth
            } else {
                lying(&truth, lie.0, lie.1)
            };
            believed = matcher.update(k, &odometry, &ring(&truth, &walls), &[]);
        }
        let truth = loop_pose(start + 1500);
        let raw = lying(&truth, lie.0, lie.1);
        assert!(
            error_m(&raw, &truth) > 0.1,
            "the lie is {} m",
            error_m(&raw, &truth)
        );
        assert!(
            error_m(&believed, &truth) < 0.3 * error_m(&raw, &truth),
            "believed {believed:?}, truth {truth:?}, odometry {raw:?}"
        );
    }

    #[test]
    fn the_reference_stays_bounded_however_far_the_belief_runs() {
        let mut matcher = ScanMatcher::new(RADIUS_M, MAX_RANGE_M);
        let ring: Vec<SonarReading> = BEARINGS_DEG
            .iter()
            .map(|deg| SonarReading {
                bearing_rad: deg.to_radians(),
                range_m: 1.0,
            })
            .collect();
        for k in 0..MAX_REFERENCE_CELLS as u64 / 4 + REFERENCE_AGE_TICKS {
            let odometry = OdometryPose {
                x_m: k as f64,
                y_m: 0.0,
                heading_rad: 0.0,
            };
            matcher.update(k, &odometry, &ring, &[]);
        }
        assert_eq!(matcher.reference_len(), MAX_REFERENCE_CELLS);
    }

    #[test]
    fn echoes_on_one_straight_wall_move_nothing() {
        let wall = [(Point2::new(-50.0, 1.0), Point2::new(50.0, 1.0))];
        let mut matcher = ScanMatcher::new(RADIUS_M, MAX_RANGE_M);
        let pose_at = |k: u64| OdometryPose {
            x_m: 0.01 * k as f64,
            y_m: 0.0,
            heading_rad: 0.0,
        };
        let start = 2 * REFERENCE_AGE_TICKS;
        for k in 0..start + 400 {
            let truth = pose_at(k % start);
            let odometry = if k < start {
                truth
            } else {
                lying(&truth, 0.0, Vector2::new(0.2, 0.0))
            };
            let believed = matcher.update(k, &odometry, &ring(&truth, &wall), &[]);
            assert_eq!(believed, odometry, "tick {k}");
        }
    }
}
