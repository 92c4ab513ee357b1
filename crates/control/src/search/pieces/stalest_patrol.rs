//! `stalest-patrol` (departure 5): a patrolling robot with nothing due drives to the least
//! recently visited vertex, so that the team keeps moving.

use crate::controller::{ControllerContext, MissionKind};
use crate::search::pieces::{Choosing, Fallback, Piece};
use crate::search::planner::stalest;

#[derive(Debug)]
pub struct StalestPatrol;

pub fn make(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(StalestPatrol)
}

impl Piece for StalestPatrol {
    fn name(&self) -> &'static str {
        "stalest-patrol"
    }

    fn fallback(&self, ctx: &Choosing) -> Option<Fallback> {
        if ctx.core.mission != MissionKind::Patrol {
            return None;
        }
        let target = stalest(&ctx.core.map, |v| v == ctx.at || ctx.claimed(v))?;
        Some(Fallback {
            plan: ctx.plan_to(target),
            errand: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::pieces::Pieces;
    use crate::search::pieces::testkit::{core, fallback_of, v};
    use nalgebra::Point2;

    #[test]
    fn patrol_with_nothing_due_heads_for_the_stalest_vertex() {
        let mut core = core(MissionKind::Patrol);
        core.map.mark_visited(v(0, 0), 50);
        core.map.mark_visited(v(1, 0), 30);
        core.map.mark_visited(v(2, 0), 10);
        let none = Pieces::default();
        let found = fallback_of(&StalestPatrol, &core, &none, Point2::new(4.0, 0.0));
        assert_eq!(
            found.map(|f| f.plan.target),
            Some(v(1, 0)),
            "not the one it stands on"
        );
        let explore = crate::search::pieces::testkit::core(MissionKind::Explore);
        assert!(fallback_of(&StalestPatrol, &explore, &none, Point2::origin()).is_none());
    }
}
