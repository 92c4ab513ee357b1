//! Connected free space: 4-connected components of free pixels (a robot cannot slip
//! between two walls that touch at a corner), the one to keep, and the removal of saddle
//! pixels, so that the kept component's boundary never touches itself.

use crate::raster::Raster;

/// The 4-connected components of the set cells of a raster.
#[derive(Debug)]
pub struct Components {
    /// Per cell: 0 for an unset cell, else the component's number (from 1), numbered in
    /// the order their first cells come bottom row first.
    labels: Vec<u32>,
    /// Cells in component k at index k − 1.
    sizes: Vec<usize>,
}

impl Components {
    pub fn of(free: &Raster) -> Components {
        let (width, height) = (free.width(), free.height());
        let mut labels = vec![0u32; width * height];
        let mut sizes = Vec::new();
        let mut stack = Vec::new();
        for start in 0..labels.len() {
            if !free.at(start) || labels[start] != 0 {
                continue;
            }
            let label = sizes.len() as u32 + 1;
            labels[start] = label;
            stack.push(start);
            let mut size = 0;
            while let Some(cell) = stack.pop() {
                size += 1;
                let (i, j) = ((cell % width) as isize, (cell / width) as isize);
                for (a, b) in [(i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)] {
                    if free.get(a, b) {
                        let next = free.index(a as usize, b as usize);
                        if labels[next] == 0 {
                            labels[next] = label;
                            stack.push(next);
                        }
                    }
                }
            }
            sizes.push(size);
        }
        Components { labels, sizes }
    }

    pub fn count(&self) -> usize {
        self.sizes.len()
    }

    /// The component of cell `index`, if it is set.
    pub fn label_at(&self, index: usize) -> Option<u32> {
        match self.labels[index] {
            0 => None,
            label => Some(label),
        }
    }

    /// The largest component (the first of equals), if there is any.
    pub fn largest(&self) -> Option<u32> {
        let mut best: Option<(usize, u32)> = None;
        for (k, &size) in self.sizes.iter().enumerate() {
            if best.is_none_or(|(most, _)| size > most) {
                best = Some((size, k as u32 + 1));
            }
        }
        best.map(|(_, label)| label)
    }

    /// The cells of component `label` as a raster like `like`.
    pub fn mask(&self, label: u32, like: &Raster) -> Raster {
        let mut mask = Raster::filled(like.width(), like.height(), false);
        for (index, &l) in self.labels.iter().enumerate() {
            if l == label {
                mask.set_at(index, true);
            }
        }
        mask
    }
}

/// Unsets one pixel of every saddle of `kept` (a 2 × 2 block whose two set pixels touch
/// only at the centre corner), never the pixel `keep`, until none is left; returns how
/// many were unset. Without saddles every corner of the boundary is passed once, so the
/// traced contours are simple and apart from each other.
pub fn remove_saddles(kept: &mut Raster, keep: Option<usize>) -> usize {
    let mut removed = 0;
    loop {
        let before = removed;
        for j in 0..kept.height().saturating_sub(1) {
            for i in 0..kept.width().saturating_sub(1) {
                if let Some(cell) = saddle_pixel(kept, i, j, keep) {
                    kept.set_at(cell, false);
                    removed += 1;
                }
            }
        }
        if removed == before {
            return removed;
        }
    }
}

/// The pixel to unset if the block with lower-left pixel (i, j) is a saddle.
fn saddle_pixel(kept: &Raster, i: usize, j: usize, keep: Option<usize>) -> Option<usize> {
    let (a, b) = (i as isize, j as isize);
    let lower_left = kept.get(a, b);
    let lower_right = kept.get(a + 1, b);
    let upper_left = kept.get(a, b + 1);
    let upper_right = kept.get(a + 1, b + 1);
    let pair = if lower_left && upper_right && !lower_right && !upper_left {
        [kept.index(i, j), kept.index(i + 1, j + 1)]
    } else if lower_right && upper_left && !lower_left && !upper_right {
        [kept.index(i + 1, j), kept.index(i, j + 1)]
    } else {
        return None;
    };
    Some(if keep == Some(pair[0]) {
        pair[1]
    } else {
        pair[0]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corner_contact_does_not_connect() {
        let free = Raster::from_rows(&["##..", "##..", "..##", "..##"]);
        let components = Components::of(&free);
        assert_eq!(components.count(), 2);
    }

    #[test]
    fn the_largest_component_is_picked() {
        let free = Raster::from_rows(&["#.###", "#.###", "..###"]);
        let components = Components::of(&free);
        let largest = components.largest().expect("a component");
        assert_eq!(components.mask(largest, &free).count(), 9);
    }

    #[test]
    fn saddles_lose_one_pixel_and_never_the_kept_one() {
        // (3, 1) and (2, 2) touch only at a corner.
        let rows = ["###.", "##.#", "...."];
        let mut kept = Raster::from_rows(&rows);
        assert_eq!(remove_saddles(&mut kept, None), 1);
        assert!(!kept.get(3, 1) && kept.get(2, 2));
        let mut kept = Raster::from_rows(&rows);
        let protect = kept.index(3, 1);
        assert_eq!(remove_saddles(&mut kept, Some(protect)), 1);
        assert!(
            kept.get(3, 1) && !kept.get(2, 2),
            "the protected pixel stays"
        );
    }
}
