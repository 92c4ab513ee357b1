//! `sweep-edges` (item 23): targets mission, every vertex visited and a target still
//! missing. The sensing range is at most the lattice's circumradius (r/√3), so a target
//! at the centre of a triangle is just out of range from corners stood on within the
//! arrival tolerance; an edge passes r/(2√3) from the centres of both triangles beside
//! it. So the robot drives along an edge to a visited neighbour it has not swept yet, the
//! least recently visited first; when every edge at its vertex is swept, to the least
//! recently visited neighbour (the walk goes on to edges not swept elsewhere). The trips
//! are private: a failure just ends the trip.

use std::collections::BTreeSet;

use trisearch_lattice::{VertexIndex, VertexState};

use crate::controller::{ControllerContext, MissionKind};
use crate::search::core::Core;
use crate::search::naming::Adoption;
use crate::search::pieces::{Choosing, Errand, Fallback, Piece};

/// A lattice edge as a key, lower end first.
fn edge(a: VertexIndex, b: VertexIndex) -> (VertexIndex, VertexIndex) {
    if a <= b { (a, b) } else { (b, a) }
}

#[derive(Debug, Default)]
pub struct SweepEdges {
    /// The lattice edges this robot has swept (lower end first).
    swept: BTreeSet<(VertexIndex, VertexIndex)>,
}

pub fn make(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(SweepEdges::default())
}

impl SweepEdges {
    fn next_edge(&self, ctx: &Choosing) -> Option<VertexIndex> {
        let map = &ctx.core.map;
        ctx.at
            .neighbours()
            .into_iter()
            .filter(|n| {
                map.state(*n) == Some(VertexState::Visited)
                    && !ctx.claimed(*n)
                    && !ctx.pieces.known_walled(*n)
            })
            .min_by_key(|n| {
                let last = map.get(*n).and_then(|r| r.last_visit_tick);
                (self.swept.contains(&edge(ctx.at, *n)), last, *n)
            })
    }

    fn swept(&mut self, errand: Errand, target: VertexIndex) {
        if let Some(from) = errand.about {
            self.swept.insert(edge(from, target));
        }
    }
}

impl Piece for SweepEdges {
    fn name(&self) -> &'static str {
        "sweep-edges"
    }

    fn on_adopted(&mut self, _: &Adoption) {
        self.swept.clear();
    }

    fn fallback(&self, ctx: &Choosing) -> Option<Fallback> {
        let core = ctx.core;
        if core.mission != MissionKind::Targets || core.targets.len() >= core.targets_total as usize
        {
            return None;
        }
        let to = self.next_edge(ctx)?;
        Some(Fallback {
            plan: ctx.plan_to(to),
            errand: Some(Some(ctx.at)),
        })
    }

    fn errand_arrived(&mut self, errand: Errand, target: VertexIndex) {
        self.swept(errand, target);
    }

    /// Nothing to give up for the team: that edge is done with.
    fn errand_failed(&mut self, _: &Core, errand: Errand, target: VertexIndex) -> Option<bool> {
        self.swept(errand, target);
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::pieces::Pieces;
    use crate::search::pieces::testkit::{core, fallback_of, v};
    use nalgebra::Point2;

    #[test]
    fn sweeps_an_edge_not_swept_yet_while_a_target_is_missing() {
        let mut core = core(MissionKind::Targets);
        for (n, tick) in v(0, 0)
            .neighbours()
            .into_iter()
            .zip([60, 10, 20, 30, 40, 50])
        {
            core.map.mark_visited(n, tick);
        }
        let none = Pieces::default();
        let mut piece = SweepEdges::default();
        let first = fallback_of(&piece, &core, &none, Point2::origin()).expect("an edge");
        let oldest = v(0, 0).neighbours()[1];
        assert_eq!(
            (first.plan.target, first.errand),
            (oldest, Some(Some(v(0, 0))))
        );
        let errand = Errand {
            by: 0,
            about: Some(v(0, 0)),
        };
        piece.errand_arrived(errand, oldest);
        let second = fallback_of(&piece, &core, &none, Point2::origin()).expect("an edge");
        assert_ne!(second.plan.target, oldest, "that edge is swept");
        core.targets.insert(0);
        assert!(
            fallback_of(&piece, &core, &none, Point2::origin()).is_none(),
            "all found"
        );
    }
}
