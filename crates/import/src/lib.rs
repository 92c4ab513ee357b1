//! `trisearch import`: occupancy maps turned into world files (format v1). A map is a ROS
//! map_server YAML file with its image, or a bitmap (PNG or PNM) with a scale, dark
//! pixels walls as Stage reads them. The free space connected to a chosen point (or the
//! largest) becomes the region, the islands in it the obstacles; walls are thickened
//! first, contours are traced along pixel edges and simplified by Douglas–Peucker to a
//! tolerance, and every polygon is checked simple and apart from the others.
//! docs/world-format.md ("Importing maps") describes the commands and the algorithms.

mod components;
mod contour;
mod crossings;
mod error;
mod frame;
pub mod json;
mod occupancy;
mod pipeline;
mod raster;
mod repair;
mod ros;
mod simplify;
mod summary;
mod thicken;
pub mod world;
mod yaml_tree;

use std::path::Path;

use trisearch_world::Point;

pub use error::ImportError;
pub use occupancy::MAX_PIXELS;
pub use summary::Summary;
pub use world::{Settings, source_map, world_file};

use crate::frame::Frame;
use crate::occupancy::Rule;
use crate::pipeline::Map;

/// Douglas–Peucker tolerance unless `--tolerance` says otherwise, metres.
pub const DEFAULT_TOLERANCE_M: f64 = 0.05;
/// How far walls grow unless `--wall-thicken` says otherwise, metres.
pub const DEFAULT_WALL_THICKEN_M: f64 = 0.07;
/// Largest `--tolerance` and `--wall-thicken`, metres.
pub const MAX_LENGTH_M: f64 = 10.0;
/// Largest pixel, metres: with at most 4096 pixels a side and an origin within ±10⁵ m,
/// every vertex stays within the world format's ±10⁶ m.
pub const MAX_PIXEL_M: f64 = 100.0;

/// How to import, whatever the map.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// `--from X,Y`: keep the free space connected to this point; `None`: the largest
    /// free component.
    pub from_m: Option<[f64; 2]>,
    /// `--tolerance`: how far (metres) a simplified contour may pass from the traced one.
    pub tolerance_m: f64,
    /// `--wall-thicken`: the occupied pixels' squares grow by this distance (metres) on
    /// every side, and every pixel whose centre falls in them is occupied too.
    pub wall_thicken_m: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            from_m: None,
            tolerance_m: DEFAULT_TOLERANCE_M,
            wall_thicken_m: DEFAULT_WALL_THICKEN_M,
        }
    }
}

/// The scale of a bitmap: square pixels of a side, or the whole image stretched to a
/// width and height (as Stage stretches a bitmap to its model's `size`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// `--resolution`: metres per pixel.
    ResolutionM(f64),
    /// `--size W,H`: the image's width and height in metres.
    SizeM([f64; 2]),
}

/// Where a bitmap lies: its scale, and `--origin`, the lower-left corner in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bitmap {
    pub scale: Scale,
    pub origin_m: [f64; 2],
}

/// What an import made: the region (counter-clockwise), the islands in it, and what was
/// kept and dropped.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    pub region: Vec<Point>,
    pub islands: Vec<Vec<Point>>,
    pub summary: Summary,
}

/// Imports the ROS map file at `yaml`.
pub fn import_ros(yaml: &Path, options: &Options) -> Result<Imported, ImportError> {
    check_options(options)?;
    let map_file = ros::read(yaml)?;
    let image = occupancy::read_image(&map_file.image).map_err(|error| match error {
        ImportError::Input(message) => ImportError::input(format!(
            "{message} (the image named by `image` in {})",
            yaml.display()
        )),
        internal => internal,
    })?;
    let frame = map_file.frame();
    let image_pixel_m = frame.cell_m[0];
    if image_pixel_m > MAX_PIXEL_M {
        return Err(ImportError::input(format!(
            "{}: resolution {image_pixel_m} m per pixel is more than the {MAX_PIXEL_M} m allowed",
            yaml.display()
        )));
    }
    let map = Map {
        source: yaml.display().to_string(),
        occupied: occupancy::occupied(&image, map_file.rule()),
        frame,
        ignored_keys: map_file.ignored_keys.clone(),
    };
    pipeline::import(&map, options)
}

/// Imports the bitmap at `path`, placed by `bitmap`.
pub fn import_bitmap(
    path: &Path,
    bitmap: &Bitmap,
    options: &Options,
) -> Result<Imported, ImportError> {
    check_options(options)?;
    check_bitmap(bitmap)?;
    let image = occupancy::read_image(path)?;
    let cell_m = match bitmap.scale {
        Scale::ResolutionM(side_m) => [side_m, side_m],
        Scale::SizeM([width_m, height_m]) => [
            width_m / f64::from(image.width()),
            height_m / f64::from(image.height()),
        ],
    };
    let map = Map {
        source: path.display().to_string(),
        occupied: occupancy::occupied(&image, Rule::Stage),
        frame: Frame {
            origin_m: bitmap.origin_m,
            yaw_rad: 0.0,
            cell_m,
        },
        ignored_keys: Vec::new(),
    };
    pipeline::import(&map, options)
}

fn check_options(options: &Options) -> Result<(), ImportError> {
    for (flag, value) in [
        ("--tolerance", options.tolerance_m),
        ("--wall-thicken", options.wall_thicken_m),
    ] {
        if !(value.is_finite() && (0.0..=MAX_LENGTH_M).contains(&value)) {
            return Err(ImportError::input(format!(
                "{flag} {value}: expected a length in metres from 0 to {MAX_LENGTH_M}"
            )));
        }
    }
    if let Some([x, y]) = options.from_m
        && !(x.is_finite() && y.is_finite())
    {
        return Err(ImportError::input(format!(
            "--from {x},{y}: expected two finite numbers X,Y in metres"
        )));
    }
    Ok(())
}

fn check_bitmap(bitmap: &Bitmap) -> Result<(), ImportError> {
    let [x, y] = bitmap.origin_m;
    if !(x.abs() <= ros::MAX_ORIGIN && y.abs() <= ros::MAX_ORIGIN) {
        return Err(ImportError::input(format!(
            "--origin {x},{y}: expected two numbers X,Y in metres within ±{}",
            ros::MAX_ORIGIN
        )));
    }
    match bitmap.scale {
        Scale::ResolutionM(side_m) if !(side_m > 0.0 && side_m <= MAX_PIXEL_M) => {
            Err(ImportError::input(format!(
                "--resolution {side_m}: expected metres per pixel, a number > 0 and ≤ {MAX_PIXEL_M}"
            )))
        }
        Scale::SizeM([w, h]) if !(w > 0.0 && h > 0.0 && w.max(h) <= MAX_PIXEL_M * 4096.0) => {
            Err(ImportError::input(format!(
                "--size {w},{h}: expected the image's width and height in metres, numbers > 0 and ≤ {}",
                MAX_PIXEL_M * 4096.0
            )))
        }
        _ => Ok(()),
    }
}
