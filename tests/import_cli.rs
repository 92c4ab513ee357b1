//! `trisearch import` through the built binary: shipped worlds rasterised to bitmaps come
//! back with their free area within a bound derived from the resolution and the
//! tolerance, and run; a hand-made ROS map (PGM + YAML, origin offset, negate, thresholds,
//! yaw) lands where its YAML says; bad maps and flags exit 2 with a message naming the
//! file or flag.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Output;

use e2e_support::{run_trisearch, shipped_worlds_dir};
use trisearch_world::geometry::edges;
use trisearch_world::{Obstacle, Point, World};

/// A fresh scratch folder for one test.
fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trisearch-import-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn import(args: &[&str]) -> Output {
    let mut full = vec!["import"];
    full.extend_from_slice(args);
    run_trisearch(&full)
}

fn path_str(path: &Path) -> &str {
    path.to_str()
        .unwrap_or_else(|| panic!("non-UTF-8 path {}", path.display()))
}

/// Rasterises `world` at `resolution_m` with a margin of walls around it: a pixel is free
/// (white) when its centre is in the free space. Returns the image's lower-left corner
/// and how many pixels are free.
fn rasterise(world: &World, resolution_m: f64, png: &Path) -> ([f64; 2], usize) {
    let (min, max) = world.region.bounding_box();
    let margin_m = 0.5;
    let origin = [min.x - margin_m, min.y - margin_m];
    let width = ((max.x - min.x + 2.0 * margin_m) / resolution_m).ceil() as u32;
    let height = ((max.y - min.y + 2.0 * margin_m) / resolution_m).ceil() as u32;
    let mut free = 0;
    let image = image::GrayImage::from_fn(width, height, |x, y| {
        let centre = Point::new(
            origin[0] + (f64::from(x) + 0.5) * resolution_m,
            origin[1] + (f64::from(height - 1 - y) + 0.5) * resolution_m,
        );
        if world.contains(centre) {
            free += 1;
            image::Luma([255])
        } else {
            image::Luma([0])
        }
    });
    image
        .save(png)
        .unwrap_or_else(|e| panic!("{}: {e}", png.display()));
    (origin, free)
}

/// Total boundary length (m) and vertex count (circles count as one) of a world.
fn boundary(world: &World) -> (f64, usize) {
    let length = |vertices: &[Point]| edges(vertices).map(|(a, b)| (b - a).norm()).sum::<f64>();
    let mut perimeter_m = length(&world.region.vertices);
    let mut vertices = world.region.vertices.len();
    for obstacle in &world.obstacles {
        match obstacle {
            Obstacle::Polygon(polygon) => {
                perimeter_m += length(&polygon.vertices);
                vertices += polygon.vertices.len();
            }
            Obstacle::Circle { radius_m, .. } => {
                perimeter_m += 2.0 * PI * radius_m;
                vertices += 1;
            }
        }
    }
    (perimeter_m, vertices)
}

fn polygon_vertices(world: &World) -> Vec<Point> {
    let mut vertices = world.region.vertices.clone();
    for obstacle in &world.obstacles {
        if let Obstacle::Polygon(polygon) = obstacle {
            vertices.extend(&polygon.vertices);
        }
    }
    vertices
}

/// The number after `label` in `text` (`kept free area 527.10 m²` → 527.1).
fn number_after(text: &str, label: &str) -> f64 {
    let start = text
        .find(label)
        .unwrap_or_else(|| panic!("no `{label}` in:\n{text}"))
        + label.len();
    let digits: String = text[start..]
        .trim_start()
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    digits
        .parse()
        .unwrap_or_else(|_| panic!("no number after `{label}` in:\n{text}"))
}

/// The bound of a round trip. Rasterising by pixel centres misclassifies only points
/// within half a pixel diagonal w = res/√2 of the boundary: at most the area of that
/// tube, 2·w·P + n·π·w² (P the original boundary's length, n its vertices). The traced
/// contour encloses exactly the free pixels. Douglas–Peucker keeps every traced point
/// within ε of the simplified contour, and what lies between the two is in the ε-tube of
/// the simplified one: at most 2·ε·P' + n'·π·ε² (P', n' of the simplified boundary).
/// (Measured: paper-obstacles off by 0.15 m² of 522.2 against a bound of 24.8 m²,
/// room-corridor by < 0.001 m² against 9.0 m².) The vertices are also checked, tightly:
/// none may be farther than w from the original boundary.
fn round_trip(world_name: &str, resolution_m: f64, tolerance_m: f64) {
    let dir = scratch(world_name);
    let original = trisearch_world::load(shipped_worlds_dir().join(format!("{world_name}.json")))
        .unwrap_or_else(|d| panic!("{d}"));
    let png = dir.join(format!("{world_name}.png"));
    let out = dir.join(format!("{world_name}-imported.json"));
    let (origin, free_pixels) = rasterise(&original, resolution_m, &png);
    let (resolution, tolerance) = (resolution_m.to_string(), tolerance_m.to_string());
    let origin_flag = format!("{},{}", origin[0], origin[1]);
    let output = import(&[
        path_str(&png),
        "--resolution",
        &resolution,
        "--origin",
        &origin_flag,
        "--tolerance",
        &tolerance,
        "--wall-thicken",
        "0",
        "--out",
        path_str(&out),
    ]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{stderr}");
    let imported = trisearch_world::load(&out).unwrap_or_else(|d| panic!("{d}"));

    // The traced contour is the free pixels exactly.
    let pixel_area_m2 = free_pixels as f64 * resolution_m * resolution_m;
    let traced_m2 = number_after(&stderr, "kept free area");
    assert!(
        (traced_m2 - pixel_area_m2).abs() < 0.01,
        "{traced_m2} vs {pixel_area_m2}:\n{stderr}"
    );

    check_area_and_vertices(world_name, &original, &imported, resolution_m, tolerance_m);
    assert_eq!(
        imported.obstacles.len(),
        original.obstacles.len(),
        "{stderr}"
    );
    check_validates_and_runs(&out);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The free area within the bound above, and every vertex within w of the original
/// boundary.
fn check_area_and_vertices(
    world_name: &str,
    original: &World,
    imported: &World,
    resolution_m: f64,
    tolerance_m: f64,
) {
    let (perimeter_m, vertices) = boundary(original);
    let (simplified_perimeter_m, simplified_vertices) = boundary(imported);
    let w = resolution_m / 2f64.sqrt();
    let bound_m2 = 2.0 * w * perimeter_m
        + vertices as f64 * PI * w * w
        + 2.0 * tolerance_m * simplified_perimeter_m
        + simplified_vertices as f64 * PI * tolerance_m * tolerance_m;
    let error_m2 = (imported.free_area_m2() - original.free_area_m2()).abs();
    eprintln!(
        "{world_name}: free area {:.3} m² imported vs {:.3} m² off by {error_m2:.3} m², bound {bound_m2:.3} m²",
        imported.free_area_m2(),
        original.free_area_m2()
    );
    assert!(
        error_m2 <= bound_m2,
        "{world_name}: free area {} m² imported vs {} m², off by {error_m2} > {bound_m2}",
        imported.free_area_m2(),
        original.free_area_m2()
    );
    // Every traced corner is a corner of a free pixel next to a blocked one, whose centres
    // lie on either side of the original boundary within w of the corner; simplification
    // only drops corners, and rounding to 1 mm moves them by < 1 mm.
    for p in polygon_vertices(imported) {
        let distance_m = original.boundary_distance(p);
        assert!(
            distance_m <= w + 1e-3,
            "{world_name}: vertex {p:?} is {distance_m} m from the original boundary"
        );
    }
}

/// `trisearch validate` accepts the file and a 5 s `trisearch run` on it runs 5 s.
fn check_validates_and_runs(out: &Path) {
    let validated = run_trisearch(["validate", path_str(out)]);
    assert_eq!(
        validated.status.code(),
        Some(0),
        "{}",
        text(&validated.stderr)
    );
    let run = run_trisearch(["run", path_str(out), "--time-limit", "5", "--json"]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&run.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", text(&run.stdout)));
    assert_eq!(summary["sim_time_s"].as_f64(), Some(5.0), "{summary}");
}

#[test]
fn paper_obstacles_comes_back_from_a_bitmap_with_its_free_area() {
    round_trip("paper-obstacles", 0.05, 0.05);
}

#[test]
fn room_corridor_comes_back_from_a_bitmap_with_its_corridor() {
    round_trip("room-corridor", 0.05, 0.05);
}

/// A PGM (P5) image from rows of grey levels, top row first.
fn write_pgm(path: &Path, rows: &[Vec<u8>]) {
    let (width, height) = (rows[0].len(), rows.len());
    let mut bytes = format!("P5\n{width} {height}\n255\n").into_bytes();
    for row in rows {
        bytes.extend(row);
    }
    std::fs::write(path, bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
}

/// A 40 × 20 pixel map as map_saver writes them (0 occupied, 254 free, 205 unknown): a
/// one-pixel wall round the edge, an unknown 4 × 4 block in the top-left (image columns
/// 3–6, rows 2–5) and a 3 × 3 occupied one at the right, all others free.
fn saver_rows() -> Vec<Vec<u8>> {
    (0..20)
        .map(|row| {
            (0..40)
                .map(|column| match (column, row) {
                    (0 | 39, _) | (_, 0 | 19) => 0,
                    (3..=6, 2..=5) => 205,
                    (30..=32, 10..=12) => 0,
                    _ => 254,
                })
                .collect()
        })
        .collect()
}

fn bounding_box(points: &[Point]) -> [f64; 4] {
    points
        .iter()
        .fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |b, p| {
            [b[0].min(p.x), b[1].min(p.y), b[2].max(p.x), b[3].max(p.y)]
        })
}

fn assert_box(actual: [f64; 4], expected: [f64; 4], what: &str) {
    let close = actual
        .iter()
        .zip(expected)
        .all(|(a, e)| (a - e).abs() < 1e-6);
    assert!(close, "{what}: {actual:?}, expected {expected:?}");
}

/// Imports `yaml` exactly (no thickening, tolerance 0) and loads the result.
fn import_ros_exactly(yaml: &Path, out: &Path) -> World {
    let output = import(&[
        path_str(yaml),
        "--wall-thicken",
        "0",
        "--tolerance",
        "0",
        "--out",
        path_str(out),
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    trisearch_world::load(out).unwrap_or_else(|d| panic!("{d}"))
}

#[test]
fn a_ros_map_lands_at_its_origin_with_unknown_cells_as_obstacles() {
    let dir = scratch("ros");
    write_pgm(&dir.join("saver.pgm"), &saver_rows());
    let yaml = dir.join("saver.yaml");
    std::fs::write(
        &yaml,
        "image: saver.pgm\nresolution: 0.1\norigin: [-2.0, 3.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let world = import_ros_exactly(&yaml, &dir.join("saver.json"));
    // The region is the inside of the wall: 3.8 × 1.8 m from (-1.9, 3.1).
    assert_box(
        bounding_box(&world.region.vertices),
        [-1.9, 3.1, 1.9, 4.9],
        "region",
    );
    // 205 is p = 0.196, not below free_thresh: unknown, so an obstacle. Image rows 2–5
    // from the top are rows 14–17 from the bottom: y 4.4 … 4.8.
    let boxes: Vec<[f64; 4]> = world
        .obstacles
        .iter()
        .map(|o| match o {
            Obstacle::Polygon(p) => bounding_box(&p.vertices),
            Obstacle::Circle { .. } => panic!("an imported obstacle is a polygon"),
        })
        .collect();
    assert_eq!(boxes.len(), 2, "{boxes:?}");
    assert!(
        boxes.iter().any(|b| b
            .iter()
            .zip([-1.7, 4.4, -1.3, 4.8])
            .all(|(a, e)| (a - e).abs() < 1e-6)),
        "{boxes:?}"
    );
    assert!(
        boxes.iter().any(|b| b
            .iter()
            .zip([1.0, 3.7, 1.3, 4.0])
            .all(|(a, e)| (a - e).abs() < 1e-6)),
        "{boxes:?}"
    );
    assert!((world.free_area_m2() - (3.8 * 1.8 - 0.16 - 0.09)).abs() < 1e-6);

    // The same map negated, with a yaw of 90°: turned about the origin, white walls.
    let negated: Vec<Vec<u8>> = saver_rows()
        .iter()
        .map(|r| r.iter().map(|v| 255 - v).collect())
        .collect();
    write_pgm(&dir.join("negated.pgm"), &negated);
    let turned = dir.join("turned.yaml");
    std::fs::write(
        &turned,
        "image: negated.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 1.5707963267948966]\nnegate: 1\nfree_thresh: 0.196\nmap_id: ignored\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let world = import_ros_exactly(&turned, &dir.join("turned.json"));
    // Map x runs along world +y, map y along world −x.
    assert_box(
        bounding_box(&world.region.vertices),
        [1.0 - 1.9, 2.1, 1.0 - 0.1, 5.9],
        "turned region",
    );
    assert_eq!(world.obstacles.len(), 2);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs `trisearch import` expecting exit code 2 and a message holding every `needle`.
fn assert_refused(args: &[&str], needles: &[&str]) {
    let output = import(args);
    let stderr = text(&output.stderr);
    assert_eq!(
        output.status.code(),
        Some(2),
        "trisearch import {args:?}:\n{stderr}"
    );
    for needle in needles {
        assert!(
            stderr.contains(needle),
            "trisearch import {args:?}: no `{needle}` in:\n{stderr}"
        );
    }
    assert!(
        output.stdout.is_empty(),
        "nothing on stdout: {}",
        text(&output.stdout)
    );
}

/// A scratch folder holding `saver.pgm`, and a writer of more files in it.
fn bad_inputs(tag: &str) -> (PathBuf, impl Fn(&str, &str) -> String) {
    let dir = scratch(tag);
    write_pgm(&dir.join("saver.pgm"), &saver_rows());
    let folder = dir.clone();
    let write = move |name: &str, contents: &str| {
        let path = folder.join(name);
        std::fs::write(&path, contents).unwrap_or_else(|e| panic!("{e}"));
        path.to_str().unwrap_or_default().to_owned()
    };
    (dir, write)
}

#[test]
fn bad_ros_map_files_exit_2_naming_the_file_and_line_and_column() {
    let (dir, write) = bad_inputs("bad-ros");
    let no_image = write(
        "no-image.yaml",
        "image: nothere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n",
    );
    assert_refused(&[&no_image], &["nothere.pgm", "no-image.yaml", "image"]);
    let no_resolution = write(
        "no-resolution.yaml",
        "image: saver.pgm\norigin: [0, 0, 0]\n",
    );
    assert_refused(
        &[&no_resolution],
        &["no-resolution.yaml", "missing key `resolution`"],
    );
    let negative = write(
        "negative.yaml",
        "image: saver.pgm\nresolution: -0.1\norigin: [0, 0, 0]\n",
    );
    assert_refused(&[&negative], &["negative.yaml:2:13: resolution", "> 0"]);
    let short_origin = write(
        "short-origin.yaml",
        "image: saver.pgm\nresolution: 0.1\norigin: [0, 0]\n",
    );
    assert_refused(
        &[&short_origin],
        &["short-origin.yaml:3:9: origin", "[x, y, yaw]"],
    );
    let syntax = write("syntax.yaml", "image: saver.pgm\nresolution: [0.1\n");
    assert_refused(&[&syntax], &["syntax.yaml:", "YAML syntax"]);
    let yaml = write(
        "good.yaml",
        "image: saver.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n",
    );
    assert_refused(
        &[&yaml, "--resolution", "0.1"],
        &["--resolution", "good.yaml"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_bitmaps_and_flags_exit_2_naming_the_file_or_flag() {
    let (dir, write) = bad_inputs("bad-bitmap");
    let pgm = dir.join("saver.pgm");
    let pgm = path_str(&pgm);
    assert_refused(&[pgm], &["saver.pgm", "--resolution", "--size"]);
    assert_refused(&[pgm, "--resolution", "0"], &["--resolution 0"]);
    // (0.05, 0.05) is in the wall pixel at the lower-left corner; (3.15, 0.85) in the
    // occupied block (image columns 30–32, rows 10–12 from the top: x 3.0–3.3, y 0.7–1.0).
    assert_refused(
        &[pgm, "--resolution", "0.1", "--from", "0.05,0.05"],
        &["--from 0.05,0.05", "occupied", "saver.pgm"],
    );
    assert_refused(
        &[pgm, "--resolution", "0.1", "--from", "3.15,0.85"],
        &["--from 3.15,0.85", "occupied"],
    );
    // (0.15, 0.15) is free but 5 cm from the wall's pixels, within the default 7 cm.
    assert_refused(
        &[pgm, "--resolution", "0.1", "--from", "0.15,0.15"],
        &[
            "--from 0.15,0.15",
            "within 0.07 m of a wall",
            "--wall-thicken",
        ],
    );
    assert_refused(
        &[pgm, "--resolution", "0.1", "--from", "-1,1"],
        &["--from -1,1", "outside", "x 0 … 4 m, y 0 … 2 m"],
    );
    assert_refused(
        &[pgm, "--resolution", "0.1", "--from", "1"],
        &["--from", "X,Y"],
    );
    assert_refused(
        &[pgm, "--resolution", "0.1", "--tolerance", "-1"],
        &["--tolerance -1"],
    );
    assert_refused(
        &[pgm, "--resolution", "0.1", "--robots", "0"],
        &["robots", "(set by --robots 0)"],
    );
    let not_an_image = write("text.png", "not a picture");
    assert_refused(
        &[&not_an_image, "--resolution", "0.1"],
        &["text.png", "cannot decode", "PNG and PNM"],
    );
    let missing = dir.join("missing.png");
    assert_refused(
        &[path_str(&missing), "--resolution", "0.1"],
        &["missing.png"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}
