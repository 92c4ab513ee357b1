//! The rapier2d world of a run: walls and obstacles as fixed colliders, each robot a dynamic
//! disc driven without sideways slip, stepped in fixed sub-steps inside each 100 ms control
//! tick. It owns the ground truth (true poses, distance driven, contact counts), the wheels'
//! own turn (what odometry integrates) and answers geometric queries (sonar rays, line of
//! sight).
//!
//! Robots are discs, so their orientation never matters to a contact: bodies have their
//! rotations locked and zero friction, and the heading is integrated here from the drive
//! state. Every sub-step sets each body's velocity along its heading from the
//! acceleration-limited drive state; rapier then resolves contacts, so a wall or another
//! robot stops a robot without penetration beyond rapier's tolerance.

use std::sync::Mutex;

use rapier2d::geometry::{
    ColliderBuilder, ColliderHandle, ColliderSet, CollisionEvent, ContactPair, Ray,
};
use rapier2d::math::{Pose as RapierPose, Real, Vector};
use rapier2d::parry::query::RayCast;
use rapier2d::parry::shape::{Ball, Compound, Polyline, SharedShape};
use rapier2d::pipeline::{
    ActiveEvents, EventHandler, PhysicsWorld as RapierWorld, QueryFilter, QueryPipeline,
};
use rapier2d::prelude::{
    CoefficientCombineRule, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet,
    SoftBodyTearEvent,
};
use trisearch_control::Command;
use trisearch_world::{Obstacle, Point, Polygon, Pose, World};

use crate::drive::{DriveLimits, DriveState};
use crate::error::SimError;

/// Simulated time and stepping of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicsConfig {
    /// Length of one control tick, seconds (the ARIA cycle, 0.1).
    pub tick_s: f64,
    /// Physics sub-steps per tick; each is `tick_s / substeps` long (at most 20 ms).
    pub substeps: u32,
    /// Rapier's outer solver iterations per sub-step.
    pub solver_iterations: usize,
}

/// The longest physics sub-step allowed, seconds.
pub const MAX_SUBSTEP_S: f64 = 0.02;

impl Default for PhysicsConfig {
    fn default() -> Self {
        PhysicsConfig {
            tick_s: 0.1,
            substeps: 5,
            solver_iterations: 4,
        }
    }
}

/// What a robot's wheels turned during the last tick, as the motors drove them: the
/// distance each wheel rolled, and the motion of a body that rolls without slip on them,
/// expressed in the body frame at the start of the tick. Odometry integrates it. It is not
/// the body's true motion: a wheel spinning against a wall rolls while the body stays, and
/// a body pushed by another robot moves while its wheels stand still.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelMotion {
    pub left_m: f64,
    pub right_m: f64,
    pub forward_m: f64,
    pub lateral_m: f64,
    pub turn_rad: f64,
}

impl WheelMotion {
    /// Adds one sub-step in which the left and right wheels rolled `left_m` and `right_m`,
    /// `wheel_base_m` apart. The step's chord is taken along its mid-step heading, as the
    /// physics drives the body, so that free driving gives the body's motion to rounding.
    pub fn add_substep(&mut self, left_m: f64, right_m: f64, wheel_base_m: f64) {
        let forward_m = 0.5 * (left_m + right_m);
        let turn_rad = (right_m - left_m) / wheel_base_m;
        let mid_rad = self.turn_rad + 0.5 * turn_rad;
        self.left_m += left_m;
        self.right_m += right_m;
        self.forward_m += forward_m * libm::cos(mid_rad);
        self.lateral_m += forward_m * libm::sin(mid_rad);
        self.turn_rad += turn_rad;
    }
}

/// How far each wheel of a robot `wheel_base_m` wide rolls in `dt_s` at the drive state
/// (v ∓ ω·b/2: the wheel speeds the Pioneer's motor controller sets).
pub fn wheel_travel(drive: &DriveState, wheel_base_m: f64, dt_s: f64) -> (f64, f64) {
    let half_m = 0.5 * wheel_base_m;
    let left_m = (drive.linear_m_s - drive.angular_rad_s * half_m) * dt_s;
    let right_m = (drive.linear_m_s + drive.angular_rad_s * half_m) * dt_s;
    (left_m, right_m)
}

/// Contact starts counted since the beginning of the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct ContactCounts {
    /// A robot started touching a wall or an obstacle.
    pub robot_wall: u64,
    /// Two robots started touching (counted once per pair).
    pub robot_robot: u64,
}

/// A robot's body in the rapier world.
#[derive(Debug, Clone, Copy)]
struct RobotBody {
    body: RigidBodyHandle,
    collider: ColliderHandle,
}

/// Collider user data: 0 for walls and obstacles, robot id + 1 for robots.
const STATIC_USER_DATA: u128 = 0;

/// Collects contact starts during a step. Rapier calls the handler through `&self` and
/// requires `Sync`, hence the mutex; it is uncontended (the pipeline is single-threaded).
#[derive(Debug, Default)]
struct ContactCollector {
    started: Mutex<Vec<(u128, u128)>>,
}

impl EventHandler for ContactCollector {
    fn handle_collision_event(
        &self,
        _bodies: &RigidBodySet,
        colliders: &ColliderSet,
        event: CollisionEvent,
        _contact_pair: Option<&ContactPair>,
    ) {
        if let CollisionEvent::Started(a, b, _) = event {
            let data = |h| colliders.get(h).map_or(STATIC_USER_DATA, |c| c.user_data);
            if let Ok(mut started) = self.started.lock() {
                started.push((data(a), data(b)));
            }
        }
    }

    fn handle_contact_force_event(
        &self,
        _dt: Real,
        _bodies: &RigidBodySet,
        _colliders: &ColliderSet,
        _contact_pair: &ContactPair,
        _total_force_magnitude: Real,
    ) {
    }

    fn handle_soft_body_tear_event(&self, _soft_bodies: &SoftBodySet, _event: &SoftBodyTearEvent) {}
}

/// The walls and obstacles alone, for line-of-sight queries that robots must not block.
#[derive(Clone)]
struct StaticScene {
    /// Every edge of the region and of the polygon obstacles, as one polyline.
    walls: Polyline,
    /// Circle obstacles.
    discs: Option<Compound>,
}

impl std::fmt::Debug for StaticScene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StaticScene")
            .field("wall_segments", &self.walls.num_segments())
            .field(
                "discs",
                &self.discs.as_ref().map_or(0, |d| d.shapes().len()),
            )
            .finish()
    }
}

impl StaticScene {
    fn blocked(&self, a: Vector, b: Vector) -> bool {
        // An unnormalised direction makes the time of impact a fraction of the segment.
        let ray = Ray::new(a, b - a);
        self.walls.intersects_local_ray(&ray, 1.0)
            || self
                .discs
                .as_ref()
                .is_some_and(|d| d.intersects_local_ray(&ray, 1.0))
    }
}

/// The physical world of a run.
pub struct PhysicsWorld {
    rapier: RapierWorld,
    frame: LocalFrame,
    config: PhysicsConfig,
    substep_s: f64,
    limits: DriveLimits,
    radius_m: f64,
    wheel_base_m: f64,
    robots: Vec<RobotBody>,
    commands: Vec<Command>,
    drive: Vec<DriveState>,
    wheels_locked: Vec<bool>,
    poses: Vec<Pose>,
    positions: Vec<Point>,
    motion: Vec<WheelMotion>,
    distance_m: Vec<f64>,
    contacts: ContactCounts,
    robot_contacts: Vec<ContactCounts>,
    collector: ContactCollector,
    scene: StaticScene,
    tick: u64,
}

impl std::fmt::Debug for PhysicsWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhysicsWorld")
            .field("config", &self.config)
            .field("robots", &self.robots.len())
            .field("tick", &self.tick)
            .field("contacts", &self.contacts)
            .field("scene", &self.scene)
            .finish_non_exhaustive()
    }
}

/// Physics runs in f32 around a local origin at the centre of the region's bounding box,
/// which halves the largest coordinate and so the rounding of positions (at 60 m from the
/// origin an f32 step is 3.8 µm).
#[derive(Debug, Clone, Copy, PartialEq)]
struct LocalFrame {
    origin: [f64; 2],
}

impl LocalFrame {
    fn of(region: &Polygon) -> LocalFrame {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in &region.vertices {
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
        let centre = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        LocalFrame {
            origin: if centre[0].is_finite() && centre[1].is_finite() {
                centre
            } else {
                [0.0; 2]
            },
        }
    }

    fn to_local(self, x_m: f64, y_m: f64) -> Vector {
        Vector::new(
            (x_m - self.origin[0]) as Real,
            (y_m - self.origin[1]) as Real,
        )
    }

    fn point(self, p: Point) -> Vector {
        self.to_local(p.x, p.y)
    }

    fn to_world(self, v: Vector) -> (f64, f64) {
        (
            f64::from(v.x) + self.origin[0],
            f64::from(v.y) + self.origin[1],
        )
    }
}

fn check_finite_positive(field: &'static str, value: f64) -> Result<f64, SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SimError::BadRobotModel { field, value })
    }
}

/// The sub-step length, once the tick length and the sub-step count are checked.
fn check_substeps(config: &PhysicsConfig) -> Result<f64, SimError> {
    let tick_s = config.tick_s;
    if !(tick_s.is_finite() && tick_s > 0.0) {
        return Err(SimError::BadParameter {
            what: "tick length",
            value: tick_s,
        });
    }
    if config.substeps == 0 || tick_s / f64::from(config.substeps) > MAX_SUBSTEP_S + 1e-12 {
        return Err(SimError::BadParameter {
            what: "sub-step count (sub-steps must be at most 20 ms)",
            value: f64::from(config.substeps),
        });
    }
    Ok(tick_s / f64::from(config.substeps))
}

/// The robot body's figures, each checked finite and positive (with the drive's).
struct RobotBodySpec {
    radius_m: f64,
    mass_kg: f64,
    wheel_base_m: f64,
}

impl RobotBodySpec {
    fn checked(world: &World) -> Result<RobotBodySpec, SimError> {
        let spec = &world.robot;
        let body = RobotBodySpec {
            radius_m: check_finite_positive("radius_m", spec.radius_m)?,
            mass_kg: check_finite_positive("mass_kg", spec.mass_kg)?,
            wheel_base_m: check_finite_positive("wheel_base_m", spec.wheel_base_m)?,
        };
        check_finite_positive("max_speed_m_s", world.max_speed_m_s)?;
        check_finite_positive("max_turn_rate_deg_s", spec.max_turn_rate_deg_s)?;
        check_finite_positive("acceleration_m_s2", spec.acceleration_m_s2)?;
        check_finite_positive("deceleration_m_s2", spec.deceleration_m_s2)?;
        check_finite_positive("rot_acceleration_deg_s2", spec.rot_acceleration_deg_s2)?;
        Ok(body)
    }
}

/// Walls: the region boundary and every polygon obstacle as one closed polyline each,
/// merged into a single collider, then the disc obstacles. Robots start in free space and
/// move a few millimetres per sub-step, so they can never tunnel into a polygon's inside.
fn insert_static_scene(
    rapier: &mut RapierWorld,
    frame: &LocalFrame,
    world: &World,
) -> Result<StaticScene, SimError> {
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    push_loop(
        frame,
        &world.region,
        || "region".to_string(),
        &mut vertices,
        &mut indices,
    )?;
    let mut discs = Vec::new();
    for (i, obstacle) in world.obstacles.iter().enumerate() {
        match obstacle {
            Obstacle::Polygon(polygon) => push_loop(
                frame,
                polygon,
                || format!("obstacle {i}"),
                &mut vertices,
                &mut indices,
            )?,
            Obstacle::Circle { center, radius_m } => {
                discs.push(disc_collider(frame, i, *center, *radius_m)?);
            }
        }
    }
    let walls = Polyline::new(vertices, Some(indices));
    rapier.colliders.insert(
        ColliderBuilder::new(SharedShape::new(walls.clone()))
            .friction(0.0)
            .user_data(STATIC_USER_DATA),
    );
    for (pose, shape) in &discs {
        rapier.colliders.insert(
            ColliderBuilder::new(shape.clone())
                .position(*pose)
                .friction(0.0)
                .user_data(STATIC_USER_DATA),
        );
    }
    Ok(StaticScene {
        walls,
        discs: (!discs.is_empty()).then(|| Compound::new(discs)),
    })
}

/// Disc obstacle `i` as a pose and a ball, once its centre and radius are checked.
fn disc_collider(
    frame: &LocalFrame,
    i: usize,
    center: Point,
    radius_m: f64,
) -> Result<(RapierPose, SharedShape), SimError> {
    if !(center.x.is_finite() && center.y.is_finite()) {
        return Err(SimError::NonFiniteGeometry {
            what: format!("obstacle {i}"),
        });
    }
    if !(radius_m.is_finite() && radius_m > 0.0) {
        return Err(SimError::BadParameter {
            what: "circle obstacle radius",
            value: radius_m,
        });
    }
    Ok((
        RapierPose::from_translation(frame.point(center)),
        SharedShape::new(Ball::new(radius_m as Real)),
    ))
}

/// One rotation-locked disc body per robot at its start pose, in id order.
fn insert_robots(
    rapier: &mut RapierWorld,
    frame: &LocalFrame,
    world: &World,
    spec: &RobotBodySpec,
) -> Result<Vec<RobotBody>, SimError> {
    let mut robots = Vec::with_capacity(world.robot_poses.len());
    for (id, pose) in world.robot_poses.iter().enumerate() {
        if !(pose.x_m.is_finite() && pose.y_m.is_finite() && pose.heading_rad.is_finite()) {
            return Err(SimError::NonFiniteGeometry {
                what: format!("start pose of robot {id}"),
            });
        }
        let body = rapier.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(frame.to_local(pose.x_m, pose.y_m))
                .lock_rotations()
                .ccd_enabled(false),
        );
        let collider = rapier.colliders.insert_with_parent(
            ColliderBuilder::ball(spec.radius_m as Real)
                .mass(spec.mass_kg as Real)
                .friction(0.0)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(0.0)
                .active_events(ActiveEvents::COLLISION_EVENTS)
                .user_data(id as u128 + 1),
            body,
            &mut rapier.bodies,
        );
        robots.push(RobotBody { body, collider });
    }
    Ok(robots)
}

/// Start poses as the f32 bodies hold them, so the first tick's motion is exact.
fn start_poses(frame: &LocalFrame, world: &World) -> Vec<Pose> {
    world
        .robot_poses
        .iter()
        .map(|p| {
            let (x_m, y_m) = frame.to_world(frame.to_local(p.x_m, p.y_m));
            Pose {
                x_m,
                y_m,
                heading_rad: wrap_angle(p.heading_rad),
            }
        })
        .collect()
}

/// Appends a closed polygon's edges to the wall polyline's vertices and index pairs.
fn push_loop(
    frame: &LocalFrame,
    polygon: &Polygon,
    what: impl Fn() -> String,
    vertices: &mut Vec<Vector>,
    indices: &mut Vec<[u32; 2]>,
) -> Result<(), SimError> {
    let n = polygon.vertices.len();
    if n < 3 {
        return Err(SimError::DegeneratePolygon {
            what: what(),
            count: n,
        });
    }
    if polygon
        .vertices
        .iter()
        .any(|p| !(p.x.is_finite() && p.y.is_finite()))
    {
        return Err(SimError::NonFiniteGeometry { what: what() });
    }
    // Collider indices are u32 in rapier; a world with 4 billion vertices is not a world.
    let first = vertices.len() as u32;
    vertices.extend(polygon.vertices.iter().map(|p| frame.point(*p)));
    for i in 0..n as u32 {
        indices.push([first + i, first + (i + 1) % n as u32]);
    }
    Ok(())
}

impl PhysicsWorld {
    /// The physical world of `world` with the default stepping (5 sub-steps of 20 ms).
    pub fn new(world: &World) -> Result<PhysicsWorld, SimError> {
        PhysicsWorld::with_config(world, PhysicsConfig::default())
    }

    /// The physical world of `world` with explicit stepping.
    pub fn with_config(world: &World, config: PhysicsConfig) -> Result<PhysicsWorld, SimError> {
        if world.robot_poses.is_empty() {
            return Err(SimError::NoRobots);
        }
        let substep_s = check_substeps(&config)?;
        let body = RobotBodySpec::checked(world)?;
        let limits = DriveLimits::new(&world.robot, world.max_speed_m_s);
        let mut rapier = RapierWorld::new();
        rapier.gravity = Vector::ZERO;
        rapier.integration_parameters.dt = substep_s as Real;
        rapier.integration_parameters.num_solver_iterations = config.solver_iterations.max(1);
        let frame = LocalFrame::of(&world.region);
        // The walls go in before the robots: collider handles follow insertion order, and
        // the run's determinism depends on them.
        let scene = insert_static_scene(&mut rapier, &frame, world)?;
        let robots = insert_robots(&mut rapier, &frame, world, &body)?;
        let poses = start_poses(&frame, world);
        let positions = poses.iter().map(|p| Point::new(p.x_m, p.y_m)).collect();
        let count = world.robot_poses.len();
        let mut physics = PhysicsWorld {
            rapier,
            frame,
            config,
            substep_s,
            limits,
            radius_m: body.radius_m,
            wheel_base_m: body.wheel_base_m,
            robots,
            commands: vec![Command::STOP; count],
            drive: vec![DriveState::default(); count],
            wheels_locked: vec![false; count],
            poses,
            positions,
            motion: vec![WheelMotion::default(); count],
            distance_m: vec![0.0; count],
            contacts: ContactCounts::default(),
            robot_contacts: vec![ContactCounts::default(); count],
            collector: ContactCollector::default(),
            scene,
            tick: 0,
        };
        // Builds the broad phase's BVH, so that sensors see the world before the first step.
        physics.rapier.detect_collisions(&(), &physics.collector);
        physics.count_contacts();
        Ok(physics)
    }

    pub fn robot_count(&self) -> usize {
        self.robots.len()
    }

    pub fn config(&self) -> &PhysicsConfig {
        &self.config
    }

    pub fn tick_s(&self) -> f64 {
        self.config.tick_s
    }

    /// Ticks stepped since the start.
    pub fn tick(&self) -> u64 {
        self.tick
    }

    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    pub fn limits(&self) -> &DriveLimits {
        &self.limits
    }

    /// Sets every robot's drive command for the next tick, in robot-id order. Commands are
    /// clamped to the speed and turn-rate limits.
    pub fn set_commands(&mut self, commands: &[Command]) -> Result<(), SimError> {
        if commands.len() != self.commands.len() {
            return Err(SimError::CommandCount {
                expected: self.commands.len(),
                got: commands.len(),
            });
        }
        for (slot, command) in self.commands.iter_mut().zip(commands) {
            *slot = self.limits.clamp(*command);
        }
        Ok(())
    }

    /// Sets one robot's drive command for the next tick.
    pub fn set_command(&mut self, robot: u32, command: Command) -> Result<(), SimError> {
        let i = self.index(robot)?;
        self.commands[i] = self.limits.clamp(command);
        Ok(())
    }

    /// Locks or frees a robot's wheels (a stuck or crashed robot): locked wheels stop at
    /// once and ignore commands, but the body can still be pushed.
    pub fn set_wheels_locked(&mut self, robot: u32, locked: bool) -> Result<(), SimError> {
        let i = self.index(robot)?;
        self.wheels_locked[i] = locked;
        if locked {
            self.drive[i] = DriveState::default();
        }
        Ok(())
    }

    fn index(&self, robot: u32) -> Result<usize, SimError> {
        let i = robot as usize;
        if i < self.robots.len() {
            Ok(i)
        } else {
            Err(SimError::UnknownRobot {
                id: robot,
                count: self.robots.len(),
            })
        }
    }

    /// Advances one control tick: every sub-step moves each drive state toward its command
    /// within the limits, sets the body velocity along the heading and steps rapier.
    pub fn step_tick(&mut self) {
        let dt_s = self.substep_s;
        for m in &mut self.motion {
            *m = WheelMotion::default();
        }
        for _ in 0..self.config.substeps {
            for (i, robot) in self.robots.iter().enumerate() {
                let drive = &mut self.drive[i];
                if self.wheels_locked[i] {
                    *drive = DriveState::default();
                } else {
                    drive.advance(self.commands[i], &self.limits, dt_s);
                }
                let turn_rad = drive.angular_rad_s * dt_s;
                let heading = &mut self.poses[i].heading_rad;
                // Driving along the mid-step heading integrates arcs to second order.
                let mid_rad = *heading + 0.5 * turn_rad;
                *heading = wrap_angle(*heading + turn_rad);
                // The wheels turn as the motors drive them, whatever the body does.
                let (left_m, right_m) = wheel_travel(drive, self.wheel_base_m, dt_s);
                self.motion[i].add_substep(left_m, right_m, self.wheel_base_m);
                let body = &mut self.rapier.bodies[robot.body];
                if drive.linear_m_s == 0.0 {
                    // A robot at rest stays asleep unless something touches it.
                    if body.linvel() != Vector::ZERO {
                        body.set_linvel(Vector::ZERO, false);
                    }
                } else {
                    let v = drive.linear_m_s;
                    let velocity = Vector::new(
                        (v * libm::cos(mid_rad)) as Real,
                        (v * libm::sin(mid_rad)) as Real,
                    );
                    body.set_linvel(velocity, true);
                }
            }
            self.rapier.step_with_events(&(), &self.collector);
            self.count_contacts();
        }
        self.tick += 1;
        self.update_ground_truth();
    }

    fn count_contacts(&mut self) {
        let Ok(mut started) = self.collector.started.lock() else {
            return;
        };
        for (a, b) in started.drain(..) {
            let robot_of = |data: u128| (data != STATIC_USER_DATA).then(|| (data - 1) as usize);
            match (robot_of(a), robot_of(b)) {
                (Some(i), Some(j)) => {
                    self.contacts.robot_robot += 1;
                    self.robot_contacts[i].robot_robot += 1;
                    self.robot_contacts[j].robot_robot += 1;
                }
                (Some(i), None) | (None, Some(i)) => {
                    self.contacts.robot_wall += 1;
                    self.robot_contacts[i].robot_wall += 1;
                }
                (None, None) => {}
            }
        }
    }

    /// Reads the bodies back after a tick: true poses and distance driven.
    fn update_ground_truth(&mut self) {
        for (i, robot) in self.robots.iter().enumerate() {
            let (x_m, y_m) = self
                .frame
                .to_world(self.rapier.bodies[robot.body].translation());
            let old = self.positions[i];
            let (dx_m, dy_m) = (x_m - old.x, y_m - old.y);
            self.distance_m[i] += (dx_m * dx_m + dy_m * dy_m).sqrt();
            self.poses[i].x_m = x_m;
            self.poses[i].y_m = y_m;
            self.positions[i] = Point::new(x_m, y_m);
        }
    }

    /// A robot's true pose in world coordinates. Ground truth: never for controllers.
    pub fn true_pose(&self, robot: u32) -> Result<Pose, SimError> {
        Ok(self.poses[self.index(robot)?])
    }

    /// Every robot's true pose, in id order.
    pub fn true_poses(&self) -> &[Pose] {
        &self.poses
    }

    /// Every robot's true position, in id order (for the radio medium).
    pub fn positions(&self) -> &[Point] {
        &self.positions
    }

    /// Every robot's wheel set-point, in id order.
    pub fn drive_states(&self) -> &[DriveState] {
        &self.drive
    }

    /// What each robot's wheels turned during the last tick, in id order (not the body's
    /// true motion: see `WheelMotion`).
    pub fn wheel_motion(&self) -> &[WheelMotion] {
        &self.motion
    }

    /// Distance each robot has driven since the start, metres, in id order.
    pub fn distance_driven_m(&self) -> &[f64] {
        &self.distance_m
    }

    /// Contact starts of the whole team.
    pub fn contacts(&self) -> ContactCounts {
        self.contacts
    }

    /// Contact starts each robot took part in, in id order.
    pub fn robot_contacts(&self) -> &[ContactCounts] {
        &self.robot_contacts
    }

    /// Whether a wall or an obstacle crosses the segment from `a` to `b`. Robots never block.
    pub fn segment_blocked(&self, a: Point, b: Point) -> bool {
        self.scene.blocked(self.frame.point(a), self.frame.point(b))
    }

    /// Ray casts from a robot's point of view: every collider but its own body.
    pub fn rays_from(&self, robot: u32) -> Result<RayScene<'_>, SimError> {
        let i = self.index(robot)?;
        Ok(self.ray_scene(i))
    }

    pub(crate) fn ray_scene(&self, i: usize) -> RayScene<'_> {
        let filter = QueryFilter::new().exclude_collider(self.robots[i].collider);
        RayScene {
            frame: self.frame,
            query: self.rapier.broad_phase.as_query_pipeline(
                self.rapier.narrow_phase.query_dispatcher(),
                &self.rapier.bodies,
                &self.rapier.colliders,
                filter,
            ),
        }
    }
}

/// Ray casts through the whole scene (walls, obstacles, robots) via rapier's BVH.
#[derive(Clone, Copy)]
pub struct RayScene<'a> {
    frame: LocalFrame,
    query: QueryPipeline<'a>,
}

impl std::fmt::Debug for RayScene<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RayScene").finish_non_exhaustive()
    }
}

impl RayScene<'_> {
    /// Distance from `origin` along the unit vector `dir` to the first surface, if one lies
    /// within `max_m`.
    pub fn cast(&self, origin: [f64; 2], dir: [f64; 2], max_m: f64) -> Option<f64> {
        let ray = Ray::new(
            self.frame.to_local(origin[0], origin[1]),
            Vector::new(dir[0] as Real, dir[1] as Real),
        );
        self.query
            .cast_ray(&ray, max_m as Real, true)
            .map(|(_, toi)| f64::from(toi))
    }
}

/// An angle wrapped into (-π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let mut r = a % TAU;
    if r > PI {
        r -= TAU;
    } else if r <= -PI {
        r += TAU;
    }
    r
}
