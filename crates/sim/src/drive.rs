//! Differential-drive limits: how the wheel set-points follow a commanded (v, ω) with the
//! Pioneer's acceleration, braking, turn-rate and speed limits. Pure kinematics; the physics
//! module turns the resulting velocities into body motion.

use trisearch_control::Command;
use trisearch_world::RobotSpec;

/// The limits of one robot model, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveLimits {
    pub max_speed_m_s: f64,
    pub max_turn_rate_rad_s: f64,
    pub acceleration_m_s2: f64,
    pub deceleration_m_s2: f64,
    pub rot_acceleration_rad_s2: f64,
}

impl DriveLimits {
    /// The limits of a robot spec with the world's speed limit.
    pub fn new(spec: &RobotSpec, max_speed_m_s: f64) -> DriveLimits {
        DriveLimits {
            max_speed_m_s,
            max_turn_rate_rad_s: spec.max_turn_rate_deg_s.to_radians(),
            acceleration_m_s2: spec.acceleration_m_s2,
            deceleration_m_s2: spec.deceleration_m_s2,
            rot_acceleration_rad_s2: spec.rot_acceleration_deg_s2.to_radians(),
        }
    }

    /// The command clamped to the speed and turn-rate limits; non-finite values (a buggy
    /// controller) become 0 so they never reach the physics.
    pub fn clamp(&self, command: Command) -> Command {
        let finite_or_zero = |x: f64| if x.is_finite() { x } else { 0.0 };
        Command {
            linear_m_s: finite_or_zero(command.linear_m_s)
                .clamp(-self.max_speed_m_s, self.max_speed_m_s),
            angular_rad_s: finite_or_zero(command.angular_rad_s)
                .clamp(-self.max_turn_rate_rad_s, self.max_turn_rate_rad_s),
        }
    }
}

/// The current wheel set-point of a robot: forward speed and turn rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DriveState {
    pub linear_m_s: f64,
    pub angular_rad_s: f64,
}

impl DriveState {
    /// Moves the set-point toward `target` (already clamped) over `dt_s`. Speeding up (|v|
    /// growing in the direction of travel) is limited by the acceleration, slowing down and
    /// reversing through zero by the larger braking limit, as on the Pioneer.
    pub fn advance(&mut self, target: Command, limits: &DriveLimits, dt_s: f64) {
        self.linear_m_s = approach_linear(self.linear_m_s, target.linear_m_s, limits, dt_s);
        let max_dw = limits.rot_acceleration_rad_s2 * dt_s;
        self.angular_rad_s += (target.angular_rad_s - self.angular_rad_s).clamp(-max_dw, max_dw);
    }

    /// Whether the wheels are at rest.
    pub fn is_stopped(&self) -> bool {
        self.linear_m_s == 0.0 && self.angular_rad_s == 0.0
    }
}

fn approach_linear(v: f64, target: f64, limits: &DriveLimits, dt_s: f64) -> f64 {
    let speeding_up = v * target >= 0.0 && target.abs() > v.abs();
    if speeding_up {
        let max_dv = limits.acceleration_m_s2 * dt_s;
        return v + (target - v).clamp(-max_dv, max_dv);
    }
    // Braking toward the target, or toward zero first when the target has the other sign.
    let max_dv = limits.deceleration_m_s2 * dt_s;
    let braked = v + (target - v).clamp(-max_dv, max_dv);
    if v * target < 0.0 && braked * v <= 0.0 {
        // Crossed zero within this step: spend what is left of the step accelerating the
        // other way, so reversing costs exactly brake time plus acceleration time.
        let brake_s = v.abs() / limits.deceleration_m_s2;
        let rest_s = (dt_s - brake_s).max(0.0);
        let dv = (limits.acceleration_m_s2 * rest_s).min(target.abs());
        return dv.copysign(target);
    }
    braked
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> DriveLimits {
        DriveLimits::new(&RobotSpec::default(), 0.4)
    }

    #[test]
    fn accelerates_at_the_limit_and_brakes_faster() {
        let l = limits();
        let mut s = DriveState::default();
        let go = Command {
            linear_m_s: 0.4,
            angular_rad_s: 0.0,
        };
        s.advance(go, &l, 0.1);
        assert!((s.linear_m_s - 0.03).abs() < 1e-12);
        for _ in 0..20 {
            s.advance(go, &l, 0.1);
        }
        assert_eq!(s.linear_m_s, 0.4);
        s.advance(Command::STOP, &l, 0.1);
        assert!((s.linear_m_s - 0.34).abs() < 1e-12);
    }

    #[test]
    fn reversing_brakes_then_accelerates() {
        let l = limits();
        let mut s = DriveState {
            linear_m_s: 0.03,
            angular_rad_s: 0.0,
        };
        let back = Command {
            linear_m_s: -0.4,
            angular_rad_s: 0.0,
        };
        s.advance(back, &l, 0.1);
        // 0.05 s braking, then 0.05 s at 0.3 m/s².
        assert!((s.linear_m_s + 0.015).abs() < 1e-12, "{}", s.linear_m_s);
    }

    #[test]
    fn clamps_commands_and_drops_non_finite_values() {
        let l = limits();
        let c = l.clamp(Command {
            linear_m_s: f64::NAN,
            angular_rad_s: 10.0,
        });
        assert_eq!(c.linear_m_s, 0.0);
        assert!((c.angular_rad_s - 100f64.to_radians()).abs() < 1e-12);
    }
}
