//! Property tests of the map-graph queries against brute force on small random maps.

use std::collections::{BTreeMap, BTreeSet};

use nalgebra::Point2;
use proptest::prelude::*;
use trisearch_lattice::{
    Grid, TopoMap, VertexIndex, VertexRecord, VertexState, nearest_by_path,
    nearest_by_straight_line, shortest_path,
};

const W: i32 = 5;

/// A random map on a (2W+1)² window, a random set of blocked vertices, and a start.
fn scene() -> impl Strategy<Value = (TopoMap, BTreeSet<VertexIndex>, VertexIndex)> {
    let cells = ((2 * W + 1) * (2 * W + 1)) as usize;
    (proptest::collection::vec(0u8..10, cells), (-W..=W, -W..=W)).prop_map(|(kinds, (si, sj))| {
        let mut map = TopoMap::new();
        let mut blocked = BTreeSet::new();
        for (n, kind) in kinds.into_iter().enumerate() {
            let n = n as i32;
            let idx = VertexIndex::new(n % (2 * W + 1) - W, n / (2 * W + 1) - W);
            match kind {
                0..=2 => {}
                3 => {
                    map.insert_detected(idx);
                    blocked.insert(idx);
                }
                4..=6 => {
                    map.insert_detected(idx);
                }
                _ => {
                    map.mark_visited(idx, u64::from(kind));
                }
            }
        }
        (map, blocked, VertexIndex::new(si, sj))
    })
}

/// Edge-count distances by repeated relaxation (Bellman–Ford), independent of the BFS.
fn brute_distances(
    map: &TopoMap,
    blocked: &BTreeSet<VertexIndex>,
    from: VertexIndex,
) -> BTreeMap<VertexIndex, usize> {
    let nodes: Vec<VertexIndex> = map
        .iter()
        .map(|(i, _)| i)
        .filter(|i| !blocked.contains(i))
        .collect();
    let mut dist = BTreeMap::new();
    dist.insert(from, 0usize);
    loop {
        let mut changed = false;
        for &v in &nodes {
            let best = dist
                .iter()
                .filter(|(u, _)| u.steps_to(v) == 1)
                .map(|(_, d)| d + 1)
                .min();
            if let Some(b) = best
                && dist.get(&v).is_none_or(|d| b < *d)
            {
                dist.insert(v, b);
                changed = true;
            }
        }
        if !changed {
            return dist;
        }
    }
}

fn check_path(
    map: &TopoMap,
    blocked: &BTreeSet<VertexIndex>,
    path: &[VertexIndex],
    from: VertexIndex,
    to: VertexIndex,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(path.first(), Some(&from));
    prop_assert_eq!(path.last(), Some(&to));
    for w in path.windows(2) {
        prop_assert!(w[0].is_neighbour(w[1]));
    }
    for v in &path[1..] {
        prop_assert!(map.contains(*v) && !blocked.contains(v));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn shortest_path_is_optimal((map, blocked, from) in scene(), ti in -W..=W, tj in -W..=W) {
        let to = VertexIndex::new(ti, tj);
        let dist = brute_distances(&map, &blocked, from);
        let got = shortest_path(&map, from, to, |v| !blocked.contains(&v));
        match (got, dist.get(&to)) {
            (Some(path), Some(d)) => {
                prop_assert_eq!(path.len() - 1, *d);
                check_path(&map, &blocked, &path, from, to)?;
            }
            (None, None) => {}
            (got, d) => prop_assert!(false, "BFS {:?} vs brute {:?}", got, d),
        }
    }

    #[test]
    fn nearest_by_path_finds_a_nearest_goal((map, blocked, from) in scene()) {
        let grid = Grid::new(Point2::new(0.3, -1.0), 0.8, 2.0);
        let dist = brute_distances(&map, &blocked, from);
        let is_goal = |_: VertexIndex, r: &VertexRecord| r.state() == VertexState::Detected;
        let best = dist
            .iter()
            .filter(|(v, _)| map.get(**v).is_some_and(|r| is_goal(**v, r)))
            .map(|(_, d)| *d)
            .min();
        let got = nearest_by_path(&grid, &map, from, |v| !blocked.contains(&v), is_goal);
        // Deterministic: the same query gives the same answer.
        let again = nearest_by_path(&grid, &map, from, |v| !blocked.contains(&v), is_goal);
        prop_assert_eq!(&again, &got);
        match (got, best) {
            (Some(route), Some(d)) => {
                prop_assert_eq!(route.path.len() - 1, d);
                prop_assert!((route.length_m - d as f64 * grid.side_m).abs() < 1e-9);
                prop_assert!(map.get(route.target).is_some_and(|r| is_goal(route.target, r)));
                check_path(&map, &blocked, &route.path, from, route.target)?;
            }
            (None, None) => {}
            (got, d) => prop_assert!(false, "BFS {:?} vs brute {:?}", got, d),
        }
    }

    #[test]
    fn nearest_by_straight_line_is_nearest((map, _blocked, from) in scene(), dx in -1.0..1.0f64, dy in -1.0..1.0f64) {
        let grid = Grid::new(Point2::new(0.3, -1.0), 0.8, 2.0);
        let p = grid.point(from) + nalgebra::Vector2::new(dx, dy);
        let is_goal = |_: VertexIndex, r: &VertexRecord| r.state() == VertexState::Detected;
        let got = nearest_by_straight_line(&grid, &map, p, is_goal);
        let best = map
            .iter()
            .filter(|(v, r)| is_goal(*v, r))
            .map(|(v, _)| grid.distance_to_vertex_m(p, v))
            .min_by(f64::total_cmp);
        match (got, best) {
            (Some((v, d)), Some(b)) => {
                prop_assert!((d - b).abs() < 1e-12);
                prop_assert!((grid.distance_to_vertex_m(p, v) - d).abs() < 1e-12);
            }
            (None, None) => {}
            (got, b) => prop_assert!(false, "{:?} vs {:?}", got, b),
        }
    }
}
