//! trisearch: the robot calibrates its odometry's distance scale against its sonar.
//!
//! Wheel odometry may measure every metre as (1 + ε) metres, ε a per-robot constant (tyre
//! wear, load: MobileSim's `random_init` mode draws it within ±0.75 %). 30 m from the start
//! that is a quarter of a metre, as much as the robot's radius, within which the ground
//! truth counts a vertex as stood on. The sonar measures distance without that
//! error. While the robot drives towards (or away from) a flat wall that two neighbouring
//! transducers both see, the change of its perpendicular distance to that wall, from the
//! two echoes, is the true distance driven along the wall's normal; the odometry's
//! displacement along the same normal is the measured one. Each such run gives a ratio; the
//! weighted median of all of them is the scale the robot applies to its odometry
//! increments. The noise of a run is that of its two end measurements only (the distances
//! in between telescope), so a run's ratio is off by about that noise over its length and
//! weighs its length squared (a plain length weight let the many short runs, whose ratios
//! spread by ±3 %, pull the median towards 1 where the ±5 % window cut their spread off:
//! measured, half of a 1.5 % error was left); the median ignores the runs that were not
//! what they seemed (a round obstacle's chord, a robot walking in step through the beams).
//!
//! Only the distance scale is calibrated; headings pass through unchanged.

use nalgebra::{Point2, Vector2};
use trisearch_lattice::normalize_angle;

use crate::search::ratio_histogram::RatioHistogram;
use crate::{NeighbourReading, OdometryPose, SonarReading};

/// Echoes farther than this are not used (the two beams of a pair spread apart and are
/// more likely to fall on different surfaces).
const MAX_RANGE_M: f64 = 4.0;
/// Two transducers form a pair when their directions are this close (and not the same).
const PAIR_MAX_SEPARATION_RAD: f64 = 0.8;
const PAIR_MIN_SEPARATION_RAD: f64 = 0.09;
/// The two echoes of a pair must be at least this far apart to fit a wall line.
const MIN_SPAN_M: f64 = 0.1;
/// The wall's normal must be within 60° of the robot's axis (driving along a wall tells
/// nothing).
const MIN_FACING_COS: f64 = 0.5;
/// A tick with more turning than this ends a run. (Turning itself does not bias a run: the
/// distance to the wall comes from the body frame and the displacement from the odometry
/// frame. But a fast turn sweeps the beams onto other surfaces.)
const MAX_TURN_RAD_PER_TICK: f64 = 0.05;
/// A run ends when the wall's direction in the odometry frame moves by more than this (the
/// beams slid onto another surface).
const SAME_WALL_RAD: f64 = 0.035;
/// A run ends when the measured distance jumps from the one the odometry predicts by more
/// than this (another surface, a robot walking into the beam).
const JUMP_M: f64 = 0.03;
/// Per-run ratios are binned this finely between 1 ± [`MAX_CORRECTION`].
const RATIO_BIN: f64 = 0.0005;
/// Runs shorter than this (odometry metres along the normal) are dropped. (Short runs are
/// noisy, but they weigh their length squared in the median, so many of them still help
/// where long ones are rare: open floors, corridors driven along.)
const MIN_RUN_M: f64 = 0.3;
/// The estimate is shrunk towards 1 by the weight L / (L + this), L the metres of runs
/// behind it: a few metres of runs measure the scale to about half a percent, no better
/// than a wheel's typical miscalibration, so they only move it part of the way.
const SHRINK_M: f64 = 5.0;
/// The scale stays within this of 1 (a larger one is a fault, not a calibration).
const MAX_CORRECTION: f64 = 0.05;
/// An echo this close to a neighbour's position is off that robot, not off a wall.
const ROBOT_ECHO_M: f64 = 0.6;

/// A wall seen by one transducer pair: distance from the robot's centre and the direction
/// of its normal (robot to wall) in the body frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WallSighting {
    pub distance_m: f64,
    pub normal_body_rad: f64,
    /// The distance between the two echoes the wall was fitted through.
    pub span_m: f64,
    /// The normal's component along the robot's axis (the cosine of its bearing).
    facing_cos: f64,
}

#[derive(Debug, Clone, Copy)]
struct WallRun {
    start_distance_m: f64,
    last_distance_m: f64,
    /// The wall's normal in the raw odometry frame, when the run started.
    normal_rad: f64,
    /// Raw odometry displacement along that normal (towards the wall positive).
    odometry_along_m: f64,
}

/// The distance-scale calibration of one robot, and its corrected odometry pose.
#[derive(Debug, Clone)]
pub struct ScaleCalibration {
    radius_m: f64,
    sonar_max_m: f64,
    scale: f64,
    /// Squared run length (odometry metres²) by ratio bin: a run's ratio is off by its end
    /// noise over its length, so its weight is the inverse of that variance.
    ratios: RatioHistogram,
    odometry_sum_m: f64,
    last_raw: Option<OdometryPose>,
    corrected: OdometryPose,
    /// Transducer pairs (indices into the sonar readings), found on the first reading.
    pairs: Vec<(usize, usize)>,
    /// The open run of each pair.
    runs: Vec<Option<WallRun>>,
}

impl ScaleCalibration {
    pub fn new(radius_m: f64, sonar_max_m: f64) -> Self {
        Self {
            radius_m,
            sonar_max_m,
            scale: 1.0,
            ratios: RatioHistogram::new(MAX_CORRECTION, RATIO_BIN),
            odometry_sum_m: 0.0,
            last_raw: None,
            corrected: OdometryPose::default(),
            pairs: Vec::new(),
            runs: Vec::new(),
        }
    }

    /// The factor applied to odometry increments (1 until there is evidence).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Metres of wall runs the estimate rests on.
    pub fn evidence_m(&self) -> f64 {
        self.odometry_sum_m
    }

    /// Takes this tick's raw odometry and sonar in and returns the corrected pose.
    pub fn update(
        &mut self,
        raw: &OdometryPose,
        sonar: &[SonarReading],
        neighbours: &[NeighbourReading],
    ) -> OdometryPose {
        if !(raw.x_m.is_finite() && raw.y_m.is_finite() && raw.heading_rad.is_finite()) {
            return self.corrected;
        }
        let Some(last) = self.last_raw.replace(*raw) else {
            self.corrected = *raw;
            return self.corrected;
        };
        let step = Vector2::new(raw.x_m - last.x_m, raw.y_m - last.y_m);
        let turn_rad = normalize_angle(raw.heading_rad - last.heading_rad);
        self.corrected = OdometryPose {
            x_m: self.corrected.x_m + self.scale * step.x,
            y_m: self.corrected.y_m + self.scale * step.y,
            heading_rad: raw.heading_rad,
        };
        let steady = turn_rad.abs() <= MAX_TURN_RAD_PER_TICK;
        if self.pairs.is_empty() {
            self.pairs = neighbouring_pairs(sonar);
            self.runs = vec![None; self.pairs.len()];
        }
        // Each reading is in two pairs and each neighbour is tested against every echo:
        // their points are computed once a tick.
        let robots = neighbour_points(neighbours);
        let echoes: Vec<Option<Point2<f64>>> =
            sonar.iter().map(|s| self.wall_echo(s, &robots)).collect();
        for pair in 0..self.pairs.len() {
            let (a, b) = self.pairs[pair];
            let sighting = match (echoes.get(a), echoes.get(b)) {
                (Some(Some(a)), Some(Some(b))) => sight(*a, *b),
                _ => None,
            };
            self.advance(pair, sighting, raw.heading_rad, step, steady);
        }
        self.corrected
    }

    fn advance(
        &mut self,
        pair: usize,
        sighting: Option<WallSighting>,
        heading_rad: f64,
        step: Vector2<f64>,
        steady: bool,
    ) {
        let continued = match (self.runs[pair].as_mut(), sighting) {
            (Some(run), Some(seen)) if steady => {
                let normal = Vector2::new(run.normal_rad.cos(), run.normal_rad.sin());
                let along_m = step.dot(&normal);
                let predicted_m = run.last_distance_m - along_m;
                let same_wall =
                    normalize_angle(heading_rad + seen.normal_body_rad - run.normal_rad).abs()
                        <= SAME_WALL_RAD;
                if same_wall && (seen.distance_m - predicted_m).abs() <= JUMP_M {
                    run.odometry_along_m += along_m;
                    run.last_distance_m = seen.distance_m;
                    true
                } else {
                    false
                }
            }
            _ => false,
        };
        if continued {
            return;
        }
        if let Some(run) = self.runs[pair].take() {
            self.commit(&run);
        }
        self.runs[pair] = sighting.map(|seen| WallRun {
            start_distance_m: seen.distance_m,
            last_distance_m: seen.distance_m,
            normal_rad: normalize_angle(heading_rad + seen.normal_body_rad),
            odometry_along_m: 0.0,
        });
    }

    fn commit(&mut self, run: &WallRun) {
        if run.odometry_along_m.abs() < MIN_RUN_M {
            return;
        }
        let true_m = (run.start_distance_m - run.last_distance_m) * run.odometry_along_m.signum();
        let odometry_m = run.odometry_along_m.abs();
        let ratio = true_m / odometry_m;
        if self.ratios.add(ratio, odometry_m * odometry_m) {
            self.odometry_sum_m += odometry_m;
            // The estimate changes only here (it takes effect from the next tick's
            // increment on).
            let weight = self.odometry_sum_m / (self.odometry_sum_m + SHRINK_M);
            self.scale = 1.0 + weight * (self.ratios.median() - 1.0);
        }
    }

    fn wall_echo(&self, s: &SonarReading, robots: &[Point2<f64>]) -> Option<Point2<f64>> {
        wall_echo(s, robots, self.radius_m, self.sonar_max_m)
    }
}

/// Where the neighbours are, in the body frame.
pub(crate) fn neighbour_points(neighbours: &[NeighbourReading]) -> Vec<Point2<f64>> {
    neighbours
        .iter()
        .map(|n| {
            Point2::new(
                n.range_m * n.bearing_rad.cos(),
                n.range_m * n.bearing_rad.sin(),
            )
        })
        .collect()
}

/// Where reading `s` echoed, in the body frame, if it echoed off something other than the
/// robots at `robots` (body frame) within the range calibration trusts.
pub(crate) fn wall_echo(
    s: &SonarReading,
    robots: &[Point2<f64>],
    radius_m: f64,
    sonar_max_m: f64,
) -> Option<Point2<f64>> {
    let echo = s.range_m.is_finite()
        && s.bearing_rad.is_finite()
        && s.range_m < sonar_max_m - 1e-6
        && s.range_m <= MAX_RANGE_M;
    if !echo {
        return None;
    }
    let reach = radius_m + s.range_m;
    let p = Point2::new(reach * s.bearing_rad.cos(), reach * s.bearing_rad.sin());
    let off_robot = robots
        .iter()
        .all(|q| (p - q).norm() >= radius_m + ROBOT_ECHO_M);
    off_robot.then_some(p)
}

/// The wall through the echoes `pa` and `pb` of two neighbouring transducers (body frame),
/// if they span enough of it and it faces the robot's axis.
fn sight(pa: Point2<f64>, pb: Point2<f64>) -> Option<WallSighting> {
    wall_through(pa, pb).filter(|seen| seen.facing_cos.abs() >= MIN_FACING_COS)
}

/// The wall line through the echoes `pa` and `pb` (body frame), if they span enough of it
/// to fit one.
pub(crate) fn wall_through(pa: Point2<f64>, pb: Point2<f64>) -> Option<WallSighting> {
    let span = pb - pa;
    if span.norm() < MIN_SPAN_M {
        return None;
    }
    let mut normal = Vector2::new(-span.y, span.x) / span.norm();
    if normal.dot(&pa.coords) < 0.0 {
        normal = -normal;
    }
    Some(WallSighting {
        distance_m: normal.dot(&pa.coords),
        normal_body_rad: normal.y.atan2(normal.x),
        span_m: span.norm(),
        facing_cos: normal.x,
    })
}

/// Pairs of transducers with neighbouring directions (the Pioneer's duplicated side
/// transducers are one direction, not a pair).
pub(crate) fn neighbouring_pairs(sonar: &[SonarReading]) -> Vec<(usize, usize)> {
    let mut pairs = Vec::new();
    for (i, a) in sonar.iter().enumerate() {
        for (j, b) in sonar.iter().enumerate().skip(i + 1) {
            let gap = normalize_angle(a.bearing_rad - b.bearing_rad).abs();
            if (PAIR_MIN_SEPARATION_RAD..=PAIR_MAX_SEPARATION_RAD).contains(&gap) {
                pairs.push((i, j));
            }
        }
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    const RADIUS_M: f64 = 0.25;
    const BEARINGS_DEG: [f64; 4] = [10.0, -10.0, -170.0, 170.0];

    /// Sonar of a robot at `(x, heading)` on the x axis between walls at x = 0 and x = 6
    /// (each tilted by `tilt_rad` about its foot on the axis), without noise.
    fn sonar_between_walls(
        x_m: f64,
        y_m: f64,
        heading_rad: f64,
        tilt_rad: f64,
    ) -> Vec<SonarReading> {
        BEARINGS_DEG
            .iter()
            .map(|deg| {
                let bearing_rad = deg.to_radians();
                let a = heading_rad + bearing_rad;
                let dir = Vector2::new(a.cos(), a.sin());
                let origin = Point2::new(x_m, y_m) + dir * RADIUS_M;
                // Wall lines through (0,0) and (12,0), normals tilted from the x axis.
                let n = Vector2::new(tilt_rad.cos(), tilt_rad.sin());
                let mut best = 5.0f64;
                for foot in [0.0, 6.0] {
                    let denom = dir.dot(&n);
                    if denom.abs() > 1e-9 {
                        let t = (Point2::new(foot, 0.0) - origin).dot(&n) / denom;
                        if t > 0.0 {
                            best = best.min(t);
                        }
                    }
                }
                SonarReading {
                    bearing_rad,
                    range_m: best,
                }
            })
            .collect()
    }

    /// Drives back and forth along the x axis between x = 1.5 and x = 4.5 with odometry that
    /// measures every metre as `1 + error`; returns the calibration and the worst error of
    /// the corrected position over the last leg.
    fn shuttle(error: f64, tilt_rad: f64, legs: usize) -> (ScaleCalibration, f64) {
        let mut cal = ScaleCalibration::new(RADIUS_M, 5.0);
        let speed_m_per_tick = 0.04;
        let mut x = 1.5;
        let mut raw_x = 1.5;
        let mut heading = 0.0;
        let mut worst = 0.0f64;
        for leg in 0..legs {
            // Turn in place (odometry heading exact here).
            for _ in 0..30 {
                let raw = OdometryPose {
                    x_m: raw_x,
                    y_m: 0.0,
                    heading_rad: heading,
                };
                cal.update(&raw, &sonar_between_walls(x, 0.0, heading, tilt_rad), &[]);
            }
            let direction = if leg % 2 == 0 { 1.0 } else { -1.0 };
            let start_true = x;
            let start_corrected = cal.update(
                &OdometryPose {
                    x_m: raw_x,
                    y_m: 0.0,
                    heading_rad: heading,
                },
                &sonar_between_walls(x, 0.0, heading, tilt_rad),
                &[],
            );
            for _ in 0..75 {
                x += direction * speed_m_per_tick;
                raw_x += direction * speed_m_per_tick * (1.0 + error);
                let raw = OdometryPose {
                    x_m: raw_x,
                    y_m: 0.0,
                    heading_rad: heading,
                };
                let corrected =
                    cal.update(&raw, &sonar_between_walls(x, 0.0, heading, tilt_rad), &[]);
                if leg + 1 == legs {
                    let moved_true = x - start_true;
                    let moved_corrected = corrected.x_m - start_corrected.x_m;
                    worst = worst.max((moved_true - moved_corrected).abs());
                }
            }
            heading = normalize_angle(heading + std::f64::consts::PI);
        }
        (cal, worst)
    }

    #[test]
    fn a_robot_shuttling_between_walls_learns_its_distance_scale() {
        for error in [-0.015, -0.0075, 0.0075, 0.015] {
            let (cal, worst_m) = shuttle(error, 0.0, 16);
            let expected = 1.0 / (1.0 + error);
            assert!(
                (cal.scale() - expected).abs() < 2e-3,
                "error {error}: scale {} expected {expected}",
                cal.scale()
            );
            // A 3 m leg measured with the learnt scale is off by millimetres, not by
            // 3 m × error.
            assert!(worst_m < 0.005, "error {error}: worst {worst_m}");
            assert!(cal.evidence_m() >= 10.0 * SHRINK_M, "{}", cal.evidence_m());
        }
    }

    #[test]
    fn tilted_walls_give_the_same_scale() {
        for tilt_deg in [20.0f64, 45.0] {
            let (cal, _) = shuttle(0.01, tilt_deg.to_radians(), 16);
            assert!(
                (cal.scale() - 1.0 / 1.01).abs() < 2e-3,
                "tilt {tilt_deg}°: {}",
                cal.scale()
            );
        }
    }

    #[test]
    fn walls_seen_edge_on_are_not_used() {
        // Tilted 70°: the wall's normal is too far from the driving direction.
        let (cal, _) = shuttle(0.01, 70f64.to_radians(), 8);
        assert_eq!(cal.evidence_m(), 0.0);
        assert_eq!(cal.scale(), 1.0);
    }

    #[test]
    fn without_walls_the_odometry_passes_through_unchanged() {
        let mut cal = ScaleCalibration::new(RADIUS_M, 5.0);
        let empty: Vec<SonarReading> = BEARINGS_DEG
            .iter()
            .map(|d| SonarReading {
                bearing_rad: d.to_radians(),
                range_m: 5.0,
            })
            .collect();
        for k in 0..500 {
            let raw = OdometryPose {
                x_m: 0.03 * k as f64,
                y_m: -0.01 * k as f64,
                heading_rad: 0.2,
            };
            assert_eq!(cal.update(&raw, &empty, &[]), raw);
        }
    }

    #[test]
    fn echoes_off_a_neighbour_are_not_a_wall() {
        let mut cal = ScaleCalibration::new(RADIUS_M, 5.0);
        let neighbour = NeighbourReading {
            id: 1,
            range_m: 1.5,
            bearing_rad: 0.0,
        };
        let mut x = 2.0;
        for _ in 0..400 {
            x += 0.04;
            let raw = OdometryPose {
                x_m: x * 1.01,
                y_m: 0.0,
                heading_rad: 0.0,
            };
            // The robot in front keeps its distance: its echoes at 1.25 m never change.
            let sonar: Vec<SonarReading> = BEARINGS_DEG
                .iter()
                .map(|d| SonarReading {
                    bearing_rad: d.to_radians(),
                    range_m: if d.abs() < 20.0 { 1.0 } else { 5.0 },
                })
                .collect();
            cal.update(&raw, &sonar, &[neighbour]);
        }
        assert_eq!(cal.evidence_m(), 0.0);
    }
}
