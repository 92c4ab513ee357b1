//! Rule (4) (and (5), patrol): the next target vertex and the way there, and the
//! announced-target bookkeeping of `trisearch`.
//!
//! `paper`: the unvisited vertex nearest in straight line, driven to straight.
//! `trisearch`: the unvisited vertex nearest along the way the robot can drive (a search
//! over its navigation raster, [`crate::search::navigation`]), driven along that way,
//! skipping vertices other robots announced with a better claim.

use std::collections::BTreeMap;

use nalgebra::Point2;
use trisearch_lattice::{Grid, TopoMap, VertexIndex, VertexRecord, VertexState};

use crate::observation::RobotId;
use crate::search::navigation::NavMap;

/// A chosen target and the way there.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub target: VertexIndex,
    /// Waypoints after the start (odometry frame), ending with the target's point.
    pub path: Vec<Point2<f64>>,
    /// Estimated travel length, metres (the ET estimate's basis).
    pub length_m: f64,
    /// A trip to a place that is not a vertex (odometry frame; the path ends there, and
    /// `target` is only the vertex nearest it); None: to the target vertex itself.
    pub spot: Option<Point2<f64>>,
}

impl Plan {
    /// Straight to `target`.
    pub fn straight(grid: &Grid, here: Point2<f64>, target: VertexIndex) -> Plan {
        Plan {
            target,
            path: vec![grid.point(target)],
            length_m: grid.distance_to_vertex_m(here, target),
            spot: None,
        }
    }
}

/// How far a route may wind, as a multiple of the longest straight distance in the window,
/// before the raster search gives up (bounds the search when nothing is reachable).
pub const MAX_DETOUR_FACTOR: f64 = 6.0;

/// Goals this much (in grid sides) farther than the nearest are as good as the nearest,
/// and the one with the fewest goal neighbours among them wins.
const TIE_SLACK_SIDES: f64 = 0.5;

/// The nearest of `candidates` along the navigation raster from `here`; with `peel`, among
/// those nearly as near, the one with the fewest candidate neighbours on the lattice.
///
/// Why peel: the plain nearest zig-zags between two rows of unvisited vertices and leaves
/// single vertices behind that cost a long trip at the end; taking the vertex at the edge
/// of the unvisited region first eats it layer by layer.
pub fn nearest_on_raster(
    grid: &Grid,
    nav: &NavMap,
    here: Point2<f64>,
    candidates: &[VertexIndex],
    peel: bool,
) -> Option<Plan> {
    let points: Vec<Point2<f64>> = candidates.iter().map(|v| grid.point(*v)).collect();
    let farthest_m = points.iter().map(|p| (p - here).norm()).fold(0.0, f64::max);
    let max_m = MAX_DETOUR_FACTOR * farthest_m + 20.0;
    let route = if peel {
        let set: std::collections::BTreeSet<VertexIndex> = candidates.iter().copied().collect();
        let rank = |i: usize| {
            candidates[i]
                .neighbours()
                .into_iter()
                .filter(|n| set.contains(n))
                .count() as u32
        };
        nav.nearest_by(here, &points, max_m, TIE_SLACK_SIDES * grid.side_m, rank)?
    } else {
        nav.nearest(here, &points, max_m)?
    };
    Some(Plan {
        target: candidates[route.goal],
        path: route.waypoints,
        length_m: route.length_m,
        spot: None,
    })
}

/// Another robot's announced target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Claim {
    pub target: VertexIndex,
    pub cost_dm: u32,
    pub tick: u64,
}

/// Claims by robot id.
#[derive(Debug, Clone, Default)]
pub struct Claims {
    pub by_robot: BTreeMap<RobotId, Claim>,
}

impl Claims {
    pub fn expire(&mut self, now_tick: u64, ttl_ticks: u64) {
        self.by_robot.retain(|_, c| c.tick + ttl_ticks >= now_tick);
    }

    /// Whether another robot claimed `v`.
    pub fn claimed(&self, v: VertexIndex) -> bool {
        self.by_robot.values().any(|c| c.target == v)
    }

    /// Whether some other robot's claim on `v` beats mine (lower cost, then lower id).
    pub fn beaten(&self, me: RobotId, v: VertexIndex, my_cost_dm: u32) -> bool {
        self.by_robot
            .iter()
            .any(|(id, c)| c.target == v && (c.cost_dm, *id) < (my_cost_dm, me))
    }
}

/// What counts as a target of rule (4).
#[derive(Debug, Clone, Copy)]
pub struct GoalRule {
    /// Patrol: visited vertices become targets again after this many ticks (0: never).
    pub patrol_period_ticks: u64,
    pub now_tick: u64,
    /// The retry pass: given-up vertices are the targets (when nothing else is left; an
    /// ET give-up is often a robot in the way rather than an unreachable vertex, and the
    /// ground truth wants every reachable vertex stood on).
    pub given_up: bool,
}

impl GoalRule {
    pub fn accepts(&self, r: &VertexRecord) -> bool {
        if self.given_up {
            return r.state() == VertexState::GivenUp;
        }
        r.state() == VertexState::Detected
            || (self.patrol_period_ticks > 0 && r.is_due(self.now_tick, self.patrol_period_ticks))
    }
}

/// The decimetre cost a claim carries.
pub fn cost_dm(length_m: f64) -> u32 {
    (length_m * 10.0).round().clamp(0.0, f64::from(u32::MAX)) as u32
}

/// Patrol when nothing is due: the least recently visited vertex, so that the team keeps
/// moving (ties by index).
pub fn stalest(map: &TopoMap, excluded: impl Fn(VertexIndex) -> bool) -> Option<VertexIndex> {
    map.iter()
        .filter(|(v, r)| r.state() == VertexState::Visited && !excluded(*v))
        .min_by_key(|(v, r)| (r.last_visit_tick, *v))
        .map(|(v, _)| v)
}

/// ET give-ups of one vertex by one robot after which that robot leaves it for good (the
/// first give-up, then one retry once nothing else is left).
pub const GIVE_UP_ATTEMPTS: u32 = 2;
