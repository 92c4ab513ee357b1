//! `scan-match` (issue 15's localisation): the belief kept consistent with the walls the
//! robot recorded earlier, by matching each ring of echoes against them
//! ([`crate::search::localisation`]); everything downstream (frames, grid, hits, the
//! sight map) sees the corrected pose.

use crate::controller::ControllerContext;
use crate::observation::{Observation, OdometryPose};
use crate::search::localisation::ScanMatcher;
use crate::search::pieces::Piece;

#[derive(Debug)]
pub struct ScanMatch(ScanMatcher);

pub fn make(context: &ControllerContext) -> Box<dyn Piece> {
    Box::new(ScanMatch(ScanMatcher::new(
        context.radius_m,
        context.sonar_max_range_m,
    )))
}

impl Piece for ScanMatch {
    fn name(&self) -> &'static str {
        "scan-match"
    }

    fn believed_odometry(
        &mut self,
        odometry: &OdometryPose,
        obs: &Observation,
    ) -> Option<OdometryPose> {
        Some(
            self.0
                .update(obs.tick, odometry, &obs.sonar, &obs.neighbours),
        )
    }
}
