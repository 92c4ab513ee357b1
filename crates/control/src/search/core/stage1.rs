//! Stage 1 (Sect. 3): rule (1), the consensus on θ and q through each neighbour's frame
//! (Remark 3.1); rule (2), driving to the nearest vertex of the current grid; and the end
//! of the stage (Sect. 5.1 gives no test; docs/algorithm.md, "departures").

use nalgebra::Point2;
use trisearch_lattice::{Grid, VertexIndex, lattice_angle_difference};

use crate::controller::Phase;
use crate::observation::{Command, Observation, RobotId};
use crate::search::Search;
use crate::search::consensus::{Leadership, agrees_with_all, rule_one};
use crate::search::core::{Core, Mode};
use crate::search::motion;

/// Stage 1: how long a robot tries to reach a vertex before it tries the next one around
/// it (its nearest may lie in a wall corner).
const STAGE1_VERTEX_PATIENCE_S: f64 = 15.0;
/// Stage 1 ends off a vertex at this multiple of the consensus cap, as a last resort.
const STAGE1_HARD_CAP_FACTOR: f64 = 1.5;
/// Frame samples a neighbour needs before its values are used.
pub(crate) const MIN_FRAME_SAMPLES: u32 = 3;

/// Where stage 1 stands this tick.
struct Stage1 {
    goal: Point2<f64>,
    on_vertex: bool,
    elapsed_s: f64,
    ready: bool,
}

impl Search {
    pub(crate) fn consensus_step(&mut self, obs: &Observation) -> Command {
        let tick = obs.tick;
        let here = Core::position(obs);
        let took_from = if self.core.rounds.is_boundary(tick) {
            self.consensus_round(tick)
        } else {
            None
        };
        let state = self.stage1_state(obs, here, took_from);
        self.track_stage1_goal(state.on_vertex, tick);
        if state.ready
            && !state.on_vertex
            && (self
                .pieces
                .ends_stage1_off_vertex(took_from.is_some(), self.core.stage1_goal_rank)
                || state.elapsed_s >= STAGE1_HARD_CAP_FACTOR * self.core.params.consensus_timeout_s)
        {
            // Still no vertex reached long after the cap (a robot boxed in by walls or
            // robots): end stage 1 where it stands and leave the vertex to stage 2, whose
            // ET give-ups deal with unreachable vertices.
            self.end_stage1(took_from, tick);
            if self.pieces.maps_where_stage1_ends() {
                self.survey_here();
            } else {
                let near = self.core.grid.nearest_vertex(here);
                self.core.map.insert_detected(near);
            }
            self.core.mode = Mode::Idle { since_tick: tick };
            return Command::STOP;
        }
        if state.on_vertex && state.ready {
            self.end_stage1(took_from, tick);
            let at = self.core.grid.nearest_vertex(here);
            self.arrive(at, obs);
            return Command::STOP;
        }
        if state.on_vertex {
            return Command::STOP;
        }
        let core = &self.core;
        motion::drive(
            &obs.odometry,
            state.goal,
            true,
            &obs.sonar,
            &obs.neighbours,
            &core.params,
            &core.limits,
        )
    }

    /// One round of rule (1); returns the neighbour whose settled grid was taken instead,
    /// if a piece takes those.
    fn consensus_round(&mut self, tick: u64) -> Option<RobotId> {
        let since = tick.saturating_sub(2 * self.core.rounds.ticks());
        let core = &mut self.core;
        let settled = self
            .pieces
            .takes_settled_grid()
            .then(|| {
                core.neighbours
                    .active(since, MIN_FRAME_SAMPLES)
                    .filter(|(_, n)| n.settled)
                    .min_by_key(|(id, n)| (n.anchor, *id))
                    .map(|(id, n)| (id, n.grid_in_my_frame()))
            })
            .flatten();
        if let Some((id, theirs)) = settled {
            // A settled neighbour's grid is frozen; rule (1) would converge to it.
            core.grid = theirs;
            core.agree_count = core.params.agree_rounds;
            return Some(id);
        }
        average_round(core, since);
        None
    }

    fn stage1_state(
        &self,
        obs: &Observation,
        here: Point2<f64>,
        took_from: Option<RobotId>,
    ) -> Stage1 {
        let tick = obs.tick;
        // Rule (2): drive to the nearest vertex of the current grid (or, when that one has
        // proved unreachable, the next nearest).
        let goal = stage1_goal(&self.core, here, obs);
        let core = &self.core;
        let on_vertex = (goal - here).norm() <= core.arrival_m;
        let elapsed_s = tick as f64 * core.tick_s;
        let alone_ticks = (core.params.alone_timeout_s / core.tick_s).ceil() as u64;
        // Alone: nobody heard for the alone timeout (not merely "never": a robot whose
        // only neighbour drove out of range must not wait for the overall cap).
        let alone = elapsed_s >= core.params.alone_timeout_s
            && core
                .neighbours
                .by_id
                .values()
                .all(|n| n.heard_tick + alone_ticks < tick);
        // The leader must also have been stable for a while: the lowest id spreads one hop
        // per round, and a robot it has not reached yet would settle on a local leader.
        let agreed = core.agree_count >= core.params.agree_rounds
            && (took_from.is_some() || core.leader_rounds >= core.params.leader_rounds);
        // At the cap without agreement the paper ends on the own average.
        let timed_out = elapsed_s >= core.params.consensus_timeout_s;
        Stage1 {
            goal,
            on_vertex,
            elapsed_s,
            ready: agreed || alone || timed_out,
        }
    }

    /// Not on a vertex for the whole patience: the goal is unreachable (a wall corner, a
    /// robot parked on it), so try the next vertex around.
    fn track_stage1_goal(&mut self, on_vertex: bool, tick: u64) {
        let core = &mut self.core;
        if on_vertex {
            core.off_vertex_since_tick = None;
            return;
        }
        let since = *core.off_vertex_since_tick.get_or_insert(tick);
        let patience_ticks = (STAGE1_VERTEX_PATIENCE_S / core.tick_s).ceil() as u64;
        if tick >= since + patience_ticks {
            core.stage1_goal_rank += 1;
            core.off_vertex_since_tick = Some(tick);
        }
    }

    fn end_stage1(&mut self, took_from: Option<RobotId>, tick: u64) {
        self.core.phase = Phase::Search;
        self.core.consensus_done_tick = Some(tick);
        if let Some(id) = took_from.or_else(|| lowest_settled(&self.core)) {
            self.maybe_adopt(id, tick);
        }
    }
}

/// Rule (1) proper: the leader's representatives of every active neighbour's θ and q,
/// averaged, and the agreement test. With rounds paced to the link (`RoundClock`) each
/// neighbour's latest value is one of this round unless its beacons of the round were lost.
fn average_round(core: &mut Core, since: u64) {
    let others: Vec<Grid> = core
        .neighbours
        .active(since, MIN_FRAME_SAMPLES)
        .map(|(_, n)| n.grid_in_my_frame())
        .collect();
    let previous_leader = core.leadership.leader;
    core.leadership = Leadership::choose(
        core.id,
        &core.grid,
        core.neighbours.active(since, MIN_FRAME_SAMPLES),
    );
    if core.leadership.leader == previous_leader {
        core.leader_rounds = core.leader_rounds.saturating_add(1);
    } else {
        core.leader_rounds = 0;
    }
    let leader = core.leadership.leader;
    let same_leader = core
        .neighbours
        .active(since, MIN_FRAME_SAMPLES)
        .all(|(_, n)| n.leader == leader);
    let reference = core.leadership.reference;
    let agree = agrees_with_all(
        &core.grid,
        &others,
        core.params.agree_tol_m,
        core.params.agree_tol_rad,
    );
    let next = rule_one(&core.grid, &others, &reference);
    // Local agreement alone is not enough: two parts of the team joined by a thin link
    // can each agree internally while still far apart. So the robot must also share its
    // neighbours' leader and agree with the leader's grid as relayed to it (within a
    // looser tolerance: relaying adds each hop's frame error).
    let near_leader = lattice_angle_difference(reference.angle_rad, next.angle_rad)
        <= core.params.leader_tol_rad
        && next.origin_gap(&reference).norm() <= core.params.leader_tol_sides * core.side_m;
    core.grid = next;
    core.agree_count = if agree && same_leader && near_leader {
        core.agree_count + 1
    } else {
        0
    };
}

/// The vertex rule (2) drives to: the nearest one, or after each
/// [`STAGE1_VERTEX_PATIENCE_S`] of failing to reach it, the next one around the robot
/// that its sonar shows clear of walls by the free margin (a vertex next to a wall may be
/// unreachable within the arrival tolerance, the potential field holding the robot off).
fn stage1_goal(core: &Core, here: Point2<f64>, obs: &Observation) -> Point2<f64> {
    if core.stage1_goal_rank == 0 {
        return core.grid.nearest_point(here);
    }
    let pose = &obs.odometry;
    let hits: Vec<Point2<f64>> = obs
        .sonar
        .iter()
        .filter(|s| s.range_m < core.limits.sonar_max_m - 1e-6)
        .map(|s| {
            let direction = pose.heading_rad + s.bearing_rad;
            Point2::new(
                pose.x_m + s.range_m * direction.cos(),
                pose.y_m + s.range_m * direction.sin(),
            )
        })
        .collect();
    let around = core.grid.vertices_within(here, 1.5 * core.side_m);
    let clear: Vec<VertexIndex> = around
        .iter()
        .copied()
        .filter(|&v| {
            let p = core.grid.point(v);
            hits.iter().all(|h| (h - p).norm() >= core.margin_m)
        })
        .collect();
    let choices = if clear.is_empty() { &around } else { &clear };
    match choices.len() {
        0 => core.grid.nearest_point(here),
        n => core.grid.point(choices[(core.stage1_goal_rank - 1) % n]),
    }
}

/// The settled neighbour with the lowest anchor below the own one, whose naming to adopt.
pub(crate) fn lowest_settled(core: &Core) -> Option<RobotId> {
    core.neighbours
        .by_id
        .iter()
        .filter(|(_, n)| n.settled && n.anchor < core.anchor)
        .min_by_key(|(id, n)| (n.anchor, **id))
        .map(|(id, _)| *id)
}
