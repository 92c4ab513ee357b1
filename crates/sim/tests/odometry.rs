//! Odometry: exact without noise, and with noise an error that grows with distance (or angle
//! turned) at about the configured rate, over many seeds.

mod common;

use common::*;
use trisearch_control::{Command, OdometryPose};
use trisearch_world::{Pose, World};

/// The true pose `p` expressed in the frame of the start pose `s`.
fn in_start_frame(s: &Pose, p: &Pose) -> OdometryPose {
    let (dx, dy) = (p.x_m - s.x_m, p.y_m - s.y_m);
    let (sn, c) = (s.heading_rad.sin(), s.heading_rad.cos());
    OdometryPose {
        x_m: c * dx + sn * dy,
        y_m: -sn * dx + c * dy,
        heading_rad: angle_diff(p.heading_rad, s.heading_rad),
    }
}

fn wiggle(tick: u64, id: u64) -> Command {
    let phase = (tick / 30 + id) % 4;
    Command {
        linear_m_s: [0.4, 0.25, -0.2, 0.4][phase as usize],
        angular_rad_s: [0.3, -1.2, 0.5, 0.0][phase as usize],
    }
}

#[test]
fn noiseless_odometry_is_the_true_pose_in_the_start_frame() {
    // Three robots in a small room so they also bump into walls and each other.
    let mut world = square_world(
        6.0,
        vec![
            pose(1.5, 1.5, 30.0),
            pose(4.5, 1.5, 120.0),
            pose(3.0, 4.5, -100.0),
        ],
    );
    world.robot = noiseless_robot();
    let starts = world.robot_poses.clone();
    let mut arena = new_arena(&world);
    for tick in 0..600u64 {
        let commands: Vec<Command> = (0..3).map(|id| wiggle(tick, id)).collect();
        step_with(&mut arena, &commands);
        for id in 0..3u32 {
            let odometry = observe(&mut arena, id).odometry;
            let truth = in_start_frame(&starts[id as usize], &true_pose(&arena, id));
            assert!(
                (odometry.x_m - truth.x_m).abs() < 1e-6
                    && (odometry.y_m - truth.y_m).abs() < 1e-6
                    && angle_diff(odometry.heading_rad, truth.heading_rad).abs() < 1e-9,
                "tick {tick} robot {id}: odometry {odometry:?} truth {truth:?}"
            );
        }
    }
    let contacts = arena.contacts();
    assert!(
        contacts.robot_wall + contacts.robot_robot > 0,
        "the script should bump into things"
    );
}

fn odometry_world(seed: u64, distance: f64, turn_deg_per_deg: f64, drift_deg_per_m: f64) -> World {
    let mut world = square_world(30.0, vec![pose(2.0, 15.0, 0.0)]);
    world.robot = noiseless_robot();
    world.robot.odometry.distance_error_m_per_m = distance;
    world.robot.odometry.heading_error_deg_per_deg = turn_deg_per_deg;
    world.robot.odometry.heading_drift_deg_per_m = drift_deg_per_m;
    world.seed = seed;
    world
}

/// Root mean square over seeds.
fn rms(values: &[f64]) -> f64 {
    (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt()
}

const SEEDS: u64 = 48;
/// With 48 seeds the RMS of a normal sample is within ±30 % of σ with probability > 0.999.
const RATE_TOLERANCE: f64 = 0.3;

#[test]
fn distance_error_grows_at_the_configured_rate() {
    let rate_m_per_m = 0.0075;
    let (mut at_5_m, mut at_20_m) = (Vec::new(), Vec::new());
    for seed in 1..=SEEDS {
        let mut arena = new_arena(&odometry_world(seed, rate_m_per_m, 0.0, 0.0));
        let start = true_pose(&arena, 0);
        let mut marked_5 = false;
        while arena.distance_driven_m()[0] < 20.0 {
            step_all(&mut arena, forward(0.4));
            let driven_m = arena.distance_driven_m()[0];
            let error_m = {
                let odometry = observe(&mut arena, 0).odometry;
                let truth = in_start_frame(&start, &true_pose(&arena, 0));
                ((odometry.x_m - truth.x_m).powi(2) + (odometry.y_m - truth.y_m).powi(2)).sqrt()
            };
            if !marked_5 && driven_m >= 5.0 {
                at_5_m.push(error_m / driven_m);
                marked_5 = true;
            }
            if driven_m >= 20.0 {
                at_20_m.push(error_m / driven_m);
            }
        }
    }
    for (label, errors) in [("5 m", &at_5_m), ("20 m", &at_20_m)] {
        let rate = rms(errors);
        assert!(
            (rate / rate_m_per_m - 1.0).abs() < RATE_TOLERANCE,
            "after {label}: RMS error {rate} m per m over seeds 1..={SEEDS}, configured {rate_m_per_m}"
        );
    }
}

#[test]
fn heading_drift_grows_with_distance_and_turn_error_with_angle() {
    let drift_deg_per_m = 0.1;
    let turn_deg_per_deg = 0.01;
    let (mut drift, mut turn) = (Vec::new(), Vec::new());
    for seed in 1..=SEEDS {
        // Straight for 10 m: heading error from drift only.
        let mut arena = new_arena(&odometry_world(seed, 0.0, 0.0, drift_deg_per_m));
        while arena.distance_driven_m()[0] < 10.0 {
            step_all(&mut arena, forward(0.4));
        }
        let d = arena.distance_driven_m()[0];
        let o = observe(&mut arena, 0).odometry;
        let truth = angle_diff(true_pose(&arena, 0).heading_rad, 0.0);
        drift.push(angle_diff(o.heading_rad, truth).to_degrees() / d);

        // Spinning in place for 36 s at 100 °/s: about 3600° turned.
        let mut arena = new_arena(&odometry_world(seed, 0.0, turn_deg_per_deg, 0.0));
        let mut turned_rad = 0.0;
        for _ in 0..360 {
            step_all(
                &mut arena,
                Command {
                    linear_m_s: 0.0,
                    angular_rad_s: 2.0,
                },
            );
            turned_rad += arena.physics().wheel_motion()[0].turn_rad;
        }
        let o = observe(&mut arena, 0).odometry;
        let truth = true_pose(&arena, 0).heading_rad;
        turn.push(angle_diff(o.heading_rad, truth) / turned_rad);
    }
    let drift_rate = rms(&drift);
    assert!(
        (drift_rate / drift_deg_per_m - 1.0).abs() < RATE_TOLERANCE,
        "heading drift {drift_rate} °/m over seeds 1..={SEEDS}, configured {drift_deg_per_m}"
    );
    let turn_rate = rms(&turn);
    assert!(
        (turn_rate / turn_deg_per_deg - 1.0).abs() < RATE_TOLERANCE,
        "turn error {turn_rate} °/° over seeds 1..={SEEDS}, configured {turn_deg_per_deg}"
    );
}
