//! The way the robot's centre drove over the last two minutes: a way out when the hits
//! show none.
//!
//! Why: a robot's body fitted there, so the cells are passable for its centre. Hits of
//! one jamb taken from different places carry different odometry errors, and their
//! inflated discs can close a 1 m door the robot drove through a minute before (the Stage
//! hospital: a robot that went into one of the narrow rooms found no way out and stopped
//! for good, with most of the floor still to search). Only the recent way: the trace is
//! in the belief's frame, which drifts, and an old stretch of it crosses walls seen since
//! (a long patrol in a small room covered less with the whole trace kept).

use std::collections::VecDeque;

use nalgebra::Point2;

use super::{Cell, cell_of};

/// How long a stretch of the way is kept, ticks (2 minutes at 10 Hz).
pub const KEEP_TICKS: u64 = 1200;
/// Two successive positions farther apart than this are not joined (a belief corrected
/// by a jump, not a drive).
const MAX_JOIN_M: f64 = 0.5;

/// The positions of the last [`KEEP_TICKS`], oldest first.
#[derive(Debug, Clone, Default)]
pub struct RecentWay {
    points: VecDeque<(u64, Point2<f64>)>,
}

impl RecentWay {
    /// The robot's centre is at `p` (the hits' frame) at `tick`.
    pub fn drive(&mut self, tick: u64, p: Point2<f64>) {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return;
        }
        while self
            .points
            .front()
            .is_some_and(|(t, _)| t + KEEP_TICKS <= tick)
        {
            self.points.pop_front();
        }
        self.points.push_back((tick, p));
    }

    /// Every cell of the way, successive positions joined by a lane of side-neighbouring
    /// cells (a diagonal step could pass between two blocked cells).
    pub fn cells(&self) -> Vec<Cell> {
        let mut cells = Vec::new();
        let mut last: Option<Point2<f64>> = None;
        for &(_, p) in &self.points {
            let to = cell_of(p);
            let mut at = match last {
                Some(q) if (p - q).norm() <= MAX_JOIN_M => cell_of(q),
                _ => {
                    cells.push(to);
                    to
                }
            };
            let from = at;
            while at != to {
                at = step_toward(at, to, from);
                cells.push(at);
            }
            last = Some(p);
        }
        cells
    }
}

/// The side neighbour of `at` that stays nearest the straight line from `from` to `to`.
fn step_toward(at: Cell, to: Cell, from: Cell) -> Cell {
    let (dx, dy) = ((to.0 - at.0).signum(), (to.1 - at.1).signum());
    let off_line = |c: Cell| {
        let (lx, ly) = (i64::from(to.0 - from.0), i64::from(to.1 - from.1));
        (lx * i64::from(c.1 - from.1) - ly * i64::from(c.0 - from.0)).abs()
    };
    let (across, along) = ((at.0 + dx, at.1), (at.0, at.1 + dy));
    match (dx, dy) {
        (0, _) => along,
        (_, 0) => across,
        _ if off_line(across) <= off_line(along) => across,
        _ => along,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn side_neighbours(a: Cell, b: Cell) -> bool {
        (a.0 - b.0).abs() + (a.1 - b.1).abs() == 1
    }

    #[test]
    fn the_way_is_a_side_connected_lane_through_every_position() {
        let mut way = RecentWay::default();
        way.drive(0, Point2::new(0.05, 0.05));
        way.drive(1, Point2::new(0.37, 0.26));
        let cells = way.cells();
        assert_eq!(cells.first(), Some(&(0, 0)));
        assert_eq!(cells.last(), Some(&(3, 2)));
        for pair in cells.windows(2) {
            assert!(side_neighbours(pair[0], pair[1]), "{cells:?}");
        }
        assert_eq!(cells.len(), 6, "3 steps across and 2 along: {cells:?}");
    }

    #[test]
    fn a_jump_of_the_belief_is_not_driven_across() {
        let mut way = RecentWay::default();
        way.drive(0, Point2::new(0.05, 0.05));
        way.drive(1, Point2::new(2.05, 0.05));
        assert_eq!(way.cells(), vec![(0, 0), (20, 0)]);
    }

    #[test]
    fn only_the_last_two_minutes_are_kept() {
        let mut way = RecentWay::default();
        way.drive(0, Point2::new(0.05, 0.05));
        way.drive(KEEP_TICKS - 1, Point2::new(1.05, 0.05));
        assert_eq!(way.cells().first(), Some(&(0, 0)));
        way.drive(KEEP_TICKS, Point2::new(1.05, 0.05));
        assert_eq!(way.cells(), vec![(10, 0)]);
        way.drive(KEEP_TICKS + 1, Point2::new(f64::NAN, 0.0));
        assert_eq!(way.cells().len(), 1, "no position: nothing kept");
    }
}
