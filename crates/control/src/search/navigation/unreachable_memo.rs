//! "No goal reachable", remembered while the raster stays the same.
//!
//! Why: a robot with no way to any vertex it may take (shut in by its own hits, or the
//! rest of the map walled off) asks again every few ticks, and each time the search
//! explores everything within its length bound, the costliest searches of a run. Whether
//! any goal is reachable depends only on the raster's blocked cells and bounds, the start
//! cell, the goal cells and the length bound, and a shorter bound reaches a subset: so the
//! answer is known again while those are the same and the bound is not longer.
//!
//! A robot that drives about (to the holes, say) asks from a new cell each time. When the
//! failed search was stopped by walls alone (no cell was left out for the length bound),
//! it popped the whole region its start lies in, and no goal was in it. A search from any
//! cell of that region, over the same window of the same raster toward the same goals,
//! finds none either, provided nothing around the new start needs opening: the cells a
//! search opens around its start are the one way its passable cells can differ, and
//! without them they are a subset of the old search's.

use super::{CLOSED, Cell};

/// The inputs of the last search that reached no goal, and the region it popped when
/// walls alone stopped it.
#[derive(Debug, Clone, Default)]
pub struct UnreachableMemo {
    last: Option<Query>,
    region: Option<Region>,
}

/// What decides whether a search reaches a goal (cells, the raster's version, metres),
/// and the window searched.
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    pub version: u64,
    pub start: Cell,
    pub goals: Vec<Cell>,
    pub max_length_m: f64,
    pub window: (Cell, Cell),
}

/// A failed search that walls alone stopped: its query and its window's flags (the
/// cells it popped are [`CLOSED`]), indexed as the search indexes them.
#[derive(Debug, Clone)]
struct Region {
    query: Query,
    flags: Vec<u8>,
}

impl Region {
    /// Whether the search popped window cell `c`.
    fn popped(&self, c: Cell) -> bool {
        let (lo, hi) = self.query.window;
        let inside = (lo.0..=hi.0).contains(&c.0) && (lo.1..=hi.1).contains(&c.1);
        let stride = hi.0 - lo.0 + 3;
        inside
            && self
                .flags
                .get(((c.1 - lo.1 + 1) * stride + c.0 - lo.0 + 1) as usize)
                .is_some_and(|f| f & CLOSED != 0)
    }
}

impl UnreachableMemo {
    /// Whether a search for `query` is known to reach no goal; `start_clear` says whether
    /// no blocked cell lies where a search from `query.start` would open the raster.
    pub fn knows(&self, query: &Query, start_clear: impl FnOnce() -> bool) -> bool {
        let same_start = self.last.as_ref().is_some_and(|last| {
            last.version == query.version
                && last.start == query.start
                && last.goals == query.goals
                && query.max_length_m <= last.max_length_m
        });
        same_start
            || self.region.as_ref().is_some_and(|region| {
                let old = &region.query;
                old.version == query.version
                    && old.window == query.window
                    && old.goals == query.goals
                    && region.popped(query.start)
                    && start_clear()
            })
    }

    /// Whether the last search that reached no goal was toward `goals` (cells).
    pub fn failed_toward(&self, goals: &[Cell]) -> bool {
        self.last.as_ref().is_some_and(|last| last.goals == goals)
    }

    /// A search for `query` reached no goal; `walls_only` when no cell was left out for
    /// the length bound, with the search's window `flags`.
    pub fn remember(&mut self, query: Query, walls_only: bool, flags: Vec<u8>) {
        self.region = walls_only.then(|| Region {
            query: query.clone(),
            flags,
        });
        self.last = Some(query);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A failed search over the window (0, 0)–(4, 4) from (1, 1) that popped (1, 1) and
    /// (2, 1), walls alone having stopped it.
    fn memo() -> (UnreachableMemo, Query) {
        let query = Query {
            version: 7,
            start: (1, 1),
            goals: vec![(4, 4)],
            max_length_m: 10.0,
            window: ((0, 0), (4, 4)),
        };
        let stride = 4 + 3;
        let mut flags = vec![0u8; (stride * stride) as usize];
        for c in [(1, 1), (2, 1)] {
            flags[((c.1 + 1) * stride + c.0 + 1) as usize] |= CLOSED;
        }
        let mut memo = UnreachableMemo::default();
        memo.remember(query.clone(), true, flags);
        (memo, query)
    }

    #[test]
    fn the_region_answers_for_a_start_it_popped_and_nothing_else() {
        let (memo, query) = memo();
        let from = |start: Cell| Query {
            start,
            ..query.clone()
        };
        assert!(memo.knows(&from((2, 1)), || true));
        // Not popped; something to open around the start; another window, raster or goal.
        assert!(!memo.knows(&from((3, 1)), || true));
        assert!(!memo.knows(&from((2, 1)), || false));
        let moved = Query {
            window: ((0, 0), (5, 4)),
            ..from((2, 1))
        };
        assert!(!memo.knows(&moved, || true));
        let changed = Query {
            version: 8,
            ..from((2, 1))
        };
        assert!(!memo.knows(&changed, || true));
        let other_goal = Query {
            goals: vec![(4, 3)],
            ..from((2, 1))
        };
        assert!(!memo.knows(&other_goal, || true));
    }

    #[test]
    fn a_search_the_length_bound_cut_short_answers_for_its_own_start_only() {
        let (mut memo, query) = memo();
        let flags = memo.region.take().map(|r| r.flags).unwrap_or_default();
        memo.remember(query.clone(), false, flags);
        assert!(memo.knows(&query, || true));
        let shorter = Query {
            max_length_m: 5.0,
            ..query.clone()
        };
        assert!(memo.knows(&shorter, || true));
        let longer = Query {
            max_length_m: 20.0,
            ..query.clone()
        };
        assert!(!memo.knows(&longer, || true));
        let elsewhere = Query {
            start: (2, 1),
            ..query
        };
        assert!(!memo.knows(&elsewhere, || true));
    }
}
