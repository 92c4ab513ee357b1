//! A uniform grid over the robots' true positions, rebuilt each tick, so that finding the
//! robots within communication range costs O(N·k) instead of O(N²) with a thousand robots.
//! Flat arrays (a counting sort), no hashing and no allocation once warmed up.

use trisearch_world::Point;

/// The most cells along one axis; keeps memory bounded when the range is tiny.
const MAX_CELLS_PER_AXIS: usize = 512;

#[derive(Debug, Clone, Default)]
pub struct NeighbourGrid {
    cell_m: f64,
    origin: [f64; 2],
    nx: usize,
    ny: usize,
    /// `starts[c]..starts[c + 1]` indexes `ids` for cell c.
    starts: Vec<u32>,
    ids: Vec<u32>,
    cell_of: Vec<u32>,
    /// Next free slot per cell while filling.
    fill: Vec<u32>,
}

impl NeighbourGrid {
    /// Rebuilds the grid for `positions` with cells at least `range_m` wide.
    pub fn rebuild(&mut self, positions: &[Point], range_m: f64) {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in positions {
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
        if positions.is_empty() {
            lo = [0.0; 2];
            hi = [0.0; 2];
        }
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        self.cell_m = range_m
            .max(extent / MAX_CELLS_PER_AXIS as f64)
            .max(f64::MIN_POSITIVE);
        self.origin = lo;
        self.nx = (((hi[0] - lo[0]) / self.cell_m) as usize + 1).min(MAX_CELLS_PER_AXIS);
        self.ny = (((hi[1] - lo[1]) / self.cell_m) as usize + 1).min(MAX_CELLS_PER_AXIS);
        let cells = self.nx * self.ny;
        self.starts.clear();
        self.starts.resize(cells + 1, 0);
        self.cell_of.clear();
        for p in positions {
            let (cx, cy) = self.cell_xy(p);
            let c = (cy * self.nx + cx) as u32;
            self.cell_of.push(c);
            self.starts[c as usize + 1] += 1;
        }
        for c in 0..cells {
            self.starts[c + 1] += self.starts[c];
        }
        self.ids.clear();
        self.ids.resize(positions.len(), 0);
        // Filling in id order keeps each cell's ids ascending.
        self.fill.clear();
        self.fill.extend_from_slice(&self.starts);
        for (id, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut self.fill[c as usize];
            self.ids[*slot as usize] = id as u32;
            *slot += 1;
        }
    }

    fn cell_xy(&self, p: &Point) -> (usize, usize) {
        let fx = ((p.x - self.origin[0]) / self.cell_m).max(0.0) as usize;
        let fy = ((p.y - self.origin[1]) / self.cell_m).max(0.0) as usize;
        (fx.min(self.nx - 1), fy.min(self.ny - 1))
    }

    /// Ids of the robots other than `robot` within `range_m` (no more than the range the
    /// grid was built with) of `robot`'s position, ascending, into `out`.
    pub fn within(&self, robot: usize, range_m: f64, positions: &[Point], out: &mut Vec<u32>) {
        out.clear();
        let Some(center) = positions.get(robot) else {
            return;
        };
        let (cx, cy) = self.cell_xy(center);
        let range2 = range_m * range_m;
        for y in cy.saturating_sub(1)..=(cy + 1).min(self.ny - 1) {
            for x in cx.saturating_sub(1)..=(cx + 1).min(self.nx - 1) {
                let c = y * self.nx + x;
                let cell = &self.ids[self.starts[c] as usize..self.starts[c + 1] as usize];
                out.extend(cell.iter().copied().filter(|&j| {
                    let q = positions[j as usize];
                    let (dx, dy) = (q.x - center.x, q.y - center.y);
                    j as usize != robot && dx * dx + dy * dy <= range2
                }));
            }
        }
        out.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_exactly_the_robots_in_range() {
        let positions: Vec<Point> = (0..300)
            .map(|i| {
                let f = f64::from(i);
                Point::new((f * 7.31) % 53.0, (f * 3.17) % 41.0)
            })
            .collect();
        let mut grid = NeighbourGrid::default();
        grid.rebuild(&positions, 6.0);
        let mut found = Vec::new();
        for i in 0..positions.len() {
            grid.within(i, 6.0, &positions, &mut found);
            let brute: Vec<u32> = (0..positions.len())
                .filter(|&j| j != i && (positions[j] - positions[i]).norm() <= 6.0)
                .map(|j| j as u32)
                .collect();
            assert_eq!(found, brute, "robot {i}");
        }
    }
}
