//! Controllers by name, so that a world file or a command-line flag picks the algorithm.

use crate::baselines::{Idle, Wander};
use crate::controller::ControllerFactory;
use crate::search::Search;

/// A controller that can be picked by name.
#[derive(Debug, Clone, Copy)]
pub struct Algorithm {
    pub name: &'static str,
    pub summary: &'static str,
    /// Whether it runs the paper's stage 1 (agrees on a grid), so that a summary can tell
    /// "stage 1 not finished" from "no stage 1 at all".
    pub builds_grid: bool,
    pub factory: ControllerFactory,
}

/// Every algorithm this build knows, in the order `--help` lists them.
pub const ALGORITHMS: &[Algorithm] = &[
    Algorithm {
        name: "trisearch",
        summary: "two-stage grid search, improved: path-length targets, lattice-edge driving, announced targets (default)",
        builds_grid: true,
        factory: Search::trisearch,
    },
    Algorithm {
        name: "paper",
        summary: "two-stage grid search as in the paper: consensus grid, nearest unvisited vertex in straight line",
        builds_grid: true,
        factory: Search::paper,
    },
    Algorithm {
        name: "idle",
        summary: "stands still and never transmits (baseline)",
        builds_grid: false,
        factory: Idle::boxed,
    },
    Algorithm {
        name: "wander",
        summary: "random walk with sonar avoidance and a 1 Hz heartbeat (baseline)",
        builds_grid: false,
        factory: Wander::boxed,
    },
];

/// The algorithm of that name.
pub fn algorithm(name: &str) -> Option<&'static Algorithm> {
    ALGORITHMS.iter().find(|a| a.name == name)
}

/// The names, for error messages.
pub fn algorithm_names() -> Vec<&'static str> {
    ALGORITHMS.iter().map(|a| a.name).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_found() {
        let names = algorithm_names();
        for name in &names {
            assert_eq!(algorithm(name).map(|a| a.name), Some(*name));
            assert_eq!(names.iter().filter(|n| *n == name).count(), 1);
        }
        assert!(algorithm("no-such-algorithm").is_none());
    }
}
