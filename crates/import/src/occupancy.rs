//! From an image file to occupied pixels: PNG or PNM (PGM, PPM, PBM) only, bounded in
//! size, read with ROS map_server's thresholds or Stage's rule.

use std::path::Path;

use image::{DynamicImage, ImageReader, Limits};

use crate::error::ImportError;
use crate::raster::Raster;

/// Largest image read, pixels (4096 × 4096): a 205 m square at 5 cm. The importer keeps
/// a few bytes per pixel, and this bounds its memory to a few hundred MiB.
pub const MAX_PIXELS: u64 = 1 << 24;

/// Which pixels are occupied.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// ROS map_server (`trinary` and `scale` modes): the grey level v (the mean of the
    /// colour channels, 0 … 255, reversed when `negate`) gives p = (255 − v) / 255;
    /// p > `occupied_thresh` is occupied, p < `free_thresh` is free, anything between is
    /// unknown. Unknown counts as occupied here, so `free_thresh` alone decides.
    Ros { free_thresh: f64, negate: bool },
    /// Stage's bitmaps: a pixel whose first channel is above 127 is free, any darker one is
    /// a wall (Stage's `polys_from_image_file`, threshold 127).
    Stage,
}

impl Rule {
    fn occupied(&self, channels: &[u8]) -> bool {
        match *self {
            Rule::Stage => channels[0] <= 127,
            Rule::Ros {
                free_thresh,
                negate,
            } => {
                let sum: f64 = channels.iter().map(|&c| f64::from(c)).sum();
                let mean = sum / channels.len() as f64;
                let grey = if negate { 255.0 - mean } else { mean };
                // Occupied (p > occupied_thresh) and unknown (between) both block.
                (255.0 - grey) / 255.0 >= free_thresh
            }
        }
    }
}

/// Reads `path` as a PNG or PNM image, refusing other formats and images over
/// [`MAX_PIXELS`].
pub fn read_image(path: &Path) -> Result<DynamicImage, ImportError> {
    let name = path.display();
    let reader = ImageReader::open(path)
        .map_err(|error| ImportError::input(format!("{name}: cannot read the image: {error}")))?
        .with_guessed_format()
        .map_err(|error| ImportError::input(format!("{name}: cannot read the image: {error}")))?;
    let format_ok = matches!(
        reader.format(),
        Some(image::ImageFormat::Png | image::ImageFormat::Pnm)
    );
    if !format_ok {
        return Err(ImportError::input(format!(
            "{name}: not a PNG or PNM (PGM, PPM, PBM) image; those are the formats the importer reads"
        )));
    }
    let mut reader = reader;
    let mut limits = Limits::default();
    limits.max_alloc = Some(MAX_PIXELS * 8);
    reader.limits(limits);
    let image = reader.decode().map_err(|error| {
        ImportError::input(format!(
            "{name}: cannot decode the image (the importer reads PNG and PNM): {error}"
        ))
    })?;
    let pixels = u64::from(image.width()) * u64::from(image.height());
    if pixels == 0 {
        return Err(ImportError::input(format!(
            "{name}: the image has no pixels"
        )));
    }
    if pixels > MAX_PIXELS {
        return Err(ImportError::input(format!(
            "{name}: {} × {} pixels is more than the {MAX_PIXELS} the importer reads; crop or scale the map down",
            image.width(),
            image.height()
        )));
    }
    Ok(image)
}

/// The occupied pixels of `image` under `rule`, bottom row first.
pub fn occupied(image: &DynamicImage, rule: Rule) -> Raster {
    let (width, height) = (image.width() as usize, image.height() as usize);
    let mut raster = Raster::filled(width, height, false);
    // Alpha is ignored, as map_server's trinary mode and Stage ignore it.
    if image.color().has_color() {
        let rgb = image.to_rgb8();
        for (x, y, pixel) in rgb.enumerate_pixels() {
            raster.set(x as usize, height - 1 - y as usize, rule.occupied(&pixel.0));
        }
    } else {
        let grey = image.to_luma8();
        for (x, y, pixel) in grey.enumerate_pixels() {
            raster.set(x as usize, height - 1 - y as usize, rule.occupied(&pixel.0));
        }
    }
    raster
}
