//! `own-visits` (item 19, [`crate::search::revisit`]): each robot remembers where it stood
//! for its own visits; when its grid has since moved more than a fifth of a side away
//! from there (alignment pulled it in after the visit), it goes back to that vertex (a
//! target of its own, not shared: the map's join cannot undo a visit), once per vertex.
//! Debts it cannot pay (nothing reachable) are forgiven.

use nalgebra::Point2;
use trisearch_lattice::{VertexIndex, VertexState};

use crate::controller::ControllerContext;
use crate::search::core::Core;
use crate::search::naming::Adoption;
use crate::search::pieces::{Errand, Piece, Way, WayAction};
use crate::search::planner::Plan;
use crate::search::revisit::OwnVisits as Visits;

/// Ticks between checks of the own visits against the (aligning) grid.
const REVISIT_CHECK_TICKS: u64 = 20;

#[derive(Debug, Default)]
pub struct OwnVisits {
    visits: Visits,
    /// With `Some(radius)`, a visit also holds where the robot's path passed within its
    /// radius of the vertex's new place (`trisearch-holes`, see [`make_path_pays`]).
    path_pays_m: Option<f64>,
}

/// `trisearch`'s: a visit holds only where the robot stood for it. Its trips back also
/// sense the wall bands near far vertices again, which `trisearch` has no other piece for.
pub fn make(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(OwnVisits::default())
}

/// `trisearch-holes`'s: the path pays too (`revisit`'s module documentation). There
/// `fill-holes` senses what is left, so a trip back is only for the vertex, and the ones
/// the path already paid were most of its tail (docs/results.md, "What the tail is made
/// of").
pub fn make_path_pays(context: &ControllerContext) -> Box<dyn Piece> {
    Box::new(OwnVisits {
        visits: Visits::default(),
        path_pays_m: Some(context.radius_m),
    })
}

impl Piece for OwnVisits {
    fn name(&self) -> &'static str {
        "own-visits"
    }

    fn on_adopted(&mut self, adoption: &Adoption) {
        match adoption {
            Adoption::Renamed(rename) => self.visits.renamed(rename),
            Adoption::NewLattice => self.visits.clear(),
        }
    }

    fn on_search_tick(&mut self, core: &Core, tick: u64) {
        if self.path_pays_m.is_some() {
            self.visits.pass(core.here);
        }
        if tick.is_multiple_of(REVISIT_CHECK_TICKS) {
            self.visits.check(&core.grid, self.path_pays_m);
        }
    }

    fn owes_visit(&self, v: VertexIndex) -> bool {
        self.visits.owes(v)
    }

    fn takes_over(&self, core: &Core, plan: &Plan) -> bool {
        self.visits.owes(plan.target) && core.map.state(plan.target) == Some(VertexState::Visited)
    }

    fn on_choice(&mut self, stranded: bool) {
        if stranded {
            self.visits.forgive_all();
        }
    }

    fn errand_wanted(&self, _: &Core, _: Errand, target: VertexIndex) -> bool {
        self.visits.owes(target)
    }

    /// It was stood on once; nothing to give up for the team.
    fn errand_failed(&mut self, _: &Core, _: Errand, target: VertexIndex) -> Option<bool> {
        self.visits.forgive(target);
        None
    }

    fn on_arrived(&mut self, at: VertexIndex, here: Point2<f64>) {
        self.visits.record(at, here);
    }

    /// An owed vertex passed on the way is paid.
    fn on_the_way(&mut self, _: &Core, way: &Way) -> Option<WayAction> {
        if way.at != way.target && way.on_it && self.visits.owes(way.at) {
            self.visits.record(way.at, way.here);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::MissionKind;
    use crate::search::pieces::testkit::{core, v};
    use trisearch_lattice::Grid;

    /// A robot that visited (1, 0) standing where its grid had it, before the grid moved.
    fn owing() -> (OwnVisits, Core) {
        let mut core = core(MissionKind::Explore);
        let mut piece = OwnVisits::default();
        core.map.mark_visited(v(1, 0), 5);
        piece.on_arrived(v(1, 0), core.grid.point(v(1, 0)));
        core.grid = Grid::new(Point2::new(0.0, 0.5), 0.0, 2.0);
        piece.on_search_tick(&core, REVISIT_CHECK_TICKS);
        (piece, core)
    }

    #[test]
    fn a_visit_the_grid_moved_away_from_is_owed_and_taken_over() {
        let (piece, core) = owing();
        assert!(piece.owes_visit(v(1, 0)));
        let plan = Plan::straight(&core.grid, Point2::origin(), v(1, 0));
        assert!(piece.takes_over(&core, &plan));
        let errand = Errand { by: 0, about: None };
        assert!(piece.errand_wanted(&core, errand, v(1, 0)));
    }

    #[test]
    fn a_debt_is_paid_by_standing_on_it_or_forgiven() {
        let (mut piece, core) = owing();
        let way = Way {
            here: core.grid.point(v(1, 0)),
            target: v(3, 0),
            tick: 30,
            at: v(1, 0),
            on_it: true,
        };
        assert_eq!(piece.on_the_way(&core, &way), None);
        assert!(!piece.owes_visit(v(1, 0)), "paid on the way");
        let (mut piece, _) = owing();
        piece.on_choice(true);
        assert!(!piece.owes_visit(v(1, 0)), "nothing reachable: forgiven");
        let (mut piece, _) = owing();
        let errand = Errand { by: 0, about: None };
        assert_eq!(piece.errand_failed(&core, errand, v(1, 0)), None);
        assert!(!piece.owes_visit(v(1, 0)), "the trip failed: forgiven");
    }
}
