//! `map-while-driving` (items 10, 22): map making from where the robot is every half
//! second, out to three sides, not only at vertices (a door passed between two vertices
//! shows the room behind it for a moment only); a robot that ends stage 1 off a vertex
//! maps from where it stands rather than vouching for the vertex it could not reach.

use crate::controller::ControllerContext;
use crate::search::core::Core;
use crate::search::pieces::{Piece, Way, WayAction};

/// Ticks between map makings while driving.
const SURVEY_ON_THE_WAY_TICKS: u64 = 5;

#[derive(Debug)]
pub struct MapWhileDriving;

pub fn make_map_while_driving(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(MapWhileDriving)
}

impl Piece for MapWhileDriving {
    fn name(&self) -> &'static str {
        "map-while-driving"
    }

    fn maps_where_stage1_ends(&self) -> bool {
        true
    }

    fn on_the_way(&mut self, core: &Core, way: &Way) -> Option<WayAction> {
        (way.tick + u64::from(core.id))
            .is_multiple_of(SURVEY_ON_THE_WAY_TICKS)
            .then_some(WayAction::SurveyHere)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::MissionKind;
    use crate::search::pieces::testkit::{core, v};
    use nalgebra::Point2;

    fn way(tick: u64, on_it: bool) -> Way {
        Way {
            here: Point2::origin(),
            target: v(3, 0),
            tick,
            at: v(0, 0),
            on_it,
        }
    }

    #[test]
    fn maps_every_half_second_on_the_way() {
        let core = core(MissionKind::Explore);
        let mut piece = MapWhileDriving;
        let surveys: Vec<u64> = (0..12)
            .filter(|t| piece.on_the_way(&core, &way(*t, false)).is_some())
            .collect();
        assert_eq!(
            surveys,
            vec![4, 9],
            "robot 1: ticks where (tick + 1) is a multiple of 5"
        );
        assert!(piece.maps_where_stage1_ends());
    }
}
