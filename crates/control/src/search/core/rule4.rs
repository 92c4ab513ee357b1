//! Rule (4) (and (5), patrol): the next target is the nearest vertex of the map still to
//! visit; when there is none, the pieces' fallbacks are tried in order, and with none the
//! robot stays.

use trisearch_lattice::{VertexIndex, VertexRecord};

use crate::observation::Observation;
use crate::search::Search;
use crate::search::core::{Core, Mode, Trip};
use crate::search::pieces::{Choosing, Errand};
use crate::search::planner::{GoalRule, Plan, cost_dm};

impl Core {
    /// What counts as a target of rule (4) at `tick`.
    pub fn goal_rule(&self, tick: u64) -> GoalRule {
        GoalRule {
            patrol_period_ticks: self.patrol_ticks,
            now_tick: tick,
            given_up: false,
        }
    }
}

impl Search {
    pub(crate) fn choose_next(&mut self, obs: &Observation) {
        let tick = obs.tick;
        let here = Core::position(obs);
        let at = self.core.grid.nearest_vertex(here);
        let rule = self.core.goal_rule(tick);
        let pieces = &self.pieces;
        let wanted = |v: VertexIndex, r: &VertexRecord| {
            (rule.accepts(r) || pieces.owes_visit(v)) && !pieces.claimed_by_other(v)
        };
        let mut plan = pieces.choose(&self.core, here, &wanted);
        let mut errand = plan.as_ref().and_then(|p| pieces.takes_over(&self.core, p));
        let stranded = plan.is_none() && self.core.map.has_unvisited();
        self.pieces.on_choice(stranded);
        if plan.is_none() {
            (plan, errand) = self.fallback(here, at, tick);
        }
        self.start_trip(plan, errand, tick);
    }

    /// The pieces' fallbacks in order, until one proposes a trip.
    fn fallback(
        &self,
        here: nalgebra::Point2<f64>,
        at: VertexIndex,
        tick: u64,
    ) -> (Option<Plan>, Option<Errand>) {
        let ctx = Choosing {
            core: &self.core,
            pieces: &self.pieces,
            here,
            at,
            tick,
        };
        for (by, piece) in self.pieces.0.iter().enumerate() {
            if let Some(found) = piece.fallback(&ctx) {
                return (
                    Some(found.plan),
                    found.errand.map(|about| Errand { by, about }),
                );
            }
        }
        (None, None)
    }

    fn start_trip(&mut self, plan: Option<Plan>, errand: Option<Errand>, tick: u64) {
        let Some(plan) = plan else {
            self.pieces.on_trip_chosen(None);
            self.core.mode = Mode::Idle { since_tick: tick };
            return;
        };
        // A look heads for a visited vertex: nothing to claim.
        let claims = errand.is_none_or(|e| self.pieces.errand_claims(e));
        self.pieces
            .on_trip_chosen(claims.then(|| (plan.target, cost_dm(plan.length_m))));
        self.core.mode = Mode::Travel(Trip {
            budget_ticks: self.core.budget_ticks(plan.length_m),
            best_m: plan.length_m,
            best_tick: tick,
            plan,
            next: 0,
            started_tick: tick,
            errand,
        });
    }
}
