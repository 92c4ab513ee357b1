//! The radio medium: robots broadcast payloads; at each tick boundary the medium decides,
//! with its own seeded random stream, which robots receive each packet and when.
//!
//! A broadcast passes, in this order: the sender's bounded send queue and bandwidth budget;
//! then, per robot within `comm_range_m`: blackout windows, scheduled partitions, line of
//! sight, log-distance path loss, the random loss model; then corruption, duplication,
//! latency and reordering. Multi-hop is the robots' business: the medium delivers one hop.
//! Every packet travels as real bytes ([`frame`]) whose size counts against bandwidth.

pub mod frame;
pub mod links;
pub mod loss;
pub mod stats;

use std::collections::VecDeque;
use std::sync::Arc;

use rand::RngExt;
use rand_pcg::Pcg64;
use trisearch_control::{Outgoing, Received, RobotId};
use trisearch_world::Point;
use trisearch_world::spec::{PathLossSpec, RadioSpec};

use crate::neighbour_grid::NeighbourGrid;
use crate::noise::standard_normal;

use links::{Components, in_any_window, partitioned};
pub use links::{LineOfSight, OpenSpace};
use loss::{LossModel, expected_loss_rate};
pub use stats::{DropCounts, RadioStats, RobotRadioStats};

/// Default bound of a robot's send queue, packets.
pub const DEFAULT_QUEUE_PACKETS: u32 = 64;

/// A copy of a frame on its way to one receiver.
#[derive(Debug)]
struct InFlight {
    deliver_tick: u64,
    /// Global transmission order, so delivery order is deterministic.
    order: u64,
    /// Held back by the reordering model: delivered after the packets that were sent
    /// after it and arrive in the same tick.
    reordered: bool,
    receiver: RobotId,
    bytes: Arc<[u8]>,
    /// Bit flipped in this copy by the corruption model.
    flipped_bit: Option<usize>,
}

/// A robot's frames waiting for bandwidth, and its unused byte credit.
#[derive(Debug, Default)]
struct SendQueue {
    frames: VecDeque<Arc<[u8]>>,
    credit_bytes: u64,
    next_sequence: u32,
}

/// The medium of one run.
#[derive(Debug)]
pub struct Medium {
    spec: RadioSpec,
    comm_range_m: f64,
    tick_s: f64,
    queue_bound: usize,
    rng: Pcg64,
    loss: LossModel,
    queues: Vec<SendQueue>,
    in_flight: Vec<InFlight>,
    next_order: u64,
    stats: RadioStats,
    neighbours: NeighbourGrid,
    receivers: Vec<RobotId>,
}

impl Medium {
    /// A medium for `robot_count` robots. `rng` is the medium's own stream, derived by the
    /// caller from the world seed.
    pub fn new(
        spec: &RadioSpec,
        comm_range_m: f64,
        tick_s: f64,
        robot_count: usize,
        rng: Pcg64,
    ) -> Medium {
        Medium {
            spec: spec.clone(),
            comm_range_m,
            tick_s,
            queue_bound: spec.queue_packets.unwrap_or(DEFAULT_QUEUE_PACKETS) as usize,
            rng,
            loss: LossModel::from_spec(spec.loss.as_ref()),
            queues: (0..robot_count).map(|_| SendQueue::default()).collect(),
            in_flight: Vec::new(),
            next_order: 0,
            stats: RadioStats::new(robot_count),
            neighbours: NeighbourGrid::default(),
            receivers: Vec::new(),
        }
    }

    pub fn stats(&self) -> &RadioStats {
        &self.stats
    }

    /// Puts a robot's broadcasts of this tick into its send queue (overflow is dropped and
    /// counted). Call in robot-id order.
    pub fn send(&mut self, sender: RobotId, outbox: Vec<Outgoing>) {
        let Some(queue) = self.queues.get_mut(sender as usize) else {
            return;
        };
        let robot = &mut self.stats.per_robot[sender as usize];
        for message in outbox {
            if queue.frames.len() >= self.queue_bound
                || message.payload.len() > frame::MAX_PAYLOAD_BYTES
            {
                robot.dropped.queue_overflow += 1;
                continue;
            }
            let bytes = frame::encode(sender, queue.next_sequence, &message.payload);
            queue.next_sequence = queue.next_sequence.wrapping_add(1);
            queue.frames.push_back(bytes.into());
        }
    }

    /// Ends tick `tick`: transmits what each queue's bandwidth allows from the robots'
    /// `positions` at this boundary and schedules the copies. Only robots whose `listening`
    /// flag is set can receive (crashed robots cannot).
    pub fn transmit(
        &mut self,
        tick: u64,
        positions: &[Point],
        listening: &[bool],
        line_of_sight: &dyn LineOfSight,
    ) {
        let t_s = tick as f64 * self.tick_s;
        self.neighbours
            .rebuild(positions, self.comm_range_m.max(1e-6));
        let blackout = in_any_window(&self.spec.blackouts, t_s);
        for sender in 0..self.queues.len() {
            let frames = self.dequeue_allowed(sender);
            if frames.is_empty() {
                continue;
            }
            let sender_id = sender as RobotId;
            let mut receivers = std::mem::take(&mut self.receivers);
            self.neighbours
                .within(sender, self.comm_range_m, positions, &mut receivers);
            // Crashed robots hear nothing (and are not counted as drops).
            receivers.retain(|&r| listening.get(r as usize).copied().unwrap_or(false));
            for bytes in frames {
                let robot = &mut self.stats.per_robot[sender];
                robot.sent_packets += 1;
                robot.sent_bytes += bytes.len() as u64;
                for &receiver in &receivers {
                    self.route(
                        tick,
                        t_s,
                        blackout,
                        sender_id,
                        receiver,
                        &bytes,
                        positions,
                        line_of_sight,
                    );
                }
            }
            self.receivers = receivers;
        }
    }

    /// Frames of one sender that fit this tick's bandwidth.
    fn dequeue_allowed(&mut self, sender: usize) -> Vec<Arc<[u8]>> {
        let queue = &mut self.queues[sender];
        let Some(budget) = self.spec.bandwidth_bytes_per_tick.map(u64::from) else {
            return queue.frames.drain(..).collect();
        };
        // Credit accumulates by the budget each tick, capped so that an idle robot cannot
        // save up a burst; a frame larger than the budget waits until credit covers it.
        let head_bytes = queue.frames.front().map_or(0, |f| f.len() as u64);
        queue.credit_bytes = (queue.credit_bytes + budget).min(budget.max(head_bytes));
        let mut allowed = Vec::new();
        while let Some(front) = queue.frames.front() {
            let size = front.len() as u64;
            if size > queue.credit_bytes {
                break;
            }
            queue.credit_bytes -= size;
            if let Some(frame) = queue.frames.pop_front() {
                allowed.push(frame);
            }
        }
        if queue.frames.is_empty() {
            queue.credit_bytes = 0;
        }
        allowed
    }

    /// Decides the fate of one copy of a frame from `sender` to `receiver`.
    #[allow(clippy::too_many_arguments)]
    fn route(
        &mut self,
        tick: u64,
        t_s: f64,
        blackout: bool,
        sender: RobotId,
        receiver: RobotId,
        bytes: &Arc<[u8]>,
        positions: &[Point],
        line_of_sight: &dyn LineOfSight,
    ) {
        let dropped = &mut self.stats.per_robot[receiver as usize].dropped;
        let (from, to) = (positions[sender as usize], positions[receiver as usize]);
        if let Some(barrier) = barrier(
            &self.spec,
            t_s,
            blackout,
            [sender, receiver],
            [from, to],
            line_of_sight,
        ) {
            match barrier {
                Barrier::Blackout => dropped.blackout += 1,
                Barrier::Partition => dropped.partition += 1,
                Barrier::LineOfSight => dropped.line_of_sight += 1,
            }
            return;
        }
        if let Some(model) = &self.spec.path_loss {
            let shadowing_db = model.shadowing_std_db * standard_normal(&mut self.rng);
            if received_dbm(model, from, to) + shadowing_db < model.threshold_dbm {
                dropped.path_loss += 1;
                return;
            }
        }
        if self.loss.is_lost(sender, receiver, tick, &mut self.rng) {
            self.stats.per_robot[receiver as usize].dropped.random_loss += 1;
            return;
        }
        let copies = if self.rng.random::<f64>() < self.spec.duplicate_probability {
            2
        } else {
            1
        };
        for copy in 0..copies {
            let flipped_bit = (self.rng.random::<f64>() < self.spec.corrupt_probability)
                .then(|| self.rng.random_range(0..bytes.len() * 8));
            let reordered = self.rng.random::<f64>() < self.spec.reorder_probability;
            let delay_ticks = self.latency_ticks() + u64::from(reordered);
            if copy > 0 {
                self.stats.per_robot[receiver as usize].duplicates += 1;
            }
            self.in_flight.push(InFlight {
                deliver_tick: tick + delay_ticks,
                order: self.next_order,
                reordered,
                receiver,
                bytes: Arc::clone(bytes),
                flipped_bit,
            });
            self.next_order += 1;
        }
    }

    fn latency_ticks(&mut self) -> u64 {
        match &self.spec.latency {
            None => 1,
            Some(latency) => {
                let min = u64::from(latency.min_ticks.max(1));
                let max = u64::from(latency.max_ticks.unwrap_or(latency.min_ticks)).max(min);
                if max == min {
                    min
                } else {
                    self.rng.random_range(min..=max)
                }
            }
        }
    }

    /// The packets due at `tick`, appended to each robot's inbox in transmission order.
    /// Copies whose checksum fails are dropped and counted as corrupted.
    pub fn deliver(&mut self, tick: u64, inboxes: &mut [Vec<Received>]) {
        let mut due: Vec<InFlight> = Vec::new();
        let mut index = 0;
        while index < self.in_flight.len() {
            if self.in_flight[index].deliver_tick <= tick {
                due.push(self.in_flight.swap_remove(index));
            } else {
                index += 1;
            }
        }
        due.sort_unstable_by_key(|copy| (copy.deliver_tick, copy.reordered, copy.order));
        for copy in due {
            let receiver = copy.receiver as usize;
            let decoded = match copy.flipped_bit {
                None => frame::decode(&copy.bytes),
                Some(bit) => {
                    let mut corrupted = copy.bytes.to_vec();
                    corrupted[bit / 8] ^= 1 << (bit % 8);
                    frame::decode(&corrupted)
                }
            };
            let robot = &mut self.stats.per_robot[receiver];
            match decoded {
                Some(frame) if receiver < inboxes.len() => {
                    robot.delivered_packets += 1;
                    robot.delivered_bytes += copy.bytes.len() as u64;
                    inboxes[receiver].push(Received {
                        from: frame.sender,
                        payload: frame.payload,
                    });
                }
                _ => robot.dropped.corrupted += 1,
            }
        }
    }

    /// Which robots the radio joins at the end of tick `tick`, directly or over others:
    /// per robot, the lowest id in its component. A link is up between two robots that
    /// both send and listen (`talking`: not crashed, not mute) and that [`Medium::link_up`]
    /// joins. For the timeline only: it draws nothing from the medium's random stream, so
    /// recording it changes no run.
    pub fn components(
        &mut self,
        tick: u64,
        positions: &[Point],
        talking: &[bool],
        line_of_sight: &dyn LineOfSight,
    ) -> Vec<RobotId> {
        let t_s = tick as f64 * self.tick_s;
        let robots = positions.len();
        let mut components = Components::new(robots);
        if in_any_window(&self.spec.blackouts, t_s) || self.carries_nothing() {
            return components.labels();
        }
        self.neighbours
            .rebuild(positions, self.comm_range_m.max(1e-6));
        let talks = |r: usize| talking.get(r).copied().unwrap_or(false);
        let mut near = std::mem::take(&mut self.receivers);
        for a in (0..robots).filter(|&a| talks(a)) {
            self.neighbours
                .within(a, self.comm_range_m, positions, &mut near);
            for b in near.iter().map(|&b| b as usize) {
                if b > a
                    && talks(b)
                    && !components.joined(a, b)
                    && self.link_up(t_s, [a, b], positions, line_of_sight)
                {
                    components.join(a, b);
                }
            }
        }
        self.receivers = near;
        components.labels()
    }

    /// Whether no packet can get through at all: every one lost or corrupted, or no queue
    /// or bandwidth to send it.
    fn carries_nothing(&self) -> bool {
        let spec = &self.spec;
        spec.corrupt_probability >= 1.0
            || self.queue_bound == 0
            || spec.bandwidth_bytes_per_tick == Some(0)
            || spec
                .loss
                .as_ref()
                .is_some_and(|l| expected_loss_rate(l) >= 1.0)
    }

    /// Whether the two robots in range can exchange packets at `t_s`: no partition or
    /// (with `line_of_sight`) wall between them either way, and a mean received power (no
    /// shadowing) over the path-loss threshold. Random loss, shadowing and corruption do
    /// not break a link: a lossy link still carries some of what is sent over it.
    fn link_up(
        &self,
        t_s: f64,
        pair: [usize; 2],
        positions: &[Point],
        line_of_sight: &dyn LineOfSight,
    ) -> bool {
        let ids = pair.map(|r| r as RobotId);
        let (from, to) = (positions[pair[0]], positions[pair[1]]);
        let spec = &self.spec;
        let walled = barrier(spec, t_s, false, ids, [from, to], line_of_sight)
            .or_else(|| barrier(spec, t_s, false, ids, [to, from], line_of_sight));
        let faint = spec
            .path_loss
            .as_ref()
            .is_some_and(|m| received_dbm(m, from, to) < m.threshold_dbm);
        walled.is_none() && !faint
    }

    /// Packets still queued at senders or in flight (for end-of-run accounting).
    pub fn pending(&self) -> usize {
        self.in_flight.len() + self.queues.iter().map(|q| q.frames.len()).sum::<usize>()
    }
}

/// What keeps a copy from its receiver before any random draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Barrier {
    Blackout,
    Partition,
    LineOfSight,
}

/// The blackout, the scheduled partitions and (when the spec asks for it) the walls
/// between robots `ids` at `points`, in that order.
fn barrier(
    spec: &RadioSpec,
    t_s: f64,
    blackout: bool,
    ids: [RobotId; 2],
    points: [Point; 2],
    line_of_sight: &dyn LineOfSight,
) -> Option<Barrier> {
    if blackout {
        return Some(Barrier::Blackout);
    }
    if partitioned(&spec.partitions, t_s, ids[0], ids[1]) {
        return Some(Barrier::Partition);
    }
    (spec.line_of_sight && line_of_sight.blocked(points[0], points[1]))
        .then_some(Barrier::LineOfSight)
}

/// The log-distance model's mean received power from `from` at `to`, dBm. Distances
/// below 1 m are clamped: the model is calibrated at 1 m.
fn received_dbm(model: &PathLossSpec, from: Point, to: Point) -> f64 {
    let distance_m = (to - from).norm().max(1.0);
    model.tx_power_dbm - 10.0 * model.exponent * distance_m.log10()
}
