//! Packet and byte counters of the radio medium, per robot and in total.

use serde::Serialize;

/// Why a packet did not reach a robot it could otherwise have reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct DropCounts {
    /// Walls or obstacles between sender and receiver (line-of-sight option).
    pub line_of_sight: u64,
    /// Received power below the threshold (path-loss option).
    pub path_loss: u64,
    /// Sender and receiver in different groups of a scheduled partition.
    pub partition: u64,
    /// Sent during a blackout window.
    pub blackout: u64,
    /// Lost by the Bernoulli or Gilbert–Elliott model.
    pub random_loss: u64,
    /// Corrupted in flight: failed its checksum at the receiver.
    pub corrupted: u64,
    /// Did not fit in the sender's bounded queue (counted once per packet, at the sender).
    pub queue_overflow: u64,
}

impl DropCounts {
    pub fn total(&self) -> u64 {
        self.line_of_sight
            + self.path_loss
            + self.partition
            + self.blackout
            + self.random_loss
            + self.corrupted
            + self.queue_overflow
    }

    fn add(&mut self, other: &DropCounts) {
        self.line_of_sight += other.line_of_sight;
        self.path_loss += other.path_loss;
        self.partition += other.partition;
        self.blackout += other.blackout;
        self.random_loss += other.random_loss;
        self.corrupted += other.corrupted;
        self.queue_overflow += other.queue_overflow;
    }
}

/// One robot's radio counters. A broadcast counts once as sent; each copy that reaches a
/// receiver counts as delivered there, each copy lost on the way counts as dropped at the
/// receiver (queue overflow at the sender).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct RobotRadioStats {
    pub sent_packets: u64,
    /// Frame bytes (header, payload, checksum) put on the air.
    pub sent_bytes: u64,
    pub delivered_packets: u64,
    pub delivered_bytes: u64,
    /// Extra copies delivered by the duplication model.
    pub duplicates: u64,
    pub dropped: DropCounts,
}

impl RobotRadioStats {
    fn add(&mut self, other: &RobotRadioStats) {
        self.sent_packets += other.sent_packets;
        self.sent_bytes += other.sent_bytes;
        self.delivered_packets += other.delivered_packets;
        self.delivered_bytes += other.delivered_bytes;
        self.duplicates += other.duplicates;
        self.dropped.add(&other.dropped);
    }
}

/// Counters of the whole medium.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct RadioStats {
    pub per_robot: Vec<RobotRadioStats>,
}

impl RadioStats {
    pub fn new(robot_count: usize) -> RadioStats {
        RadioStats {
            per_robot: vec![RobotRadioStats::default(); robot_count],
        }
    }

    /// Sum over all robots.
    pub fn total(&self) -> RobotRadioStats {
        let mut total = RobotRadioStats::default();
        for robot in &self.per_robot {
            total.add(robot);
        }
        total
    }
}
