//! `fill-holes` (issue 15): the paper's guarantee covers the vertices, not the area; the
//! bands along walls, vertex-less corridors and alcoves are sensed only in passing. The
//! robot keeps a [`SightMap`] of what its sonar has shown empty and what it has been within
//! r_s of, learns from its neighbours what they covered (a grow-only set, merged by union,
//! so that no two robots close the same hole), and when rule (4) and the other fallbacks
//! have nothing left, drives to the nearest place from which a hole is within r_s.

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};

use nalgebra::Point2;
use trisearch_lattice::{Grid, VertexIndex};

use crate::controller::{ControllerContext, MissionKind, Phase};
use crate::observation::{Observation, RobotId};
use crate::search::core::Core;
use crate::search::coverage::{CELL_M, Cell, Echoes, SightMap, ViewRay, cell_of, centre};
use crate::search::mapping::ROBOT_ECHO_EXTRA_M;
use crate::search::navigation::NavMap;
use crate::search::params::free_margin_m;
use crate::search::pieces::{Choosing, Errand, Fallback, Piece};
use crate::search::planner::MAX_DETOUR_FACTOR;
use crate::search::wire::{COVER_SUBDIVISION, Message};

/// A quarter of a cell counts as covered when its centre is this much inside r_s (half the
/// quarter's diagonal: then the whole quarter was in range).
const COVER_SLACK_M: f64 = 0.075;
/// The robot marks a new view after moving or turning this much.
const VIEW_STEP_M: f64 = 0.05;
const VIEW_TURN_RAD: f64 = 0.1;
/// Where a hole cannot be stood on, places this far from it are tried, in this many
/// directions each (nearest first).
const VIEWPOINT_RINGS_M: [f64; 3] = [0.25, 0.5, 0.75];
const VIEWPOINT_DIRECTIONS: usize = 12;
/// A sight line to a hole is checked against the own echoes up to this far from the hole
/// (the hole itself may touch a wall, and the echoes are widened by a cell).
const SIGHT_END_M: f64 = 0.25;
/// Covered cells per packet.
const POINTS_PER_PACKET: usize = 96;

#[derive(Debug)]
pub struct FillHoles {
    sight: SightMap,
    echoes: Echoes,
    /// r_s less the slack: what a view covers.
    covered_m: f64,
    radius_m: f64,
    /// The clearance of a vertex (map making's margin): a viewpoint keeps it too.
    margin_m: f64,
    sonar_max_m: f64,
    mission: MissionKind,
    last_view: Option<(Point2<f64>, f64)>,
    /// Own covered cells still to repeat in this round of gossip (the last first).
    gossip: Vec<Cell>,
    /// Viewpoints already driven to (or tried): never proposed again.
    spent: BTreeSet<Cell>,
    /// The versions (sight, raster, map) and the robot's cell at which no hole was within
    /// reach: nothing to search again until one changes.
    nothing_at: RefCell<Option<(u64, u64, u64, Cell)>>,
    viewpoints: RefCell<ViewpointMemo>,
}

/// Each hole's viewpoint, while what it depends on is the same: the raster's and the
/// echoes' versions and the spent places (they only grow: their count). A re-plan every
/// two seconds asks for them all again, mostly on the same raster.
#[derive(Debug, Default)]
struct ViewpointMemo {
    key: Option<(u64, u64, usize)>,
    by_hole: BTreeMap<Cell, Option<Point2<f64>>>,
}

pub fn make(context: &ControllerContext) -> Box<dyn Piece> {
    Box::new(FillHoles::new(context))
}

impl FillHoles {
    pub fn new(context: &ControllerContext) -> FillHoles {
        FillHoles {
            sight: SightMap::default(),
            echoes: Echoes::default(),
            covered_m: (context.sensing_range_m - COVER_SLACK_M).max(0.0),
            radius_m: context.radius_m,
            margin_m: free_margin_m(context.radius_m),
            sonar_max_m: context.sonar_max_range_m,
            mission: context.mission,
            last_view: None,
            spent: BTreeSet::new(),
            gossip: Vec::new(),
            nothing_at: RefCell::new(None),
            viewpoints: RefCell::new(ViewpointMemo::default()),
        }
    }

    fn active(&self) -> bool {
        self.mission != MissionKind::Patrol
    }

    /// The sonar ring as rays from the robot's centre; the echoes off walls are kept.
    fn view_rays(&mut self, obs: &Observation) -> Vec<ViewRay> {
        let pose = &obs.odometry;
        let here = Point2::new(pose.x_m, pose.y_m);
        let robots: Vec<Point2<f64>> = obs
            .neighbours
            .iter()
            .filter(|n| n.range_m.is_finite() && n.bearing_rad.is_finite())
            .map(|n| here + direction(pose.heading_rad + n.bearing_rad) * n.range_m)
            .collect();
        let mut rays = Vec::with_capacity(obs.sonar.len());
        for reading in &obs.sonar {
            let angle_rad = pose.heading_rad + reading.bearing_rad;
            let range_m = reading.range_m.clamp(0.0, self.sonar_max_m);
            let reach_m = self.radius_m + range_m;
            let hit = here + direction(angle_rad) * reach_m;
            let robot = robots
                .iter()
                .any(|r| (hit - r).norm() < self.radius_m + ROBOT_ECHO_EXTRA_M);
            if range_m < self.sonar_max_m - 1e-6 && !robot {
                self.echoes.record(hit);
            }
            rays.push(ViewRay { angle_rad, reach_m });
        }
        rays
    }

    /// The holes worth a trip: not within reach of a vertex rule (4) still wants (its
    /// visit will cover them). Frontier cells count where neither an echo (next to the
    /// cell's centre: a corridor's side walls are 0.25 m from its middle) nor the raster
    /// says wall: a wall seen from afar leaves gaps between its echoes.
    fn open_holes(&self, core: &Core, nav: Option<&NavMap>, tick: u64) -> Vec<Cell> {
        let rule = core.goal_rule(tick);
        let frontier = self.sight.frontier().into_iter().filter(|c| {
            let p = centre(*c);
            !self.echoes.next_to(p) && nav.is_none_or(|n| !n.blocked(p))
        });
        self.sight
            .holes()
            .into_iter()
            .chain(frontier)
            .filter(|c| {
                !core
                    .grid
                    .vertices_within(centre(*c), self.covered_m)
                    .into_iter()
                    .any(|v| core.map.get(v).is_some_and(|r| rule.accepts(r)))
            })
            .collect()
    }

    /// Where to stand to sense the hole at `hole`: the hole itself when the robot fits
    /// there, else the nearest place around it that it fits on with a clear sight line.
    fn viewpoint(&self, nav: Option<&NavMap>, hole: Point2<f64>) -> Option<Point2<f64>> {
        // With the margin of a vertex first; where nothing that wide is near (a corridor
        // narrower than two margins), with the raster's clearance alone.
        [self.margin_m, self.radius_m]
            .into_iter()
            .find_map(|clearance_m| self.viewpoint_with(nav, hole, clearance_m))
    }

    fn viewpoint_with(
        &self,
        nav: Option<&NavMap>,
        hole: Point2<f64>,
        clearance_m: f64,
    ) -> Option<Point2<f64>> {
        let fits = |p: Point2<f64>| nav.is_none_or(|n| self.clear_around(n, p, clearance_m));
        let unspent = |p: Point2<f64>| !self.spent.contains(&cell_of(p));
        if fits(hole) && unspent(hole) {
            return Some(hole);
        }
        nav?;
        VIEWPOINT_RINGS_M
            .iter()
            .filter(|ring_m| **ring_m <= self.covered_m - CELL_M)
            .flat_map(|ring_m| {
                (0..VIEWPOINT_DIRECTIONS).map(move |k| {
                    let a = std::f64::consts::TAU * k as f64 / VIEWPOINT_DIRECTIONS as f64;
                    hole + nalgebra::Vector2::new(a.cos(), a.sin()) * *ring_m
                })
            })
            .find(|p| fits(*p) && unspent(*p) && self.echoes.clear(*p, hole, SIGHT_END_M))
    }

    /// The viewpoints of `holes`, each place once, in the holes' order.
    fn viewpoints_of(&self, nav: Option<&NavMap>, holes: &[Cell]) -> Vec<Point2<f64>> {
        let key = (
            nav.map_or(0, NavMap::version),
            self.echoes.version(),
            self.spent.len(),
        );
        let mut memo = self.viewpoints.borrow_mut();
        if memo.key != Some(key) {
            *memo = ViewpointMemo {
                key: Some(key),
                by_hole: BTreeMap::new(),
            };
        }
        let mut seen = BTreeSet::new();
        holes
            .iter()
            .filter_map(|c| {
                *memo
                    .by_hole
                    .entry(*c)
                    .or_insert_with(|| self.viewpoint(nav, centre(*c)))
            })
            .filter(|p| seen.insert(cell_of(*p)))
            .collect()
    }

    /// Whether the robot can stand at `p` with the margin of a vertex to the walls (the
    /// raster keeps its radius; the wall avoidance keeps it off the last few centimetres).
    fn clear_around(&self, nav: &NavMap, p: Point2<f64>, clearance_m: f64) -> bool {
        let extra_m = clearance_m - self.radius_m;
        !nav.blocked(p)
            && (extra_m <= 0.0
                || (0..8).all(|k| {
                    let a = std::f64::consts::TAU * f64::from(k) / 8.0;
                    !nav.blocked(p + direction(a) * extra_m)
                }))
    }

    fn versions(&self, ctx: &Choosing) -> (u64, u64, u64, Cell) {
        let nav = ctx.pieces.raster().map_or(0, NavMap::version);
        (
            self.sight.version(),
            nav,
            ctx.core.map.version(),
            cell_of(ctx.here),
        )
    }
}

fn covered_message(core: &Core, cells: &[Cell]) -> Message {
    Message::Covered {
        anchor: core.anchor,
        points: cells
            .iter()
            .map(|c| to_lattice(&core.grid, centre(*c)))
            .collect(),
    }
}

/// A point of the robot's odometry frame as a point of the subdivided lattice.
fn to_lattice(grid: &Grid, p: Point2<f64>) -> VertexIndex {
    let (u, v) = grid.lattice_coords(p);
    let k = f64::from(COVER_SUBDIVISION);
    let round = |x: f64| (x * k).round().clamp(-1e9, 1e9) as i32;
    VertexIndex::new(round(u), round(v))
}

fn from_lattice(grid: &Grid, point: VertexIndex) -> Point2<f64> {
    let (a, b) = grid.basis();
    let k = f64::from(COVER_SUBDIVISION);
    grid.origin + a * (f64::from(point.i) / k) + b * (f64::from(point.j) / k)
}

impl Piece for FillHoles {
    fn name(&self) -> &'static str {
        "fill-holes"
    }

    fn on_sensed(&mut self, _core: &Core, obs: &Observation) {
        let here = Point2::new(obs.odometry.x_m, obs.odometry.y_m);
        let heading = obs.odometry.heading_rad;
        if !(self.active() && here.x.is_finite() && here.y.is_finite()) {
            return;
        }
        let moved = self.last_view.is_none_or(|(p, h)| {
            (p - here).norm() >= VIEW_STEP_M
                || trisearch_lattice::normalize_angle(heading - h).abs() >= VIEW_TURN_RAD
        });
        if moved {
            self.last_view = Some((here, heading));
            let rays = self.view_rays(obs);
            self.sight.mark_view(here, &rays, self.covered_m);
        }
    }

    fn on_message(&mut self, core: &Core, _: RobotId, message: &Message, _: u64) {
        if let Message::Covered { anchor, points } = message
            && *anchor == core.anchor
            && core.phase != Phase::Consensus
        {
            for point in points {
                self.sight
                    .mark_covered_by_team(from_lattice(&core.grid, *point));
            }
        }
    }

    /// What the own views covered, on the team's lattice, every map delta; and one packet
    /// of everything they ever covered, round after round (the anti-entropy of the map: a
    /// robot that was out of range when a cell was covered hears of it later). What others
    /// covered is not passed on: each hop moves a cell to the receiver's raster, and cells
    /// relayed back and forth would creep over the holes.
    fn outgoing(&mut self, core: &Core, tick: u64, out: &mut Vec<Message>) {
        let due = (tick + u64::from(core.id)).is_multiple_of(core.params.delta_ticks.max(1));
        if !self.active() || !due || core.phase == Phase::Consensus {
            return;
        }
        let told = self.sight.take_untold();
        for part in told.chunks(POINTS_PER_PACKET) {
            out.push(covered_message(core, part));
        }
        if self.gossip.is_empty() {
            self.gossip = self.sight.own_covered_cells();
        }
        let keep = self.gossip.len().saturating_sub(POINTS_PER_PACKET);
        let part = self.gossip.split_off(keep);
        if !part.is_empty() {
            out.push(covered_message(core, &part));
        }
    }

    fn fallback(&self, ctx: &Choosing) -> Option<Fallback> {
        if !self.active() {
            return None;
        }
        let versions = self.versions(ctx);
        if *self.nothing_at.borrow() == Some(versions) {
            return None;
        }
        let nav = ctx.pieces.raster();
        let spots = self.viewpoints_of(nav, &self.open_holes(ctx.core, nav, ctx.tick));
        let found = nearest_spot(nav, ctx.here, &spots);
        if found.is_none() {
            *self.nothing_at.borrow_mut() = Some(versions);
        }
        let (spot, path, length_m) = found?;
        Some(Fallback {
            plan: crate::search::planner::Plan {
                target: ctx.core.grid.nearest_vertex(spot),
                path,
                length_m,
                spot: Some(spot),
            },
            errand: Some(None),
        })
    }

    /// A trip to a hole claims no vertex and finds none walled.
    fn errand_claims(&self, _: Errand) -> bool {
        false
    }

    fn spot_wanted(&self, _core: &Core, spot: Point2<f64>) -> bool {
        !self
            .sight
            .holes_near(spot, self.covered_m - CELL_M)
            .is_empty()
    }

    /// The holes the robot should have sensed from there but did not are given up (the
    /// sonar showed them, nothing stands between, yet they are not covered); those behind
    /// an echo stay, for another place to see.
    fn spot_ended(&mut self, core: &Core, spot: Point2<f64>, arrived: bool) {
        self.spent.insert(cell_of(spot));
        let from = if arrived { core.here } else { spot };
        let echoes = &self.echoes;
        self.sight
            .drop_holes_near(from, self.covered_m - CELL_M, |c| {
                !echoes.clear(from, c, SIGHT_END_M)
            });
    }
}

fn direction(angle_rad: f64) -> nalgebra::Vector2<f64> {
    nalgebra::Vector2::new(angle_rad.cos(), angle_rad.sin())
}

/// The nearest of `spots` along the raster (straight without one): the spot, the way and
/// its length.
fn nearest_spot(
    nav: Option<&NavMap>,
    here: Point2<f64>,
    spots: &[Point2<f64>],
) -> Option<(Point2<f64>, Vec<Point2<f64>>, f64)> {
    let Some(nav) = nav else {
        let (spot, d) = spots
            .iter()
            .map(|p| (*p, (p - here).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        return Some((spot, vec![spot], d));
    };
    let farthest_m = spots.iter().map(|p| (p - here).norm()).fold(0.0, f64::max);
    let route = nav.nearest(here, spots, MAX_DETOUR_FACTOR * farthest_m + 20.0)?;
    Some((spots[route.goal], route.waypoints, route.length_m))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observation::{OdometryPose, SonarReading};
    use crate::search::pieces::Pieces;
    use crate::search::pieces::testkit::{context, core, fallback_of, pieces, v};

    /// A robot at `(x, 0)` whose 16 transducers see 3 m of free space all round.
    fn open_ring(tick: u64, x_m: f64) -> Observation {
        Observation {
            tick,
            tick_s: 0.1,
            odometry: OdometryPose {
                x_m,
                y_m: 0.0,
                heading_rad: 0.0,
            },
            sonar: (0..16)
                .map(|k| SonarReading {
                    bearing_rad: std::f64::consts::TAU * f64::from(k) / 16.0,
                    range_m: 3.0,
                })
                .collect(),
            neighbours: Vec::new(),
            targets: Vec::new(),
        }
    }

    /// A robot at the origin on the axis of a corridor 0.7 m wide along x, its Pioneer
    /// ring (±10°, ±30°, ±50°, ±90° front and back) ending on the side walls or, before
    /// them, on an end wall at `end_x_m`.
    fn corridor_ring(context: &ControllerContext, end_x_m: f64) -> Observation {
        let sonar = [10.0f64, 30.0, 50.0, 90.0]
            .iter()
            .flat_map(|a| [*a, -*a, 180.0 - *a, *a - 180.0])
            .map(|deg| {
                let a = deg.to_radians();
                let side_m = 0.35 / a.sin().abs();
                let end_m = if a.cos() > 0.0 {
                    end_x_m / a.cos()
                } else {
                    f64::INFINITY
                };
                SonarReading {
                    bearing_rad: a,
                    range_m: (side_m.min(end_m) - context.radius_m).min(context.sonar_max_range_m),
                }
            })
            .collect();
        Observation {
            sonar,
            ..open_ring(1, 0.0)
        }
    }

    #[test]
    fn the_corridor_beyond_the_front_beams_is_worth_a_trip_unless_an_echo_walls_it() {
        let context = context(MissionKind::Explore);
        let core = core(MissionKind::Explore);
        let ahead = Point2::new(2.1, 0.1);
        let mut holes = FillHoles::new(&context);
        // Open or closed 2.2 m ahead, the ring cannot tell: its front beams end on the sides.
        holes.on_sensed(&core, &corridor_ring(&context, 2.2));
        assert!(holes.open_holes(&core, None, 10).contains(&cell_of(ahead)));
        holes.echoes.record(ahead);
        assert!(!holes.open_holes(&core, None, 10).contains(&cell_of(ahead)));
    }

    fn piece(mission: MissionKind) -> FillHoles {
        FillHoles::new(&context(mission))
    }

    #[test]
    fn a_hole_seen_from_afar_gets_a_trip_to_a_place_from_which_it_is_within_r_s() {
        let core = core(MissionKind::Explore);
        let mut holes = piece(MissionKind::Explore);
        holes.on_sensed(&core, &open_ring(1, 0.0));
        let others = pieces(&["raster-planning"]);
        let found = fallback_of(&holes, &core, &others, Point2::origin()).expect("a trip");
        let spot = found.plan.spot.expect("to a spot, not a vertex");
        assert_eq!(found.errand, Some(None));
        assert!(!holes.errand_claims(Errand { by: 0, about: None }));
        assert!(holes.spot_wanted(&core, spot));
        assert!(
            !holes
                .sight
                .holes_near(spot, holes.covered_m - CELL_M)
                .is_empty(),
            "a hole within reach of {spot:?}"
        );
        assert_eq!(found.plan.path.last(), Some(&spot));
    }

    #[test]
    fn what_a_neighbour_covered_is_no_hole() {
        let core = core(MissionKind::Explore);
        let mut mine = piece(MissionKind::Explore);
        mine.on_sensed(&core, &open_ring(1, 0.0));
        // A neighbour on the same naming stood 2 m east and 2 m west.
        let mut other = piece(MissionKind::Explore);
        let mut told = Vec::new();
        for (tick, x_m) in [(1, 2.0), (2, -2.0), (3, 0.0), (4, 0.0)] {
            let mut obs = open_ring(tick, x_m);
            obs.odometry.heading_rad = 0.2 * tick as f64;
            other.on_sensed(&core, &obs);
            other.outgoing(&core, core.params.delta_ticks - 1, &mut told);
        }
        assert!(!told.is_empty() && told.iter().all(|m| matches!(m, Message::Covered { .. })));
        let before = mine.sight.holes().len();
        for message in &told {
            mine.on_message(&core, 2, message, 5);
        }
        let after = mine.sight.holes().len();
        // Its two discs of r_s: about 7 m² of the 30 m² ring this robot saw beyond r_s.
        assert!(
            after * 5 < before * 4,
            "{before} holes, {after} after the neighbour's cover"
        );
        let hole_free = Point2::new(2.1, 0.1);
        assert!(mine.sight.covered(hole_free));
    }

    #[test]
    fn a_robot_out_of_range_at_first_hears_the_own_cover_again_later() {
        let core = core(MissionKind::Explore);
        let mut other = piece(MissionKind::Explore);
        other.on_sensed(&core, &open_ring(1, 0.0));
        let due = core.params.delta_ticks - 1;
        let mut first = Vec::new();
        other.outgoing(&core, due, &mut first);
        let mut heard = piece(MissionKind::Explore);
        heard.on_sensed(&core, &open_ring(1, 2.0));
        let p = Point2::new(0.1, 0.1);
        assert!(heard.sight.seen(p) && !heard.sight.covered(p));
        // The first packets were lost; later rounds repeat everything the views covered.
        for round in 1..=200 {
            let mut later = Vec::new();
            other.outgoing(&core, due + round * core.params.delta_ticks, &mut later);
            for message in &later {
                heard.on_message(&core, 2, message, 5);
            }
        }
        assert!(heard.sight.covered(p));
        let mut relayed = Vec::new();
        heard.outgoing(&core, due, &mut relayed);
        let relays_p = relayed.iter().any(|m| match m {
            Message::Covered { points, .. } => points.contains(&to_lattice(&core.grid, p)),
            _ => false,
        });
        assert!(!relays_p, "what others covered is not passed on");
    }

    #[test]
    fn holes_next_to_a_vertex_still_to_visit_are_left_to_that_visit() {
        let mut core = core(MissionKind::Explore);
        let mut holes = piece(MissionKind::Explore);
        holes.on_sensed(&core, &open_ring(1, 0.0));
        let all = holes.open_holes(&core, None, 10).len();
        core.map.insert_detected(v(1, 0));
        let left = holes.open_holes(&core, None, 10);
        assert!(left.len() < all);
        let vertex = core.grid.point(v(1, 0));
        assert!(
            left.iter()
                .all(|c| (centre(*c) - vertex).norm() > holes.covered_m),
            "no hole within r_s of the unvisited vertex"
        );
    }

    #[test]
    fn a_trip_that_ended_gives_up_the_holes_in_plain_sight_and_its_place() {
        let core = core(MissionKind::Explore);
        let mut holes = piece(MissionKind::Explore);
        holes.on_sensed(&core, &open_ring(1, 0.0));
        let none = Pieces::default();
        let spot = fallback_of(&holes, &core, &none, Point2::origin())
            .and_then(|f| f.plan.spot)
            .expect("a spot");
        holes.spot_ended(&core, spot, false);
        assert!(!holes.spot_wanted(&core, spot), "given up");
        let next = fallback_of(&holes, &core, &none, Point2::origin()).and_then(|f| f.plan.spot);
        assert_ne!(next, Some(spot), "a place is tried once");
    }

    #[test]
    fn patrol_fills_no_holes() {
        let core = core(MissionKind::Patrol);
        let mut holes = piece(MissionKind::Patrol);
        holes.on_sensed(&core, &open_ring(1, 0.0));
        assert!(holes.sight.holes().is_empty());
        let none = Pieces::default();
        assert!(fallback_of(&holes, &core, &none, Point2::origin()).is_none());
    }

    #[test]
    fn covered_points_survive_the_trip_through_the_lattice() {
        let grid = Grid::new(Point2::new(0.3, -1.2), 0.7, 2.0);
        let p = Point2::new(3.17, 4.05);
        let back = from_lattice(&grid, to_lattice(&grid, p));
        assert!(
            (back - p).norm() < 2.0 / f64::from(COVER_SUBDIVISION),
            "{back:?}"
        );
    }
}
