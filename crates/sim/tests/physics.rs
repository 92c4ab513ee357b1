//! Physics: walls and robots stop a robot, nothing passes through anything, and the drive
//! respects its speed and acceleration limits on every tick.

mod common;

use common::*;
use trisearch_control::Command;
use trisearch_world::Obstacle;

/// Rapier's allowed penetration is 5 mm at a 1 m length unit; leave a little room for it.
const PENETRATION_TOLERANCE_M: f64 = 0.01;

#[test]
fn a_robot_driven_at_a_wall_stops_at_the_wall() {
    let world = square_world(10.0, vec![pose(5.0, 5.0, 0.0)]);
    let r = world.robot.radius_m;
    let mut arena = new_arena(&world);
    // 30 s at up to 0.4 m/s: the 4.75 m to the wall and then 15 s pushing against it.
    for tick in 0..300 {
        step_all(&mut arena, forward(0.4));
        let p = true_pose(&arena, 0);
        assert!(
            p.x_m <= 10.0 - r + PENETRATION_TOLERANCE_M,
            "tick {tick}: x = {} beyond the wall",
            p.x_m
        );
        assert!(
            (p.y_m - 5.0).abs() < 1e-3,
            "tick {tick}: slid sideways to y = {}",
            p.y_m
        );
    }
    let p = true_pose(&arena, 0);
    assert!(
        (p.x_m - (10.0 - r)).abs() < PENETRATION_TOLERANCE_M,
        "stopped at x = {}, expected about {}",
        p.x_m,
        10.0 - r
    );
    assert_eq!(arena.contacts().robot_wall, 1, "one contact start");
    assert_eq!(arena.contacts().robot_robot, 0);
}

#[test]
fn a_robot_driven_at_obstacles_stays_outside_them() {
    // A disc and a square obstacle, each straight ahead of one robot.
    let mut world = square_world(20.0, vec![pose(2.0, 5.0, 0.0), pose(2.0, 15.0, 0.0)]);
    world.obstacles = vec![
        circle(8.0, 5.0, 1.0),
        Obstacle::Polygon(rectangle(8.0, 14.0, 10.0, 16.0)),
    ];
    let r = world.robot.radius_m;
    let mut arena = new_arena(&world);
    for tick in 0..300 {
        step_all(&mut arena, forward(0.4));
        let disc = true_pose(&arena, 0);
        let gap_m = ((disc.x_m - 8.0).powi(2) + (disc.y_m - 5.0).powi(2)).sqrt() - 1.0 - r;
        assert!(
            gap_m > -PENETRATION_TOLERANCE_M,
            "tick {tick}: into the disc by {gap_m}"
        );
        let square = true_pose(&arena, 1);
        assert!(
            square.x_m <= 8.0 - r + PENETRATION_TOLERANCE_M,
            "tick {tick}: into the square at x = {}",
            square.x_m
        );
    }
    let disc = true_pose(&arena, 0);
    assert!((disc.x_m - (8.0 - 1.0 - r)).abs() < PENETRATION_TOLERANCE_M);
    let square = true_pose(&arena, 1);
    assert!((square.x_m - (8.0 - r)).abs() < PENETRATION_TOLERANCE_M);
    assert_eq!(arena.contacts().robot_wall, 2);
}

#[test]
fn robots_driven_head_on_do_not_pass_through_each_other() {
    let world = square_world(10.0, vec![pose(3.0, 5.0, 0.0), pose(7.0, 5.0, 180.0)]);
    let r = world.robot.radius_m;
    let mut arena = new_arena(&world);
    for tick in 0..200 {
        step_all(&mut arena, forward(0.4));
        let (a, b) = (true_pose(&arena, 0), true_pose(&arena, 1));
        assert!(
            a.x_m < b.x_m,
            "tick {tick}: passed through ({} vs {})",
            a.x_m,
            b.x_m
        );
        let gap_m = (b.x_m - a.x_m) - 2.0 * r;
        assert!(
            gap_m > -PENETRATION_TOLERANCE_M,
            "tick {tick}: overlap {gap_m}"
        );
    }
    let (a, b) = (true_pose(&arena, 0), true_pose(&arena, 1));
    assert!(((b.x_m - a.x_m) - 2.0 * r).abs() < PENETRATION_TOLERANCE_M);
    // Equal robots pushing equally meet in the middle.
    assert!(
        (a.x_m + b.x_m - 10.0).abs() < 0.02,
        "met at {} and {}",
        a.x_m,
        b.x_m
    );
    assert_eq!(arena.contacts().robot_robot, 1);
    assert_eq!(arena.contacts().robot_wall, 0);
}

/// A scripted command sequence that asks for more than the limits allow: full reverse from
/// full forward, fast turns, out-of-range values.
fn demanding_command(tick: u64) -> Command {
    match (tick / 25) % 6 {
        0 => Command {
            linear_m_s: 2.0,
            angular_rad_s: 0.0,
        },
        1 => Command {
            linear_m_s: -2.0,
            angular_rad_s: 5.0,
        },
        2 => Command {
            linear_m_s: 0.3,
            angular_rad_s: -5.0,
        },
        3 => Command::STOP,
        4 => Command {
            linear_m_s: 0.4,
            angular_rad_s: 1.0,
        },
        _ => Command {
            linear_m_s: -0.1,
            angular_rad_s: -0.2,
        },
    }
}

#[test]
fn speed_and_acceleration_limits_hold_on_every_tick() {
    let world = square_world(40.0, vec![pose(35.0, 35.0, 0.0)]);
    let spec = world.robot.clone();
    let dt_s = 0.1;
    let max_v = world.max_speed_m_s;
    let max_w = spec.max_turn_rate_deg_s.to_radians();
    let accel = spec.acceleration_m_s2;
    let decel = spec.deceleration_m_s2;
    let rot_accel = spec.rot_acceleration_deg_s2.to_radians();
    let eps = 1e-6;
    let mut arena = new_arena(&world);
    let mut previous = arena.physics().drive_states()[0];
    let mut previous_v_m_s = 0.0;
    let mut previous_w_rad_s = 0.0;
    for tick in 0..600 {
        let before = true_pose(&arena, 0);
        step_with(&mut arena, &[demanding_command(tick)]);
        let after = true_pose(&arena, 0);
        let state = arena.physics().drive_states()[0];
        // The wheel set-point.
        assert!(
            state.linear_m_s.abs() <= max_v + eps,
            "tick {tick}: v = {}",
            state.linear_m_s
        );
        assert!(
            state.angular_rad_s.abs() <= max_w + eps,
            "tick {tick}: ω = {}",
            state.angular_rad_s
        );
        let dv = state.linear_m_s - previous.linear_m_s;
        assert!(dv.abs() <= decel * dt_s + eps, "tick {tick}: Δv = {dv}");
        if previous.linear_m_s >= 0.0 && state.linear_m_s > previous.linear_m_s {
            assert!(dv <= accel * dt_s + eps, "tick {tick}: speeding up by {dv}");
        }
        if previous.linear_m_s <= 0.0 && state.linear_m_s < previous.linear_m_s {
            assert!(
                -dv <= accel * dt_s + eps,
                "tick {tick}: speeding up backwards by {dv}"
            );
        }
        let dw = state.angular_rad_s - previous.angular_rad_s;
        assert!(dw.abs() <= rot_accel * dt_s + eps, "tick {tick}: Δω = {dw}");
        // The body itself: its mean velocities over the tick obey the same bounds.
        let dist_m = ((after.x_m - before.x_m).powi(2) + (after.y_m - before.y_m).powi(2)).sqrt();
        let v_m_s = dist_m / dt_s;
        let w_rad_s = angle_diff(after.heading_rad, before.heading_rad) / dt_s;
        // Bodies move in f32: at 20 m from the local origin each solver sub-step rounds
        // positions by up to 1 µm, a bias of up to 0.1 % of the speed.
        let f32_m_s = 1e-3;
        assert!(v_m_s <= max_v + f32_m_s, "tick {tick}: body speed {v_m_s}");
        assert!(
            w_rad_s.abs() <= max_w + eps,
            "tick {tick}: body turn rate {w_rad_s}"
        );
        assert!(
            (v_m_s - previous_v_m_s).abs() <= decel * dt_s + f32_m_s,
            "tick {tick}: body speed jumped from {previous_v_m_s} to {v_m_s}"
        );
        assert!(
            (w_rad_s - previous_w_rad_s).abs() <= rot_accel * dt_s + eps,
            "tick {tick}: body turn rate jumped from {previous_w_rad_s} to {w_rad_s}"
        );
        previous = state;
        previous_v_m_s = v_m_s;
        previous_w_rad_s = w_rad_s;
    }
    assert_eq!(
        arena.contacts().robot_wall,
        0,
        "the script stays clear of the walls"
    );
}

#[test]
fn a_locked_robot_ignores_commands_and_bad_input_is_an_error() {
    let world = square_world(10.0, vec![pose(5.0, 5.0, 0.0)]);
    let mut arena = new_arena(&world);
    assert!(arena.set_commands(&[]).is_err());
    assert!(arena.true_pose(1).is_err());
    assert!(arena.set_wheels_locked(0, true).is_ok());
    for _ in 0..20 {
        step_all(&mut arena, forward(0.4));
    }
    let p = true_pose(&arena, 0);
    assert_eq!((p.x_m, p.y_m), (5.0, 5.0));
    let mut empty = square_world(10.0, Vec::new());
    assert!(trisearch_sim::Arena::new(&empty).is_err());
    empty.robot_poses = vec![pose(5.0, 5.0, 0.0)];
    empty.robot.radius_m = -1.0;
    assert!(trisearch_sim::Arena::new(&empty).is_err());
}
