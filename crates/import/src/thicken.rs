//! Wall thickening: the walls as drawn (the occupied pixels' squares) grow by a distance
//! on every side, and every pixel whose centre falls in the grown walls is occupied too.
//! Distances are in metres, so pixels that are not square are handled. An exact distance
//! transform does it in time linear in the pixels whatever the distance: for each column
//! the distance to the nearest occupied pixel in that column, then along each row the
//! lower envelope of parabolas (Felzenszwalb and Huttenlocher, "Distance Transforms of
//! Sampled Functions", 2012), once with every parabola's apex half a pixel to the right
//! of its pixel's centre and once half a pixel to the left: the squared distance from a
//! centre to a pixel's square d pixels away is ((|d| − ½)·side)², which the apex on the
//! near side gives and the far one overestimates.

use crate::raster::Raster;

/// `occupied` grown by `distance_m` (pixels `cell_m` wide and tall). Distance 0 returns
/// the occupied pixels unchanged.
pub fn thicken(occupied: &Raster, cell_m: [f64; 2], distance_m: f64) -> Raster {
    let (width, height) = (occupied.width(), occupied.height());
    let rows_away = column_distances(occupied);
    let mut blocked = Raster::filled(width, height, false);
    // A hair over the distance, so that a centre exactly at it (1.5 pixels of 5 cm
    // against 0.075 m) does not fall either way by rounding.
    let limit_m2 = distance_m * distance_m * (1.0 + 1e-9);
    let mut envelope = Envelope::default();
    let mut column_m2 = vec![0.0; width];
    let mut left_m2 = vec![0.0; width];
    let mut right_m2 = vec![0.0; width];
    for j in 0..height {
        for (i, value) in column_m2.iter_mut().enumerate() {
            *value = match rows_away[occupied.index(i, j)] {
                u32::MAX => f64::INFINITY,
                0 => 0.0,
                rows => ((f64::from(rows) - 0.5) * cell_m[1]).powi(2),
            };
        }
        envelope.distances(&column_m2, 0.5, cell_m[0], &mut left_m2);
        envelope.distances(&column_m2, -0.5, cell_m[0], &mut right_m2);
        for i in 0..width {
            let distance_m2 = column_m2[i].min(left_m2[i]).min(right_m2[i]);
            if distance_m2 <= limit_m2 {
                blocked.set(i, j, true);
            }
        }
    }
    blocked
}

/// For every pixel, how many rows away the nearest occupied pixel of its column is
/// (`u32::MAX`: none in the column).
fn column_distances(occupied: &Raster) -> Vec<u32> {
    let (width, height) = (occupied.width(), occupied.height());
    let mut rows_away = vec![u32::MAX; width * height];
    for i in 0..width {
        let mut last: Option<usize> = None;
        for j in 0..height {
            if occupied.get(i as isize, j as isize) {
                last = Some(j);
            }
            if let Some(at) = last {
                rows_away[occupied.index(i, j)] = (j - at) as u32;
            }
        }
        last = None;
        for j in (0..height).rev() {
            if occupied.get(i as isize, j as isize) {
                last = Some(j);
            }
            if let Some(at) = last {
                let index = occupied.index(i, j);
                rows_away[index] = rows_away[index].min((at - j) as u32);
            }
        }
    }
    rows_away
}

/// Scratch space of the one-dimensional transform, reused row after row.
#[derive(Debug, Default)]
struct Envelope {
    /// Samples whose parabolas form the lower envelope, left to right.
    apexes: Vec<usize>,
    /// Where each of them starts being the lowest, metres.
    starts_m: Vec<f64>,
}

impl Envelope {
    /// out[p] = min over q of ((p − q − shift)·step_m)² + f[q]: parabolas with apexes at
    /// (q + shift)·step_m; infinite where every f is.
    fn distances(&mut self, f: &[f64], shift: f64, step_m: f64, out: &mut [f64]) {
        self.apexes.clear();
        self.starts_m.clear();
        let apex_m = |q: usize| (q as f64 + shift) * step_m;
        let height = |q: usize| f[q] + apex_m(q).powi(2);
        for q in (0..f.len()).filter(|&q| f[q].is_finite()) {
            loop {
                let Some(&last) = self.apexes.last() else {
                    self.apexes.push(q);
                    self.starts_m.push(f64::NEG_INFINITY);
                    break;
                };
                // Where the parabola of q gets below that of `last`.
                let crossing_m = (height(q) - height(last)) / (2.0 * (apex_m(q) - apex_m(last)));
                if crossing_m <= self.starts_m[self.starts_m.len() - 1] {
                    self.apexes.pop();
                    self.starts_m.pop();
                } else {
                    self.apexes.push(q);
                    self.starts_m.push(crossing_m);
                    break;
                }
            }
        }
        if self.apexes.is_empty() {
            out.fill(f64::INFINITY);
            return;
        }
        let mut k = 0;
        for (p, value) in out.iter_mut().enumerate() {
            let x_m = p as f64 * step_m;
            while k + 1 < self.apexes.len() && self.starts_m[k + 1] < x_m {
                k += 1;
            }
            let q = self.apexes[k];
            *value = (x_m - apex_m(q)).powi(2) + f[q];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn single(width: usize, height: usize, at: (usize, usize)) -> Raster {
        let mut raster = Raster::filled(width, height, false);
        raster.set(at.0, at.1, true);
        raster
    }

    /// The grown walls, by brute force: a centre within the distance of an occupied
    /// pixel's square.
    fn brute(occupied: &Raster, cell_m: [f64; 2], radius_m: f64) -> Raster {
        let (w, h) = (occupied.width(), occupied.height());
        let mut out = Raster::filled(w, h, false);
        for j in 0..h {
            for i in 0..w {
                let near = (0..h).any(|b| {
                    (0..w).any(|a| {
                        occupied.get(a as isize, b as isize) && {
                            let gap = |d: f64| (d.abs() - 0.5).max(0.0);
                            let dx = gap(a as f64 - i as f64) * cell_m[0];
                            let dy = gap(b as f64 - j as f64) * cell_m[1];
                            dx * dx + dy * dy <= radius_m * radius_m * (1.0 + 1e-9)
                        }
                    })
                });
                out.set(i, j, near);
            }
        }
        out
    }

    #[test]
    fn a_pixel_grows_by_the_distance_from_its_edges() {
        let occupied = single(9, 9, (4, 4));
        // 5 cm pixels: a centre 1 pixel away is 2.5 cm from the square, diagonally
        // 3.5 cm, 2 pixels away 7.5 cm.
        assert_eq!(thicken(&occupied, [0.05, 0.05], 0.02).count(), 1);
        assert_eq!(thicken(&occupied, [0.05, 0.05], 0.07).count(), 9);
        // 8 cm also takes (2, 0) and (2, 1) at 7.9 cm but not (2, 2) at 10.6 cm.
        assert_eq!(thicken(&occupied, [0.05, 0.05], 0.08).count(), 21);
        assert_eq!(thicken(&occupied, [0.05, 0.05], 0.0).count(), 1);
    }

    #[test]
    fn matches_brute_force_on_scattered_walls_and_stretched_pixels() {
        let mut occupied = Raster::filled(23, 17, false);
        for (i, j) in [(0, 0), (5, 3), (6, 3), (12, 9), (22, 16), (3, 14), (17, 2)] {
            occupied.set(i, j, true);
        }
        for (cell_m, radius_m) in [
            ([0.05, 0.05], 0.12),
            ([0.037, 0.041], 0.1),
            ([0.1, 0.03], 0.2),
        ] {
            assert_eq!(
                thicken(&occupied, cell_m, radius_m),
                brute(&occupied, cell_m, radius_m),
                "cell {cell_m:?}, radius {radius_m}"
            );
        }
    }

    #[test]
    fn nothing_occupied_stays_free() {
        let occupied = Raster::filled(4, 3, false);
        assert_eq!(thicken(&occupied, [0.05, 0.05], 1.0).count(), 0);
    }
}
