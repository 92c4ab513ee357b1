//! The import itself, once the image is read and placed: occupied pixels → thickened walls
//! → the kept free component without saddles → traced contours in metres → simplified
//! rings that are still simple and apart → the summary.

use trisearch_world::Point;
use trisearch_world::geometry::signed_area;
use trisearch_world::limits::{MAX_OBSTACLES, MAX_POLYGON_VERTICES, MAX_TOTAL_VERTICES};

use crate::components::{Components, remove_saddles};
use crate::contour::{self, Ring};
use crate::error::ImportError;
use crate::frame::Frame;
use crate::raster::Raster;
use crate::repair::simplify_keeping_topology;
use crate::summary::Summary;
use crate::thicken::thicken;
use crate::{Imported, Options};

/// A map ready to import: its occupied pixels and where they lie.
#[derive(Debug)]
pub struct Map {
    /// The map file as given (YAML or image), for messages.
    pub source: String,
    pub occupied: Raster,
    pub frame: Frame,
    pub ignored_keys: Vec<String>,
}

pub fn import(map: &Map, options: &Options) -> Result<Imported, ImportError> {
    let blocked = thicken(&map.occupied, map.frame.cell_m, options.wall_thicken_m);
    let free = inverted(&blocked);
    let seed = seed_cell(map, &blocked, options)?;
    let (kept, components, saddle_pixels) = kept_component(map, &free, seed)?;
    let contours = contour::trace(&kept)?;
    let decimals = map.frame.decimals();
    let to_metres = |ring: &Ring| -> Vec<Point> {
        ring.iter()
            .map(|&(i, j)| map.frame.corner(f64::from(i), f64::from(j), decimals))
            .collect()
    };
    let mut traced = vec![to_metres(&contours.outer)];
    traced.extend(contours.holes.iter().map(to_metres));
    let simplified = simplify_keeping_topology(&traced, options.tolerance_m)?;
    check_limits(map, options, &simplified.rings)?;
    let pixel_m2 = map.frame.cell_m[0] * map.frame.cell_m[1];
    let area = |pixels: usize| pixels as f64 * pixel_m2;
    let mut rings = simplified.rings;
    let region = rings.remove(0);
    let free_area_m2 =
        signed_area(&region).abs() - rings.iter().map(|r| signed_area(r).abs()).sum::<f64>();
    let summary = Summary {
        source: map.source.clone(),
        width_px: map.occupied.width(),
        height_px: map.occupied.height(),
        cell_m: map.frame.cell_m,
        tolerance_m: options.tolerance_m,
        wall_thicken_m: options.wall_thicken_m,
        free_pixels_area_m2: area(
            map.occupied.width() * map.occupied.height() - map.occupied.count(),
        ),
        thickened_area_m2: area(blocked.count_not_in(&map.occupied)),
        dropped_components: components - 1,
        dropped_area_m2: area(free.count() - kept.count() - saddle_pixels),
        saddle_pixels,
        kept_pixels_area_m2: area(kept.count()),
        free_area_m2,
        islands: rings.len(),
        vertices_traced: traced.iter().map(Vec::len).sum(),
        vertices_kept: region.len() + rings.iter().map(Vec::len).sum::<usize>(),
        rings_tightened: simplified.tightened,
        ignored_keys: map.ignored_keys.clone(),
    };
    Ok(Imported {
        region,
        islands: rings,
        summary,
    })
}

fn inverted(raster: &Raster) -> Raster {
    let mut out = Raster::filled(raster.width(), raster.height(), false);
    for index in 0..raster.width() * raster.height() {
        out.set_at(index, !raster.at(index));
    }
    out
}

/// The pixel of `--from`, checked to be on the map and free after thickening.
fn seed_cell(map: &Map, blocked: &Raster, options: &Options) -> Result<Option<usize>, ImportError> {
    let Some(from) = options.from_m else {
        return Ok(None);
    };
    let (width, height) = (blocked.width(), blocked.height());
    let flag = format!("--from {},{}", from[0], from[1]);
    let Some((i, j)) = map.frame.cell_of(from, width, height) else {
        return Err(ImportError::input(format!(
            "{flag}: the point is outside the map {}, which covers {}",
            map.source,
            map.frame.extent_text(width, height)
        )));
    };
    let index = blocked.index(i, j);
    if map.occupied.at(index) {
        return Err(ImportError::input(format!(
            "{flag}: the point is in an occupied pixel of {} (column {i}, row {} from the top; occupied or unknown); give a point in free space",
            map.source,
            height - 1 - j
        )));
    }
    if blocked.at(index) {
        return Err(ImportError::input(format!(
            "{flag}: the point is within {} m of a wall of {} (the walls are thickened by --wall-thicken); give a point farther from the walls",
            options.wall_thicken_m, map.source
        )));
    }
    Ok(Some(index))
}

/// The free component to keep, with saddles removed, the number of free components, and
/// the pixels removed at saddles.
fn kept_component(
    map: &Map,
    free: &Raster,
    seed: Option<usize>,
) -> Result<(Raster, usize, usize), ImportError> {
    let components = Components::of(free);
    let count = components.count();
    let pick = |components: &Components| match seed {
        Some(index) => components.label_at(index),
        None => components.largest(),
    };
    let Some(label) = pick(&components) else {
        return Err(ImportError::input(format!(
            "{}: no free pixel is left (after thickening the walls by --wall-thicken); check the thresholds, or give a smaller --wall-thicken",
            map.source
        )));
    };
    let mut kept = components.mask(label, free);
    let mut saddles = 0;
    loop {
        let removed = remove_saddles(&mut kept, seed);
        if removed == 0 {
            return Ok((kept, count, saddles));
        }
        saddles += removed;
        // Removing a pixel may have split the component: keep the right part again.
        let parts = Components::of(&kept);
        let label = pick(&parts)
            .ok_or_else(|| ImportError::Internal("saddle removal left no free pixel".into()))?;
        let before = kept.count();
        kept = parts.mask(label, &kept);
        saddles += before - kept.count();
    }
}

/// The world format's limits on vertices and obstacles, with what to change.
fn check_limits(map: &Map, options: &Options, rings: &[Vec<Point>]) -> Result<(), ImportError> {
    let hint = format!(
        "a larger --tolerance (now {} m) keeps fewer vertices",
        options.tolerance_m
    );
    if let Some(ring) = rings.iter().find(|r| r.len() > MAX_POLYGON_VERTICES) {
        return Err(ImportError::input(format!(
            "{}: a simplified contour has {} vertices, more than the {MAX_POLYGON_VERTICES} a world-file polygon may have; {hint}",
            map.source,
            ring.len()
        )));
    }
    let total: usize = rings.iter().map(Vec::len).sum();
    if total > MAX_TOTAL_VERTICES {
        return Err(ImportError::input(format!(
            "{}: the simplified contours have {total} vertices in all, more than the {MAX_TOTAL_VERTICES} a world file may have; {hint}",
            map.source
        )));
    }
    if rings.len() - 1 > MAX_OBSTACLES {
        return Err(ImportError::input(format!(
            "{}: the kept free space holds {} islands, more than the {MAX_OBSTACLES} obstacles a world file may have; clean specks from the map, or keep another part with --from",
            map.source,
            rings.len() - 1
        )));
    }
    Ok(())
}
