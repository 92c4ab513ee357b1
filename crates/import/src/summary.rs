//! What an import kept and dropped, for the lines it prints on stderr.

use std::fmt;

use crate::frame::round;

/// Areas in m², counts of pixels converted with the pixel's area.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// The map file (the YAML or the image) as given.
    pub source: String,
    pub width_px: usize,
    pub height_px: usize,
    /// One pixel's width and height, metres.
    pub cell_m: [f64; 2],
    pub tolerance_m: f64,
    pub wall_thicken_m: f64,
    /// Area of the free pixels before thickening (ROS: below `free_thresh`).
    pub free_pixels_area_m2: f64,
    /// Free pixels that the thickening of the walls turned into wall.
    pub thickened_area_m2: f64,
    /// Free components left out (not connected to the one kept) and their area.
    pub dropped_components: usize,
    pub dropped_area_m2: f64,
    /// Pixels left out so that no two parts of the boundary touch at a corner, with any
    /// part of the component they cut off.
    pub saddle_pixels: usize,
    /// Area of the kept pixels, and of the simplified region minus its islands.
    pub kept_pixels_area_m2: f64,
    pub free_area_m2: f64,
    pub islands: usize,
    /// Corners of the traced contours, and vertices after simplification.
    pub vertices_traced: usize,
    pub vertices_kept: usize,
    /// Rings simplified with less than the tolerance so that they stay simple and apart.
    pub rings_tightened: usize,
    /// Keys of a ROS map file that were not used.
    pub ignored_keys: Vec<String>,
}

impl fmt::Display for Summary {
    /// A few lines, for stderr.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "imported {}: {} × {} pixels of {} × {} m",
            self.source,
            self.width_px,
            self.height_px,
            round(self.cell_m[0], 6),
            round(self.cell_m[1], 6)
        )?;
        writeln!(
            f,
            "  free pixels {:.2} m²; walls thickened by {} m took {:.2} m²; {} other free component(s) dropped ({:.2} m²); {} saddle pixel(s) dropped",
            self.free_pixels_area_m2,
            self.wall_thicken_m,
            self.thickened_area_m2,
            self.dropped_components,
            self.dropped_area_m2,
            self.saddle_pixels
        )?;
        writeln!(
            f,
            "  kept free area {:.2} m² of pixels, {:.2} m² after simplification; region and {} island(s)",
            self.kept_pixels_area_m2, self.free_area_m2, self.islands
        )?;
        write!(
            f,
            "  vertices {} traced, {} after simplification to {} m ({} ring(s) simplified less to stay simple)",
            self.vertices_traced, self.vertices_kept, self.tolerance_m, self.rings_tightened
        )?;
        if !self.ignored_keys.is_empty() {
            write!(
                f,
                "\n  ignored keys of the map file: {}",
                self.ignored_keys.join(", ")
            )?;
        }
        Ok(())
    }
}
