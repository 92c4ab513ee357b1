//! Type checks: each top-level key (and each element of the list-valued ones) is
//! deserialized on its own, so that wrong types in several places are all reported, each
//! with the full JSON path serde_path_to_error recovers.

use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

use crate::diagnostics::Problem;
use crate::keys::suggest;
use crate::spans::{child_index, is_within};
use crate::spec::{FaultsSpec, Mission, ObstacleSpec, PointSpec, RadioSpec, RobotSpec, RobotsSpec};

type Checker = fn(&Value, &str) -> Vec<Problem>;

/// The checker of each top-level key of a world file; `None` for unknown keys (which the
/// key checks report).
pub(crate) fn checker(key: &str) -> Option<Checker> {
    Some(match key {
        "name" => one::<String>,
        "description" => one::<Option<String>>,
        "region" | "targets" => each::<PointSpec>,
        "obstacles" => each::<ObstacleSpec>,
        "robots" => one::<RobotsSpec>,
        "mission" => one::<Mission>,
        "grid_side_m" | "comm_range_m" | "sensing_range_m" | "max_speed_m_s" | "time_limit_s" => {
            one::<Option<f64>>
        }
        "seed" => one::<Option<u64>>,
        "robot" => one::<Option<RobotSpec>>,
        "radio" => one::<Option<RadioSpec>>,
        "faults" => one::<Option<FaultsSpec>>,
        _ => return None,
    })
}

/// Type-checks every top-level key, skipping values inside `skip` paths (which already
/// have key problems, so a second message about them would only repeat the first).
pub(crate) fn check_types(map: &Map<String, Value>, skip: &[String]) -> Vec<Problem> {
    let mut problems = Vec::new();
    for (key, value) in map {
        let Some(check) = checker(key) else { continue };
        for problem in check(value, key) {
            // Drop type errors in an object that has key problems: serde would only
            // restate them ("unknown field"), less clearly.
            // Missing keys of the root object (path "") concern no value, so they skip
            // nothing.
            let overlaps = skip
                .iter()
                .filter(|s| !s.is_empty())
                .any(|s| is_within(s, &problem.path) || is_within(&problem.path, s));
            if !overlaps {
                problems.push(problem);
            }
        }
    }
    problems
}

/// Deserializes a list element by element, so every bad element is reported.
fn each<T: DeserializeOwned>(value: &Value, path: &str) -> Vec<Problem> {
    match value {
        Value::Array(items) => items
            .iter()
            .enumerate()
            .flat_map(|(i, item)| one::<T>(item, &child_index(path, i)))
            .collect(),
        other => one::<Vec<T>>(other, path),
    }
}

fn one<T: DeserializeOwned>(value: &Value, path: &str) -> Vec<Problem> {
    match serde_path_to_error::deserialize::<_, T>(value) {
        Ok(_) => Vec::new(),
        Err(error) => {
            let mut full = path.to_owned();
            for segment in error.path().iter() {
                match segment {
                    serde_path_to_error::Segment::Seq { index } => {
                        full.push_str(&format!("[{index}]"));
                    }
                    serde_path_to_error::Segment::Map { key } => {
                        full.push('.');
                        full.push_str(key);
                    }
                    serde_path_to_error::Segment::Enum { variant } => {
                        full.push('.');
                        full.push_str(variant);
                    }
                    serde_path_to_error::Segment::Unknown => {}
                }
            }
            vec![Problem::new(
                full,
                plain_message(&error.inner().to_string()),
            )]
        }
    }
}

/// Rewrites serde's type names into words a world-file author knows.
fn plain_message(message: &str) -> String {
    let mut text = message
        .replace("expected f64", "expected a number")
        .replace(
            "expected u64",
            "expected a whole number from 0 to 18446744073709551615",
        )
        .replace(
            "expected u32",
            "expected a whole number from 0 to 4294967295",
        )
        .replace("expected a sequence", "expected a list `[...]`")
        .replace("expected a string", "expected a string `\"...\"`");
    if let Some(hint) = variant_hint(message) {
        text.push_str(&hint);
    }
    text
}

/// "did you mean" for an unknown string choice such as `"mission": "explor"`.
fn variant_hint(message: &str) -> Option<String> {
    let rest = message.strip_prefix("unknown variant `")?;
    let (given, rest) = rest.split_once('`')?;
    let (_, list) = rest.split_once("expected one of ")?;
    let allowed: Vec<&str> = list.split(", ").map(|s| s.trim_matches('`')).collect();
    suggest(given, &allowed).map(|best| format!("; did you mean `{best}`?"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn every_schema_key_has_a_checker() {
        let schema = crate::schema::json_schema();
        let properties = schema["properties"]
            .as_object()
            .cloned()
            .unwrap_or_default();
        assert!(!properties.is_empty());
        for key in properties.keys() {
            assert!(
                checker(key).is_some(),
                "no type check for top-level key `{key}`"
            );
        }
    }

    #[test]
    fn several_type_errors_with_nested_paths() {
        let value = json!({
            "name": 5,
            "obstacles": [{"polygon": [[0, 0], [1, 0], [1, 1]]}, {"circle": {"center": [0, 0], "radius": "big"}}],
            "region": [[0, 0], [1, "x"], [0, 1, 2]],
            "mission": "explor"
        });
        let map = value.as_object().cloned().unwrap_or_default();
        let found = check_types(&map, &[]);
        let paths: Vec<&str> = found.iter().map(|p| p.path.as_str()).collect();
        assert_eq!(
            paths,
            [
                "mission",
                "name",
                "obstacles[1].circle.radius",
                "region[1][1]",
                "region[2]"
            ],
            "{found:#?}"
        );
        assert!(
            found[0].message.contains("did you mean `explore`?"),
            "{}",
            found[0].message
        );
        assert!(
            found[2].message.contains("expected a number"),
            "{}",
            found[2].message
        );
    }
}
