//! Sonar readings against analytic distances: walls, a disc obstacle, another robot, and
//! max range when nothing is in range.

mod common;

use common::*;
use trisearch_sim::sonar::PIONEER_SONAR_DEG;
use trisearch_world::World;

/// f32 physics resolves surfaces to a few micrometres.
const GEOMETRY_EPS_M: f64 = 1e-4;

/// Distance from a transducer on the body surface to the walls of the square [0, side]²,
/// or None beyond `max_m`.
fn analytic_square(
    side_m: f64,
    x: f64,
    y: f64,
    radius_m: f64,
    angle_rad: f64,
    max_m: f64,
) -> Option<f64> {
    let (c, s) = (angle_rad.cos(), angle_rad.sin());
    let (ox, oy) = (x + radius_m * c, y + radius_m * s);
    let mut best = f64::INFINITY;
    if c > 1e-12 {
        best = best.min((side_m - ox) / c);
    }
    if c < -1e-12 {
        best = best.min(-ox / c);
    }
    if s > 1e-12 {
        best = best.min((side_m - oy) / s);
    }
    if s < -1e-12 {
        best = best.min(-oy / s);
    }
    (best <= max_m).then_some(best)
}

/// Distance along a ray to a disc, if it hits within `max_m`.
fn analytic_disc(
    origin: (f64, f64),
    angle_rad: f64,
    centre: (f64, f64),
    r: f64,
    max_m: f64,
) -> Option<f64> {
    let (c, s) = (angle_rad.cos(), angle_rad.sin());
    let (fx, fy) = (origin.0 - centre.0, origin.1 - centre.1);
    let b = fx * c + fy * s;
    let disc = b * b - (fx * fx + fy * fy - r * r);
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t >= 0.0 && t <= max_m).then_some(t)
}

fn world_with_sonar_noise(std_m: f64, robots: Vec<trisearch_world::Pose>, side_m: f64) -> World {
    let mut world = square_world(side_m, robots);
    world.robot = noiseless_robot();
    world.robot.sonar.range_noise_std_m = std_m;
    world
}

#[test]
fn wall_readings_match_analytic_distances() {
    // Facing -x near the left wall: the front ring sees that wall, the sides see the walls
    // at 5 m minus the radius, the rear ring sees nothing within 5 m.
    let (x, y, heading_deg) = (2.0, 5.0, 180.0);
    for (std_m, seed) in [(0.0, 1), (0.01, 1), (0.01, 2), (0.05, 3)] {
        let mut world = world_with_sonar_noise(std_m, vec![pose(x, y, heading_deg)], 10.0);
        world.seed = seed;
        let r = world.robot.radius_m;
        let max_m = world.robot.sonar.max_range_m;
        let min_m = world.robot.sonar.min_range_m;
        let mut arena = new_arena(&world);
        let bound_m = if std_m == 0.0 {
            GEOMETRY_EPS_M
        } else {
            // Five standard deviations: a deterministic seed either passes or fails, and a
            // correct model fails this with probability below 1e-6 per reading.
            5.0 * std_m + GEOMETRY_EPS_M
        };
        let mut square_errors = Vec::new();
        for _ in 0..20 {
            let o = observe(&mut arena, 0);
            assert_eq!(o.sonar.len(), 16);
            for (k, reading) in o.sonar.iter().enumerate() {
                assert_eq!(reading.bearing_rad, PIONEER_SONAR_DEG[k].to_radians());
                let angle = heading_deg.to_radians() + reading.bearing_rad;
                match analytic_square(10.0, x, y, r, angle, max_m) {
                    Some(d) => {
                        let error = reading.range_m - d;
                        assert!(
                            error.abs() <= bound_m,
                            "seed {seed} σ {std_m}: transducer {k} read {} for {d}",
                            reading.range_m
                        );
                        assert!(reading.range_m >= min_m && reading.range_m <= max_m);
                        square_errors.push(error * error);
                    }
                    None => assert_eq!(
                        reading.range_m, max_m,
                        "seed {seed}: transducer {k} should see nothing"
                    ),
                }
            }
            // Observing again without stepping draws fresh noise.
        }
        if std_m > 0.0 {
            let rms_m = (square_errors.iter().sum::<f64>() / square_errors.len() as f64).sqrt();
            assert!(
                (rms_m / std_m - 1.0).abs() < 0.25,
                "seed {seed}: noise RMS {rms_m} for σ {std_m}"
            );
        }
    }
}

#[test]
fn disc_obstacle_readings_match_analytic_distances() {
    let mut world = world_with_sonar_noise(0.0, vec![pose(2.0, 5.0, 0.0)], 10.0);
    world.obstacles = vec![circle(4.0, 5.3, 1.0)];
    let r = world.robot.radius_m;
    let max_m = world.robot.sonar.max_range_m;
    let mut arena = new_arena(&world);
    let o = observe(&mut arena, 0);
    let mut hits = 0;
    for (k, reading) in o.sonar.iter().enumerate() {
        let angle = reading.bearing_rad;
        let origin = (2.0 + r * angle.cos(), 5.0 + r * angle.sin());
        let expected = analytic_disc(origin, angle, (4.0, 5.3), 1.0, max_m)
            .or_else(|| analytic_square(10.0, 2.0, 5.0, r, angle, max_m));
        match expected {
            Some(d) => assert!(
                (reading.range_m - d).abs() < GEOMETRY_EPS_M,
                "transducer {k} read {} for {d}",
                reading.range_m
            ),
            None => assert_eq!(reading.range_m, max_m, "transducer {k}"),
        }
        hits += usize::from(analytic_disc(origin, angle, (4.0, 5.3), 1.0, max_m).is_some());
    }
    assert!(
        hits >= 3,
        "the disc should be seen by several transducers, saw {hits}"
    );
}

#[test]
fn max_range_when_nothing_is_in_range() {
    let world = world_with_sonar_noise(0.05, vec![pose(50.0, 50.0, 37.0)], 100.0);
    let max_m = world.robot.sonar.max_range_m;
    let mut arena = new_arena(&world);
    for _ in 0..10 {
        let o = observe(&mut arena, 0);
        assert!(o.sonar.iter().all(|s| s.range_m == max_m), "{:?}", o.sonar);
        step_all(&mut arena, forward(0.3));
    }
}

#[test]
fn other_robots_are_seen_and_wide_beams_see_more() {
    // A robot 1.5 m to the left (90° transducer) and one 2 m straight ahead, between the
    // ±10° transducer axes, which a single axial ray misses and a 30° beam catches.
    let robots = vec![
        pose(10.0, 10.0, 0.0),
        pose(10.0, 11.5, 0.0),
        pose(12.0, 10.0, 0.0),
    ];
    let world = world_with_sonar_noise(0.0, robots.clone(), 20.0);
    let r = world.robot.radius_m;
    let max_m = world.robot.sonar.max_range_m;
    let mut narrow = new_arena(&world);
    let o = observe(&mut narrow, 0);
    assert!(
        (o.sonar[0].range_m - (1.5 - 2.0 * r)).abs() < GEOMETRY_EPS_M,
        "{:?}",
        o.sonar[0]
    );
    assert_eq!(
        o.sonar[3].range_m, max_m,
        "an axial ray at 10° misses the robot ahead"
    );
    assert_eq!(o.sonar[4].range_m, max_m);

    let mut wide = world.clone();
    wide.robot.sonar.rays_per_beam = 7;
    let mut wide = new_arena(&wide);
    let o = observe(&mut wide, 0);
    for k in [3, 4] {
        // The nearest ray of the beam hits the robot ahead a little beyond 2 m - 2r.
        let d = o.sonar[k].range_m;
        assert!(
            d > 2.0 - 2.0 * r - 0.01 && d < 2.0 - r,
            "transducer {k} read {d}"
        );
    }
}

#[test]
fn a_sonar_dropout_reads_max_range() {
    let world = world_with_sonar_noise(0.01, vec![pose(1.0, 1.0, 0.0)], 10.0);
    let max_m = world.robot.sonar.max_range_m;
    let mut arena = new_arena(&world);
    assert!(
        observe(&mut arena, 0)
            .sonar
            .iter()
            .any(|s| s.range_m < max_m)
    );
    assert!(arena.set_sonar_dropout(0, true).is_ok());
    assert!(
        observe(&mut arena, 0)
            .sonar
            .iter()
            .all(|s| s.range_m == max_m)
    );
}

#[test]
fn fast_sonar_casts_agree_with_rapier_ray_casts() {
    // A cluttered room: boxes, discs and 40 robots driving about, each reading cross-checked
    // against a ray cast through rapier's own query pipeline.
    let mut robots = Vec::new();
    for k in 0..40 {
        let (i, j) = (k % 8, k / 8);
        robots.push(pose(
            1.5 + 2.1 * f64::from(i),
            1.5 + 3.2 * f64::from(j),
            37.0 * f64::from(k),
        ));
    }
    let mut world = world_with_sonar_noise(0.0, robots, 18.0);
    world.obstacles = vec![
        circle(4.0, 9.0, 0.8),
        circle(13.0, 4.0, 0.5),
        trisearch_world::Obstacle::Polygon(rectangle(8.0, 12.0, 10.5, 12.6)),
        trisearch_world::Obstacle::Polygon(trisearch_world::Polygon {
            vertices: vec![
                trisearch_world::Point::new(14.0, 14.0),
                trisearch_world::Point::new(17.0, 15.0),
                trisearch_world::Point::new(15.0, 17.5),
            ],
        }),
    ];
    world.robot.sonar.rays_per_beam = 3;
    let r = world.robot.radius_m;
    let spec = world.robot.sonar.clone();
    let mut arena = new_arena(&world);
    let mut compared = 0;
    for tick in 0..60u64 {
        let commands: Vec<trisearch_control::Command> = (0..40u64)
            .map(|id| trisearch_control::Command {
                linear_m_s: 0.4,
                angular_rad_s: if (tick / 10 + id) % 3 == 0 { 0.8 } else { -0.3 },
            })
            .collect();
        step_with(&mut arena, &commands);
        if tick % 10 != 0 {
            continue;
        }
        for id in 0..40u32 {
            let o = observe(&mut arena, id);
            let p = true_pose(&arena, id);
            let scene = match arena.physics().rays_from(id) {
                Ok(scene) => scene,
                Err(e) => panic!("{e}"),
            };
            for (k, reading) in o.sonar.iter().enumerate() {
                let width = spec.beam_width_deg.to_radians();
                let mut nearest = f64::INFINITY;
                for ray in 0..3 {
                    let a = p.heading_rad
                        + reading.bearing_rad
                        + width * ((f64::from(ray) + 0.5) / 3.0 - 0.5);
                    let origin = [p.x_m + r * a.cos(), p.y_m + r * a.sin()];
                    if let Some(d) = scene.cast(origin, [a.cos(), a.sin()], spec.max_range_m) {
                        nearest = nearest.min(d);
                    }
                }
                let expected = if nearest <= spec.max_range_m {
                    nearest.clamp(spec.min_range_m, spec.max_range_m)
                } else {
                    spec.max_range_m
                };
                // Rapier works in f32; the fast path in f64.
                assert!(
                    (reading.range_m - expected).abs() < 1e-3,
                    "tick {tick} robot {id} transducer {k}: fast {} rapier {expected}",
                    reading.range_m
                );
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 6 * 40 * 16);
}
