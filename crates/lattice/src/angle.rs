//! Angle arithmetic for the grid angle θ of `T[q, θ]`.
//!
//! A triangular lattice looks the same after a rotation by 60°, so θ is only meaningful
//! modulo 60°. Averaging the θ of several robots (rule (1) of the paper) is only meaningful
//! after each value has been moved to the representative θ + k·60° nearest to a common
//! reference; this module provides that and the reductions the canonical grid form uses.

use std::f64::consts::{PI, TAU};

/// The lattice's rotational symmetry: 60°, in radians.
pub const SYMMETRY_RAD: f64 = PI / 3.0;

/// Wraps an angle into (−π, π], the range the range-and-bearing sensor reports in.
///
/// Non-finite input comes back unchanged (NaN stays NaN) rather than panicking.
pub fn normalize_angle(angle_rad: f64) -> f64 {
    if !angle_rad.is_finite() {
        return angle_rad;
    }
    let mut wrapped = (angle_rad + PI).rem_euclid(TAU) - PI;
    // rem_euclid gives [−π, π); the sensor convention includes +π and excludes −π.
    if wrapped <= -PI {
        wrapped += TAU;
    }
    wrapped
}

/// Reduces a grid angle to [0, 60°): the representative the canonical grid form uses.
///
/// All θ + k·60° describe the same lattice, so this loses nothing about the vertex set.
pub fn canonical_angle(angle_rad: f64) -> f64 {
    if !angle_rad.is_finite() {
        return angle_rad;
    }
    let reduced = angle_rad.rem_euclid(SYMMETRY_RAD);
    // Rounding can make rem_euclid return exactly the modulus for tiny negative input.
    if reduced >= SYMMETRY_RAD {
        0.0
    } else {
        reduced
    }
}

/// The multiple k of 60° such that `angle_rad + k·60°` is nearest to `reference_rad`.
///
/// Exact halfway cases round away from zero (`f64::round`), which is deterministic.
pub fn symmetry_steps_toward(angle_rad: f64, reference_rad: f64) -> i64 {
    let steps = ((reference_rad - angle_rad) / SYMMETRY_RAD).round();
    if steps.is_finite() {
        // `as` saturates, so an absurd input gives a large but harmless count.
        steps as i64
    } else {
        0
    }
}

/// The lattice-equivalent angle θ + k·60° nearest to `reference_rad`.
///
/// This is what makes rule (1) meaningful: before averaging the θ_j received from
/// neighbours, robot i replaces each by its representative nearest to its own θ_i, so that
/// e.g. 59° and 1° (almost the same lattice) average to 60° ≡ 0° rather than to 30°.
pub fn angle_representative_near(angle_rad: f64, reference_rad: f64) -> f64 {
    let steps = symmetry_steps_toward(angle_rad, reference_rad);
    angle_rad + steps as f64 * SYMMETRY_RAD
}

/// The smallest difference between two grid angles modulo 60°, in [0, 30°].
///
/// Zero means the two angles give lattices with parallel edges.
pub fn lattice_angle_difference(a_rad: f64, b_rad: f64) -> f64 {
    let d = canonical_angle(a_rad - b_rad);
    d.min(SYMMETRY_RAD - d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_keeps_pi_and_maps_minus_pi_to_pi() {
        assert_eq!(normalize_angle(PI), PI);
        assert!((normalize_angle(-PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(3.0 * PI) - PI).abs() < 1e-9);
        assert!((normalize_angle(0.5 + TAU * 7.0) - 0.5).abs() < 1e-9);
    }

    #[test]
    fn canonical_angle_is_in_range() {
        for k in -20..20 {
            let a = canonical_angle(0.3 + k as f64 * SYMMETRY_RAD);
            assert!((a - 0.3).abs() < 1e-9, "{a}");
        }
        assert_eq!(canonical_angle(-1e-18), 0.0);
    }

    #[test]
    fn representative_of_59_near_1_is_minus_1() {
        let r = angle_representative_near(59f64.to_radians(), 1f64.to_radians());
        assert!((r - (-1f64).to_radians()).abs() < 1e-12);
    }

    #[test]
    fn lattice_angle_difference_wraps() {
        let d = lattice_angle_difference(59f64.to_radians(), 1f64.to_radians());
        assert!((d - 2f64.to_radians()).abs() < 1e-12);
    }
}
