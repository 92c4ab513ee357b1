//! `trisearch`'s improvements on the paper, each a named [`Piece`] plugged into the core at
//! its decision points.
//!
//! The core (`crate::search::core`) is the paper's algorithm and knows no improvement: at
//! each point where `trisearch` decides differently it asks its [`Pieces`], and every
//! method of [`Piece`] has a default that keeps the paper's behaviour. `paper` is the core
//! with no pieces; `trisearch` is the core with [`TRISEARCH`] (docs/algorithm.md lists each
//! piece, what it changes and what it was measured to be worth; `--without NAME` drops one).
//!
//! Decision hooks take `&self` and return what to do; the core applies the decision, so
//! each state change happens in one place. Event hooks (`on_…`) take `&mut self` and touch
//! only the piece's own state, except where they are handed `&mut Core` (stated on each).

mod aimed_looks;
mod alignment;
mod calibration;
mod fade_walls;
mod fill_holes;
mod heading_calibration;
mod intents;
mod keep_right;
mod lattices;
mod lossy_links;
mod make_way;
mod on_the_way;
mod own_visits;
mod planning;
mod random_neighbour;
mod replanning;
mod retries;
mod scan_match;
mod slack;
mod stage1;
mod stalest_patrol;
mod steady_link;
mod sweep_edges;
mod team_verdicts;
#[cfg(test)]
mod testkit;
mod walled_inside;

use nalgebra::Point2;
use trisearch_lattice::{VertexIndex, VertexRecord};

use crate::controller::ControllerContext;
use crate::observation::{Command, Observation, OdometryPose, RobotId};
use crate::search::core::Core;
use crate::search::motion::Limits;
use crate::search::naming::Adoption;
use crate::search::navigation::NavMap;
use crate::search::params::Params;
use crate::search::planner::Plan;
use crate::search::wire::Message;

/// A trip made for a piece rather than for rule (4): the index of the piece in the list
/// and the vertex it is about (the neighbour to look at, the edge's start).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Errand {
    pub by: usize,
    pub about: Option<VertexIndex>,
}

/// What a piece proposes when rule (4) found nothing: the plan, and whether it is the
/// piece's own errand (else a plain visit of rule (4)) and what about.
#[derive(Debug, Clone, PartialEq)]
pub struct Fallback {
    pub plan: Plan,
    pub errand: Option<Option<VertexIndex>>,
}

/// How the core gives up a vertex after a trip failed (Sect. 4.1, ET).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GiveUp {
    pub target: VertexIndex,
    pub here: Point2<f64>,
    /// The own hits show a wall where the robot would stand (else: over the budget).
    pub walled: bool,
    /// The trip was a second attempt at a vertex given up before.
    pub second_attempt: bool,
}

/// What a piece wants done on the way to a target (a travel tick).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WayAction {
    /// Map making from where the robot stands.
    SurveyHere,
}

/// A travel tick, as the on-the-way hooks see it.
#[derive(Debug, Clone, Copy)]
pub struct Way {
    pub here: Point2<f64>,
    pub target: VertexIndex,
    pub tick: u64,
    /// The vertex nearest the robot, and whether the robot is on it.
    pub at: VertexIndex,
    pub on_it: bool,
}

/// A trip at a re-plan: when it began, its budget, the best way left seen so far and the
/// way found now.
#[derive(Debug, Clone, Copy)]
pub struct Replanned {
    pub tick: u64,
    pub started_tick: u64,
    pub budget_ticks: u64,
    pub best_m: f64,
    pub best_tick: u64,
    pub fresh_m: f64,
    /// Ticks to drive the way found now at cruise speed.
    pub fresh_drive_ticks: u64,
}

/// What a piece concludes at a re-plan: give the trip up now, or count new progress.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReplanVerdict {
    Abandon,
    Progress,
    Nothing,
}

/// What a piece hears of a neighbour's beacon.
#[derive(Debug, Clone, Copy)]
pub struct BeaconHeard {
    pub from: RobotId,
    /// The sender is in stage 2 (it beacons every `beacon_ticks`, else more often).
    pub settled: bool,
    /// The tick it was sent in, by the sender's clock (the run's).
    pub sent_tick: u64,
}

/// The gaps between the own lattice and a neighbour's when adopting its naming.
#[derive(Debug, Clone, Copy)]
pub struct LatticeGap {
    pub angle_rad: f64,
    pub origin_m: f64,
}

/// What a piece sees while rule (4) chooses: the core, the other pieces, where the robot
/// is and the vertex it is nearest to.
#[derive(Debug)]
pub struct Choosing<'a> {
    pub core: &'a Core,
    pub pieces: &'a Pieces,
    pub here: Point2<f64>,
    pub at: VertexIndex,
    pub tick: u64,
}

impl Choosing<'_> {
    /// Rule (4) over the vertices `wanted` accepts, by whichever planner the pieces give.
    pub fn choose(&self, wanted: &dyn Fn(VertexIndex, &VertexRecord) -> bool) -> Option<Plan> {
        self.pieces.choose(self.core, self.here, wanted)
    }

    pub fn plan_to(&self, to: VertexIndex) -> Plan {
        self.pieces.plan_to(self.core, self.here, to)
    }

    pub fn claimed(&self, v: VertexIndex) -> bool {
        self.pieces.claimed_by_other(v)
    }
}

/// One improvement: every method defaults to the paper's behaviour.
pub trait Piece: std::fmt::Debug + Send {
    /// The name `--without` takes and docs/algorithm.md lists.
    fn name(&self) -> &'static str;

    /// Changes the piece makes to the parameters (applied once, before the first tick).
    fn tune(&self, _params: &mut Params) {}

    // ---------------- what the robot believes ----------------

    /// The odometry pose the robot should believe this tick, given `odometry`, what the
    /// pieces before this one made of the raw one (None: `odometry` as it is).
    fn believed_odometry(
        &mut self,
        _odometry: &OdometryPose,
        _obs: &Observation,
    ) -> Option<OdometryPose> {
        None
    }
    /// The robot-private raster of inflated sonar hits, if this piece keeps one.
    fn raster(&self) -> Option<&NavMap> {
        None
    }
    fn raster_mut(&mut self) -> Option<&mut NavMap> {
        None
    }

    /// What the robot sensed this tick, at the pose it believes (any stage).
    fn on_sensed(&mut self, _core: &Core, _obs: &Observation) {}

    // ---------------- stage 1 ----------------

    /// Whether a settled neighbour's grid is taken at once instead of averaged in.
    fn takes_settled_grid(&self) -> bool {
        false
    }
    /// Whether a robot that took a settled grid and has not reached a vertex within the
    /// patience (`goal_rank` vertices tried) ends stage 1 where it stands.
    fn ends_stage1_off_vertex(&self, _took_settled: bool, _goal_rank: usize) -> bool {
        false
    }
    /// Whether a robot ending stage 1 off a vertex maps from where it stands (else it puts
    /// its nearest vertex in the map).
    fn maps_where_stage1_ends(&self) -> bool {
        false
    }

    // ---------------- messages and naming ----------------

    fn on_message(&mut self, _core: &Core, _from: RobotId, _message: &Message, _tick: u64) {}
    /// A stage-2 beacon of a neighbour on the same naming; may move the core's grid.
    fn on_beacon_same_naming(&mut self, _core: &mut Core, _from: RobotId, _tick: u64) {}
    /// Hops to the naming anchor to put in the beacon (None: no alignment gradient).
    fn align_hops(&self, _core: &Core, _tick: u64) -> Option<u8> {
        None
    }
    /// A beacon arrived in tick `tick` (any stage).
    fn on_beacon(&mut self, _heard: &BeaconHeard, _tick: u64) {}
    /// Whether the robot declines the naming of neighbour `from` when taking it means a
    /// new lattice and the own map started afresh.
    fn declines_new_lattice(&self, _core: &Core, _from: RobotId, _tick: u64) -> bool {
        false
    }
    /// Whether adopting a naming may keep the own lattice when it matches the neighbour's.
    fn keeps_own_lattice(&self, _core: &Core, _gap: LatticeGap) -> bool {
        true
    }
    /// Ticks to stand still after adopting a naming (`far`: the grid moved a lot).
    fn settle_ticks_after_adoption(&self, _far: bool) -> u64 {
        0
    }
    fn on_adopted(&mut self, _adoption: &Adoption) {}
    /// Packets to send this tick (after the map's, before the targets').
    fn outgoing(&mut self, _core: &Core, _tick: u64, _out: &mut Vec<Message>) {}

    // ---------------- map making ----------------

    /// Whether the robot aims beams at unsettled neighbours instead of sweeping 45°.
    fn looks_instead_of_sweeping(&self) -> bool {
        false
    }
    /// For occluded candidates a ray showed empty, whether each is to be mapped after all.
    fn reachable_occluded(
        &self,
        _core: &Core,
        _pieces: &Pieces,
        _points: &[Point2<f64>],
    ) -> Option<Vec<bool>> {
        None
    }
    /// How close an own hit must be to a target for it to count as walled in.
    fn walled_within_m(&self, _core: &Core) -> Option<f64> {
        None
    }
    /// Whether being `distance_m` from `target` counts as arrived although it is beyond
    /// the arrival tolerance.
    fn arrived_close(&self, _core: &Core, _target: VertexIndex, _distance_m: f64) -> bool {
        false
    }

    // ---------------- rule (4) ----------------

    /// The way to `to` (None: straight).
    fn plan_to(&self, _core: &Core, _here: Point2<f64>, _to: VertexIndex) -> Option<Plan> {
        None
    }
    /// The way to a place that is not a vertex: waypoints ending at `to`, and its length
    /// (None: straight).
    fn way_to_point(
        &self,
        _here: Point2<f64>,
        _to: Point2<f64>,
    ) -> Option<(Vec<Point2<f64>>, f64)> {
        None
    }
    /// Rule (4) by this piece's planner (None: nearest in straight line).
    fn choose(
        &self,
        _core: &Core,
        _pieces: &Pieces,
        _here: Point2<f64>,
        _wanted: &dyn Fn(VertexIndex, &VertexRecord) -> bool,
    ) -> Option<Option<Plan>> {
        None
    }
    /// Whether near-ties are broken towards the edge of the unvisited region.
    fn peels(&self) -> bool {
        false
    }
    /// Whether another robot announced `v`.
    fn claimed_by_other(&self, _v: VertexIndex) -> bool {
        false
    }
    /// Whether the team's verdicts rule out retrying `v` from `here`.
    fn rules_out_retry(&self, _core: &Core, _v: VertexIndex, _here: Point2<f64>) -> bool {
        false
    }
    /// Whether the team knows `v` walled in.
    fn known_walled(&self, _v: VertexIndex) -> bool {
        false
    }
    /// Whether the robot owes `v` another visit although the map has it visited.
    fn owes_visit(&self, _v: VertexIndex) -> bool {
        false
    }
    /// Whether a plan of rule (4) is this piece's errand.
    fn takes_over(&self, _core: &Core, _plan: &Plan) -> bool {
        false
    }
    /// Rule (4) found nothing and the map still has unvisited vertices (`stranded`), or not.
    fn on_choice(&mut self, _stranded: bool) {}
    /// What to do when rule (4) and the fallbacks before this one found nothing.
    fn fallback(&self, _ctx: &Choosing) -> Option<Fallback> {
        None
    }
    /// A trip was chosen (its claim: target and cost), or none.
    fn on_trip_chosen(&mut self, _claim: Option<(VertexIndex, u32)>) {}
    /// Whether the unvisited vertices left count as out of this robot's reach.
    fn out_of_reach(&self) -> bool {
        false
    }
    /// Ticks between attempts to find work when idle (None: the core's).
    fn idle_retry_ticks(&self) -> Option<u64> {
        None
    }
    /// What an idle robot does (None: stays, rule (4)).
    fn idle_command(
        &self,
        _obs: &Observation,
        _params: &Params,
        _limits: &Limits,
    ) -> Option<Command> {
        None
    }

    // ---------------- trips ----------------

    /// Every stage-2 tick, before the robot acts.
    fn on_search_tick(&mut self, _core: &Core, _tick: u64) {}
    /// Whether the own trip lost its target to a better claim.
    fn beaten(&self, _core: &Core) -> bool {
        false
    }
    fn errand_wanted(&self, _core: &Core, _errand: Errand, _target: VertexIndex) -> bool {
        true
    }
    /// Whether the errand's target is announced and may be found walled (a look at a
    /// visited vertex is neither).
    fn errand_claims(&self, _errand: Errand) -> bool {
        true
    }
    fn errand_arrived(&mut self, _errand: Errand, _target: VertexIndex) {}
    /// Whether the errand's trip to a place that is not a vertex is still worth it.
    fn spot_wanted(&self, _core: &Core, _spot: Point2<f64>) -> bool {
        true
    }
    /// The errand's trip to `spot` ended, there (`arrived`) or not.
    fn spot_ended(&mut self, _core: &Core, _spot: Point2<f64>, _arrived: bool) {}
    /// The errand ended without arriving; Some(second attempt) when the core is to give
    /// its target up as for a failed visit.
    fn errand_failed(
        &mut self,
        _core: &Core,
        _errand: Errand,
        _target: VertexIndex,
    ) -> Option<bool> {
        None
    }
    fn on_given_up(&mut self, _core: &Core, _given: &GiveUp) {}
    /// The robot arrived at `at` (rule (4)), standing at `here`.
    fn on_arrived(&mut self, _at: VertexIndex, _here: Point2<f64>) {}
    fn on_the_way(&mut self, _core: &Core, _way: &Way) -> Option<WayAction> {
        None
    }
    /// Whether the trip is re-planned this tick; Some(how much nearer, metres, another
    /// target must be to switch to it).
    fn replan_due(&self, _core: &Core, _tick: u64, _started_tick: u64) -> Option<f64> {
        None
    }
    fn after_replan(&self, _trip: &Replanned) -> ReplanVerdict {
        ReplanVerdict::Nothing
    }
    fn on_replanned(&mut self, _target: VertexIndex, _cost_dm: u32) {}
}

/// The pieces of one controller, in the order their hooks are asked.
#[derive(Debug, Default)]
pub struct Pieces(pub Vec<Box<dyn Piece>>);

/// A piece's constructor.
type Make = fn(&ControllerContext) -> Box<dyn Piece>;

/// `trisearch`'s pieces by name, in the order they are asked (map making while driving
/// before the visits on the way, which see the vertices it adds; the fallbacks in the
/// order they are tried; the announcements before the verdicts on the air).
pub const TRISEARCH: &[(&str, Make)] = &[
    ("calibration", calibration::make),
    ("raster-planning", planning::make_raster),
    ("peeling", planning::make_peeling),
    ("settled-grid", stage1::make_settled_grid),
    ("alignment", alignment::make),
    ("new-lattice-when-far", lattices::make),
    ("steady-link-lattice", steady_link::make),
    ("stream-on-lossy-links", lossy_links::make),
    ("intents", intents::make),
    ("team-verdicts", team_verdicts::make),
    ("aimed-looks", aimed_looks::make_aimed_looks),
    ("occluded-reachable", aimed_looks::make_occluded_reachable),
    ("map-while-driving", on_the_way::make_map_while_driving),
    ("own-visits", own_visits::make),
    ("walled-inside", walled_inside::make),
    ("replanning", replanning::make_replanning),
    ("foreseen-et", replanning::make_foreseen_et),
    ("out-of-reach", retries::make_out_of_reach),
    ("stalest-patrol", stalest_patrol::make),
    ("retries", retries::make_retries),
    ("sweep-edges", sweep_edges::make),
    ("make-way", make_way::make),
    ("et-slack", slack::make),
    ("keep-right", keep_right::make),
    ("fade-walls", fade_walls::make),
];

/// The names `--without` takes.
pub fn names() -> Vec<&'static str> {
    TRISEARCH.iter().map(|(name, _)| *name).collect()
}

/// `trisearch-holes`: [`TRISEARCH`] with `fill-holes` (issue 15), which is tried after the
/// fallbacks that visit vertices. Kept out of `trisearch` until it ends its searches as
/// reliably (docs/algorithm.md, "Filling the holes").
/// `heading-calibration` and `scan-match` (localisation from the sonar) go with it for now,
/// in that order after `calibration`, each correcting the odometry the one before made.
/// Each entry: the piece of [`TRISEARCH`] it follows, and the piece.
const WITH_HOLES: &[(&str, (&str, Make))] = &[
    (
        "calibration",
        ("heading-calibration", heading_calibration::make),
    ),
    ("calibration", ("scan-match", scan_match::make)),
    ("sweep-edges", ("fill-holes", fill_holes::make)),
];

/// Pieces of [`TRISEARCH`] that `trisearch-holes` builds otherwise (same name, so that
/// `--without` drops either).
const SWAPPED_WITH_HOLES: &[(&str, Make)] = &[("own-visits", own_visits::make_path_pays)];

/// The names `--without` takes for `trisearch-holes`.
pub fn names_with_holes() -> Vec<&'static str> {
    let mut all = names();
    all.extend(WITH_HOLES.iter().map(|(_, (name, _))| *name));
    all
}

impl Pieces {
    /// The `random-grid` baseline's one piece (ref. [31]: a random unvisited neighbour).
    pub fn random_grid(context: &ControllerContext) -> Pieces {
        Pieces(vec![random_neighbour::make(context)])
    }

    /// `trisearch`'s pieces except those named in `without`.
    pub fn trisearch(context: &ControllerContext, without: &[&str]) -> Pieces {
        Pieces(
            TRISEARCH
                .iter()
                .filter(|(name, _)| !without.contains(name))
                .map(|(_, make)| make(context))
                .collect(),
        )
    }

    /// `trisearch-holes`'s pieces except those named in `without`.
    pub fn trisearch_holes(context: &ControllerContext, without: &[&str]) -> Pieces {
        let mut pieces = Vec::new();
        for (name, make) in TRISEARCH {
            let make = SWAPPED_WITH_HOLES
                .iter()
                .find(|(swapped, _)| swapped == name)
                .map_or(*make, |(_, swap)| *swap);
            if !without.contains(name) {
                pieces.push(make(context));
            }
            for (after, (extra, make_extra)) in WITH_HOLES {
                if after == name && !without.contains(extra) {
                    pieces.push(make_extra(context));
                }
            }
        }
        Pieces(pieces)
    }

    fn first<T>(&self, f: impl Fn(&dyn Piece) -> Option<T>) -> Option<T> {
        self.0.iter().find_map(|p| f(p.as_ref()))
    }

    fn any(&self, f: impl Fn(&dyn Piece) -> bool) -> bool {
        self.0.iter().any(|p| f(p.as_ref()))
    }

    pub fn tune(&self, params: &mut Params) {
        for p in &self.0 {
            p.tune(params);
        }
    }

    pub fn raster(&self) -> Option<&NavMap> {
        self.0.iter().find_map(|p| p.raster())
    }

    pub fn raster_mut(&mut self) -> Option<&mut NavMap> {
        self.0.iter_mut().find_map(|p| p.raster_mut())
    }

    /// Each piece's belief in turn, from the raw odometry (None: no piece changed it).
    pub fn believed_odometry(&mut self, obs: &Observation) -> Option<OdometryPose> {
        self.0.iter_mut().fold(None, |so_far, p| {
            p.believed_odometry(so_far.as_ref().unwrap_or(&obs.odometry), obs)
                .or(so_far)
        })
    }

    pub fn on_sensed(&mut self, core: &Core, obs: &Observation) {
        for p in &mut self.0 {
            p.on_sensed(core, obs);
        }
    }

    pub fn takes_settled_grid(&self) -> bool {
        self.any(|p| p.takes_settled_grid())
    }

    pub fn ends_stage1_off_vertex(&self, took_settled: bool, goal_rank: usize) -> bool {
        self.any(|p| p.ends_stage1_off_vertex(took_settled, goal_rank))
    }

    pub fn maps_where_stage1_ends(&self) -> bool {
        self.any(|p| p.maps_where_stage1_ends())
    }

    pub fn on_message(&mut self, core: &Core, from: RobotId, message: &Message, tick: u64) {
        for p in &mut self.0 {
            p.on_message(core, from, message, tick);
        }
    }

    pub fn on_beacon_same_naming(&mut self, core: &mut Core, from: RobotId, tick: u64) {
        for p in &mut self.0 {
            p.on_beacon_same_naming(core, from, tick);
        }
    }

    pub fn align_hops(&self, core: &Core, tick: u64) -> Option<u8> {
        self.first(|p| p.align_hops(core, tick))
    }

    pub fn on_beacon(&mut self, heard: &BeaconHeard, tick: u64) {
        for p in &mut self.0 {
            p.on_beacon(heard, tick);
        }
    }

    pub fn declines_new_lattice(&self, core: &Core, from: RobotId, tick: u64) -> bool {
        self.any(|p| p.declines_new_lattice(core, from, tick))
    }

    pub fn keeps_own_lattice(&self, core: &Core, gap: LatticeGap) -> bool {
        self.0.iter().all(|p| p.keeps_own_lattice(core, gap))
    }

    pub fn settle_ticks_after_adoption(&self, far: bool) -> u64 {
        self.0
            .iter()
            .map(|p| p.settle_ticks_after_adoption(far))
            .max()
            .unwrap_or(0)
    }

    pub fn on_adopted(&mut self, adoption: &Adoption) {
        for p in &mut self.0 {
            p.on_adopted(adoption);
        }
    }

    pub fn outgoing(&mut self, core: &Core, tick: u64, out: &mut Vec<Message>) {
        for p in &mut self.0 {
            p.outgoing(core, tick, out);
        }
    }

    pub fn looks_instead_of_sweeping(&self) -> bool {
        self.any(|p| p.looks_instead_of_sweeping())
    }

    pub fn reachable_occluded(&self, core: &Core, points: &[Point2<f64>]) -> Option<Vec<bool>> {
        self.first(|p| p.reachable_occluded(core, self, points))
    }

    pub fn walled_within_m(&self, core: &Core) -> Option<f64> {
        self.first(|p| p.walled_within_m(core))
    }

    pub fn arrived_close(&self, core: &Core, target: VertexIndex, distance_m: f64) -> bool {
        self.any(|p| p.arrived_close(core, target, distance_m))
    }

    /// The way to `to`: the first piece's planner, else straight (the paper).
    pub fn plan_to(&self, core: &Core, here: Point2<f64>, to: VertexIndex) -> Plan {
        self.first(|p| p.plan_to(core, here, to))
            .unwrap_or_else(|| Plan::straight(&core.grid, here, to))
    }

    /// The way to a place that is not a vertex (a piece's errand): the first piece's
    /// planner, else straight.
    pub fn plan_to_spot(&self, core: &Core, here: Point2<f64>, spot: Point2<f64>) -> Plan {
        let (path, length_m) = self
            .first(|p| p.way_to_point(here, spot))
            .unwrap_or_else(|| (vec![spot], (spot - here).norm()));
        Plan {
            target: core.grid.nearest_vertex(spot),
            path,
            length_m,
            spot: Some(spot),
        }
    }

    /// Rule (4): the first piece's planner, else the nearest in straight line (the paper).
    pub fn choose(
        &self,
        core: &Core,
        here: Point2<f64>,
        wanted: &dyn Fn(VertexIndex, &VertexRecord) -> bool,
    ) -> Option<Plan> {
        self.first(|p| p.choose(core, self, here, wanted))
            .unwrap_or_else(|| {
                trisearch_lattice::nearest_by_straight_line(&core.grid, &core.map, here, wanted)
                    .map(|(target, _)| Plan::straight(&core.grid, here, target))
            })
    }

    pub fn peels(&self) -> bool {
        self.any(|p| p.peels())
    }

    pub fn claimed_by_other(&self, v: VertexIndex) -> bool {
        self.any(|p| p.claimed_by_other(v))
    }

    pub fn rules_out_retry(&self, core: &Core, v: VertexIndex, here: Point2<f64>) -> bool {
        self.any(|p| p.rules_out_retry(core, v, here))
    }

    pub fn known_walled(&self, v: VertexIndex) -> bool {
        self.any(|p| p.known_walled(v))
    }

    pub fn owes_visit(&self, v: VertexIndex) -> bool {
        self.any(|p| p.owes_visit(v))
    }

    /// The errand a plan of rule (4) becomes, if a piece takes it over.
    pub fn takes_over(&self, core: &Core, plan: &Plan) -> Option<Errand> {
        self.0
            .iter()
            .position(|p| p.takes_over(core, plan))
            .map(|by| Errand { by, about: None })
    }

    pub fn on_choice(&mut self, stranded: bool) {
        for p in &mut self.0 {
            p.on_choice(stranded);
        }
    }

    pub fn on_trip_chosen(&mut self, claim: Option<(VertexIndex, u32)>) {
        for p in &mut self.0 {
            p.on_trip_chosen(claim);
        }
    }

    pub fn out_of_reach(&self) -> bool {
        self.any(|p| p.out_of_reach())
    }

    pub fn idle_retry_ticks(&self) -> Option<u64> {
        self.first(|p| p.idle_retry_ticks())
    }

    pub fn idle_command(
        &self,
        obs: &Observation,
        params: &Params,
        limits: &Limits,
    ) -> Option<Command> {
        self.first(|p| p.idle_command(obs, params, limits))
    }

    pub fn on_search_tick(&mut self, core: &Core, tick: u64) {
        for p in &mut self.0 {
            p.on_search_tick(core, tick);
        }
    }

    pub fn beaten(&self, core: &Core) -> bool {
        self.any(|p| p.beaten(core))
    }

    pub fn errand_wanted(&self, core: &Core, errand: Errand, target: VertexIndex) -> bool {
        self.0[errand.by].errand_wanted(core, errand, target)
    }

    pub fn errand_claims(&self, errand: Errand) -> bool {
        self.0[errand.by].errand_claims(errand)
    }

    pub fn errand_arrived(&mut self, errand: Errand, target: VertexIndex) {
        self.0[errand.by].errand_arrived(errand, target);
    }

    pub fn spot_wanted(&self, errand: Errand, core: &Core, spot: Point2<f64>) -> bool {
        self.0[errand.by].spot_wanted(core, spot)
    }

    pub fn spot_ended(&mut self, errand: Errand, core: &Core, spot: Point2<f64>, arrived: bool) {
        self.0[errand.by].spot_ended(core, spot, arrived);
    }

    pub fn errand_failed(
        &mut self,
        core: &Core,
        errand: Errand,
        target: VertexIndex,
    ) -> Option<bool> {
        self.0[errand.by].errand_failed(core, errand, target)
    }

    pub fn on_given_up(&mut self, core: &Core, given: &GiveUp) {
        for p in &mut self.0 {
            p.on_given_up(core, given);
        }
    }

    pub fn on_arrived(&mut self, at: VertexIndex, here: Point2<f64>) {
        for p in &mut self.0 {
            p.on_arrived(at, here);
        }
    }

    pub fn replan_due(&self, core: &Core, tick: u64, started_tick: u64) -> Option<f64> {
        self.first(|p| p.replan_due(core, tick, started_tick))
    }

    /// Abandon if any piece says so, else count progress if any piece does.
    pub fn after_replan(&self, trip: &Replanned) -> ReplanVerdict {
        let verdicts: Vec<ReplanVerdict> = self.0.iter().map(|p| p.after_replan(trip)).collect();
        if verdicts.contains(&ReplanVerdict::Abandon) {
            ReplanVerdict::Abandon
        } else if verdicts.contains(&ReplanVerdict::Progress) {
            ReplanVerdict::Progress
        } else {
            ReplanVerdict::Nothing
        }
    }

    pub fn on_replanned(&mut self, target: VertexIndex, cost_dm: u32) {
        for p in &mut self.0 {
            p.on_replanned(target, cost_dm);
        }
    }
}
