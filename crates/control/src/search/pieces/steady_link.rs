//! `steady-link-lattice`: a robot takes a neighbour's lattice as a new one (its own map
//! started afresh, see `new-lattice-when-far` and `naming::adopt`) only over a link that
//! delivers. Starting afresh pays when the neighbour's team map follows; over a link that
//! loses nearly everything it does not: at 99 % loss the frame samples a naming needs
//! (one beacon a second) gather over ~800 s, so a robot adopted a far lattice late in the
//! search, or after it had finished, and searched the whole area again on a map nobody
//! could fill (paper-528, 5 robots: 1819–2502 s against ~920 s with no radio at all;
//! docs/reliability.md, "The stress campaign"). Renaming onto the neighbour's names on the
//! own lattice keeps the map and is never declined.

use std::collections::{BTreeMap, VecDeque};

use crate::controller::ControllerContext;
use crate::observation::RobotId;
use crate::search::core::Core;
use crate::search::pieces::{BeaconHeard, Piece};

/// Beacons that must have arrived from the neighbour within [`STEADY_WINDOW_TICKS`]: as
/// many as a naming needs frame samples.
const STEADY_BEACONS: usize = 8;

/// 120 s: with one beacon a second, a link losing up to ~93 % of its packets.
const STEADY_WINDOW_TICKS: u64 = 1200;

#[derive(Debug, Default)]
pub struct SteadyLinkLattice {
    /// The ticks of the last [`STEADY_BEACONS`] beacons heard from each neighbour.
    heard: BTreeMap<RobotId, VecDeque<u64>>,
}

pub fn make(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(SteadyLinkLattice::default())
}

impl SteadyLinkLattice {
    fn steady(&self, from: RobotId, tick: u64) -> bool {
        self.heard.get(&from).is_some_and(|ticks| {
            ticks.len() >= STEADY_BEACONS
                && ticks
                    .front()
                    .is_some_and(|first| tick.saturating_sub(*first) <= STEADY_WINDOW_TICKS)
        })
    }
}

impl Piece for SteadyLinkLattice {
    fn name(&self) -> &'static str {
        "steady-link-lattice"
    }

    fn on_beacon(&mut self, heard: &BeaconHeard, tick: u64) {
        let ticks = self.heard.entry(heard.from).or_default();
        if ticks.len() >= STEADY_BEACONS {
            ticks.pop_front();
        }
        ticks.push_back(tick);
    }

    fn declines_new_lattice(&self, _core: &Core, from: RobotId, tick: u64) -> bool {
        !self.steady(from, tick)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::MissionKind;
    use crate::search::pieces::testkit::core;

    fn heard_from(from: RobotId, tick: u64) -> BeaconHeard {
        BeaconHeard {
            from,
            settled: true,
            sent_tick: tick,
        }
    }

    #[test]
    fn a_new_lattice_only_from_a_neighbour_heard_steadily() {
        let core = core(MissionKind::Explore);
        let mut piece = SteadyLinkLattice::default();
        // One beacon every 100 s (a link losing 99 %): 8 of them span 700 s.
        for k in 0..8 {
            piece.on_beacon(&heard_from(2, k * 1000), k * 1000);
        }
        assert!(piece.declines_new_lattice(&core, 2, 7000));
        // Then 8 within 8 s: steady.
        for k in 0..8 {
            piece.on_beacon(&heard_from(2, 8000 + k * 10), 8000 + k * 10);
        }
        assert!(!piece.declines_new_lattice(&core, 2, 8070));
        assert!(
            piece.declines_new_lattice(&core, 3, 8070),
            "a neighbour never heard"
        );
        assert!(
            piece.declines_new_lattice(&core, 2, 8000 + STEADY_WINDOW_TICKS + 1),
            "the window has passed since the oldest of the 8"
        );
    }
}
