//! The paper's algorithm (Sect. 3 and 4): what one robot knows and the rules it follows.
//! It knows no improvement: where `trisearch` decides differently, the rules ask the
//! controller's [`Pieces`](crate::search::pieces::Pieces), whose defaults are the paper's.
//!
//! - `stage1.rs`: rules (1) and (2), the end of stage 1 (Sect. 5.1);
//! - `naming.rs`: messages, naming adoption (Sect. 4.1, Remark 3.1), the beacon;
//! - `map_making.rs`: Fig. 5, arriving at a vertex;
//! - `rule4.rs`: rule (4) and its fallbacks: the next target;
//! - `trips.rs`: stage 2 tick by tick: scan, idle, travel, ET.

mod map_making;
mod naming;
mod rule4;
mod stage1;
mod trips;

use std::collections::BTreeSet;

use nalgebra::Point2;
use trisearch_lattice::{Grid, TopoMap, VertexIndex};

use crate::controller::{ControllerContext, ControllerEvent, MissionKind, Phase};
use crate::observation::{Observation, OdometryPose, RobotId};
use crate::search::consensus::{HISTORY_TICKS, History, Leadership, Neighbours};
use crate::search::mapping::Mapper;
use crate::search::mission;
use crate::search::motion::Limits;
use crate::search::params::{Params, arrival_tolerance_m, free_margin_m};
use crate::search::pieces::{Errand, Pieces};
use crate::search::planner::Plan;
use crate::search::rounds::RoundClock;
use crate::search::sharing::Sharer;

/// A target is left at once when a hit is this much closer than the margin to it.
const BLOCKED_SLACK_M: f64 = 0.03;

/// What the robot is doing in stage 2.
#[derive(Debug, Clone)]
pub enum Mode {
    /// At a vertex: sweeping the sonar to fill gaps, or aiming a transducer at a neighbour
    /// vertex the sonar has not settled (`aimed`: those looked at so far).
    Scan {
        at: VertexIndex,
        goal_heading_rad: f64,
        started_tick: u64,
        aimed: Vec<VertexIndex>,
    },
    /// Travelling to a target.
    Travel(Trip),
    /// Nothing to do for now.
    Idle { since_tick: u64 },
}

/// A trip to a target.
#[derive(Debug, Clone)]
pub struct Trip {
    pub plan: Plan,
    /// The waypoint being driven to.
    pub next: usize,
    pub started_tick: u64,
    /// ET: the trip is given up after this many ticks.
    pub budget_ticks: u64,
    /// None: a visit of rule (4); else the piece whose errand it is.
    pub errand: Option<Errand>,
    /// The shortest way left any re-plan found (metres), and when.
    pub best_m: f64,
    pub best_tick: u64,
}

/// One robot's state under the paper's rules.
#[derive(Debug)]
pub struct Core {
    pub id: RobotId,
    pub params: Params,
    pub limits: Limits,
    pub tick_s: f64,
    pub side_m: f64,
    pub margin_m: f64,
    pub arrival_m: f64,
    pub mission: MissionKind,
    pub targets_total: u32,
    pub patrol_ticks: u64,
    pub phase: Phase,
    pub consensus_done_tick: Option<u64>,
    pub grid: Grid,
    /// After adopting another lattice the robot may stand still until this tick.
    pub settle_until_tick: u64,
    /// The robot whose naming this robot uses.
    pub anchor: RobotId,
    /// Stage 1: the leader whose grid picks the representatives of rule (1).
    pub leadership: Leadership,
    /// Rounds since the leader last changed.
    pub leader_rounds: u32,
    pub agree_count: u32,
    /// Stage 1: the round length, paced to the slowest link heard.
    pub rounds: RoundClock,
    /// Stage 1: since when the robot has not stood on a vertex, and which of the vertices
    /// around it (0 = nearest) it is driving to. A robot that starts in a corner may have
    /// an unreachable nearest vertex; it then tries the next one.
    pub off_vertex_since_tick: Option<u64>,
    pub stage1_goal_rank: usize,
    pub history: History,
    pub neighbours: Neighbours,
    pub mapper: Mapper,
    pub map: TopoMap,
    pub sharer: Sharer,
    pub targets: BTreeSet<u32>,
    pub targets_sent: usize,
    pub mode: Mode,
    /// The latest odometry position, and the whole pose as the robot believes it.
    pub here: Point2<f64>,
    pub believed: OdometryPose,
    /// What the robot did that the experimenter's log records, since it was last read.
    pub events: Vec<ControllerEvent>,
}

impl Core {
    pub fn new(context: &ControllerContext, params: Params) -> Core {
        let tick_s = context.tick_s.max(1e-3);
        let side_m = if context.grid_side_m.is_finite() && context.grid_side_m > 0.0 {
            context.grid_side_m
        } else {
            1.0
        };
        // Stage 1 starts from q = own position, θ = own heading (both 0 in odometry).
        let grid = Grid::new(Point2::origin(), 0.0, side_m);
        let rounds = RoundClock::new(params.consensus_round_ticks, HISTORY_TICKS as u64);
        Core {
            id: context.id,
            limits: Limits {
                radius_m: context.radius_m,
                max_speed_m_s: context.max_speed_m_s,
                max_turn_rad_s: context.max_turn_rate_rad_s,
                sonar_max_m: context.sonar_max_range_m,
            },
            tick_s,
            side_m,
            margin_m: free_margin_m(context.radius_m),
            arrival_m: arrival_tolerance_m(side_m),
            mission: context.mission,
            targets_total: context.targets_total,
            patrol_ticks: mission::patrol_period_ticks(
                context.mission,
                params.patrol_period_s,
                tick_s,
            ),
            params,
            phase: Phase::Consensus,
            consensus_done_tick: None,
            grid,
            settle_until_tick: 0,
            anchor: context.id,
            leadership: Leadership {
                leader: context.id,
                hops: 0,
                reference: grid,
            },
            leader_rounds: 0,
            agree_count: 0,
            rounds,
            off_vertex_since_tick: None,
            stage1_goal_rank: 0,
            history: History::default(),
            neighbours: Neighbours::default(),
            mapper: Mapper::default(),
            map: TopoMap::new(),
            sharer: Sharer::default(),
            targets: BTreeSet::new(),
            targets_sent: 0,
            mode: Mode::Idle { since_tick: 0 },
            here: Point2::origin(),
            believed: OdometryPose::default(),
            events: Vec::new(),
        }
    }

    pub fn position(obs: &Observation) -> Point2<f64> {
        Point2::new(obs.odometry.x_m, obs.odometry.y_m)
    }

    pub fn cruise_speed_m_s(&self) -> f64 {
        (self.params.cruise_fraction * self.limits.max_speed_m_s).max(0.05)
    }

    /// ET's budget for a trip of `length_m` (Sect. 4.1: ET × the estimate from distance
    /// and speed, plus the parameters' extras).
    pub fn budget_ticks(&self, length_m: f64) -> u64 {
        let estimate_s = length_m / self.cruise_speed_m_s() + self.params.et_estimate_extra_s;
        ((self.params.et * estimate_s + self.params.et_slack_s) / self.tick_s).ceil() as u64
    }

    /// Ticks to drive `length_m` at cruise speed, nothing added.
    pub fn drive_ticks(&self, length_m: f64) -> u64 {
        (length_m / self.cruise_speed_m_s() / self.tick_s).ceil() as u64
    }

    /// Whether an own sonar hit lies within `distance_m` of vertex `v`.
    pub fn hits_within(&self, v: VertexIndex, distance_m: f64) -> bool {
        let p = self.grid.point(v);
        self.mapper.hit_near_segment(p, p, distance_m)
    }

    /// Close enough to `target` for the own sonar hits around it to be dense: what goes
    /// wrong here is about the vertex, not the way to it.
    pub fn near_target(&self, target: VertexIndex, here: Point2<f64>) -> bool {
        (self.grid.point(target) - here).norm() < 2.0 * self.margin_m + 1.0
    }

    /// Whether the own sonar hits put a wall within the margin of vertex `v` (Sect. 4.1:
    /// such a vertex "will be eliminated"), less a little for the noise.
    pub fn known_blocked(&self, pieces: &Pieces, v: VertexIndex) -> bool {
        let need_m = pieces
            .walled_within_m(self)
            .unwrap_or(self.margin_m - BLOCKED_SLACK_M);
        self.hits_within(v, need_m)
    }
}
