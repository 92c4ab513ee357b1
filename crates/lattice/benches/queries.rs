//! Benchmarks of the queries a controller runs often: nearest vertex, disc queries, and
//! target selection / routing over a map of about 2000 vertices (the size of a large
//! world's map), which every robot repeats every few seconds.

use divan::{Bencher, black_box};
use nalgebra::Point2;
use trisearch_lattice::{
    Grid, TopoMap, VertexIndex, VertexRecord, VertexState, decode_entries, encode_map,
    nearest_by_path, nearest_by_straight_line, shortest_path,
};

fn main() {
    divan::main();
}

fn grid() -> Grid {
    Grid::new(Point2::new(0.3, -0.2), 0.4, 0.8)
}

/// A 45 × 45 block (2025 vertices) with a wall across the middle that leaves a gap, all
/// visited except one far corner, so nearest-unvisited searches cross the whole map.
fn big_map() -> TopoMap {
    let mut map = TopoMap::new();
    for i in 0..45 {
        for j in 0..45 {
            if j == 22 && i > 3 {
                continue;
            }
            let idx = VertexIndex::new(i, j);
            if i > 40 && j > 40 {
                map.insert_detected(idx);
            } else {
                map.mark_visited(idx, (i * 45 + j) as u64);
            }
        }
    }
    map
}

#[divan::bench]
fn nearest_vertex(bencher: Bencher) {
    let g = grid();
    bencher.bench(|| g.nearest_vertex(black_box(Point2::new(12.34, -5.67))));
}

#[divan::bench]
fn vertices_within_sonar_range(bencher: Bencher) {
    let g = grid();
    bencher.bench(|| g.vertices_within(black_box(Point2::new(1.0, 2.0)), 5.0));
}

#[divan::bench]
fn nearest_unvisited_by_path(bencher: Bencher) {
    let (g, map) = (grid(), big_map());
    bencher.bench(|| {
        nearest_by_path(
            &g,
            &map,
            black_box(VertexIndex::new(0, 0)),
            |_| true,
            |_, r| r.state() == VertexState::Detected,
        )
    });
}

#[divan::bench]
fn nearest_unvisited_by_straight_line(bencher: Bencher) {
    let (g, map) = (grid(), big_map());
    bencher.bench(|| {
        nearest_by_straight_line(
            &g,
            &map,
            black_box(Point2::origin()),
            |_, r: &VertexRecord| r.state() == VertexState::Detected,
        )
    });
}

#[divan::bench]
fn shortest_path_across_map(bencher: Bencher) {
    let map = big_map();
    bencher.bench(|| {
        shortest_path(
            &map,
            black_box(VertexIndex::new(0, 0)),
            VertexIndex::new(44, 44),
            |_| true,
        )
    });
}

#[divan::bench]
fn full_map_join(bencher: Bencher) {
    let map = big_map();
    let bytes = encode_map(&map);
    bencher.bench(|| {
        let mut other = TopoMap::new();
        other.join_entries(decode_entries(black_box(&bytes)).unwrap_or_default())
    });
}

#[divan::bench]
fn full_map_join_into_equal_map(bencher: Bencher) {
    let map = big_map();
    let bytes = encode_map(&map);
    bencher.bench(|| {
        let mut other = map.clone();
        other.join_entries(decode_entries(black_box(&bytes)).unwrap_or_default())
    });
}
