//! Stage 1 checked from the robots' telemetry (docs/reliability.md, "Checks"): the
//! consensus values of rule (1) stay within the range of the initial values, and the
//! team's disagreement never grows.
//!
//! θ is an angle modulo the lattice's 60° symmetry, so "within the range of the initial
//! values" is taken on that circle: for a value v, each initial θ is replaced by its
//! representative nearest v (within ±30°), and v must lie between the smallest and the
//! largest of them. q has no such check: it is a point of a lattice whose orientation
//! itself moves during the consensus, so "the hull of the initial q" has no single
//! meaning; its disagreement is checked instead. Disagreement: for θ the shortest arc of
//! the 60° circle holding every robot's θ, for q the largest origin gap
//! (`Grid::origin_gap`) over every pair of robots, each at its latest value (a robot that
//! ended stage 1 keeps its last one). It must never rise above the lowest it has been by
//! more than the tolerance. It is checked only while the θ arc is shorter than half the
//! period (30°): with the values spread wider, "the representative nearest" is ambiguous
//! for some pair, each robot averages in the chart of its own leader's reference, and no
//! measure of spread on the circle need shrink (nor do origin gaps of lattices that far
//! apart in angle mean anything).

use trisearch_lattice::Grid;
use trisearch_sim::timeline::ConsensusSample;
use trisearch_world::World;

/// The 60° symmetry of the triangular lattice.
const SYMMETRY_RAD: f64 = std::f64::consts::FRAC_PI_3;

/// How much one noisy round may move a value, from the world's range-and-bearing sensor
/// alone (never from the controller): three standard deviations of one measurement of a
/// neighbour's frame at the communication range. The relative orientation of two frames
/// comes from two bearings (√2·σ_b); a neighbour's position is off by σ_r along the ray
/// and r_c·σ_b across it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsensusTolerance {
    pub angle_rad: f64,
    pub origin_m: f64,
}

impl ConsensusTolerance {
    pub fn of(world: &World) -> ConsensusTolerance {
        let sensor = &world.robot.range_bearing;
        let bearing_rad = sensor.bearing_noise_std_deg.to_radians();
        ConsensusTolerance {
            angle_rad: 3.0 * std::f64::consts::SQRT_2 * bearing_rad,
            origin_m: 3.0 * (sensor.range_noise_std_m + world.comm_range_m * bearing_rad),
        }
    }
}

/// What the consensus did in one run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ConsensusFigures {
    /// How far a value of θ went outside the range of the initial ones, radians.
    pub angle_outside_rad: f64,
    /// How far the θ disagreement rose above the lowest it had been, radians.
    pub angle_growth_rad: f64,
    /// How far the q disagreement rose above the lowest it had been, metres.
    pub origin_growth_m: f64,
    /// The θ and q disagreement when the last value changed.
    pub final_angle_rad: f64,
    pub final_origin_m: f64,
}

impl ConsensusFigures {
    /// The checks this run fails, each with its message.
    pub fn failures(&self, tolerance: &ConsensusTolerance) -> Vec<(&'static str, String)> {
        let mut failures = Vec::new();
        if self.angle_outside_rad > tolerance.angle_rad {
            failures.push((
                "stage-1 values within the initial range",
                format!(
                    "a robot's θ went {:.2}° outside the initial values' range (tolerance {:.2}°)",
                    self.angle_outside_rad.to_degrees(),
                    tolerance.angle_rad.to_degrees()
                ),
            ));
        }
        let grew_angle = self.angle_growth_rad > tolerance.angle_rad;
        let grew_origin = self.origin_growth_m > tolerance.origin_m;
        if grew_angle || grew_origin {
            failures.push((
                "stage-1 disagreement never grows",
                format!(
                    "disagreement rose {:.2}° in θ and {:.2} m in q above its lowest \
                     (tolerances {:.2}° and {:.2} m)",
                    self.angle_growth_rad.to_degrees(),
                    self.origin_growth_m,
                    tolerance.angle_rad.to_degrees(),
                    tolerance.origin_m
                ),
            ));
        }
        failures
    }
}

/// The figures of a run's consensus samples (ordered by tick, as the timeline keeps them).
pub fn consensus_figures(samples: &[ConsensusSample], robots: usize) -> ConsensusFigures {
    let mut initial: Vec<Option<f64>> = vec![None; robots];
    for sample in samples {
        let slot = &mut initial[sample.robot as usize];
        slot.get_or_insert(sample.grid.angle_rad);
    }
    let initial: Vec<f64> = initial.into_iter().flatten().collect();
    let mut current: Vec<Option<Grid>> = vec![None; robots];
    let mut figures = ConsensusFigures::default();
    let mut lowest = (f64::INFINITY, f64::INFINITY);
    let mut reporting = 0;
    for (index, sample) in samples.iter().enumerate() {
        let slot = &mut current[sample.robot as usize];
        if slot.is_none() {
            // A robot joining the count may widen the disagreement: start the lowest afresh.
            reporting += 1;
            lowest = (f64::INFINITY, f64::INFINITY);
        }
        *slot = Some(sample.grid);
        figures.angle_outside_rad = figures
            .angle_outside_rad
            .max(outside_range_rad(sample.grid.angle_rad, &initial));
        let tick_done = samples.get(index + 1).is_none_or(|n| n.tick != sample.tick);
        if !tick_done || reporting < 2 {
            continue;
        }
        let (angle_rad, origin_m) = disagreement(&current);
        if angle_rad >= 0.5 * SYMMETRY_RAD {
            continue;
        }
        lowest = (lowest.0.min(angle_rad), lowest.1.min(origin_m));
        figures.angle_growth_rad = figures.angle_growth_rad.max(angle_rad - lowest.0);
        figures.origin_growth_m = figures.origin_growth_m.max(origin_m - lowest.1);
        (figures.final_angle_rad, figures.final_origin_m) = (angle_rad, origin_m);
    }
    figures
}

/// How far `value` lies outside the initial angles, each taken at its representative
/// nearest `value`.
fn outside_range_rad(value: f64, initial: &[f64]) -> f64 {
    let representatives = initial.iter().map(|a| {
        value + (a - value + 0.5 * SYMMETRY_RAD).rem_euclid(SYMMETRY_RAD) - 0.5 * SYMMETRY_RAD
    });
    let (low, high) = representatives.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
        (lo.min(r), hi.max(r))
    });
    if low > high {
        return 0.0;
    }
    (low - value).max(value - high).max(0.0)
}

/// The θ disagreement (the shortest arc of the 60° circle holding every θ) and the q
/// disagreement (the largest origin gap over every ordered pair).
fn disagreement(current: &[Option<Grid>]) -> (f64, f64) {
    let grids: Vec<&Grid> = current.iter().flatten().collect();
    let mut origin_m = 0.0_f64;
    for a in &grids {
        for b in &grids {
            origin_m = origin_m.max(a.origin_gap(b).norm());
        }
    }
    let angles: Vec<f64> = grids.iter().map(|g| g.angle_rad).collect();
    (circular_range_rad(&angles), origin_m)
}

/// The length of the shortest arc of the 60° circle that holds every angle: the period
/// minus the widest gap between neighbouring angles around the circle.
fn circular_range_rad(angles: &[f64]) -> f64 {
    let mut on_circle: Vec<f64> = angles.iter().map(|a| a.rem_euclid(SYMMETRY_RAD)).collect();
    on_circle.sort_by(f64::total_cmp);
    let (Some(first), Some(last)) = (on_circle.first(), on_circle.last()) else {
        return 0.0;
    };
    let wrap_gap = SYMMETRY_RAD - last + first;
    let widest = on_circle
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(wrap_gap, f64::max);
    SYMMETRY_RAD - widest
}

#[cfg(test)]
mod tests {
    use super::*;
    use trisearch_world::Point;

    fn sample(tick: u64, robot: u32, x_m: f64, angle_deg: f64) -> ConsensusSample {
        ConsensusSample {
            tick,
            robot,
            grid: Grid::new(Point::new(x_m, 0.0), angle_deg.to_radians(), 2.0),
        }
    }

    const TOLERANCE: ConsensusTolerance = ConsensusTolerance {
        angle_rad: 0.05,
        origin_m: 0.2,
    };

    #[test]
    fn averaging_towards_each_other_passes() {
        let samples = [
            sample(0, 0, 0.0, 10.0),
            sample(0, 1, 0.6, 20.0),
            sample(5, 0, 0.3, 15.0),
            sample(5, 1, 0.3, 15.0),
        ];
        let figures = consensus_figures(&samples, 2);
        assert!(figures.failures(&TOLERANCE).is_empty(), "{figures:?}");
        assert!(figures.final_angle_rad < 1e-9 && figures.final_origin_m < 1e-9);
    }

    #[test]
    fn the_range_wraps_at_the_lattice_symmetry() {
        // 58° is -2°: a value of 0° lies between the initial -2° and 2°.
        let samples = [
            sample(0, 0, 0.0, 58.0),
            sample(0, 1, 0.0, 2.0),
            sample(5, 0, 0.0, 0.0),
            sample(5, 1, 0.0, 60.0),
        ];
        let figures = consensus_figures(&samples, 2);
        assert!(figures.angle_outside_rad < 1e-9, "{figures:?}");
        assert!(figures.failures(&TOLERANCE).is_empty());
    }

    #[test]
    fn a_value_beyond_the_initial_ones_fails() {
        let samples = [
            sample(0, 0, 0.0, 10.0),
            sample(0, 1, 0.0, 20.0),
            sample(5, 0, 0.0, 26.0),
        ];
        let figures = consensus_figures(&samples, 2);
        assert!((figures.angle_outside_rad.to_degrees() - 6.0).abs() < 1e-6);
        let checks: Vec<&str> = figures.failures(&TOLERANCE).iter().map(|f| f.0).collect();
        assert!(
            checks.contains(&"stage-1 values within the initial range"),
            "{checks:?}"
        );
    }

    #[test]
    fn disagreement_that_grows_again_fails_in_either_value() {
        let apart_again = [
            sample(0, 0, 0.0, 10.0),
            sample(0, 1, 0.0, 20.0),
            sample(5, 0, 0.0, 15.0),
            sample(5, 1, 0.0, 15.0),
            sample(9, 1, 0.0, 19.0),
        ];
        let figures = consensus_figures(&apart_again, 2);
        assert!((figures.angle_growth_rad.to_degrees() - 4.0).abs() < 1e-6);
        assert_eq!(figures.failures(&TOLERANCE).len(), 1);
        let origins_apart = [
            sample(0, 0, 0.0, 10.0),
            sample(0, 1, 0.1, 10.0),
            sample(5, 1, 0.5, 10.0),
        ];
        let figures = consensus_figures(&origins_apart, 2);
        assert!((figures.origin_growth_m - 0.4).abs() < 1e-9, "{figures:?}");
        assert_eq!(
            figures.failures(&TOLERANCE)[0].0,
            "stage-1 disagreement never grows"
        );
    }

    #[test]
    fn the_theta_spread_is_the_shortest_arc_round_the_lattice_symmetry() {
        let arc = |degrees: &[f64]| {
            let radians: Vec<f64> = degrees.iter().map(|d| d.to_radians()).collect();
            circular_range_rad(&radians).to_degrees()
        };
        assert!((arc(&[10.0, 20.0]) - 10.0).abs() < 1e-9);
        assert!((arc(&[58.0, 2.0, 61.0]) - 4.0).abs() < 1e-9, "wraps at 60°");
        assert!((arc(&[0.0, 20.0, 40.0]) - 40.0).abs() < 1e-9);
        assert_eq!(arc(&[]), 0.0);
    }

    #[test]
    fn a_spread_beyond_half_the_period_is_not_judged() {
        // 0°, 20° and 40° span 40°: nothing is checked until the arc is below 30°.
        let samples = [
            sample(0, 0, 0.0, 0.0),
            sample(0, 1, 0.0, 20.0),
            sample(0, 2, 0.0, 40.0),
            sample(5, 0, 0.0, 10.0),
            sample(9, 2, 0.0, 30.0),
            sample(12, 1, 0.0, 12.0),
        ];
        let figures = consensus_figures(&samples, 3);
        assert_eq!(figures.angle_growth_rad, 0.0, "{figures:?}");
        assert!((figures.final_angle_rad.to_degrees() - 20.0).abs() < 1e-9);
    }
}
