//! Map sharing (Sect. 4.1, every robot a hub): deltas of what changed, relayed because a
//! merged packet changes the own map and so lands in the next delta; anti-entropy by a
//! periodic digest, answered with the full map (in chunks) when the digests differ, so a
//! robot that was out of range catches up. Only maps under the same naming anchor merge.

use std::collections::VecDeque;

use trisearch_lattice::{TopoMap, VertexIndex, VertexRecord};

use crate::observation::RobotId;
use crate::search::wire::Message;

/// Outgoing map traffic state.
#[derive(Debug, Clone, Default)]
pub struct Sharer {
    /// Map version covered by the last delta.
    sent_version: u64,
    /// Full-map chunks waiting, one per tick.
    queue: VecDeque<Vec<(VertexIndex, VertexRecord)>>,
    last_full_tick: Option<u64>,
}

impl Sharer {
    /// After a rename the whole map is new to everyone: send it as a delta.
    pub fn reset(&mut self) {
        self.sent_version = 0;
        self.queue.clear();
    }

    /// A peer with the same anchor reported `digest`: schedule the full map if it differs
    /// and the cooldown allows.
    pub fn on_digest(
        &mut self,
        map: &TopoMap,
        digest: u64,
        now_tick: u64,
        cooldown_ticks: u64,
        chunk: usize,
    ) {
        if digest == map.digest() || map.is_empty() || !self.queue.is_empty() {
            return;
        }
        if self
            .last_full_tick
            .is_some_and(|t| t + cooldown_ticks > now_tick)
        {
            return;
        }
        self.last_full_tick = Some(now_tick);
        let entries = map.entries();
        for part in entries.chunks(chunk.max(1)) {
            self.queue.push_back(part.to_vec());
        }
    }

    /// This tick's map messages: a delta every `delta_ticks` when something changed, a
    /// digest every `digest_ticks`, and at most one queued full-map chunk.
    #[allow(clippy::too_many_arguments)]
    pub fn outgoing(
        &mut self,
        map: &TopoMap,
        anchor: RobotId,
        now_tick: u64,
        phase_offset: u64,
        delta_ticks: u64,
        digest_ticks: u64,
        chunk: usize,
        out: &mut Vec<Message>,
    ) {
        if (now_tick + phase_offset).is_multiple_of(delta_ticks.max(1))
            && map.version() > self.sent_version
        {
            let delta = map.delta_since(self.sent_version);
            for part in delta.chunks(chunk.max(1)) {
                out.push(Message::Map {
                    anchor,
                    entries: part.to_vec(),
                });
            }
            self.sent_version = map.version();
        }
        if let Some(part) = self.queue.pop_front() {
            out.push(Message::Map {
                anchor,
                entries: part,
            });
        }
        if (now_tick + phase_offset).is_multiple_of(digest_ticks.max(1)) && !map.is_empty() {
            out.push(Message::Digest {
                anchor,
                digest: map.digest(),
                vertices: u32::try_from(map.len()).unwrap_or(u32::MAX),
            });
        }
    }
}
