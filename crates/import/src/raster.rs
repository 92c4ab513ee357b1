//! A boolean raster over the map's pixels, indexed from the bottom-left as the world is
//! (column `i` to the east, row `j` to the north), so that image rows, which run from the
//! top, are flipped once when the image is read and nowhere else.

/// One flag per pixel, `width × height`, row-major from the bottom row up.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Raster {
    width: usize,
    height: usize,
    cells: Vec<bool>,
}

impl Raster {
    /// A raster with every cell `value`.
    pub fn filled(width: usize, height: usize, value: bool) -> Raster {
        Raster {
            width,
            height,
            cells: vec![value; width * height],
        }
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    /// The index of cell (i, j) in row-major order.
    pub fn index(&self, i: usize, j: usize) -> usize {
        j * self.width + i
    }

    /// Cell (i, j); cells outside the raster read `false`.
    pub fn get(&self, i: isize, j: isize) -> bool {
        if i < 0 || j < 0 || i as usize >= self.width || j as usize >= self.height {
            return false;
        }
        self.cells[self.index(i as usize, j as usize)]
    }

    pub fn at(&self, index: usize) -> bool {
        self.cells[index]
    }

    pub fn set(&mut self, i: usize, j: usize, value: bool) {
        let index = self.index(i, j);
        self.cells[index] = value;
    }

    pub fn set_at(&mut self, index: usize, value: bool) {
        self.cells[index] = value;
    }

    /// How many cells are set.
    pub fn count(&self) -> usize {
        self.cells.iter().filter(|&&c| c).count()
    }

    /// Cells set here and not in `other` (same size).
    pub fn count_not_in(&self, other: &Raster) -> usize {
        self.cells
            .iter()
            .zip(&other.cells)
            .filter(|&(&a, &b)| a && !b)
            .count()
    }
}

#[cfg(test)]
impl Raster {
    /// A raster drawn as text, top row first: `#` set, anything else unset.
    pub fn from_rows(rows: &[&str]) -> Raster {
        let height = rows.len();
        let width = rows.first().map_or(0, |row| row.len());
        let mut raster = Raster::filled(width, height, false);
        for (k, row) in rows.iter().enumerate() {
            for (i, c) in row.chars().enumerate() {
                raster.set(i, height - 1 - k, c == '#');
            }
        }
        raster
    }
}
