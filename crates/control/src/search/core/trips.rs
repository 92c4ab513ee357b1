//! Stage 2 tick by tick: a sweep at a vertex, waiting for work, and the trip to a target
//! with the ET rule (Sect. 4.1): over its budget, a trip is given up and so is its vertex.

use nalgebra::Point2;
use trisearch_lattice::VertexIndex;

use crate::controller::{ControllerEvent, GiveUpReason, MissionKind};
use crate::observation::{Command, Observation};
use crate::search::Search;
use crate::search::core::{Core, Mode, Trip};
use crate::search::motion;
use crate::search::pieces::{GiveUp, ReplanVerdict, Replanned, Way, WayAction};
use crate::search::planner::cost_dm;

/// Ticks between attempts to find work when idle.
const IDLE_RETRY_TICKS: u64 = 5;
/// Longest in-place sweep, ticks.
const SCAN_MAX_TICKS: u64 = 40;

impl Search {
    pub(crate) fn search_step(&mut self, obs: &Observation) -> Command {
        let tick = obs.tick;
        if tick < self.core.settle_until_tick {
            return Command::STOP;
        }
        self.pieces.on_search_tick(&self.core, tick);
        match self.core.mode.clone() {
            Mode::Scan {
                at,
                goal_heading_rad,
                started_tick,
                aimed,
            } => {
                let err =
                    trisearch_lattice::normalize_angle(goal_heading_rad - obs.odometry.heading_rad);
                // This tick's sonar was recorded at the heading reached: survey with it. An
                // aimed beam may be off by a few degrees (the evidence width is ±0.3 m at
                // one side's distance), a sweep's end is less critical still.
                let tolerance_rad = if aimed.is_empty() { 0.05 } else { 0.08 };
                if err.abs() < tolerance_rad || tick >= started_tick + SCAN_MAX_TICKS {
                    self.look_or_choose(at, aimed, obs);
                    return Command::STOP;
                }
                motion::turn_to(&obs.odometry, goal_heading_rad, &self.core.limits)
            }
            Mode::Idle { since_tick } => self.idle_step(obs, since_tick),
            Mode::Travel(trip) => self.travel_step(obs, trip),
        }
    }

    /// Rule (4) with no target: p(k + 1) = p(k), looking for work now and then.
    fn idle_step(&mut self, obs: &Observation, since_tick: u64) -> Command {
        let tick = obs.tick;
        let retry_ticks = self.pieces.idle_retry_ticks().unwrap_or(IDLE_RETRY_TICKS);
        if tick >= since_tick + retry_ticks || since_tick == tick {
            self.choose_next(obs);
            if matches!(self.core.mode, Mode::Idle { .. }) {
                self.core.mode = Mode::Idle { since_tick: tick };
            }
        }
        if !matches!(self.core.mode, Mode::Idle { .. }) {
            return Command::STOP;
        }
        self.pieces
            .idle_command(obs, &self.core.params, &self.core.limits)
            .unwrap_or(Command::STOP)
    }

    /// Whether the trip's target is still worth the trip.
    fn still_wanted(&self, trip: &Trip, tick: u64) -> bool {
        let target = trip.plan.target;
        if let Some(errand) = trip.errand {
            return self.pieces.errand_wanted(&self.core, errand, target)
                && trip
                    .plan
                    .spot
                    .is_none_or(|spot| self.pieces.spot_wanted(errand, &self.core, spot));
        }
        let rule = self.core.goal_rule(tick);
        // Patrol may head for a vertex that is not due; it stays wanted until someone
        // visits it after the trip began.
        self.core.map.get(target).is_none_or(|r| {
            rule.accepts(r)
                || (self.core.mission == MissionKind::Patrol
                    && r.last_visit_tick.is_none_or(|t| t < trip.started_tick))
        })
    }

    fn travel_step(&mut self, obs: &Observation, mut trip: Trip) -> Command {
        let tick = obs.tick;
        let here = Core::position(obs);
        let target = trip.plan.target;
        if !self.still_wanted(&trip, tick) || self.pieces.beaten(&self.core) {
            self.choose_next(obs);
            return Command::STOP;
        }
        // The sonar near the target shows a wall within the margin of it (the hits seen
        // when it was detected were too sparse): it cannot be stood on, so leave it now
        // instead of pushing against the wall until ET.
        let walled = trip.errand.is_none_or(|e| self.pieces.errand_claims(e))
            && self.core.near_target(target, here)
            && self.core.known_blocked(&self.pieces, target);
        if walled || tick > trip.started_tick + trip.budget_ticks {
            self.leave_trip(&trip, here, tick, walled);
            self.choose_next(obs);
            return Command::STOP;
        }
        let target_point = trip
            .plan
            .spot
            .unwrap_or_else(|| self.core.grid.point(target));
        if self.arrived(&trip, (target_point - here).norm(), obs) {
            return Command::STOP;
        }
        self.on_the_way(here, target, tick);
        let last = trip.plan.path.len().saturating_sub(1);
        while trip.next < last
            && (trip.plan.path[trip.next] - here).norm() <= self.core.params.waypoint_tolerance_m
        {
            trip.next += 1;
        }
        if let Some(switch_m) = self.pieces.replan_due(&self.core, tick, trip.started_tick)
            && self.replan(obs, &mut trip, switch_m)
        {
            return Command::STOP;
        }
        let final_leg = trip.next >= last;
        let waypoint = trip
            .plan
            .path
            .get(trip.next)
            .copied()
            .unwrap_or(target_point);
        if let Mode::Travel(current) = &mut self.core.mode {
            current.next = trip.next;
            current.plan = trip.plan;
        }
        let core = &self.core;
        motion::drive(
            &obs.odometry,
            waypoint,
            final_leg,
            &obs.sonar,
            &obs.neighbours,
            &core.params,
            &core.limits,
        )
    }

    /// Whether the trip ended here, `to_target_m` from its end: at a spot the errand's
    /// piece is told and the next target chosen; at a vertex the robot arrives (Fig. 5).
    fn arrived(&mut self, trip: &Trip, to_target_m: f64, obs: &Observation) -> bool {
        let target = trip.plan.target;
        if let (Some(spot), Some(errand)) = (trip.plan.spot, trip.errand) {
            if to_target_m > self.core.arrival_m {
                return false;
            }
            self.pieces.spot_ended(errand, &self.core, spot, true);
            self.choose_next(obs);
            return true;
        }
        if to_target_m > self.core.arrival_m
            && !self.pieces.arrived_close(&self.core, target, to_target_m)
        {
            return false;
        }
        if let Some(errand) = trip.errand {
            self.pieces.errand_arrived(errand, target);
        }
        self.arrive(target, obs);
        true
    }

    /// What the pieces do on the way, each seeing what the one before did.
    fn on_the_way(&mut self, here: Point2<f64>, target: VertexIndex, tick: u64) {
        let at = self.core.grid.nearest_vertex(here);
        let way = Way {
            here,
            target,
            tick,
            at,
            on_it: (self.core.grid.point(at) - here).norm() <= self.core.arrival_m,
        };
        for i in 0..self.pieces.0.len() {
            match self.pieces.0[i].on_the_way(&self.core, &way) {
                Some(WayAction::SurveyHere) => self.survey_here(),
                None => {}
            }
        }
    }

    /// The way to the target planned again on what the sonar has shown since, against the
    /// nearest target now; true when the robot switched to another target.
    fn replan(&mut self, obs: &Observation, trip: &mut Trip, switch_m: f64) -> bool {
        let tick = obs.tick;
        let target = trip.plan.target;
        let here = Core::position(obs);
        let fresh = match trip.plan.spot {
            Some(spot) => self.pieces.plan_to_spot(&self.core, here, spot),
            None => self.pieces.plan_to(&self.core, here, target),
        };
        let current = self.core.mode.clone();
        self.choose_next(obs);
        let better = match &self.core.mode {
            Mode::Travel(other) => {
                // A trip to a spot gives way to a vertex only: spots do not take turns
                // (each switch would start the ET budget afresh).
                other.plan.target != target
                    && other.plan.length_m + switch_m < fresh.length_m
                    && (trip.plan.spot.is_none() || other.plan.spot.is_none())
            }
            _ => false,
        };
        if better {
            return true;
        }
        self.core.mode = current;
        let verdict = self.pieces.after_replan(&Replanned {
            tick,
            started_tick: trip.started_tick,
            budget_ticks: trip.budget_ticks,
            best_m: trip.best_m,
            best_tick: trip.best_tick,
            fresh_m: fresh.length_m,
            fresh_drive_ticks: self.core.drive_ticks(fresh.length_m),
        });
        if let Mode::Travel(current) = &mut self.core.mode {
            match verdict {
                // Given up on the next tick, as for a budget run out.
                ReplanVerdict::Abandon => current.budget_ticks = 0,
                ReplanVerdict::Progress => {
                    current.best_m = fresh.length_m;
                    current.best_tick = tick;
                }
                ReplanVerdict::Nothing => {}
            }
        }
        self.pieces.on_replanned(target, cost_dm(fresh.length_m));
        trip.plan.path = fresh.path;
        trip.next = 0;
        false
    }

    /// A trip ends without arriving: `walled` (the own hits show a wall where the robot
    /// would stand), else over its budget (ET).
    fn leave_trip(&mut self, trip: &Trip, here: Point2<f64>, tick: u64, walled: bool) {
        let target = trip.plan.target;
        if let (Some(spot), Some(errand)) = (trip.plan.spot, trip.errand) {
            // Not a vertex: nothing to give up but the errand.
            self.pieces.spot_ended(errand, &self.core, spot, false);
            return;
        }
        let second_attempt = match trip.errand {
            None => false,
            Some(errand) => match self.pieces.errand_failed(&self.core, errand, target) {
                Some(second) => second,
                None => return,
            },
        };
        // ET (Sect. 4.1): leave the vertex and say so.
        self.core.map.give_up(target, tick);
        let reason = if walled {
            GiveUpReason::Walled
        } else {
            GiveUpReason::OverBudget
        };
        self.core.events.push(ControllerEvent::VertexGivenUp {
            vertex: target,
            reason,
        });
        let given = GiveUp {
            target,
            here,
            walled,
            second_attempt,
        };
        self.pieces.on_given_up(&self.core, &given);
    }
}
