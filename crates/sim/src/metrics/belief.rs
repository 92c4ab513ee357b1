//! Belief error: how far each robot's own estimate of where it is lies from where it is.
//!
//! A robot believes a pose in its odometry frame, whose origin and x-axis are its true
//! start pose; the simulator puts the belief in world coordinates through that pose and
//! measures it against the true position. The belief is the controller's own estimate
//! (`Telemetry::belief`) where it reports one, else the odometry it last observed.

use trisearch_control::OdometryPose;
use trisearch_lattice::Frame2;
use trisearch_world::{Point, Pose};

/// The true start pose as the frame that maps odometry coordinates to world coordinates.
pub fn odometry_frame(start: &Pose) -> Frame2 {
    Frame2::from_pose(start.x_m, start.y_m, start.heading_rad)
}

/// A pose of the odometry frame `frame` in world coordinates: the point and the heading.
pub fn in_world(frame: &Frame2, pose: &OdometryPose) -> (Point, f64) {
    let p = frame.apply_point(Point::new(pose.x_m, pose.y_m));
    (p, frame.apply_angle(pose.heading_rad))
}

/// Per robot, the distance from its belief to its true position, metres.
pub fn belief_errors_m(starts: &[Pose], beliefs: &[OdometryPose], positions: &[Point]) -> Vec<f64> {
    starts
        .iter()
        .zip(beliefs)
        .zip(positions)
        .map(|((start, belief), truth)| {
            let (believed, _) = in_world(&odometry_frame(start), belief);
            (believed - truth).norm()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_belief_is_measured_in_the_world_through_the_true_start_pose() {
        // Started at (2, 1) facing +y; believes it drove 3 m straight ahead and 0.5 m left.
        let start = Pose {
            x_m: 2.0,
            y_m: 1.0,
            heading_rad: std::f64::consts::FRAC_PI_2,
        };
        let belief = OdometryPose {
            x_m: 3.0,
            y_m: 0.5,
            heading_rad: 0.0,
        };
        let truth = Point::new(1.5, 4.0);
        let errors = belief_errors_m(&[start], &[belief], &[truth]);
        assert!(errors[0] < 1e-9, "believed (1.5, 4): {errors:?}");
        let errors = belief_errors_m(&[start], &[belief], &[Point::new(1.5, 4.3)]);
        assert!((errors[0] - 0.3).abs() < 1e-9, "{errors:?}");
    }
}
