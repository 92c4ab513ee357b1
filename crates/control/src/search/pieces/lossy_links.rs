//! `stream-on-lossy-links`: over a link that loses most of its packets, a robot streams
//! its whole map, a slice with each beacon, so that what it knows reaches its neighbours.
//!
//! The map's sharing (`sharing.rs`) sends each change once, as a delta, and repairs a
//! loss only after a digest that differs arrives and the full map follows in chunks: at
//! 97 % loss that needs the digest and then every chunk to get through, each with a 3 %
//! chance, so the team's maps hardly meet. The robots then search as if alone, but on
//! the few entries that did arrive: the other robots' detections without their visits,
//! holes left in their own sweep, which can make the team slower than robots without a
//! radio (measured in docs/reliability.md, "Maps streamed over lossy links").
//!
//! How lossy a link is comes from what a real robot has: its range-and-bearing sensor
//! shows a neighbour within the communication range, and a neighbour beacons every
//! `beacon_ticks` when settled and every `STAGE1_BEACON_TICKS` in stage 1 (its beacons
//! say which). Each beacon heard that was sent while its sender was in view accounts for
//! one period of the time in view; less than half the time in view accounted for, over
//! the last one to two minutes, is a lossy link. Judging a beacon by its send tick keeps
//! a late link from looking lossy. With no loss a neighbour in view is in radio range
//! and every beacon it sends arrives, so nothing is streamed while every neighbour
//! talks. A crashed, panicked or muted robot in view looks like a lossy link, and the
//! others stream to it (a muted one still listens). The loss measured on the way in is
//! taken for the loss on the way out: true of the radio's Bernoulli and burst losses,
//! which draw for every packet and receiver alike.

use std::collections::{BTreeMap, VecDeque};

use trisearch_lattice::{VertexIndex, VertexRecord};

use crate::controller::ControllerContext;
use crate::observation::{Observation, RobotId};
use crate::search::STAGE1_BEACON_TICKS;
use crate::search::core::Core;
use crate::search::pieces::{BeaconHeard, Piece};
use crate::search::wire::Message;

/// Ticks of one counting epoch (60 s at the 0.1 s tick); the rate is read over the
/// current and the last one.
const EPOCH_TICKS: u64 = 600;
/// Beacon periods in view before a rate is trusted: below this a link counts as good.
const MIN_DUE_BEACONS: u64 = 10;
/// Ticks of sightings remembered, to judge a late beacon by whether its sender was in view
/// when it was sent (as long as stage 1's pose history: 12.8 s of latency).
const SIGHTINGS_TICKS: usize = 128;

/// Ticks a neighbour was in view, and how many of them the beacons heard from it while in
/// view account for (each its sender's beacon period), this epoch and the last.
#[derive(Debug, Default, Clone, Copy)]
struct LinkCounts {
    in_view_ticks: [u64; 2],
    covered_ticks: [u64; 2],
}

impl LinkCounts {
    fn roll(&mut self) {
        self.in_view_ticks = [self.in_view_ticks[1], 0];
        self.covered_ticks = [self.covered_ticks[1], 0];
    }

    /// The beacons heard account for less than half the time in view: fewer than half
    /// arrived (a clean link delivers every one).
    fn lossy(&self, beacon_ticks: u64) -> bool {
        let in_view: u64 = self.in_view_ticks.iter().sum();
        in_view >= MIN_DUE_BEACONS * beacon_ticks
            && 2 * self.covered_ticks.iter().sum::<u64>() < in_view
    }
}

#[derive(Debug, Default)]
pub struct LossyLinks {
    links: BTreeMap<RobotId, LinkCounts>,
    epoch: u64,
    /// The neighbours in view on each of the last ticks sensed, newest last.
    sightings: VecDeque<(u64, Vec<RobotId>)>,
    /// The last vertex streamed; the next slice starts after it.
    cursor: Option<VertexIndex>,
    /// A settled neighbour's beacon period (the core's parameter, read when sensing).
    beacon_ticks: u64,
}

pub fn make(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(LossyLinks::default())
}

impl LossyLinks {
    /// Moves the counts on when `tick` has entered a new epoch (ticks only go forward;
    /// after a gap of more than one epoch, nothing counted is recent any more).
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
        let in_view = self.sightings.back().map(|(_, ids)| ids.as_slice());
        in_view.unwrap_or_default().iter().any(|id| {
            self.links
                .get(id)
                .is_some_and(|link| link.lossy(beacon_ticks))
        })
    }

    /// Whether `id` was in view in `tick` (false once that tick is forgotten).
    fn was_in_view(&self, id: RobotId, tick: u64) -> bool {
        self.sightings
            .iter()
            .rev()
            .find(|(t, _)| *t == tick)
            .is_some_and(|(_, ids)| ids.contains(&id))
    }

    /// The next `chunk` entries after the cursor, wrapping round to the map's start.
    fn next_slice(&mut self, core: &Core, chunk: usize) -> Vec<(VertexIndex, VertexRecord)> {
        let after = |v: &VertexIndex| self.cursor.is_none_or(|c| *v > c);
        let slice: Vec<_> = core
            .map
            .iter()
            .filter(|(v, _)| after(v))
            .chain(core.map.iter().filter(|(v, _)| !after(v)))
            .take(chunk)
            .map(|(v, r)| (v, *r))
            .collect();
        self.cursor = slice.last().map(|(v, _)| *v);
        slice
    }
}

impl Piece for LossyLinks {
    fn name(&self) -> &'static str {
        "stream-on-lossy-links"
    }

    fn on_sensed(&mut self, core: &Core, obs: &Observation) {
        self.roll_to(obs.tick);
        self.beacon_ticks = core.params.beacon_ticks.max(1);
        if self.sightings.len() >= SIGHTINGS_TICKS {
            self.sightings.pop_front();
        }
        let in_view: Vec<RobotId> = obs.neighbours.iter().map(|n| n.id).collect();
        for id in &in_view {
            self.links.entry(*id).or_default().in_view_ticks[1] += 1;
        }
        self.sightings.push_back((obs.tick, in_view));
    }

    /// Counted only when its sender was in view as it sent it, where the time in view is
    /// counted: a neighbour heard through a wall the sensor does not see through says
    /// nothing about the beacons due, and a late beacon belongs to the tick it was sent.
    fn on_beacon(&mut self, heard: &BeaconHeard, tick: u64) {
        self.roll_to(tick);
        if !self.was_in_view(heard.from, heard.sent_tick) {
            return;
        }
        let period = if heard.settled {
            self.beacon_ticks
        } else {
            STAGE1_BEACON_TICKS
        };
        self.links.entry(heard.from).or_default().covered_ticks[1] += period;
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

    /// What robot 2's link to robot 1 does on a tick.
    #[derive(Clone, Copy)]
    struct Link {
        /// Robot 2 is in view of robot 1's sensor on ticks where this holds.
        in_view: fn(u64) -> bool,
        /// Robot 2 is within radio range on ticks where this holds.
        in_range: fn(u64) -> bool,
        /// A beacon of robot 2 sent in range on a tick that is a multiple of this arrives.
        heard_every: u64,
        /// Robot 2 is in stage 2 (else stage 1, beaconing every STAGE1_BEACON_TICKS).
        settled: bool,
        /// Ticks each beacon spent on the air.
        late_ticks: u64,
    }

    const ALWAYS: fn(u64) -> bool = |_| true;

    /// Robot 1's ticks `start..start + ticks` over `link`: the vertices of every slice it
    /// streams.
    fn drive(
        piece: &mut LossyLinks,
        core: &Core,
        start: u64,
        ticks: u64,
        link: Link,
    ) -> Vec<Vec<VertexIndex>> {
        let mut sent = Vec::new();
        for tick in start..start + ticks {
            let neighbours = (link.in_view)(tick)
                .then_some(NeighbourReading {
                    id: 2,
                    range_m: 5.0,
                    bearing_rad: 0.0,
                })
                .into_iter()
                .collect();
            let obs = Observation {
                tick,
                neighbours,
                ..Observation::default()
            };
            piece.on_sensed(core, &obs);
            let sent_tick = tick.saturating_sub(link.late_ticks);
            if sent_tick.is_multiple_of(link.heard_every) && (link.in_range)(sent_tick) {
                let heard = BeaconHeard {
                    from: 2,
                    settled: link.settled,
                    sent_tick,
                };
                piece.on_beacon(&heard, tick);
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

    /// A settled neighbour always in view, one beacon of `heard_every` ticks heard.
    fn settled_in_view(heard_every: u64) -> Link {
        Link {
            in_view: ALWAYS,
            in_range: ALWAYS,
            heard_every,
            settled: true,
            late_ticks: 0,
        }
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
        assert!(drive(&mut piece, &core, 0, 3000, settled_in_view(every)).is_empty());
        // Half the beacons is not yet "most lost".
        assert!(drive(&mut piece, &core, 3000, 3000, settled_in_view(2 * every)).is_empty());
        // A neighbour in stage 1 beacons five times as often: one in five heard is half.
        let stage1 = Link {
            settled: false,
            ..settled_in_view(2 * STAGE1_BEACON_TICKS)
        };
        assert!(drive(&mut piece, &core, 6000, 3000, stage1).is_empty());
    }

    #[test]
    fn over_a_lossy_link_the_whole_map_goes_round_a_slice_per_beacon() {
        let core = core_with_map();
        let mut piece = LossyLinks::default();
        let every = core.params.beacon_ticks;
        // One beacon in 30 arrives (97 % loss), over two epochs.
        let sent = drive(&mut piece, &core, 0, 1200, settled_in_view(30 * every));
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
    fn a_link_that_recovers_stops_the_stream_within_two_epochs() {
        let core = core_with_map();
        let mut piece = LossyLinks::default();
        let every = core.params.beacon_ticks;
        assert!(!drive(&mut piece, &core, 0, 3000, settled_in_view(30 * every)).is_empty());
        let clean = drive(
            &mut piece,
            &core,
            3000,
            2 * EPOCH_TICKS,
            settled_in_view(every),
        );
        assert!(!clean.is_empty(), "the last two epochs' loss is remembered");
        let later = drive(&mut piece, &core, 4200, EPOCH_TICKS, settled_in_view(every));
        assert!(
            later.is_empty(),
            "{} slices after two clean epochs",
            later.len()
        );
    }

    #[test]
    fn a_late_beacon_counts_for_the_tick_it_was_sent() {
        let core = core_with_map();
        let mut piece = LossyLinks::default();
        let every = core.params.beacon_ticks;
        // Contacts of 6 s every 12 s, every beacon 5 s late: most arrive after the sender
        // has left view, yet the link loses nothing.
        let contacts: fn(u64) -> bool = |tick| tick % 120 < 60;
        let late = Link {
            in_view: contacts,
            in_range: contacts,
            late_ticks: 50,
            ..settled_in_view(every)
        };
        assert!(drive(&mut piece, &core, 0, 3000, late).is_empty());
    }

    #[test]
    fn beacons_count_only_while_their_sender_is_in_view() {
        let core = core_with_map();
        let mut piece = LossyLinks::default();
        let every = core.params.beacon_ticks;
        // In view on odd ticks, heard on even ones (through a wall the sensor does not see
        // through, say): nothing arrives while it is in view.
        let hidden = Link {
            in_view: |tick| tick % 2 == 1,
            ..settled_in_view(every)
        };
        assert!(!drive(&mut piece, &core, 0, 2000, hidden).is_empty());
        // One stage-1 beacon in ten arrives (90 % loss): lossy, although as many arrive as
        // half of a settled neighbour's.
        let mut piece = LossyLinks::default();
        let stage1 = Link {
            settled: false,
            ..settled_in_view(10 * STAGE1_BEACON_TICKS)
        };
        assert!(!drive(&mut piece, &core, 0, 2000, stage1).is_empty());
    }

    #[test]
    fn nothing_is_streamed_without_a_lossy_neighbour_in_view() {
        let core = core_with_map();
        let mut piece = LossyLinks::default();
        let every = core.params.beacon_ticks;
        let silent = settled_in_view(1_000_000);
        // Too briefly in view for a rate: fewer beacon periods than MIN_DUE_BEACONS.
        let short = (MIN_DUE_BEACONS - 1) * every;
        assert!(drive(&mut piece, &core, 1, short, silent).is_empty());
        // Lossy, then out of view: the next beacon ticks send nothing.
        assert!(!drive(&mut piece, &core, 1 + short, 600, silent).is_empty());
        let gone = Link {
            in_view: |_| false,
            ..silent
        };
        assert!(drive(&mut piece, &core, 1 + short + 600, 2 * every, gone).is_empty());
    }
}
