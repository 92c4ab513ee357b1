//! Test support: the noiseless sonar ring of a robot in a room of straight walls, for the
//! localisation and calibration tests.

use nalgebra::{Point2, Vector2};
use rand_pcg::Pcg64;

use crate::baselines::mantegna::standard_normal;

use crate::observation::{OdometryPose, SonarReading};

pub const RADIUS_M: f64 = 0.25;
pub const MAX_RANGE_M: f64 = 5.0;
/// The Pioneer ring's bearings, degrees.
pub const BEARINGS_DEG: [f64; 16] = [
    90.0, 50.0, 30.0, 10.0, -10.0, -30.0, -50.0, -90.0, -90.0, -130.0, -150.0, -170.0, 170.0,
    150.0, 130.0, 90.0,
];

/// The ring a robot at `pose` (the truth) reads between `walls`.
pub fn ring(pose: &OdometryPose, walls: &[(Point2<f64>, Point2<f64>)]) -> Vec<SonarReading> {
    BEARINGS_DEG
        .iter()
        .map(|deg| {
            let bearing_rad = deg.to_radians();
            let d = direction(pose.heading_rad + bearing_rad);
            let from = Point2::new(pose.x_m, pose.y_m) + d * RADIUS_M;
            let range_m = walls
                .iter()
                .filter_map(|(a, b)| ray_hit(from, d, *a, *b))
                .fold(MAX_RANGE_M, f64::min);
            SonarReading {
                bearing_rad,
                range_m,
            }
        })
        .collect()
}

/// [`ring`] with Gaussian range noise of `std_m` (the sonar's default: 0.01 m) on every
/// echo, drawn from `rng`.
pub fn noisy_ring(
    pose: &OdometryPose,
    walls: &[(Point2<f64>, Point2<f64>)],
    std_m: f64,
    rng: &mut Pcg64,
) -> Vec<SonarReading> {
    let mut readings = ring(pose, walls);
    for r in &mut readings {
        if r.range_m < MAX_RANGE_M {
            r.range_m = (r.range_m + std_m * standard_normal(rng)).clamp(0.0, MAX_RANGE_M);
        }
    }
    readings
}

fn direction(angle_rad: f64) -> Vector2<f64> {
    Vector2::new(angle_rad.cos(), angle_rad.sin())
}

fn ray_hit(from: Point2<f64>, d: Vector2<f64>, a: Point2<f64>, b: Point2<f64>) -> Option<f64> {
    let e = b - a;
    let denom = d.x * e.y - d.y * e.x;
    if denom.abs() < 1e-12 {
        return None;
    }
    let w = a - from;
    let t = (w.x * e.y - w.y * e.x) / denom;
    let u = (w.x * d.y - w.y * d.x) / denom;
    (t >= 0.0 && (0.0..=1.0).contains(&u)).then_some(t)
}

/// A 6 × 4 m room with its corner at the origin.
pub fn room() -> Vec<(Point2<f64>, Point2<f64>)> {
    let c = [(0.0, 0.0), (6.0, 0.0), (6.0, 4.0), (0.0, 4.0)].map(|(x, y)| Point2::new(x, y));
    (0..4).map(|k| (c[k], c[(k + 1) % 4])).collect()
}
