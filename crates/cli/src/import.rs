//! `trisearch import MAP`: a ROS map file or a bitmap turned into a world file, written on
//! stdout or to `--out`, after the same validation `trisearch validate` runs; what was
//! kept and dropped goes to stderr.

use std::path::Path;

use trisearch_import::{Bitmap, ImportError, Imported, Options, Scale, json};
use trisearch_world::World;

use crate::args::ImportArgs;
use crate::failure::{Failure, emit};
use crate::validate;

pub fn main(args: &ImportArgs) -> Result<(), Failure> {
    let options = Options {
        from_m: args.from,
        tolerance_m: args.tolerance,
        wall_thicken_m: args.wall_thicken,
    };
    let imported = if is_ros_map(&args.map) {
        refuse_bitmap_flags(args)?;
        trisearch_import::import_ros(&args.map, &options)
    } else {
        let bitmap = bitmap(args)?;
        trisearch_import::import_bitmap(&args.map, &bitmap, &options)
    }
    .map_err(failure)?;
    let settings = args.settings();
    let file = trisearch_import::world_file(&imported, &settings, &default_name(&args.map));
    let source = trisearch_import::source_map(&settings, &args.map.display().to_string());
    let world = World::from_file_with_source(file.clone(), &source).map_err(|diagnostics| {
        Failure::BadInput(format!(
            "{diagnostics}\ntrisearch import: the imported world does not validate; change the flags named above (or the map)"
        ))
    })?;
    let text = json::to_text(&file).map_err(|error| {
        Failure::Failed(format!(
            "trisearch import: cannot write the world file: {error}"
        ))
    })?;
    report(&imported, &world);
    match &args.out {
        Some(path) => std::fs::write(path, text).map_err(|error| {
            Failure::Failed(format!(
                "trisearch import: cannot write {}: {error}",
                path.display()
            ))
        }),
        None => emit(&text),
    }
}

fn is_ros_map(path: &Path) -> bool {
    path.extension()
        .and_then(|ext| ext.to_str())
        .is_some_and(|ext| ext.eq_ignore_ascii_case("yaml") || ext.eq_ignore_ascii_case("yml"))
}

/// A ROS map file gives its own scale and origin; a flag that would say otherwise is a
/// mistake worth naming.
fn refuse_bitmap_flags(args: &ImportArgs) -> Result<(), Failure> {
    let given = [
        ("--resolution", args.resolution.is_some()),
        ("--size", args.size.is_some()),
        ("--origin", args.origin.is_some()),
    ];
    match given.iter().find(|(_, set)| *set) {
        Some((flag, _)) => Err(Failure::BadInput(format!(
            "trisearch import: {flag} is for bitmaps; {} is a ROS map file, whose `resolution` and `origin` keys say where its image lies",
            args.map.display()
        ))),
        None => Ok(()),
    }
}

fn bitmap(args: &ImportArgs) -> Result<Bitmap, Failure> {
    let scale = match (args.resolution, args.size) {
        (Some(side_m), _) => Scale::ResolutionM(side_m),
        (None, Some(size_m)) => Scale::SizeM(size_m),
        (None, None) => {
            return Err(Failure::BadInput(format!(
                "trisearch import: {} is a bitmap, which does not say how large it is: give --resolution METRES (per pixel) or --size W,H (the image's width and height in metres); a ROS map file ends in .yaml",
                args.map.display()
            )));
        }
    };
    Ok(Bitmap {
        scale,
        origin_m: args.origin.unwrap_or([0.0, 0.0]),
    })
}

fn failure(error: ImportError) -> Failure {
    match error {
        ImportError::Input(message) => Failure::BadInput(format!("trisearch import: {message}")),
        internal @ ImportError::Internal(_) => {
            Failure::Failed(format!("trisearch import: {internal}"))
        }
    }
}

/// The map file's name without its extension, or `imported`.
fn default_name(path: &Path) -> String {
    path.file_stem()
        .and_then(|stem| stem.to_str())
        .filter(|stem| !stem.trim().is_empty())
        .unwrap_or("imported")
        .to_owned()
}

/// What was kept, on stderr, and the line `trisearch validate` would print.
fn report(imported: &Imported, world: &World) {
    eprintln!("{}", imported.summary);
    eprintln!("{}", validate::summary(world));
}
