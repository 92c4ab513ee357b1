//! Stage 1 (rules (1), (2), Remark 3.1): per-neighbour estimates of the transform between
//! odometry frames from range-and-bearing exchanges, and the rule (1) average of θ and q.
//!
//! The transform `my_odom_from_their_odom` is constant while both odometries are exact, so
//! each exchange is one noisy sample of a constant; a running mean (with a weight floor so
//! that it follows slow drift) makes the converted grids far more precise than a single
//! exchange would, which is what lets the team agree within centimetres.

use std::collections::{BTreeMap, VecDeque};

use nalgebra::{Point2, Vector2};
use trisearch_lattice::{
    Frame2, Grid, OriginAveraging, VertexIndex, lattice_angle_difference, normalize_angle,
    odometry_frame_from_neighbour, relative_frame_from_range_bearing,
};

use crate::observation::{NeighbourReading, OdometryPose, RobotId};
use crate::search::wire::{Beacon, FLAG_SETTLED};

/// Own pose and neighbour readings of the last ticks, to pair a beacon with the
/// measurements of the tick it was sent at (robots move between ticks).
const HISTORY_TICKS: usize = 24;
/// A sample this far from the running estimate is an outlier (a bad bearing, a reset).
const OUTLIER_M: f64 = 1.5;
const OUTLIER_RAD: f64 = 0.26;
/// This many outliers in a row mean the estimate itself is stale: start over.
const OUTLIERS_TO_RESET: u32 = 6;

#[derive(Debug, Clone)]
struct PoseSample {
    tick: u64,
    pose: Frame2,
    neighbours: Vec<NeighbourReading>,
}

/// The own-pose history.
#[derive(Debug, Clone, Default)]
pub struct History {
    samples: VecDeque<PoseSample>,
}

impl History {
    pub fn record(&mut self, tick: u64, pose: &OdometryPose, neighbours: &[NeighbourReading]) {
        if self.samples.len() >= HISTORY_TICKS {
            self.samples.pop_front();
        }
        self.samples.push_back(PoseSample {
            tick,
            pose: Frame2::from_pose(pose.x_m, pose.y_m, pose.heading_rad),
            neighbours: neighbours.to_vec(),
        });
    }

    fn at(&self, tick: u64) -> Option<&PoseSample> {
        self.samples.iter().rev().find(|s| s.tick == tick)
    }
}

/// What one neighbour told us last, and our estimate of its frame.
#[derive(Debug, Clone)]
pub struct Neighbour {
    /// `my_odom_from_their_odom`, running mean.
    pub frame: Frame2,
    pub samples: u32,
    outliers: u32,
    /// Its grid in its own odometry frame, origin near itself.
    pub grid: Grid,
    pub origin_name: VertexIndex,
    pub anchor: RobotId,
    pub settled: bool,
    pub heard_tick: u64,
    /// Its position in my odometry frame at `heard_tick`.
    pub position: Point2<f64>,
}

impl Neighbour {
    /// Its grid in my odometry frame, still with the origin near it (named `origin_name`).
    pub fn grid_in_my_frame(&self) -> Grid {
        self.grid.transformed(&self.frame)
    }
}

/// Per-neighbour state, by id (a `BTreeMap` so that every iteration is deterministic).
#[derive(Debug, Clone, Default)]
pub struct Neighbours {
    pub by_id: BTreeMap<RobotId, Neighbour>,
}

impl Neighbours {
    /// Takes a beacon from `from` in: refines the frame estimate when both sides measured
    /// each other at the beacon's tick, and stores the values. Returns whether the
    /// neighbour has a usable frame estimate.
    #[allow(clippy::too_many_arguments)]
    pub fn receive(
        &mut self,
        my_id: RobotId,
        from: RobotId,
        beacon: &Beacon,
        side_m: f64,
        history: &History,
        min_weight: f64,
        now_tick: u64,
    ) -> bool {
        let their_pose = Frame2::from_pose(
            f64::from(beacon.pose_x_m),
            f64::from(beacon.pose_y_m),
            f64::from(beacon.pose_heading_rad),
        );
        let grid = Grid::new(
            Point2::new(f64::from(beacon.origin_x_m), f64::from(beacon.origin_y_m)),
            f64::from(beacon.angle_rad),
            side_m,
        );
        let sample = history.at(beacon.tick).and_then(|mine| {
            let seen = mine.neighbours.iter().find(|n| n.id == from)?;
            let back = beacon.bearings.iter().find(|(id, _)| *id == my_id)?;
            let body = relative_frame_from_range_bearing(
                seen.range_m,
                seen.bearing_rad,
                f64::from(back.1),
            );
            Some(odometry_frame_from_neighbour(
                &mine.pose,
                &body,
                &their_pose,
            ))
        });
        let entry = self.by_id.entry(from).or_insert(Neighbour {
            frame: Frame2::IDENTITY,
            samples: 0,
            outliers: 0,
            grid,
            origin_name: beacon.origin_name,
            anchor: beacon.anchor,
            settled: false,
            heard_tick: now_tick,
            position: Point2::origin(),
        });
        if let Some(sample) =
            sample.filter(|s| s.translation.x.is_finite() && s.translation.y.is_finite())
        {
            if entry.samples == 0 {
                entry.frame = sample;
                entry.samples = 1;
            } else {
                let d_rot = normalize_angle(sample.rotation_rad - entry.frame.rotation_rad);
                let d_trans = sample.translation - entry.frame.translation;
                let lever = their_pose.translation.norm().max(1.0);
                if d_rot.abs() > OUTLIER_RAD || d_trans.norm() > OUTLIER_M + lever * OUTLIER_RAD {
                    entry.outliers += 1;
                    if entry.outliers >= OUTLIERS_TO_RESET {
                        entry.frame = sample;
                        entry.samples = 1;
                        entry.outliers = 0;
                    }
                } else {
                    entry.outliers = 0;
                    let w = (1.0 / f64::from(entry.samples + 1)).max(min_weight);
                    entry.frame = Frame2::new(
                        entry.frame.translation + d_trans * w,
                        normalize_angle(entry.frame.rotation_rad + d_rot * w),
                    );
                    entry.samples = entry.samples.saturating_add(1);
                }
            }
        }
        entry.grid = grid;
        entry.origin_name = beacon.origin_name;
        entry.anchor = beacon.anchor;
        entry.settled = beacon.flags & FLAG_SETTLED != 0;
        entry.heard_tick = now_tick;
        entry.position = entry
            .frame
            .apply_point(Point2::from(their_pose.translation));
        entry.samples > 0
    }

    /// Neighbours heard since `since_tick` with at least `min_samples` frame samples.
    pub fn active(
        &self,
        since_tick: u64,
        min_samples: u32,
    ) -> impl Iterator<Item = (RobotId, &Neighbour)> {
        self.by_id
            .iter()
            .filter(move |(_, n)| n.heard_tick >= since_tick && n.samples >= min_samples)
            .map(|(id, n)| (*id, n))
    }
}

/// Rule (1) over the active neighbours; returns the new grid and whether every one of
/// them already agreed with `mine` within the tolerances (and there was at least one).
pub fn rule_one(mine: &Grid, others: &[Grid], tol_m: f64, tol_rad: f64) -> (Grid, bool) {
    let agree = !others.is_empty()
        && others.iter().all(|g| {
            lattice_angle_difference(g.angle_rad, mine.angle_rad) <= tol_rad
                && mine.origin_gap(g).norm() <= tol_m
        });
    (
        mine.consensus_mean(others.iter(), OriginAveraging::NearestRepresentative),
        agree,
    )
}

/// The own grid as a beacon carries it: origin moved to the vertex nearest to the robot,
/// with that vertex's name in the own naming.
pub fn grid_near(grid: &Grid, position: Point2<f64>) -> (Grid, VertexIndex) {
    let name = grid.nearest_vertex(position);
    (
        Grid {
            origin: grid.point(name),
            ..*grid
        },
        name,
    )
}

/// A grid whose vertex `name` sits at `grid.origin`, re-described so that its origin is
/// the vertex named (0, 0).
pub fn grid_from_named_origin(grid: &Grid, name: VertexIndex) -> Grid {
    Grid {
        origin: grid.point(VertexIndex::new(0, 0).minus(name)),
        ..*grid
    }
}

/// Unused-direction helper kept small: the unit vector of an angle.
pub fn unit(angle_rad: f64) -> Vector2<f64> {
    Vector2::new(angle_rad.cos(), angle_rad.sin())
}
