//! `heading-calibration` (issue 15's localisation, in `trisearch-holes`): the odometry's
//! heading scale calibrated against the turn of the walls the sonar tracks
//! ([`crate::search::heading_calibration`]); `scan-match`, after it, corrects what is left.

use crate::controller::ControllerContext;
use crate::observation::{Observation, OdometryPose};
use crate::search::heading_calibration::HeadingCalibration;
use crate::search::pieces::Piece;

#[derive(Debug)]
pub struct HeadingScale(HeadingCalibration);

pub fn make(context: &ControllerContext) -> Box<dyn Piece> {
    Box::new(HeadingScale(HeadingCalibration::new(
        context.radius_m,
        context.sonar_max_range_m,
    )))
}

impl Piece for HeadingScale {
    fn name(&self) -> &'static str {
        "heading-calibration"
    }

    fn believed_odometry(
        &mut self,
        odometry: &OdometryPose,
        obs: &Observation,
    ) -> Option<OdometryPose> {
        Some(self.0.update(odometry, &obs.sonar, &obs.neighbours))
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector2;
    use rand::SeedableRng;
    use rand_pcg::Pcg64;
    use trisearch_lattice::normalize_angle;

    use crate::observation::{OdometryPose, SonarReading};
    use crate::search::calibration::ScaleCalibration;
    use crate::search::heading_calibration::HeadingCalibration;
    use crate::search::localisation::ScanMatcher;
    use crate::search::synthetic_room::{MAX_RANGE_M, RADIUS_M, noisy_ring, room};

    /// Stage's position model at its bounds (docs/world-format.md, `stage`): every metre
    /// measured 3 % wrong, every turn 5 %, both too long or both too short.
    const STAGE_ERRORS: [(f64, f64); 2] = [(0.03, 0.05), (-0.03, -0.05)];
    /// The bound: the robot's radius, within which the ground truth counts a vertex as
    /// stood on.
    const BOUND_M: f64 = RADIUS_M;

    /// The true motion, one tick at a time, of laps round a 4 × 2 m rectangle inside the
    /// 6 × 4 m room: 0.4 m/s along the sides, a quarter turn in place at each corner.
    fn laps(count: usize) -> Vec<(f64, f64)> {
        let side = |m: f64| vec![(0.04, 0.0); (m / 0.04).round() as usize];
        let corner = vec![(0.0, std::f64::consts::FRAC_PI_2 / 30.0); 30];
        let mut motion = Vec::new();
        for _ in 0..count {
            for m in [4.0, 2.0, 4.0, 2.0] {
                motion.extend(side(m));
                motion.extend(corner.iter().copied());
            }
        }
        motion
    }

    /// The worst distance between the truth and what the robot believes over five laps
    /// driven with Stage's odometry error, the belief made by `believe` from the odometry
    /// and the ring; and the worst distance of the raw odometry.
    fn worst_errors(
        seed: u64,
        (distance_error, heading_error): (f64, f64),
        mut believe: impl FnMut(u64, &OdometryPose, &[SonarReading]) -> OdometryPose,
    ) -> (f64, f64) {
        let walls = room();
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut truth = OdometryPose {
            x_m: 1.0,
            y_m: 1.0,
            heading_rad: 0.0,
        };
        let mut raw = truth;
        let (mut worst_belief, mut worst_raw) = (0.0f64, 0.0f64);
        let error = |a: &OdometryPose, truth: &OdometryPose| {
            Vector2::new(a.x_m - truth.x_m, a.y_m - truth.y_m).norm()
        };
        for (tick, (forward_m, turn_rad)) in laps(5).into_iter().enumerate() {
            truth.x_m += forward_m * truth.heading_rad.cos();
            truth.y_m += forward_m * truth.heading_rad.sin();
            truth.heading_rad = normalize_angle(truth.heading_rad + turn_rad);
            let measured_m = forward_m * (1.0 + distance_error);
            raw.x_m += measured_m * raw.heading_rad.cos();
            raw.y_m += measured_m * raw.heading_rad.sin();
            raw.heading_rad = normalize_angle(raw.heading_rad + turn_rad * (1.0 + heading_error));
            let ring = noisy_ring(&truth, &walls, 0.01, &mut rng);
            let believed = believe(tick as u64, &raw, &ring);
            worst_belief = worst_belief.max(error(&believed, &truth));
            worst_raw = worst_raw.max(error(&raw, &truth));
        }
        (worst_belief, worst_raw)
    }

    /// `trisearch-holes`'s localisation: `calibration`, then `heading-calibration` (or not),
    /// then `scan-match`, each correcting the pose the one before made.
    fn localised(
        with_heading: bool,
    ) -> impl FnMut(u64, &OdometryPose, &[SonarReading]) -> OdometryPose {
        let mut scale = ScaleCalibration::new(RADIUS_M, MAX_RANGE_M);
        let mut heading = HeadingCalibration::new(RADIUS_M, MAX_RANGE_M);
        let mut matcher = ScanMatcher::new(RADIUS_M, MAX_RANGE_M);
        move |tick, raw, ring| {
            let mut pose = scale.update(raw, ring, &[]);
            if with_heading {
                pose = heading.update(&pose, ring, &[]);
            }
            matcher.update(tick, &pose, ring, &[])
        }
    }

    #[test]
    fn a_robot_with_stage_odometry_keeps_its_belief_within_its_radius() {
        for errors in STAGE_ERRORS {
            for seed in 1..=3 {
                let (with, raw) = worst_errors(seed, errors, localised(true));
                let (without, _) = worst_errors(seed, errors, localised(false));
                let case = format!("seed {seed}, errors {errors:?}");
                eprintln!("{case}: with {with:.3} m, without {without:.3} m, raw {raw:.3} m");
                assert!(with <= BOUND_M, "{case}: {with} m with the piece");
                assert!(without > BOUND_M, "{case}: {without} m without the piece");
                assert!(raw > BOUND_M, "{case}: the raw odometry is {raw} m off");
            }
        }
    }
}
