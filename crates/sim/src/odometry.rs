//! Wheel odometry: each robot's pose in its own start frame, integrated from its true wheel
//! motion through a miscalibrated model, so the belief drifts from the truth.
//!
//! Noise model (as Stage/MobileSim: each robot's odometry is miscalibrated by factors drawn
//! once, from the robot's own odometry stream, when the run starts):
//! - distance scale error ε_d ~ N(0, σ_d²), σ_d = `distance_error_m_per_m`: every metre
//!   travelled is measured as (1 + ε_d) metres, so after a distance D the position error has
//!   standard deviation σ_d·D;
//! - turn scale error ε_θ ~ N(0, σ_θ²), σ_θ = `heading_error_deg_per_deg`: every angle
//!   turned is measured as (1 + ε_θ) times itself;
//! - heading drift κ ~ N(0, σ_κ²), σ_κ = `heading_drift_deg_per_m` (in radians per metre):
//!   every metre driven forward adds κ to the measured heading (unequal wheel diameters),
//!   so the heading error after D metres has standard deviation σ_κ·D.
//!
//! With all three at zero the odometry equals the true pose in the start frame exactly (up
//! to rounding). A fault may multiply all three errors by a factor from some time on.

use rand_pcg::Pcg64;
use trisearch_control::OdometryPose;
use trisearch_world::spec::OdometrySpec;

use crate::error::SimError;
use crate::noise::standard_normal;
use crate::physics::{WheelMotion, wrap_angle};

/// One robot's odometry.
#[derive(Debug, Clone)]
pub struct Odometry {
    pose: OdometryPose,
    /// Standard normal draws of the three calibration errors, scaled at use so that a fault
    /// can change the error magnitude without redrawing.
    z_distance: f64,
    z_turn: f64,
    z_drift: f64,
    distance_std_m_per_m: f64,
    turn_std_rad_per_rad: f64,
    drift_std_rad_per_m: f64,
    factor: f64,
}

impl Odometry {
    /// A robot's odometry at its start pose, drawing its calibration errors from `rng`.
    pub fn new(spec: &OdometrySpec, rng: &mut Pcg64) -> Result<Odometry, SimError> {
        let non_negative = |what: &'static str, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(value)
            } else {
                Err(SimError::BadParameter { what, value })
            }
        };
        let distance_std_m_per_m = non_negative(
            "odometry distance_error_m_per_m",
            spec.distance_error_m_per_m,
        )?;
        let turn_std_rad_per_rad = non_negative(
            "odometry heading_error_deg_per_deg",
            spec.heading_error_deg_per_deg,
        )?;
        let drift_std_rad_per_m = non_negative(
            "odometry heading_drift_deg_per_m",
            spec.heading_drift_deg_per_m,
        )?
        .to_radians();
        // Always three draws, so the stream's use does not depend on the spec.
        let z_distance = standard_normal(rng);
        let z_turn = standard_normal(rng);
        let z_drift = standard_normal(rng);
        Ok(Odometry {
            pose: OdometryPose::default(),
            z_distance,
            z_turn,
            z_drift,
            distance_std_m_per_m,
            turn_std_rad_per_rad,
            drift_std_rad_per_m,
            factor: 1.0,
        })
    }

    /// The current odometry pose.
    pub fn pose(&self) -> OdometryPose {
        self.pose
    }

    /// Multiplies every error standard deviation by `factor` (≥ 0) from now on.
    pub fn set_noise_factor(&mut self, factor: f64) {
        if factor.is_finite() && factor >= 0.0 {
            self.factor = factor;
        }
    }

    /// Integrates one tick of wheel motion.
    pub fn integrate(&mut self, motion: &WheelMotion) {
        let scale = 1.0 + self.factor * self.distance_std_m_per_m * self.z_distance;
        let forward_m = motion.forward_m * scale;
        let lateral_m = motion.lateral_m * scale;
        let turn_rad = motion.turn_rad
            * (1.0 + self.factor * self.turn_std_rad_per_rad * self.z_turn)
            + motion.forward_m * self.factor * self.drift_std_rad_per_m * self.z_drift;
        let h = self.pose.heading_rad;
        let (s, c) = (libm::sin(h), libm::cos(h));
        self.pose.x_m += c * forward_m - s * lateral_m;
        self.pose.y_m += s * forward_m + c * lateral_m;
        self.pose.heading_rad = wrap_angle(h + turn_rad);
    }
}
