//! Stage 1's departure that `trisearch` adds: `settled-grid` (a settled neighbour's grid is
//! taken at once instead of averaged in, and a robot that took one but cannot reach a
//! vertex leaves that to stage 2).

use crate::controller::ControllerContext;
use crate::search::pieces::Piece;

#[derive(Debug)]
pub struct SettledGrid;

pub fn make_settled_grid(_: &ControllerContext) -> Box<dyn Piece> {
    Box::new(SettledGrid)
}

impl Piece for SettledGrid {
    fn name(&self) -> &'static str {
        "settled-grid"
    }

    fn takes_settled_grid(&self) -> bool {
        true
    }

    /// A robot that took a settled neighbour's grid has nothing left to agree on; if it
    /// has not reached a vertex within the patience (its start in a wall corner), stage
    /// 2's planner gets it to one.
    fn ends_stage1_off_vertex(&self, took_settled: bool, goal_rank: usize) -> bool {
        took_settled && goal_rank >= 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_settled_grid_is_taken_and_a_robot_that_took_one_may_leave_stage1_off_vertex() {
        let piece = SettledGrid;
        assert!(piece.takes_settled_grid());
        assert!(piece.ends_stage1_off_vertex(true, 1));
        assert!(
            !piece.ends_stage1_off_vertex(false, 3),
            "only after taking a grid"
        );
        assert!(
            !piece.ends_stage1_off_vertex(true, 0),
            "only after the patience ran out"
        );
    }
}
