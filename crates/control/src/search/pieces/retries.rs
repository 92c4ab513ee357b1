//! `retries` (departure 1 moved to `trisearch`): when nothing else is left, a robot
//! retries the vertices ET gave up (an ET give-up is often a robot in the way rather than
//! an unreachable vertex), each at most once more. `out-of-reach` (item 20): a robot that
//! finds no way to any unvisited vertex left is done (and looks again every 3 s) instead
//! of waiting for ever or giving them up for the team (another robot, or this one later,
//! may have a way).

use std::collections::BTreeMap;

use trisearch_lattice::{VertexIndex, VertexState};

use crate::controller::{ControllerContext, MissionKind};
use crate::search::core::Core;
use crate::search::naming::Adoption;
use crate::search::pieces::{Choosing, Errand, Fallback, GiveUp, Piece};
use crate::search::planner::GIVE_UP_ATTEMPTS;

/// Ticks between attempts when the unvisited vertices left were out of reach (each
/// attempt searches the whole raster).
const OUT_OF_REACH_RETRY_TICKS: u64 = 30;

#[derive(Debug, Default)]
pub struct Retries {
    /// This robot's own give-ups per vertex (bounds the retries).
    give_ups: BTreeMap<VertexIndex, u32>,
}

pub fn make_retries(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(Retries::default())
}

impl Retries {
    fn rules_out(&self, ctx: &Choosing, v: VertexIndex) -> bool {
        self.give_ups.get(&v).copied().unwrap_or(0) >= GIVE_UP_ATTEMPTS
            || ctx.claimed(v)
            || ctx.pieces.rules_out_retry(ctx.core, v, ctx.here)
            || ctx.core.known_blocked(ctx.pieces, v)
    }
}

impl Piece for Retries {
    fn name(&self) -> &'static str {
        "retries"
    }

    fn on_adopted(&mut self, _: &Adoption) {
        self.give_ups.clear();
    }

    fn on_given_up(&mut self, _: &Core, given: &GiveUp) {
        if given.walled {
            self.give_ups.insert(given.target, GIVE_UP_ATTEMPTS);
        } else {
            *self.give_ups.entry(given.target).or_insert(0) += 1;
        }
    }

    fn fallback(&self, ctx: &Choosing) -> Option<Fallback> {
        if ctx.core.mission == MissionKind::Patrol {
            return None;
        }
        let rule = crate::search::planner::GoalRule {
            given_up: true,
            ..ctx.core.goal_rule(ctx.tick)
        };
        let plan = ctx.choose(&|v, r| rule.accepts(r) && !self.rules_out(ctx, v))?;
        Some(Fallback {
            plan,
            errand: Some(None),
        })
    }

    fn errand_wanted(&self, core: &Core, _: Errand, target: VertexIndex) -> bool {
        core.map.state(target) != Some(VertexState::Visited)
    }

    fn errand_failed(&mut self, _: &Core, _: Errand, _: VertexIndex) -> Option<bool> {
        Some(true)
    }
}

#[derive(Debug, Default)]
pub struct OutOfReach {
    /// The unvisited vertices left are out of this robot's reach (or claimed).
    stranded: bool,
}

pub fn make_out_of_reach(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(OutOfReach::default())
}

impl Piece for OutOfReach {
    fn name(&self) -> &'static str {
        "out-of-reach"
    }

    fn on_choice(&mut self, stranded: bool) {
        self.stranded = stranded;
    }

    fn out_of_reach(&self) -> bool {
        self.stranded
    }

    fn idle_retry_ticks(&self) -> Option<u64> {
        self.stranded.then_some(OUT_OF_REACH_RETRY_TICKS)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::pieces::Pieces;
    use crate::search::pieces::testkit::{core, fallback_of, pieces, v};
    use nalgebra::Point2;

    fn given_up(target: VertexIndex, walled: bool) -> GiveUp {
        GiveUp {
            target,
            here: Point2::origin(),
            walled,
            second_attempt: false,
        }
    }

    #[test]
    fn retries_a_given_up_vertex_once_more_and_never_in_patrol() {
        let mut core = core(MissionKind::Explore);
        core.map.give_up(v(2, 0), 10);
        let mut piece = Retries::default();
        piece.on_given_up(&core, &given_up(v(2, 0), false));
        let none = Pieces::default();
        let found = fallback_of(&piece, &core, &none, Point2::origin()).expect("a retry");
        assert_eq!((found.plan.target, found.errand), (v(2, 0), Some(None)));
        piece.on_given_up(&core, &given_up(v(2, 0), false));
        assert!(
            fallback_of(&piece, &core, &none, Point2::origin()).is_none(),
            "two give-ups"
        );
        let mut patrol = crate::search::pieces::testkit::core(MissionKind::Patrol);
        patrol.map.give_up(v(2, 0), 10);
        assert!(fallback_of(&Retries::default(), &patrol, &none, Point2::origin()).is_none());
    }

    #[test]
    fn a_walled_give_up_is_final_and_a_retry_is_over_once_visited() {
        let mut core = core(MissionKind::Explore);
        core.map.give_up(v(2, 0), 10);
        let mut piece = Retries::default();
        piece.on_given_up(&core, &given_up(v(2, 0), true));
        assert!(fallback_of(&piece, &core, &pieces(&[]), Point2::origin()).is_none());
        let errand = Errand { by: 0, about: None };
        assert!(piece.errand_wanted(&core, errand, v(2, 0)));
        core.map.mark_visited(v(2, 0), 20);
        assert!(!piece.errand_wanted(&core, errand, v(2, 0)));
        assert_eq!(piece.errand_failed(&core, errand, v(2, 0)), Some(true));
    }

    #[test]
    fn stranded_means_out_of_reach_and_a_slower_idle() {
        let mut piece = OutOfReach::default();
        assert!(!piece.out_of_reach() && piece.idle_retry_ticks().is_none());
        piece.on_choice(true);
        assert!(piece.out_of_reach());
        assert_eq!(piece.idle_retry_ticks(), Some(OUT_OF_REACH_RETRY_TICKS));
        piece.on_choice(false);
        assert!(!piece.out_of_reach());
    }
}
