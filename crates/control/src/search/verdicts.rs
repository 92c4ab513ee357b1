//! trisearch: what the team has settled about vertices nobody could stand on.
//!
//! Two grow-only sets, merged by union and relayed like the map (so they converge whatever
//! the order, loss or duplication of packets):
//!
//! - *walled*: a robot's own sonar showed the vertex walled in, or a retry failed next to
//!   it. Nobody retries it.
//! - *struck*: a retry failed away from the vertex (wedged in a narrow door on the way, a
//!   detour round walls nobody had seen). That says more about the way from where that
//!   robot was than about the vertex, so others nearby may still retry it; a second such
//!   failure, by anyone, walls it. This bounds what a falsely detected vertex (seen through gaps
//!   between sparse hits, just outside a wall) costs the team to two failed retries.

use std::collections::BTreeSet;

use trisearch_lattice::{IndexMap, VertexIndex};

use super::wire::Message;
use crate::observation::RobotId;

#[derive(Debug, Clone, Default)]
pub struct Verdicts {
    walled: BTreeSet<VertexIndex>,
    struck: BTreeSet<VertexIndex>,
    /// Set sizes when they were last sent (a set that grew is sent at once).
    walled_sent: usize,
    struck_sent: usize,
}

impl Verdicts {
    pub fn is_walled(&self, v: VertexIndex) -> bool {
        self.walled.contains(&v)
    }

    pub fn is_struck(&self, v: VertexIndex) -> bool {
        self.struck.contains(&v)
    }

    pub fn wall(&mut self, v: VertexIndex) {
        self.walled.insert(v);
    }

    /// A retry of `v` failed away from it: the first such failure strikes it, the second
    /// walls it.
    pub fn strike(&mut self, v: VertexIndex) {
        if !self.struck.insert(v) {
            self.walled.insert(v);
        }
    }

    pub fn merge_walled(&mut self, vertices: Vec<VertexIndex>) {
        self.walled.extend(vertices);
    }

    pub fn merge_struck(&mut self, vertices: Vec<VertexIndex>) {
        self.struck.extend(vertices);
    }

    /// The naming changed by `rename` (same lattice): the verdicts follow their vertices.
    pub fn renamed(&mut self, rename: &IndexMap) {
        self.walled = self.walled.iter().map(|v| rename.apply(*v)).collect();
        self.struck = self.struck.iter().map(|v| rename.apply(*v)).collect();
        self.mark_unsent();
    }

    /// A new lattice: nothing known holds any more.
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// Both sets go out again on the next `messages` (new naming, new neighbours).
    fn mark_unsent(&mut self) {
        self.walled_sent = 0;
        self.struck_sent = 0;
    }

    /// The packets to send this tick: a set that grew since it was last sent, and both on
    /// `periodic` ticks (a robot that was out of range catches up).
    pub fn messages(
        &mut self,
        anchor: RobotId,
        periodic: bool,
        per_packet: usize,
        out: &mut Vec<Message>,
    ) {
        let per_packet = per_packet.max(1);
        send_set(
            &self.walled,
            &mut self.walled_sent,
            periodic,
            per_packet,
            out,
            |vertices| Message::Walled { anchor, vertices },
        );
        send_set(
            &self.struck,
            &mut self.struck_sent,
            periodic,
            per_packet,
            out,
            |vertices| Message::Struck { anchor, vertices },
        );
    }
}

/// One set's packets: when it grew since `sent` (its size then), or on `periodic` ticks.
fn send_set(
    set: &BTreeSet<VertexIndex>,
    sent: &mut usize,
    periodic: bool,
    per_packet: usize,
    out: &mut Vec<Message>,
    message: impl Fn(Vec<VertexIndex>) -> Message,
) {
    if set.is_empty() || !(periodic || set.len() != *sent) {
        return;
    }
    *sent = set.len();
    let all: Vec<VertexIndex> = set.iter().copied().collect();
    out.extend(all.chunks(per_packet).map(|chunk| message(chunk.to_vec())));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(i: i32, j: i32) -> VertexIndex {
        VertexIndex::new(i, j)
    }

    #[test]
    fn a_second_strike_walls_a_vertex() {
        let mut verdicts = Verdicts::default();
        assert!(!verdicts.is_struck(v(1, 2)));
        verdicts.strike(v(1, 2));
        assert!(verdicts.is_struck(v(1, 2)));
        assert!(
            !verdicts.is_walled(v(1, 2)),
            "one failure away from it is not enough"
        );
        verdicts.strike(v(1, 2));
        assert!(verdicts.is_walled(v(1, 2)));
    }

    #[test]
    fn a_strike_heard_from_another_robot_counts() {
        let mut verdicts = Verdicts::default();
        verdicts.merge_struck(vec![v(0, 3)]);
        verdicts.strike(v(0, 3));
        assert!(verdicts.is_walled(v(0, 3)));
        assert!(!verdicts.is_walled(v(3, 0)));
    }

    #[test]
    fn grown_sets_are_sent_once_then_only_periodically() {
        let mut verdicts = Verdicts::default();
        let mut out = Vec::new();
        verdicts.messages(0, false, 64, &mut out);
        assert!(out.is_empty(), "nothing to say yet: {out:?}");
        verdicts.wall(v(1, 1));
        verdicts.strike(v(2, 2));
        verdicts.messages(0, false, 64, &mut out);
        assert_eq!(
            out,
            vec![
                Message::Walled {
                    anchor: 0,
                    vertices: vec![v(1, 1)]
                },
                Message::Struck {
                    anchor: 0,
                    vertices: vec![v(2, 2)]
                },
            ]
        );
        out.clear();
        verdicts.messages(0, false, 64, &mut out);
        assert!(out.is_empty(), "nothing new: {out:?}");
        verdicts.messages(0, true, 64, &mut out);
        assert_eq!(out.len(), 2, "periodic resend: {out:?}");
    }

    #[test]
    fn verdicts_follow_a_renaming() {
        let mut verdicts = Verdicts::default();
        verdicts.wall(v(1, 0));
        verdicts.strike(v(0, 1));
        let shift = IndexMap {
            rotation_sixths: 0,
            offset: v(5, -5),
        };
        verdicts.renamed(&shift);
        assert!(verdicts.is_walled(shift.apply(v(1, 0))));
        assert!(!verdicts.is_walled(v(1, 0)));
        verdicts.strike(shift.apply(v(0, 1)));
        assert!(
            verdicts.is_walled(shift.apply(v(0, 1))),
            "the strike was renamed too"
        );
    }
}
