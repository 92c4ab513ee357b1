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
    Frame2, Grid, VertexIndex, angle_representative_near, lattice_angle_difference,
    normalize_angle, odometry_frame_from_neighbour, relative_frame_from_range_bearing,
};

use crate::observation::{NeighbourReading, OdometryPose, RobotId};
use crate::search::wire::{Beacon, FLAG_SETTLED};

/// Own pose and neighbour readings of the last ticks, to pair a beacon with the
/// measurements of the tick it was sent at (robots move between ticks). Long enough for a
/// link that delivers 12 s late at the default 0.1 s tick: a beacon older than the history
/// gives no frame sample, and a neighbour heard only through such beacons never becomes
/// usable. (Frame samples are not agreement: with rounds that long, the 10 rounds a leader
/// must hold outlast stage 1's 120 s cap from about 10 s of delay on.)
pub const HISTORY_TICKS: usize = 128;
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
        // One sample a tick: look where it should be first, then search (a robot that
        // skipped a tick).
        let last = self.samples.back()?;
        let back = usize::try_from(last.tick.checked_sub(tick)?).ok()?;
        let guess = self.samples.len().checked_sub(back + 1);
        guess
            .and_then(|i| self.samples.get(i))
            .filter(|s| s.tick == tick)
            .or_else(|| self.samples.iter().rev().find(|s| s.tick == tick))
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
    /// Its stage-1 leader, hops to it, and its copy of the leader's grid (own frame).
    pub leader: RobotId,
    pub leader_hops: u8,
    pub reference: Grid,
    /// Its hops to its naming anchor along the stage-2 alignment gradient.
    pub align_hops: u8,
    pub settled: bool,
    pub heard_tick: u64,
    /// Its position in my odometry frame at the tick its latest beacon was sent in.
    pub position: Point2<f64>,
}

impl Neighbour {
    /// Its grid in my odometry frame, still with the origin near it (named `origin_name`).
    /// One more estimate of the transform into this neighbour's odometry frame, taken
    /// into the running mean unless it is an outlier (`lever_m`: how far the neighbour is
    /// from its own origin, which scales the translation error of a rotation error);
    /// enough outliers in a row restart the mean (the frames really moved: a collision).
    fn add_frame_sample(&mut self, sample: Frame2, lever_m: f64, min_weight: f64) {
        if self.samples == 0 {
            self.frame = sample;
            self.samples = 1;
            return;
        }
        let d_rot = normalize_angle(sample.rotation_rad - self.frame.rotation_rad);
        let d_trans = sample.translation - self.frame.translation;
        let lever = lever_m.max(1.0);
        if d_rot.abs() > OUTLIER_RAD || d_trans.norm() > OUTLIER_M + lever * OUTLIER_RAD {
            self.outliers += 1;
            if self.outliers >= OUTLIERS_TO_RESET {
                self.frame = sample;
                self.samples = 1;
                self.outliers = 0;
            }
            return;
        }
        self.outliers = 0;
        let w = (1.0 / f64::from(self.samples + 1)).max(min_weight);
        self.frame = Frame2::new(
            self.frame.translation + d_trans * w,
            normalize_angle(self.frame.rotation_rad + d_rot * w),
        );
        self.samples = self.samples.saturating_add(1);
    }

    pub fn grid_in_my_frame(&self) -> Grid {
        self.grid.transformed(&self.frame)
    }

    /// Its copy of the leader's grid in my odometry frame.
    pub fn reference_in_my_frame(&self) -> Grid {
        self.reference.transformed(&self.frame)
    }
}

/// Per-neighbour state, by id (a `BTreeMap` so that every iteration is deterministic).
#[derive(Debug, Clone, Default)]
pub struct Neighbours {
    pub by_id: BTreeMap<RobotId, Neighbour>,
}

/// The transform into neighbour `from`'s odometry frame from one beacon (Remark 3.1): the
/// own pose and reading of it at the beacon's tick, its pose and reading of this robot.
fn frame_sample(
    history: &History,
    beacon: &Beacon,
    my_id: RobotId,
    from: RobotId,
    their_pose: &Frame2,
) -> Option<Frame2> {
    let mine = history.at(beacon.tick)?;
    let seen = mine.neighbours.iter().find(|n| n.id == from)?;
    let back = beacon.bearings.iter().find(|(id, _)| *id == my_id)?;
    let body = relative_frame_from_range_bearing(seen.range_m, seen.bearing_rad, f64::from(back.1));
    Some(odometry_frame_from_neighbour(&mine.pose, &body, their_pose))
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
        let reference = Grid::new(
            Point2::new(
                f64::from(beacon.ref_origin_x_m),
                f64::from(beacon.ref_origin_y_m),
            ),
            f64::from(beacon.ref_angle_rad),
            side_m,
        );
        let sample = frame_sample(history, beacon, my_id, from, &their_pose);
        let entry = self.by_id.entry(from).or_insert(Neighbour {
            frame: Frame2::IDENTITY,
            samples: 0,
            outliers: 0,
            grid,
            origin_name: beacon.origin_name,
            anchor: beacon.anchor,
            leader: beacon.leader,
            leader_hops: beacon.leader_hops,
            reference,
            align_hops: beacon.align_hops,
            settled: false,
            heard_tick: now_tick,
            position: Point2::origin(),
        });
        if let Some(sample) =
            sample.filter(|s| s.translation.x.is_finite() && s.translation.y.is_finite())
        {
            entry.add_frame_sample(sample, their_pose.translation.norm(), min_weight);
        }
        entry.grid = grid;
        entry.origin_name = beacon.origin_name;
        entry.anchor = beacon.anchor;
        entry.leader = beacon.leader;
        entry.leader_hops = beacon.leader_hops;
        entry.reference = reference;
        entry.align_hops = beacon.align_hops;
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

/// Whether every neighbour's grid (`others`, there must be at least one) agrees with
/// `mine` within the tolerances: the end test of stage 1's rounds.
pub fn agrees_with_all(mine: &Grid, others: &[Grid], tol_m: f64, tol_rad: f64) -> bool {
    !others.is_empty()
        && others.iter().all(|g| {
            lattice_angle_difference(g.angle_rad, mine.angle_rad) <= tol_rad
                && mine.origin_gap(g).norm() <= tol_m
        })
}

/// Rule (1): the own grid averaged with the neighbours' latest grids (`theirs`).
///
/// θ is only defined modulo 60° and q modulo lattice vectors, so every value is first
/// replaced by its representative nearest to `reference`, the leader's grid as this robot
/// knows it (see [`Leadership`]), and then plainly averaged. Taking representatives near
/// the robot's *own* value instead (what `OriginAveraging::NearestRepresentative` does) has
/// stable "twisted" equilibria on graphs with cycles: around a loop of robots every
/// neighbour pair is a fraction of a cell apart, each robot is the mean of representatives
/// on opposite sides of it, and nobody moves again (seen with 14 robots on paper-528: gaps
/// of 0.4–0.9 m frozen for 100 s). With one common reference all robots pick consistent
/// representatives, the update is the linear average of points in one convex cell, and it
/// converges on any connected graph.
pub fn rule_one(mine: &Grid, theirs: &[Grid], reference: &Grid) -> Grid {
    let mut angle_sum_rad = 0.0;
    let mut origin_sum = nalgebra::Vector2::zeros();
    for g in std::iter::once(mine).chain(theirs) {
        angle_sum_rad += angle_representative_near(g.angle_rad, reference.angle_rad);
        origin_sum += g.origin_representative_near(reference.origin).coords;
    }
    let count = (theirs.len() + 1) as f64;
    Grid {
        origin: (origin_sum / count).into(),
        angle_rad: angle_sum_rad / count,
        side_m: mine.side_m,
    }
}

/// Hops beyond which a leader claim is dropped: a leader that left the team is then
/// forgotten within this many rounds instead of being counted up forever.
pub const MAX_LEADER_HOPS: u8 = 24;

/// The stage-1 leader of a robot: the lowest id reachable through the team (a min-flood
/// with hop counts), and that leader's grid carried hop by hop into the own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leadership {
    pub leader: RobotId,
    pub hops: u8,
    pub reference: Grid,
}

impl Leadership {
    /// The best claim among the own (leader = self, reference = own grid) and those of the
    /// active neighbours, by (leader, hops, neighbour id): deterministic.
    pub fn choose<'a>(
        my_id: RobotId,
        mine: &Grid,
        neighbours: impl Iterator<Item = (RobotId, &'a Neighbour)>,
    ) -> Leadership {
        let own = Leadership {
            leader: my_id,
            hops: 0,
            reference: *mine,
        };
        neighbours
            .filter(|(_, n)| n.leader_hops < MAX_LEADER_HOPS && n.leader < my_id)
            .min_by_key(|(id, n)| (n.leader, n.leader_hops, *id))
            .map(|(_, n)| Leadership {
                leader: n.leader,
                hops: n.leader_hops + 1,
                reference: n.reference_in_my_frame(),
            })
            .unwrap_or(own)
    }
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
