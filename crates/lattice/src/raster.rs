//! Walking a square raster: the eight moves, and the rule that keeps a disc robot from
//! cutting a corner. Shared by the robots' navigation raster (crates/control) and the
//! simulator's reachability ground truth (crates/sim), which must agree on what a step is.

/// The eight moves of a raster walk: the four straight ones, then the four diagonal ones.
pub const EIGHT_MOVES: [(i32, i32); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (1, -1),
    (-1, 1),
    (-1, -1),
];

/// Whether the move (dx, dy) from (x, y) cuts a corner: a diagonal move with one of the two
/// cells beside it (`passable` says which are open) closed. Straight moves never do.
pub fn cuts_corner(passable: impl Fn(i32, i32) -> bool, x: i32, y: i32, dx: i32, dy: i32) -> bool {
    dx != 0 && dy != 0 && !(passable(x + dx, y) && passable(x, y + dy))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diagonal_move_between_two_closed_cells_cuts_the_corner() {
        // Closed: (1, 0). Open: everything else.
        let open = |x: i32, y: i32| (x, y) != (1, 0);
        assert!(cuts_corner(open, 0, 0, 1, 1));
        assert!(cuts_corner(open, 0, 0, 1, -1));
        assert!(!cuts_corner(open, 0, 0, -1, 1));
        assert!(!cuts_corner(open, 0, 0, 0, 1), "straight moves never cut");
        assert_eq!(
            EIGHT_MOVES.iter().filter(|(dx, dy)| dx * dy != 0).count(),
            4
        );
    }
}
