//! Area coverage: the fraction of the free area that fell within the sensing range r_s of
//! some robot's true position at some time, on a fine raster, and its curve over time.

use trisearch_world::{Point, World};

/// A raster of the free space and which cells were ever sensed.
#[derive(Debug, Clone)]
pub struct AreaCoverage {
    origin: Point,
    cell_m: f64,
    columns: usize,
    rows: usize,
    /// Per cell: `None` outside the free space, else whether it was sensed.
    cells: Vec<Option<bool>>,
    free_cells: usize,
    covered_cells: usize,
    /// (time, fraction) each time the fraction was sampled.
    curve: Vec<(f64, f64)>,
}

impl AreaCoverage {
    /// A raster with cells of `cell_m` over the region's bounding box; a cell is free when its
    /// centre lies in the free space.
    pub fn new(world: &World, cell_m: f64) -> AreaCoverage {
        let (min, max) = bounding_box(&world.region.vertices);
        let columns = (((max.x - min.x) / cell_m).ceil() as usize).max(1);
        let rows = (((max.y - min.y) / cell_m).ceil() as usize).max(1);
        let mut cells = Vec::with_capacity(columns * rows);
        for row in 0..rows {
            for column in 0..columns {
                let center = Point::new(
                    min.x + (column as f64 + 0.5) * cell_m,
                    min.y + (row as f64 + 0.5) * cell_m,
                );
                cells.push(world.contains(center).then_some(false));
            }
        }
        let free_cells = cells.iter().filter(|c| c.is_some()).count();
        AreaCoverage {
            origin: min,
            cell_m,
            columns,
            rows,
            cells,
            free_cells,
            covered_cells: 0,
            curve: Vec::new(),
        }
    }

    /// Marks every free cell whose centre lies within `radius_m` of a position.
    pub fn mark(&mut self, positions: &[Point], radius_m: f64) {
        let reach = (radius_m / self.cell_m).ceil() as i64 + 1;
        let radius_sq = radius_m * radius_m;
        for p in positions {
            let cx = ((p.x - self.origin.x) / self.cell_m).floor() as i64;
            let cy = ((p.y - self.origin.y) / self.cell_m).floor() as i64;
            for row in (cy - reach).max(0)..=(cy + reach).min(self.rows as i64 - 1) {
                let y = self.origin.y + (row as f64 + 0.5) * self.cell_m - p.y;
                for column in (cx - reach).max(0)..=(cx + reach).min(self.columns as i64 - 1) {
                    let x = self.origin.x + (column as f64 + 0.5) * self.cell_m - p.x;
                    if x * x + y * y > radius_sq {
                        continue;
                    }
                    let cell = &mut self.cells[row as usize * self.columns + column as usize];
                    if *cell == Some(false) {
                        *cell = Some(true);
                        self.covered_cells += 1;
                    }
                }
            }
        }
    }

    /// Fraction of free cells sensed so far, in [0, 1].
    pub fn fraction(&self) -> f64 {
        if self.free_cells == 0 {
            0.0
        } else {
            self.covered_cells as f64 / self.free_cells as f64
        }
    }

    /// Appends the current fraction to the curve at time `t_s`.
    pub fn sample(&mut self, t_s: f64) {
        let fraction = self.fraction();
        self.curve.push((t_s, fraction));
    }

    /// (time, fraction) samples in time order.
    pub fn curve(&self) -> &[(f64, f64)] {
        &self.curve
    }

    pub fn free_area_m2(&self) -> f64 {
        self.free_cells as f64 * self.cell_m * self.cell_m
    }
}

fn bounding_box(points: &[Point]) -> (Point, Point) {
    let mut min = Point::new(f64::INFINITY, f64::INFINITY);
    let mut max = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in points {
        min = Point::new(min.x.min(p.x), min.y.min(p.y));
        max = Point::new(max.x.max(p.x), max.y.max(p.y));
    }
    (min, max)
}
