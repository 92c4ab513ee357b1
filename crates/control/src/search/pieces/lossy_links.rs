//! `stream-on-lossy-links`: over a link that loses most of its packets, a robot streams
//! its whole map, a slice with each beacon, so that what it knows reaches its neighbours.
//!
//! The map's sharing (`sharing.rs`) sends each change once, as a delta, and repairs a
//! loss only after a digest that differs arrives and the full map follows in chunks: at
//! 97 % loss that needs the digest and then every chunk to get through, each with a 3 %
//! chance, so the team's maps hardly meet. The robots then search as if alone, but on
//! the few entries that did arrive: the other robots' detections without their visits,
//! holes left in their own sweep. Five robots on paper-528 took longer than with the
//! radio cut (docs/reliability.md, "Maps streamed over lossy links").
//!
//! How lossy a link is comes from what a real robot has: its range-and-bearing sensor
//! shows a neighbour within the communication range, and a settled neighbour beacons at
//! least once every `beacon_ticks` (stage 1 more often). Beacons heard against beacons
//! due while the neighbour was in view, over the last one to two minutes, estimate the
//! delivery rate. With no loss a neighbour in view is in radio range and every beacon it
//! sends arrives, so the rate is at least 1 and nothing is streamed: runs on a clean
//! radio are unchanged.

use std::collections::BTreeMap;

use trisearch_lattice::{VertexIndex, VertexRecord};

use crate::controller::ControllerContext;
use crate::observation::{Observation, RobotId};
use crate::search::core::Core;
use crate::search::pieces::Piece;
use crate::search::wire::Message;

/// Ticks of one counting epoch; the rate is read over the current and the last one.
const EPOCH_TICKS: u64 = 600;
/// Beacons due before a rate is trusted: below this a link counts as good.
const MIN_DUE_BEACONS: u64 = 10;

/// Ticks a neighbour was in view, and beacons heard from it, this epoch and the last.
#[derive(Debug, Default, Clone, Copy)]
struct LinkCounts {
    in_view_ticks: [u64; 2],
    heard: [u64; 2],
}

impl LinkCounts {
    fn roll(&mut self) {
        self.in_view_ticks = [self.in_view_ticks[1], 0];
        self.heard = [self.heard[1], 0];
    }

    /// Fewer than half the beacons due arrived. A neighbour beacons at least once every
    /// `beacon_ticks` (in stage 1 more often), so a clean link delivers at least all.
    fn lossy(&self, beacon_ticks: u64) -> bool {
        let due = self.in_view_ticks.iter().sum::<u64>() / beacon_ticks.max(1);
        due >= MIN_DUE_BEACONS && 2 * self.heard.iter().sum::<u64>() < due
    }
}

#[derive(Debug, Default)]
pub struct LossyLinks {
    links: BTreeMap<RobotId, LinkCounts>,
    epoch: u64,
    /// Neighbours in view on the last tick sensed.
    in_view: Vec<RobotId>,
    /// The last vertex streamed; the next slice starts after it.
    cursor: Option<VertexIndex>,
}

pub fn make(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(LossyLinks::default())
}

impl LossyLinks {
    /// Starts a new epoch when `tick` is in one (ticks only go forward).
    fn roll_to(&mut self, tick: u64) {
        let epoch = tick / EPOCH_TICKS;
        if epoch == self.epoch {
            return;
        }
        let next = epoch == self.epoch + 1;
        for link in self.links.values_mut() {
            if next {
                link.roll();
            } else {
                *link = LinkCounts::default();
            }
        }
        self.epoch = epoch;
    }

    /// Whether a neighbour in view now has a link losing most of its packets.
    fn streams(&self, beacon_ticks: u64) -> bool {
        self.in_view.iter().any(|id| {
            self.links
                .get(id)
                .is_some_and(|link| link.lossy(beacon_ticks))
        })
    }

    /// The next `chunk` entries after the cursor, wrapping round to the map's start.
    fn next_slice(&mut self, core: &Core, chunk: usize) -> Vec<(VertexIndex, VertexRecord)> {
        let after = self.cursor;
        let mut slice: Vec<_> = core
            .map
            .iter()
            .filter(|(v, _)| after.is_none_or(|c| *v > c))
            .take(chunk)
            .map(|(v, r)| (v, *r))
            .collect();
        if slice.len() < chunk {
            let wrapped = core.map.iter().take(chunk - slice.len());
            slice.extend(
                wrapped
                    .filter(|(v, _)| after.is_some_and(|c| *v <= c))
                    .map(|(v, r)| (v, *r)),
            );
        }
        self.cursor = slice.last().map(|(v, _)| *v);
        slice
    }
}

impl Piece for LossyLinks {
    fn name(&self) -> &'static str {
        "stream-on-lossy-links"
    }

    fn on_sensed(&mut self, _core: &Core, obs: &Observation) {
        self.roll_to(obs.tick);
        self.in_view.clear();
        for n in &obs.neighbours {
            self.links.entry(n.id).or_default().in_view_ticks[1] += 1;
            self.in_view.push(n.id);
        }
    }

    fn on_beacon(&mut self, from: RobotId, tick: u64) {
        self.roll_to(tick);
        self.links.entry(from).or_default().heard[1] += 1;
    }

    fn outgoing(&mut self, core: &Core, tick: u64, out: &mut Vec<Message>) {
        let beacon_ticks = core.params.beacon_ticks.max(1);
        if core.map.is_empty()
            || !(tick + u64::from(core.id)).is_multiple_of(beacon_ticks)
            || !self.streams(beacon_ticks)
        {
            return;
        }
        let entries = self.next_slice(core, core.params.entries_per_packet.max(1));
        out.push(Message::Map {
            anchor: core.anchor,
            entries,
        });
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;

    use super::*;
    use crate::controller::MissionKind;
    use crate::observation::NeighbourReading;
    use crate::search::pieces::testkit::{core, v};

    /// Robot 2 in view of robot 1 for `ticks` ticks from `start`, beaconing every
    /// `every` ticks; what robot 1 sends on each of those ticks.
    fn in_view_beaconing(
        piece: &mut LossyLinks,
        core: &Core,
        start: u64,
        ticks: u64,
        every: u64,
    ) -> Vec<Vec<VertexIndex>> {
        let mut sent = Vec::new();
        for tick in start..start + ticks {
            let obs = Observation {
                tick,
                neighbours: vec![NeighbourReading {
                    id: 2,
                    range_m: 5.0,
                    bearing_rad: 0.0,
                }],
                ..Observation::default()
            };
            piece.on_sensed(core, &obs);
            if tick % every == 0 {
                piece.on_beacon(2, tick);
            }
            let mut out = Vec::new();
            piece.outgoing(core, tick, &mut out);
            for message in out {
                let Message::Map { anchor, entries } = message else {
                    panic!("only map packets are streamed");
                };
                assert_eq!(anchor, core.anchor);
                sent.push(entries.iter().map(|(v, _)| *v).collect());
            }
        }
        sent
    }

    /// A core whose map holds 150 detected vertices (three slices of 64).
    fn core_with_map() -> Core {
        let mut core = core(MissionKind::Explore);
        for i in 0..15 {
            for j in 0..10 {
                core.map.insert_detected(v(i, j));
            }
        }
        core
    }

    #[test]
    fn a_link_that_delivers_every_beacon_streams_nothing() {
        let core = core_with_map();
        let mut piece = LossyLinks::default();
        let every = core.params.beacon_ticks;
        assert!(in_view_beaconing(&mut piece, &core, 0, 3000, every).is_empty());
        // Half the beacons is not yet "most lost".
        assert!(in_view_beaconing(&mut piece, &core, 3000, 3000, 2 * every).is_empty());
    }

    #[test]
    fn over_a_lossy_link_the_whole_map_goes_round_a_slice_per_beacon() {
        let core = core_with_map();
        let mut piece = LossyLinks::default();
        let every = core.params.beacon_ticks;
        // One beacon in 30 arrives (97 % loss).
        let sent = in_view_beaconing(&mut piece, &core, 0, 1200, 30 * every);
        let due = 1200 / every;
        assert!(
            sent.len() as u64 >= due - MIN_DUE_BEACONS - 1,
            "{} slices in {due} beacon periods",
            sent.len()
        );
        let chunk = core.params.entries_per_packet;
        assert!(sent.iter().all(|s| !s.is_empty() && s.len() <= chunk));
        // The stream goes round the map in index order: any map.len() consecutive
        // entries are the whole map, each once.
        let stream: Vec<VertexIndex> = sent.concat();
        let n = core.map.len();
        let first: BTreeSet<VertexIndex> = stream[..n].iter().copied().collect();
        assert_eq!(first, core.map.iter().map(|(v, _)| v).collect());
        assert!(
            (0..stream.len() - n).all(|k| stream[k] == stream[k + n]),
            "the stream repeats with the map's period"
        );
    }

    #[test]
    fn nothing_is_streamed_without_a_lossy_neighbour_in_view() {
        let core = core_with_map();
        let mut piece = LossyLinks::default();
        let every = core.params.beacon_ticks;
        // Too briefly in view for a rate: fewer beacons due than MIN_DUE_BEACONS.
        let short = (MIN_DUE_BEACONS - 1) * every;
        assert!(in_view_beaconing(&mut piece, &core, 0, short, 1_000_000).is_empty());
        // Lossy, then out of view: the next beacon ticks send nothing.
        assert!(!in_view_beaconing(&mut piece, &core, short, 600, 1_000_000).is_empty());
        let mut out = Vec::new();
        let obs = Observation {
            tick: short + 600,
            ..Observation::default()
        };
        piece.on_sensed(&core, &obs);
        for tick in short + 600..short + 600 + 2 * every {
            piece.outgoing(&core, tick, &mut out);
        }
        assert!(out.is_empty());
    }
}
