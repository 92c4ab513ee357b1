//! Which simplified rings broke the guarantees of the traced ones: a ring that is not a
//! simple polygon (too few vertices, no area, a repeated vertex, edges that meet or fold
//! back), two rings whose edges meet, an island no longer inside the region, or an island
//! inside another. The traced rings have none of these, so simplifying a flagged ring less
//! always ends the repair.

use trisearch_world::Point;
use trisearch_world::geometry::{orient, point_in_polygon, segments_intersect, signed_area};

/// Below this a ring's area counts as none, m² (the validator's bound).
const MIN_AREA_M2: f64 = 1e-6;

/// Per ring, whether it is in trouble. Ring 0 is the region, the others its islands.
pub fn troubled(rings: &[Vec<Point>]) -> Vec<bool> {
    let mut flags: Vec<bool> = rings.iter().map(|ring| !well_formed(ring)).collect();
    for (a, b) in meeting_edges(rings) {
        flags[a] = true;
        flags[b] = true;
    }
    for (a, b) in misplaced_islands(rings) {
        flags[a] = true;
        flags[b] = true;
    }
    flags
}

fn well_formed(ring: &[Point]) -> bool {
    let n = ring.len();
    n >= 3 && signed_area(ring).abs() >= MIN_AREA_M2 && (0..n).all(|k| ring[k] != ring[(k + 1) % n])
}

/// An edge: its ring and its first vertex.
type Edge = (usize, usize);

/// Pairs of rings (possibly a ring with itself) with edges that meet where they may not.
fn meeting_edges(rings: &[Vec<Point>]) -> Vec<(usize, usize)> {
    let edges: Vec<Edge> = rings
        .iter()
        .enumerate()
        .filter(|(_, ring)| ring.len() >= 2)
        .flat_map(|(r, ring)| (0..ring.len()).map(move |k| (r, k)))
        .collect();
    let ends = |&(r, k): &Edge| (rings[r][k], rings[r][(k + 1) % rings[r].len()]);
    let boxes: Vec<[f64; 4]> = edges
        .iter()
        .map(|e| {
            let (a, b) = ends(e);
            [a.x.min(b.x), a.y.min(b.y), a.x.max(b.x), a.y.max(b.y)]
        })
        .collect();
    let grid = BucketGrid::new(&boxes);
    let mut bad = Vec::new();
    grid.for_each_pair(&boxes, |first, second| {
        let (e, f) = (edges[first], edges[second]);
        let ((a, b), (c, d)) = (ends(&e), ends(&f));
        let n = rings[e.0].len();
        let adjacent = e.0 == f.0 && ((e.1 + 1) % n == f.1 || (f.1 + 1) % n == e.1);
        let meets = if adjacent {
            // Adjacent edges share a vertex: bad only when they fold back along a line.
            let (shared, p, q) = if (e.1 + 1) % n == f.1 {
                (b, a, d)
            } else {
                (a, b, c)
            };
            orient(shared, p, q) == 0.0 && (p - shared).dot(&(q - shared)) > 0.0
        } else {
            segments_intersect(a, b, c, d)
        };
        if meets {
            bad.push((e.0, f.0));
        }
    });
    bad
}

/// Islands (ring 1 on) outside the region or inside another island, paired with the ring
/// they are wrongly placed against.
fn misplaced_islands(rings: &[Vec<Point>]) -> Vec<(usize, usize)> {
    let Some(region) = rings.first() else {
        return Vec::new();
    };
    let boxes: Vec<[f64; 4]> = rings.iter().map(|ring| bounding_box(ring)).collect();
    let mut bad = Vec::new();
    for a in 1..rings.len() {
        let Some(&probe) = rings[a].first() else {
            continue;
        };
        if !point_in_polygon(probe, region) {
            bad.push((a, 0));
        }
        for b in (1..rings.len()).filter(|&b| b != a) {
            let inside_box = boxes[b][0] <= probe.x
                && probe.x <= boxes[b][2]
                && boxes[b][1] <= probe.y
                && probe.y <= boxes[b][3];
            if inside_box && point_in_polygon(probe, &rings[b]) {
                bad.push((a, b));
            }
        }
    }
    bad
}

fn bounding_box(ring: &[Point]) -> [f64; 4] {
    ring.iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |[x0, y0, x1, y1], p| [x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y)],
    )
}

/// Boxes sorted into square buckets, so that only boxes sharing a bucket are compared.
#[derive(Debug)]
struct BucketGrid {
    origin: [f64; 2],
    bucket_m: f64,
    columns: usize,
    buckets: Vec<Vec<usize>>,
}

/// Most buckets: a few per edge for the largest valid world (8192 vertices).
const MAX_BUCKETS: usize = 1 << 16;

impl BucketGrid {
    fn new(boxes: &[[f64; 4]]) -> BucketGrid {
        let all = boxes.iter().fold(
            [
                f64::INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ],
            |[x0, y0, x1, y1], b| [x0.min(b[0]), y0.min(b[1]), x1.max(b[2]), y1.max(b[3])],
        );
        let (width_m, height_m) = ((all[2] - all[0]).max(0.0), (all[3] - all[1]).max(0.0));
        let wanted = boxes.len().clamp(1, MAX_BUCKETS) as f64;
        let bucket_m = ((width_m * height_m / wanted).sqrt())
            .max(width_m.max(height_m) / MAX_BUCKETS as f64)
            .max(1e-9);
        let columns = (width_m / bucket_m) as usize + 1;
        let rows = (height_m / bucket_m) as usize + 1;
        let mut grid = BucketGrid {
            origin: [all[0], all[1]],
            bucket_m,
            columns,
            buckets: vec![Vec::new(); columns * rows],
        };
        for (index, b) in boxes.iter().enumerate() {
            let (c0, r0) = grid.bucket_of(b[0], b[1]);
            let (c1, r1) = grid.bucket_of(b[2], b[3]);
            for r in r0..=r1 {
                for c in c0..=c1 {
                    grid.buckets[r * columns + c].push(index);
                }
            }
        }
        grid
    }

    fn bucket_of(&self, x: f64, y: f64) -> (usize, usize) {
        let c = ((x - self.origin[0]) / self.bucket_m) as usize;
        let r = ((y - self.origin[1]) / self.bucket_m) as usize;
        let rows = self.buckets.len() / self.columns;
        (c.min(self.columns - 1), r.min(rows - 1))
    }

    /// Calls `visit` once for every pair of boxes that overlap (touching counts): in the
    /// bucket holding the lower-left corner of their overlap.
    fn for_each_pair(&self, boxes: &[[f64; 4]], mut visit: impl FnMut(usize, usize)) {
        for (bucket, members) in self.buckets.iter().enumerate() {
            for (k, &a) in members.iter().enumerate() {
                for &b in &members[k + 1..] {
                    let (p, q) = (boxes[a], boxes[b]);
                    if p[2] < q[0] || q[2] < p[0] || p[3] < q[1] || q[3] < p[1] {
                        continue;
                    }
                    let (c, r) = self.bucket_of(p[0].max(q[0]), p[1].max(q[1]));
                    if r * self.columns + c == bucket {
                        visit(a, b);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(points: &[(f64, f64)]) -> Vec<Point> {
        points.iter().map(|&(x, y)| Point::new(x, y)).collect()
    }

    fn square(x0: f64, y0: f64, side: f64) -> Vec<Point> {
        ring(&[
            (x0, y0),
            (x0 + side, y0),
            (x0 + side, y0 + side),
            (x0, y0 + side),
        ])
    }

    #[test]
    fn a_region_with_an_island_inside_is_fine() {
        let rings = vec![square(0.0, 0.0, 10.0), square(2.0, 2.0, 1.0)];
        assert_eq!(troubled(&rings), vec![false, false]);
    }

    #[test]
    fn a_bow_tie_is_flagged() {
        let rings = vec![ring(&[(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)])];
        assert_eq!(troubled(&rings), vec![true]);
    }

    #[test]
    fn an_island_touching_the_region_flags_both() {
        let rings = vec![
            square(0.0, 0.0, 10.0),
            square(9.0, 2.0, 1.0),
            square(3.0, 3.0, 1.0),
        ];
        assert_eq!(troubled(&rings), vec![true, true, false]);
    }

    #[test]
    fn islands_outside_the_region_or_inside_each_other_are_flagged() {
        let rings = vec![
            square(0.0, 0.0, 10.0),
            square(20.0, 2.0, 1.0),
            square(2.0, 2.0, 4.0),
            square(3.0, 3.0, 1.0),
        ];
        assert_eq!(troubled(&rings), vec![true, true, true, true]);
    }

    #[test]
    fn an_edge_folding_back_on_its_neighbour_is_flagged() {
        let rings = vec![ring(&[(0.0, 0.0), (2.0, 0.0), (1.0, 0.0), (1.0, 1.0)])];
        assert_eq!(troubled(&rings), vec![true]);
    }
}
