//! ROS map_server map files: a YAML mapping with `image` (relative to the YAML file unless
//! absolute), `resolution` (metres per pixel), `origin` ([x, y, yaw] of the lower-left
//! pixel, yaw in radians), `negate`, `occupied_thresh` and `free_thresh`, and `mode`.
//! The thresholds, `negate` and `mode` may be left out (Nav2's defaults 0.65, 0.25, 0,
//! trinary); other keys are ignored and listed in the summary.

use std::path::{Path, PathBuf};

use crate::error::ImportError;
use crate::frame::Frame;
use crate::occupancy::Rule;
use crate::yaml_tree::{self, Node, Position};

/// Largest map file read, bytes: a map file is a handful of lines.
const MAX_YAML_BYTES: u64 = 64 * 1024;

/// What a map file says.
#[derive(Debug, Clone, PartialEq)]
pub struct RosMap {
    /// The image, resolved against the map file's folder.
    pub image: PathBuf,
    pub resolution_m: f64,
    pub origin: [f64; 3],
    pub occupied_thresh: f64,
    pub free_thresh: f64,
    pub negate: bool,
    /// Keys the importer does not use, in file order.
    pub ignored_keys: Vec<String>,
}

impl RosMap {
    pub fn frame(&self) -> Frame {
        Frame {
            origin_m: [self.origin[0], self.origin[1]],
            yaw_rad: self.origin[2],
            cell_m: [self.resolution_m, self.resolution_m],
        }
    }

    pub fn rule(&self) -> Rule {
        Rule::Ros {
            free_thresh: self.free_thresh,
            negate: self.negate,
        }
    }
}

/// Reads and checks the map file at `path`.
pub fn read(path: &Path) -> Result<RosMap, ImportError> {
    let name = path.display().to_string();
    let text = read_text(path, &name)?;
    let root = yaml_tree::parse(&text).map_err(|(at, what)| {
        ImportError::input(format!("{}: YAML syntax: {what}", at_text(&name, at)))
    })?;
    let Some(Node::Mapping(entries, _)) = root else {
        return Err(ImportError::input(format!(
            "{name}: a ROS map file is a YAML mapping with keys image, resolution, origin (and optionally negate, occupied_thresh, free_thresh, mode)"
        )));
    };
    let keys = Keys::new(&name, entries)?;
    let map = interpret(&keys, path)?;
    Ok(map)
}

fn read_text(path: &Path, name: &str) -> Result<String, ImportError> {
    let bytes = std::fs::read(path).map_err(|error| {
        ImportError::input(format!("{name}: cannot read the map file: {error}"))
    })?;
    if bytes.len() as u64 > MAX_YAML_BYTES {
        return Err(ImportError::input(format!(
            "{name}: {} bytes is too long for a ROS map file (at most {MAX_YAML_BYTES})",
            bytes.len()
        )));
    }
    String::from_utf8(bytes)
        .map_err(|error| ImportError::input(format!("{name}: not UTF-8 text: {error}")))
}

fn at_text(name: &str, at: Position) -> String {
    format!("{name}:{}:{}", at.line, at.column)
}

/// The top-level keys of a map file, each with its value.
struct Keys<'a> {
    name: &'a str,
    entries: Vec<(String, Node)>,
}

impl<'a> Keys<'a> {
    fn new(name: &'a str, entries: Vec<(Node, Node)>) -> Result<Keys<'a>, ImportError> {
        let mut named: Vec<(String, Node)> = Vec::new();
        for (key, value) in entries {
            let Node::Scalar(text, at) = key else {
                return Err(ImportError::input(format!(
                    "{}: keys of a map file are plain names",
                    at_text(name, key.position())
                )));
            };
            if named.iter().any(|(k, _)| *k == text) {
                return Err(ImportError::input(format!(
                    "{}: `{text}` is given twice",
                    at_text(name, at)
                )));
            }
            named.push((text, value));
        }
        Ok(Keys {
            name,
            entries: named,
        })
    }

    fn get(&self, key: &str) -> Option<&Node> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    fn required(&self, key: &str, what: &str) -> Result<&Node, ImportError> {
        self.get(key).ok_or_else(|| {
            ImportError::input(format!("{}: missing key `{key}` ({what})", self.name))
        })
    }

    fn bad(&self, node: &Node, key: &str, message: &str) -> ImportError {
        ImportError::input(format!(
            "{}: {key}: {message}",
            at_text(self.name, node.position())
        ))
    }

    /// A number from a scalar, or a message saying what was wanted.
    fn number(&self, node: &Node, key: &str, wanted: &str) -> Result<f64, ImportError> {
        match node {
            Node::Scalar(text, _) => match text.trim().parse::<f64>() {
                Ok(value) if value.is_finite() => Ok(value),
                _ => Err(self.bad(node, key, &format!("expected {wanted} (got `{text}`)"))),
            },
            _ => Err(self.bad(node, key, &format!("expected {wanted}"))),
        }
    }
}

/// Reads every key the importer uses and checks its value.
fn interpret(keys: &Keys, path: &Path) -> Result<RosMap, ImportError> {
    const USED: [&str; 7] = [
        "image",
        "resolution",
        "origin",
        "negate",
        "occupied_thresh",
        "free_thresh",
        "mode",
    ];
    let image = image_path(keys, path)?;
    let node = keys.required("resolution", "the map's metres per pixel, a number > 0")?;
    let resolution_m = keys.number(node, "resolution", "metres per pixel, a number > 0")?;
    if resolution_m <= 0.0 {
        return Err(keys.bad(
            node,
            "resolution",
            &format!("metres per pixel must be > 0 (got {resolution_m})"),
        ));
    }
    let origin = origin(keys)?;
    let occupied_thresh = threshold(keys, "occupied_thresh", 0.65)?;
    let free_thresh = threshold(keys, "free_thresh", 0.25)?;
    if free_thresh > occupied_thresh {
        let node = keys.get("free_thresh").or(keys.get("occupied_thresh"));
        let message = format!(
            "free_thresh ({free_thresh}) must not be above occupied_thresh ({occupied_thresh})"
        );
        return Err(match node {
            Some(node) => keys.bad(node, "free_thresh", &message),
            None => ImportError::input(format!("{}: {message}", keys.name)),
        });
    }
    let negate = negate(keys)?;
    mode(keys)?;
    let ignored_keys = keys
        .entries
        .iter()
        .map(|(k, _)| k.clone())
        .filter(|k| !USED.contains(&k.as_str()))
        .collect();
    Ok(RosMap {
        image,
        resolution_m,
        origin,
        occupied_thresh,
        free_thresh,
        negate,
        ignored_keys,
    })
}

fn image_path(keys: &Keys, path: &Path) -> Result<PathBuf, ImportError> {
    let node = keys.required("image", "the map image, a path relative to this file")?;
    let Node::Scalar(text, _) = node else {
        return Err(keys.bad(node, "image", "expected a file name"));
    };
    if text.trim().is_empty() {
        return Err(keys.bad(node, "image", "expected a file name (got an empty one)"));
    }
    let folder = path.parent().unwrap_or(Path::new(""));
    Ok(folder.join(text.trim()))
}

fn origin(keys: &Keys) -> Result<[f64; 3], ImportError> {
    let wanted =
        "[x, y, yaw]: the lower-left pixel's position in metres and the map's turn in radians";
    let node = keys.required("origin", wanted)?;
    let Node::Sequence(items, _) = node else {
        return Err(keys.bad(node, "origin", &format!("expected {wanted}")));
    };
    if items.len() != 3 {
        return Err(keys.bad(
            node,
            "origin",
            &format!("expected 3 numbers {wanted} (got {})", items.len()),
        ));
    }
    let mut origin = [0.0; 3];
    for (value, item) in origin.iter_mut().zip(items) {
        *value = keys.number(item, "origin", "a number")?;
        if value.abs() > MAX_ORIGIN {
            return Err(keys.bad(item, "origin", &format!("{value} is beyond ±{MAX_ORIGIN}")));
        }
    }
    Ok(origin)
}

/// Largest origin coordinate (metres) or yaw (radians) accepted: worlds are bounded to
/// ±10⁶ m and a map must fit inside.
pub const MAX_ORIGIN: f64 = 1e5;

fn threshold(keys: &Keys, key: &str, default: f64) -> Result<f64, ImportError> {
    let Some(node) = keys.get(key) else {
        return Ok(default);
    };
    let value = keys.number(node, key, "a number from 0 to 1")?;
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(keys.bad(
            node,
            key,
            &format!("expected a number from 0 to 1 (got {value})"),
        ))
    }
}

fn negate(keys: &Keys) -> Result<bool, ImportError> {
    match keys.get("negate") {
        None => Ok(false),
        Some(Node::Scalar(text, _)) if matches!(text.trim(), "0" | "false") => Ok(false),
        Some(Node::Scalar(text, _)) if matches!(text.trim(), "1" | "true") => Ok(true),
        Some(node) => Err(keys.bad(node, "negate", "expected 0 or 1 (or false, true)")),
    }
}

fn mode(keys: &Keys) -> Result<(), ImportError> {
    match keys.get("mode") {
        None => Ok(()),
        Some(Node::Scalar(text, _)) if matches!(text.trim(), "trinary" | "scale") => Ok(()),
        Some(node) => Err(keys.bad(
            node,
            "mode",
            "expected trinary or scale (both read the same here: unknown cells are occupied); raw maps are not supported",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_text(name: &str, text: &str) -> Result<RosMap, ImportError> {
        let dir = std::env::temp_dir().join(format!("trisearch-ros-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(|e| ImportError::Internal(e.to_string()))?;
        let path = dir.join("map.yaml");
        std::fs::write(&path, text).map_err(|e| ImportError::Internal(e.to_string()))?;
        let map = read(&path);
        let _ = std::fs::remove_dir_all(&dir);
        map
    }

    #[test]
    fn left_out_keys_take_nav2_defaults_and_unknown_keys_are_listed() {
        let map = read_text(
            "defaults",
            "image: maps/a.pgm\nresolution: 0.05\norigin: [1, -2.5, 0.1]\nframe: map\n",
        )
        .expect("read");
        assert!(map.image.ends_with("maps/a.pgm"));
        assert_eq!(map.origin, [1.0, -2.5, 0.1]);
        assert_eq!(
            (map.occupied_thresh, map.free_thresh, map.negate),
            (0.65, 0.25, false)
        );
        assert_eq!(map.ignored_keys, vec!["frame".to_owned()]);
    }

    #[test]
    fn thresholds_out_of_order_or_range_and_raw_mode_are_refused_where_they_are() {
        let base = "image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
        let message = |extra: &str| match read_text("refused", &format!("{base}{extra}")) {
            Err(ImportError::Input(message)) => message,
            other => panic!("{extra}: {other:?}"),
        };
        assert!(message("free_thresh: 0.7\n").contains(
            "map.yaml:4:14: free_thresh: free_thresh (0.7) must not be above occupied_thresh (0.65)"
        ));
        assert!(
            message("occupied_thresh: 1.5\n")
                .contains(":4:18: occupied_thresh: expected a number from 0 to 1")
        );
        assert!(message("mode: raw\n").contains(":4:7: mode: expected trinary or scale"));
        assert!(message("negate: 2\n").contains(":4:9: negate: expected 0 or 1"));
        assert!(message("image: b.pgm\n").contains(":4:1: `image` is given twice"));
    }
}
