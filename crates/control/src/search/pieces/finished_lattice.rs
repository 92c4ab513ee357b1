//! `finished-keeps-lattice`: a robot that has finished its search (its map has nothing
//! left to visit) declines a naming that would start its map afresh on another lattice.
//! Its own search already sensed what it could reach; taking the new lattice means
//! searching that ground again on an empty map, and the neighbour's team searches its own
//! lattice's vertices anyway. Over a lossy link the team's map seldom follows the naming,
//! so the finished robot searched the whole area again, doubling the mission at 97 % loss
//! (docs/reliability.md). Renaming on the own lattice keeps the map and is never declined.

use crate::controller::{ControllerContext, Phase};
use crate::observation::RobotId;
use crate::search::core::Core;
use crate::search::pieces::Piece;

#[derive(Debug)]
pub struct FinishedKeepsLattice;

pub fn make(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(FinishedKeepsLattice)
}

impl Piece for FinishedKeepsLattice {
    fn name(&self) -> &'static str {
        "finished-keeps-lattice"
    }

    fn declines_new_lattice(&self, core: &Core, _from: RobotId, _tick: u64) -> bool {
        core.phase == Phase::Finished
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::MissionKind;
    use crate::search::pieces::testkit::core;

    #[test]
    fn only_a_finished_robot_declines_a_new_lattice() {
        let mut core = core(MissionKind::Explore);
        core.phase = Phase::Search;
        assert!(!FinishedKeepsLattice.declines_new_lattice(&core, 2, 100));
        core.phase = Phase::Finished;
        assert!(FinishedKeepsLattice.declines_new_lattice(&core, 2, 100));
    }
}
