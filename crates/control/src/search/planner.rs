//! Rule (4) (and (5), patrol): the next target vertex and the way there, and the
//! announced-target bookkeeping of `trisearch`.
//!
//! `paper`: the unvisited vertex nearest in straight line, driven to straight.
//! `trisearch`: the unvisited vertex nearest along the map graph (breadth-first search over
//! the known lattice edges), driven along that path, skipping vertices other robots
//! announced with a better claim.

use std::collections::BTreeMap;

use nalgebra::Point2;
use trisearch_lattice::{
    Grid, TopoMap, VertexIndex, VertexRecord, VertexState, nearest_by_path,
    nearest_by_straight_line,
};

use crate::observation::RobotId;
use crate::search::params::Variant;

/// A chosen target and the way there.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub target: VertexIndex,
    /// Waypoints after the start, ending with `target`.
    pub path: Vec<VertexIndex>,
    /// Estimated travel length, metres (the ET estimate's basis).
    pub length_m: f64,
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

/// Chooses the next target from `here` (robot position) / `at` (its nearest vertex).
pub fn choose(
    variant: Variant,
    grid: &Grid,
    map: &TopoMap,
    here: Point2<f64>,
    at: VertexIndex,
    rule: GoalRule,
    excluded: impl Fn(VertexIndex) -> bool,
) -> Option<Plan> {
    let goal = |v: VertexIndex, r: &VertexRecord| rule.accepts(r) && !excluded(v);
    let straight = || {
        nearest_by_straight_line(grid, map, here, goal).map(|(target, length_m)| Plan {
            target,
            path: vec![target],
            length_m,
        })
    };
    match variant {
        Variant::Paper => straight(),
        Variant::Trisearch => {
            // Given-up vertices may be unreachable: never route through them (a retried
            // one is passable as a goal).
            let passable = |v: VertexIndex| {
                map.get(v)
                    .is_none_or(|r| r.state() != VertexState::GivenUp || goal(v, r))
            };
            match nearest_by_path(grid, map, at, passable, goal) {
                Some(route) => {
                    let path: Vec<VertexIndex> =
                        route.path.into_iter().skip_while(|v| *v == at).collect();
                    let path = if path.is_empty() {
                        vec![route.target]
                    } else {
                        path
                    };
                    Some(Plan {
                        target: route.target,
                        length_m: route.length_m + (grid.point(at) - here).norm(),
                        path,
                    })
                }
                None => straight(),
            }
        }
    }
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
