//! The target detector: targets within the sensing range r_s of a robot's centre and, if
//! the spec asks for it, in line of sight (walls and obstacles hide them, robots do not),
//! reported as id (the index in the world's target list), range and body-frame bearing.
//!
//! Noise model: as the range-and-bearing sensor (see [`crate::range_bearing`]) with the
//! detector's own standard deviations; detection depends on the true distance only.

use rand_pcg::Pcg64;
use trisearch_control::TargetReading;
use trisearch_world::spec::TargetDetectorSpec;
use trisearch_world::{Point, Pose};

use crate::error::SimError;
use crate::range_bearing::RangeBearingNoise;

/// The detector model and the targets of the world.
#[derive(Debug, Clone)]
pub struct TargetDetector {
    targets: Vec<Point>,
    range_m: f64,
    line_of_sight: bool,
    noise: RangeBearingNoise,
}

impl TargetDetector {
    pub fn new(
        spec: &TargetDetectorSpec,
        targets: &[Point],
        sensing_range_m: f64,
    ) -> Result<TargetDetector, SimError> {
        if !(sensing_range_m.is_finite() && sensing_range_m >= 0.0) {
            return Err(SimError::BadParameter {
                what: "sensing_range_m",
                value: sensing_range_m,
            });
        }
        Ok(TargetDetector {
            targets: targets.to_vec(),
            range_m: sensing_range_m,
            line_of_sight: spec.line_of_sight,
            noise: RangeBearingNoise::new(
                "target detector noise",
                spec.range_noise_std_m,
                spec.bearing_noise_std_deg,
            )?,
        })
    }

    /// The targets a robot at `pose` detects, ascending id, into `out`. `blocked` is the
    /// walls-only line-of-sight query.
    pub fn sense(
        &self,
        pose: &Pose,
        blocked: impl Fn(Point, Point) -> bool,
        rng: &mut Pcg64,
        out: &mut Vec<TargetReading>,
    ) {
        out.clear();
        let me = Point::new(pose.x_m, pose.y_m);
        let range2 = self.range_m * self.range_m;
        for (id, &target) in self.targets.iter().enumerate() {
            let (dx, dy) = (target.x - me.x, target.y - me.y);
            if dx * dx + dy * dy > range2 || (self.line_of_sight && blocked(me, target)) {
                continue;
            }
            let (range_m, bearing_rad) = self.noise.measure(pose, target, rng);
            out.push(TargetReading {
                // Target lists come from world files; more than 4 billion is not a world.
                id: id as u32,
                range_m,
                bearing_rad,
            });
        }
    }
}
