//! Rigid 2D frame changes, and the relative pose of two robots from range and bearing
//! (Remark 3.1 of the paper): consensus variables travel in the sender's frame and the
//! receiver converts them into its own with the transform built here.

use nalgebra::{Isometry2, Point2, Vector2};

use crate::angle::normalize_angle;
use crate::grid::Grid;

/// A rigid transform of the plane that maps coordinates in a *child* frame to coordinates
/// in a *parent* frame: `p_parent = R(rotation) · p_child + translation`.
///
/// Read `Frame2` named `parent_from_child`: the child frame's origin is at `translation`
/// in the parent and its x-axis at angle `rotation_rad`. A robot's pose in its odometry
/// frame is exactly `odom_from_body` ([`Frame2::from_pose`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame2 {
    pub translation: Vector2<f64>,
    pub rotation_rad: f64,
}

impl Default for Frame2 {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Frame2 {
    /// The transform that changes nothing.
    pub const IDENTITY: Frame2 = Frame2 {
        translation: Vector2::new(0.0, 0.0),
        rotation_rad: 0.0,
    };

    /// A transform from its parts.
    pub const fn new(translation: Vector2<f64>, rotation_rad: f64) -> Self {
        Self {
            translation,
            rotation_rad,
        }
    }

    /// `parent_from_body` of a body standing at `(x_m, y_m)` with heading `heading_rad` in
    /// the parent frame (e.g. a robot's odometry pose gives `odom_from_body`).
    pub fn from_pose(x_m: f64, y_m: f64, heading_rad: f64) -> Self {
        Self::new(Vector2::new(x_m, y_m), heading_rad)
    }

    /// Child-frame point to parent-frame point.
    pub fn apply_point(&self, p: Point2<f64>) -> Point2<f64> {
        Point2::from(self.apply_vector(p.coords) + self.translation)
    }

    /// Child-frame direction to parent-frame direction (rotation only).
    pub fn apply_vector(&self, v: Vector2<f64>) -> Vector2<f64> {
        let (s, c) = self.rotation_rad.sin_cos();
        Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }

    /// Child-frame heading to parent-frame heading, wrapped to (−π, π].
    pub fn apply_angle(&self, angle_rad: f64) -> f64 {
        normalize_angle(angle_rad + self.rotation_rad)
    }

    /// `self ∘ inner`: if `self` is `a_from_b` and `inner` is `b_from_c`, the result is
    /// `a_from_c` (apply `inner` first).
    pub fn compose(&self, inner: &Frame2) -> Frame2 {
        Frame2 {
            translation: self.apply_vector(inner.translation) + self.translation,
            rotation_rad: normalize_angle(self.rotation_rad + inner.rotation_rad),
        }
    }

    /// The inverse: `b_from_a` from `a_from_b`.
    pub fn inverse(&self) -> Frame2 {
        let back = Frame2::new(Vector2::zeros(), -self.rotation_rad);
        Frame2 {
            translation: -back.apply_vector(self.translation),
            rotation_rad: normalize_angle(-self.rotation_rad),
        }
    }

    /// The same transform as an nalgebra isometry (for callers that prefer nalgebra).
    pub fn to_isometry(&self) -> Isometry2<f64> {
        Isometry2::new(self.translation, self.rotation_rad)
    }

    /// A transform from an nalgebra isometry.
    pub fn from_isometry(iso: &Isometry2<f64>) -> Frame2 {
        Frame2::new(iso.translation.vector, iso.rotation.angle())
    }
}

impl Grid {
    /// The same physical lattice described in the parent frame of `parent_from_child`
    /// (`self` being described in the child frame).
    ///
    /// Vertex names are preserved exactly: vertex `(i, j)` of `self` and vertex `(i, j)` of
    /// the result are the same physical point, because the basis rotates with the frame.
    /// So `nearest_vertex` commutes with frame changes, which is what lets a robot adopt a
    /// neighbour's naming by converting its grid with the relative pose.
    pub fn transformed(&self, parent_from_child: &Frame2) -> Grid {
        Grid {
            origin: parent_from_child.apply_point(self.origin),
            angle_rad: parent_from_child.apply_angle(self.angle_rad),
            side_m: self.side_m,
        }
    }
}

/// `my_body_from_their_body` from a range-and-bearing exchange (Remark 3.1).
///
/// I measure the neighbour at `range_m` and bearing β = `my_bearing_rad` in my body frame;
/// the neighbour measures me at bearing β' = `their_bearing_rad` in its body frame and
/// sends β' in its packet. Then the neighbour stands at ρ(cos β, sin β) and its heading is
/// β − β' + π: the direction from it to me is β + π in my frame and β' in its own.
///
/// The paper sends the consensus variables in a frame on the line (p_i, p_j); sending them
/// in the sender's own frame with β' attached carries the same information and lets one
/// broadcast serve every neighbour.
pub fn relative_frame_from_range_bearing(
    range_m: f64,
    my_bearing_rad: f64,
    their_bearing_rad: f64,
) -> Frame2 {
    let (s, c) = my_bearing_rad.sin_cos();
    Frame2::new(
        Vector2::new(range_m * c, range_m * s),
        normalize_angle(my_bearing_rad - their_bearing_rad + std::f64::consts::PI),
    )
}

/// `my_odom_from_their_odom`: the transform of a neighbour's odometry-frame values (its
/// consensus q and θ, its grid) into my odometry frame.
///
/// It is the composition `my_odom_from_my_body ∘ my_body_from_their_body ∘
/// their_body_from_their_odom`, with `my_pose` = my odometry pose (`my_odom_from_my_body`,
/// [`Frame2::from_pose`]), `body_to_body` from [`relative_frame_from_range_bearing`], and
/// `their_pose` = the neighbour's odometry pose that it sends in its packet. Both poses and
/// the bearings should be from the same tick; a pose from an older tick puts the error of
/// the motion since then into the transform.
pub fn odometry_frame_from_neighbour(
    my_pose: &Frame2,
    body_to_body: &Frame2,
    their_pose: &Frame2,
) -> Frame2 {
    my_pose.compose(body_to_body).compose(&their_pose.inverse())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn close(a: Point2<f64>, b: Point2<f64>) -> bool {
        (a - b).norm() < 1e-9
    }

    #[test]
    fn relative_frame_matches_ground_truth() {
        // World poses of two robots; compute what each would measure, then check the
        // reconstructed relative transform against the true one.
        let me = Frame2::from_pose(1.0, 2.0, 0.4);
        let them = Frame2::from_pose(-2.0, 3.5, -2.1);
        let them_in_me = me.inverse().apply_point(Point2::from(them.translation));
        let me_in_them = them.inverse().apply_point(Point2::from(me.translation));
        let range = them_in_me.coords.norm();
        let beta = them_in_me.y.atan2(them_in_me.x);
        let beta_back = me_in_them.y.atan2(me_in_them.x);
        let rel = relative_frame_from_range_bearing(range, beta, beta_back);
        let truth = me.inverse().compose(&them);
        assert!((rel.translation - truth.translation).norm() < 1e-9);
        assert!(normalize_angle(rel.rotation_rad - truth.rotation_rad).abs() < 1e-9);
    }

    #[test]
    fn odometry_frames_compose_to_ground_truth() {
        // Odometry frames = start poses in the world; current poses in odometry frames.
        let my_start = Frame2::from_pose(0.5, -1.0, 1.0);
        let their_start = Frame2::from_pose(4.0, 2.0, -0.3);
        let my_pose = Frame2::from_pose(1.0, 1.0, 0.2);
        let their_pose = Frame2::from_pose(-0.5, 2.0, PI * 0.7);
        let me_world = my_start.compose(&my_pose);
        let them_world = their_start.compose(&their_pose);
        let body_to_body = me_world.inverse().compose(&them_world);
        let got = odometry_frame_from_neighbour(&my_pose, &body_to_body, &their_pose);
        let truth = my_start.inverse().compose(&their_start);
        let p = Point2::new(3.0, -7.0);
        assert!(close(got.apply_point(p), truth.apply_point(p)));
    }

    #[test]
    fn isometry_round_trip() {
        let f = Frame2::from_pose(1.0, -2.0, 2.5);
        let back = Frame2::from_isometry(&f.to_isometry());
        let p = Point2::new(0.3, 0.9);
        assert!(close(f.apply_point(p), back.apply_point(p)));
        assert!(close(f.to_isometry() * p, f.apply_point(p)));
    }
}
