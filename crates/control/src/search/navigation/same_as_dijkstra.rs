//! The A* search against the Dijkstra search it replaced (kept here as the reference): on
//! random rasters both must find the same goals at the same costs and the very same ways.

use nalgebra::Point2;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use trisearch_lattice::raster::{EIGHT_MOVES, cuts_corner};

use super::{CELL_M, DIAGONAL, NavMap, Route, STEP, Search};
use crate::search::bucket_queue::BucketQueue;

/// What the Dijkstra search gave: the goals reached in pop order, and the parents.
struct Reference {
    reached: Vec<(usize, usize)>,
    cost: Vec<u32>,
    parent: Vec<u32>,
}

/// The Dijkstra search as it was before A* (same window, same queue order).
fn dijkstra(search: &Search, max_length_m: f64, slack_m: Option<f64>) -> Reference {
    let to_cost = |m: f64| (m / CELL_M * f64::from(STEP)).min(f64::from(u32::MAX - 1)) as u32;
    let mut max_cost = to_cost(max_length_m);
    let n = search.cost.len();
    let (mut cost, mut parent) = (vec![u32::MAX; n], vec![u32::MAX; n]);
    let mut reached = Vec::new();
    let mut queue = BucketQueue::new(DIAGONAL);
    cost[search.start] = 0;
    queue.push(0, search.start as u32);
    while let Some((c, k)) = queue.pop() {
        let k = k as usize;
        if c > cost[k] {
            continue;
        }
        if c > max_cost {
            break;
        }
        if let Some(goals) = search.goal_at.get(&k) {
            if let Some(slack_m) = slack_m
                && reached.is_empty()
            {
                max_cost = max_cost.min(c.saturating_add(to_cost(slack_m)));
            }
            reached.extend(goals.iter().map(|g| (*g, k)));
        }
        let (x, y) = search.xy(k);
        for (dx, dy) in EIGHT_MOVES {
            let (nx, ny) = (x + dx, y + dy);
            if !search.free(nx, ny) || cuts_corner(|x, y| search.free(x, y), x, y, dx, dy) {
                continue;
            }
            let nc = c + if dx != 0 && dy != 0 { DIAGONAL } else { STEP };
            let nk = search.index(nx, ny);
            if nc <= max_cost && nc < cost[nk] {
                cost[nk] = nc;
                parent[nk] = k as u32;
                queue.push(nc, nk as u32);
            }
        }
    }
    Reference {
        reached,
        cost,
        parent,
    }
}

/// `NavMap::nearest_by` as it was, on the Dijkstra search and its parents.
fn reference_nearest_by(
    nav: &NavMap,
    start: Point2<f64>,
    goals: &[Point2<f64>],
    max_length_m: f64,
    slack_m: f64,
    rank: impl Fn(usize) -> u32,
) -> Option<Route> {
    let search = Search::new(nav, start, goals, max_length_m);
    let found = dijkstra(&search, max_length_m, Some(slack_m));
    let &(goal, end) = found
        .reached
        .iter()
        .min_by_key(|(g, k)| (rank(*g), found.cost[*k], *g))?;
    let mut chain = vec![end];
    let mut k = end;
    while k != search.start && found.parent[k] != u32::MAX {
        k = found.parent[k] as usize;
        chain.push(k);
    }
    chain.reverse();
    Some(search.route(goals, goal, &chain, found.cost[end]))
}

/// `NavMap::reachable` on the Dijkstra search.
fn reference_reachable(
    nav: &NavMap,
    start: Point2<f64>,
    goals: &[Point2<f64>],
    max_length_m: f64,
) -> Vec<bool> {
    let search = Search::new(nav, start, goals, max_length_m);
    let mut reached = vec![false; goals.len()];
    for (g, _) in dijkstra(&search, max_length_m, None).reached {
        reached[g] = true;
    }
    reached
}

/// A raster of random walls (straight runs of hits, some with gaps) and blobs in a
/// 30 × 20 m area.
fn random_raster(rng: &mut Pcg64) -> NavMap {
    let mut nav = NavMap::new(rng.random_range(0.15..0.4));
    for _ in 0..rng.random_range(0..25) {
        let a = Point2::new(rng.random_range(0.0..30.0), rng.random_range(0.0..20.0));
        let angle: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let length_m: f64 = rng.random_range(0.5..15.0);
        let gap_every = rng.random_range(5..200);
        for i in 0..(length_m / 0.05) as usize {
            if i % gap_every < gap_every - 3 {
                let d = 0.05 * i as f64;
                nav.stamp(a + nalgebra::Vector2::new(angle.cos(), angle.sin()) * d, 1);
            }
        }
    }
    for _ in 0..rng.random_range(0..40) {
        nav.stamp(
            Point2::new(rng.random_range(0.0..30.0), rng.random_range(0.0..20.0)),
            1,
        );
    }
    nav
}

fn random_point(rng: &mut Pcg64) -> Point2<f64> {
    Point2::new(rng.random_range(-2.0..32.0), rng.random_range(-2.0..22.0))
}

#[test]
fn a_star_finds_the_same_routes_as_dijkstra_on_random_rasters() {
    let mut compared = 0;
    for seed in 1..=60 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let nav = random_raster(&mut rng);
        for case in 0..10 {
            let start = random_point(&mut rng);
            let goals: Vec<Point2<f64>> = (0..rng.random_range(1..40))
                .map(|_| random_point(&mut rng))
                .collect();
            let max_m = rng.random_range(1.0..80.0);
            let slack_m = if rng.random_bool(0.3) {
                0.0
            } else {
                rng.random_range(0.0..3.0)
            };
            let ranks: Vec<u32> = goals.iter().map(|_| rng.random_range(0..4)).collect();
            let rank = |i: usize| ranks[i];
            let expected = reference_nearest_by(&nav, start, &goals, max_m, slack_m, rank);
            let got = nav.nearest_by(start, &goals, max_m, slack_m, rank);
            assert_eq!(got, expected, "seed {seed}, case {case}");
            let one = &goals[..1];
            let expected = reference_nearest_by(&nav, start, one, max_m, 0.0, |_| 0);
            assert_eq!(
                nav.nearest(start, one, max_m),
                expected,
                "seed {seed}, case {case}"
            );
            compared += usize::from(expected.is_some());
            assert_eq!(
                nav.reachable(start, &goals, max_m),
                reference_reachable(&nav, start, &goals, max_m),
                "seed {seed}, case {case}"
            );
        }
    }
    assert!(compared > 150, "too few reachable single goals: {compared}");
}

/// A closed room of walls, `w` × `h` m from `corner`, stamped on `nav`.
fn closed_room(nav: &mut NavMap, corner: Point2<f64>, w: f64, h: f64) {
    let corners = [(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (0.0, 0.0)];
    for pair in corners.windows(2) {
        let (a, b) = (
            corner + nalgebra::Vector2::new(pair[0].0, pair[0].1),
            corner + nalgebra::Vector2::new(pair[1].0, pair[1].1),
        );
        let steps = ((b - a).norm() / 0.05).ceil() as usize;
        for i in 0..=steps {
            nav.stamp(a + (b - a) * (i as f64 / steps as f64), 1);
        }
    }
}

/// Searches from inside a closed room toward goals outside it fail, and after the first,
/// the memo of the walled-off region answers some of them; every answer, and every
/// search from outside the room, still agrees with Dijkstra.
#[test]
fn searches_after_a_failed_one_agree_with_dijkstra() {
    let mut known = 0;
    for seed in 1..=30 {
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut nav = random_raster(&mut rng);
        let corner = Point2::new(rng.random_range(2.0..15.0), rng.random_range(2.0..8.0));
        let (w, h) = (rng.random_range(3.0..10.0), rng.random_range(3.0..8.0));
        closed_room(&mut nav, corner, w, h);
        let goals: Vec<Point2<f64>> = (0..rng.random_range(1..4))
            .map(|_| random_point(&mut rng))
            .collect();
        let max_m = 300.0;
        for case in 0..30 {
            let start = if rng.random_bool(0.8) {
                corner + nalgebra::Vector2::new(rng.random_range(0.0..w), rng.random_range(0.0..h))
            } else {
                random_point(&mut rng)
            };
            known += usize::from(nav.known_unreachable(&nav.query(start, &goals, max_m)));
            assert_eq!(
                nav.reachable(start, &goals, max_m),
                reference_reachable(&nav, start, &goals, max_m),
                "seed {seed}, case {case}"
            );
        }
    }
    assert!(known > 30, "the memo answered only {known} times");
}

/// A goal in a closed room, asked for from outside (no way) and again (the search floods
/// from the goal first, as the last failed search had the same goal), then from inside
/// the room: found there, on Dijkstra's way.
#[test]
fn a_goal_walled_off_from_outside_is_found_from_inside_its_room() {
    let mut nav = NavMap::new(0.3);
    closed_room(&mut nav, Point2::new(10.0, 10.0), 3.0, 3.0);
    let goal = [Point2::new(11.5, 11.5)];
    for start in [(5.0, 5.0), (4.0, 6.0), (10.9, 12.1)] {
        let start = Point2::new(start.0, start.1);
        let expected = reference_nearest_by(&nav, start, &goal, 60.0, 0.0, |_| 0);
        assert_eq!(nav.nearest(start, &goal, 60.0), expected, "from {start}");
    }
    assert!(nav.nearest(Point2::new(10.9, 12.1), &goal, 60.0).is_some());
}
