//! `raster-planning` (items 1, 2, 6, 12, 13): rule (4)'s nearest by the length of the way
//! the robot can drive, planned on its private raster of inflated sonar hits
//! ([`crate::search::navigation`]), and driven along that way's taut legs (with a lower
//! wall influence, as the legs already keep clear of walls). `peeling` (item 8): among
//! targets nearly as near, the one at the edge of the unvisited region.

use nalgebra::Point2;
use trisearch_lattice::{VertexIndex, VertexRecord};

use crate::controller::ControllerContext;
use crate::observation::Observation;
use crate::search::core::Core;
use crate::search::navigation::NavMap;
use crate::search::params::Params;
use crate::search::pieces::{Piece, Pieces};
use crate::search::planner::{MAX_DETOUR_FACTOR, Plan, nearest_on_raster};

/// Wall influence when driving planned legs (the paper's field: 0.6 m).
const LEG_WALL_INFLUENCE_M: f64 = 0.35;

#[derive(Debug)]
pub struct RasterPlanning(NavMap);

pub fn make_raster(context: &ControllerContext) -> Box<dyn Piece> {
    Box::new(RasterPlanning(NavMap::new(context.radius_m)))
}

impl Piece for RasterPlanning {
    fn name(&self) -> &'static str {
        "raster-planning"
    }

    fn tune(&self, params: &mut Params) {
        params.wall_influence_m = LEG_WALL_INFLUENCE_M;
    }

    fn raster(&self) -> Option<&NavMap> {
        Some(&self.0)
    }

    fn raster_mut(&mut self) -> Option<&mut NavMap> {
        Some(&mut self.0)
    }

    fn on_sensed(&mut self, core: &Core, obs: &Observation) {
        self.0.drive(obs.tick, core.here);
    }

    fn plan_to(&self, core: &Core, here: Point2<f64>, to: VertexIndex) -> Option<Plan> {
        nearest_on_raster(&core.grid, &self.0, here, &[to], false)
    }

    fn way_to_point(&self, here: Point2<f64>, to: Point2<f64>) -> Option<(Vec<Point2<f64>>, f64)> {
        let max_m = MAX_DETOUR_FACTOR * (to - here).norm() + 20.0;
        let route = self.0.nearest(here, &[to], max_m)?;
        Some((route.waypoints, route.length_m))
    }

    fn choose(
        &self,
        core: &Core,
        pieces: &Pieces,
        here: Point2<f64>,
        wanted: &dyn Fn(VertexIndex, &VertexRecord) -> bool,
    ) -> Option<Option<Plan>> {
        let candidates: Vec<VertexIndex> = core
            .map
            .iter()
            .filter(|(v, r)| wanted(*v, r))
            .map(|(v, _)| v)
            .collect();
        if candidates.is_empty() {
            return Some(None);
        }
        Some(nearest_on_raster(
            &core.grid,
            &self.0,
            here,
            &candidates,
            pieces.peels(),
        ))
    }
}

#[derive(Debug)]
pub struct Peeling;

pub fn make_peeling(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(Peeling)
}

impl Piece for Peeling {
    fn name(&self) -> &'static str {
        "peeling"
    }

    fn peels(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::MissionKind;
    use crate::search::pieces::testkit::{core, echo, pieces, v};

    #[test]
    fn plans_around_the_walls_its_sonar_has_shown() {
        let mut core = core(MissionKind::Explore);
        let mut set = pieces(&["raster-planning"]);
        for k in -10..=10 {
            let y = f64::from(k) * 0.1;
            echo(&mut core, set.raster_mut(), Point2::new(1.0, y), 1);
        }
        let plan = set.plan_to(&core, Point2::origin(), v(1, 0));
        assert!(
            plan.length_m > 2.5,
            "round the 2 m wall: {} m",
            plan.length_m
        );
        let mut params = Params::new();
        set.tune(&mut params);
        assert_eq!(params.wall_influence_m, LEG_WALL_INFLUENCE_M);
        assert_eq!(
            Pieces::default()
                .plan_to(&core, Point2::origin(), v(1, 0))
                .length_m,
            2.0
        );
    }

    #[test]
    fn peeling_takes_the_vertex_at_the_edge_of_the_unvisited_region() {
        let mut core = core(MissionKind::Explore);
        // A row of three unvisited vertices ahead; the middle one is nearest.
        for i in [-1, 0, 1] {
            core.map.insert_detected(v(i, 1));
        }
        let here = core.grid.point(v(0, 1)) - nalgebra::Vector2::new(0.0, 4.0);
        let wanted = |_: VertexIndex, _: &VertexRecord| true;
        let plain = pieces(&["raster-planning"]).choose(&core, here, &wanted);
        let peeled = pieces(&["raster-planning", "peeling"]).choose(&core, here, &wanted);
        let target = |p: Option<Plan>| p.map(|p| p.target);
        assert_eq!(target(plain), Some(v(0, 1)));
        assert_ne!(target(peeled), Some(v(0, 1)), "an end of the row first");
        assert!(Peeling.peels());
    }
}
