//! `calibration` (docs/algorithm.md, item 17): the odometry's distance scale calibrated
//! against the sonar's wall runs ([`crate::search::calibration`]); everything downstream
//! (frames, grid, hits) sees the corrected pose.

use crate::controller::ControllerContext;
use crate::observation::{Observation, OdometryPose};
use crate::search::calibration::ScaleCalibration;
use crate::search::pieces::Piece;

#[derive(Debug)]
pub struct Calibration(ScaleCalibration);

pub fn make(context: &ControllerContext) -> Box<dyn Piece> {
    Box::new(Calibration(ScaleCalibration::new(
        context.radius_m,
        context.sonar_max_range_m,
    )))
}

impl Piece for Calibration {
    fn name(&self) -> &'static str {
        "calibration"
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
    use super::*;
    use crate::observation::OdometryPose;

    #[test]
    fn the_robot_believes_the_calibrated_pose() {
        let context = ControllerContext::pioneer(0, 0);
        let mut piece = make(&context);
        let mut reference = ScaleCalibration::new(context.radius_m, context.sonar_max_range_m);
        for k in 0..5 {
            let obs = Observation {
                tick: k,
                tick_s: 0.1,
                odometry: OdometryPose {
                    x_m: 0.04 * k as f64,
                    y_m: 0.0,
                    heading_rad: 0.0,
                },
                sonar: Vec::new(),
                neighbours: Vec::new(),
                targets: Vec::new(),
            };
            let expected = reference.update(&obs.odometry, &obs.sonar, &obs.neighbours);
            assert_eq!(piece.believed_odometry(&obs.odometry, &obs), Some(expected));
        }
    }
}
