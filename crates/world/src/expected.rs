//! Type errors in the user's words: what a value at a JSON path must be (as
//! docs/world-format.md says it, with an example where the form is not obvious) and what
//! was given instead. serde's vocabulary (its type names, variants, maps, sequences,
//! untagged enums) never reaches a user: every type error of a world file is worded here.

use serde_json::Value;

use crate::keys::suggest;
use crate::limits::{MAX_LATENCY_TICKS, MAX_QUEUE_PACKETS, MAX_RAYS_PER_BEAM, MAX_ROBOTS};

const POINT: &str = "a point [x, y]: two numbers, in metres";
const POINTS: &str = "a list of points [[x, y], ...]";
const POSE: &str = "a pose [x, y, heading_deg]: three numbers, x and y in metres and the heading in degrees counter-clockwise from +x";
const ROBOT_ID: &str = "a robot id: a whole number from 0 (ids are 0-based)";
const ROBOTS: &str = "an object: {\"count\": n} places n robots at random (anywhere, or in a \"start_area\"), {\"poses\": [[x, y, heading_deg], ...]} places each robot itself";
const OBSTACLE: &str = "one obstacle: {\"polygon\": [[x, y], ...]}, {\"circle\": {\"center\": [x, y], \"radius\": r}}, {\"wall\": {\"from\": [x, y], \"to\": [x, y]}} or {\"walls\": {\"path\": [[x, y], ...]}}";
const START_AREA: &str =
    "a polygon [[x, y], ...] (at least 3 points) or a circle {\"center\": [x, y], \"radius\": r}";
const DOOR: &str = "a door {\"at\": [x, y], \"width_m\": w}";

/// `obstacles[2].polygon[0]` → `obstacles[].polygon[]`: the path with its list indices
/// left out, to look up what a value there must be.
pub(crate) fn pattern(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    let mut in_index = false;
    for c in path.chars() {
        match c {
            '[' => {
                in_index = true;
                out.push_str("[]");
            }
            ']' => in_index = false,
            _ if in_index => {}
            _ => out.push(c),
        }
    }
    out
}

/// What the value at a path (as [`pattern`] gives it) must be, where the format says more
/// than its type: choices, whole-number ranges, points and poses, the common objects.
fn expectation(pattern: &str) -> Option<String> {
    let text = match pattern {
        "region" | "obstacles[].polygon" | "targets" => POINTS.to_owned(),
        "obstacles[].walls.path" => format!("{POINTS} (at least 2)"),
        "region[]" | "targets[]" | "obstacles[].polygon[]" | "obstacles[].circle.center"
        | "obstacles[].wall.from" | "obstacles[].wall.to" | "obstacles[].walls.path[]"
        | "obstacles[].wall.doors[].at" | "obstacles[].walls.doors[].at"
        | "robots.start_area[]" | "robots.start_area.center" => POINT.to_owned(),
        "obstacles" => format!("a list of obstacles, each {OBSTACLE}"),
        "obstacles[]" => OBSTACLE.to_owned(),
        "obstacles[].circle" => "a circle {\"center\": [x, y], \"radius\": r}".to_owned(),
        "obstacles[].wall" => "a wall {\"from\": [x, y], \"to\": [x, y]}, with optional \"thickness_m\" and \"doors\"".to_owned(),
        "obstacles[].walls" => "a wall along a path {\"path\": [[x, y], ...]}, with optional \"thickness_m\" and \"doors\"".to_owned(),
        "obstacles[].wall.doors" | "obstacles[].walls.doors" => format!("a list of doors, each {DOOR}"),
        "obstacles[].wall.doors[]" | "obstacles[].walls.doors[]" => DOOR.to_owned(),
        "robots" => ROBOTS.to_owned(),
        "robots.count" => format!("a whole number of robots from 1 to {MAX_ROBOTS}"),
        "robots.poses" => format!("a list of poses, each {POSE}"),
        "robots.poses[]" => POSE.to_owned(),
        "robots.start_area" => START_AREA.to_owned(),
        "mission" => "one of \"explore\", \"targets\", \"patrol\"".to_owned(),
        "seed" => "a whole number from 0 to 18446744073709551615 (2⁶⁴ − 1)".to_owned(),
        "robot.odometry.mode" => "one of \"random_each_update\", \"random_init\", \"constant\", \"none\", \"stage\"".to_owned(),
        "robot.sonar.rays_per_beam" => format!("a whole number from 1 to {MAX_RAYS_PER_BEAM}"),
        "radio.loss" => "{\"bernoulli\": {\"probability\": p}} (each packet lost with probability p) or {\"gilbert_elliott\": {\"p_good_to_bad\": …, \"p_bad_to_good\": …, \"loss_good\": …, \"loss_bad\": …}} (losses in bursts), every value a probability from 0 to 1".to_owned(),
        "radio.loss.bernoulli" => "{\"probability\": p}, p a probability from 0 to 1".to_owned(),
        "radio.loss.gilbert_elliott" => "{\"p_good_to_bad\": …, \"p_bad_to_good\": …, \"loss_good\": …, \"loss_bad\": …}, every value a probability from 0 to 1".to_owned(),
        "radio.latency.min_ticks" | "radio.latency.max_ticks" => format!("a whole number of ticks from 1 to {MAX_LATENCY_TICKS}"),
        "radio.bandwidth_bytes_per_tick" => "a whole number of bytes ≥ 1".to_owned(),
        "radio.queue_packets" => format!("a whole number of packets from 1 to {MAX_QUEUE_PACKETS}"),
        "radio.partitions[].groups" => "a list of groups of robot ids, e.g. [[0, 1], [2]]".to_owned(),
        "radio.partitions[].groups[]" => "a group of robot ids, e.g. [0, 1]".to_owned(),
        "radio.partitions[].groups[][]" | "faults.crashes[].robot" | "faults.stuck[].robot"
        | "faults.mute[].robot" | "faults.sonar_dropouts[].robot"
        | "faults.odometry_noise[].robot" => ROBOT_ID.to_owned(),
        _ => return None,
    };
    Some(text)
}

/// What was given, in a few words.
pub(crate) fn describe(value: &Value) -> String {
    match value {
        Value::Null => "null".to_owned(),
        Value::Bool(b) => format!("`{b}`"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) if s.chars().count() > 40 => {
            format!("the string \"{}…\"", s.chars().take(40).collect::<String>())
        }
        Value::String(s) => format!("the string \"{s}\""),
        Value::Array(items) if items.is_empty() => "an empty list []".to_owned(),
        Value::Array(items) if items.iter().all(Value::is_number) => {
            let n = items.len();
            format!("a list of {n} number{}", if n == 1 { "" } else { "s" })
        }
        Value::Array(items) => {
            let n = items.len();
            format!("a list of {n} item{}", if n == 1 { "" } else { "s" })
        }
        Value::Object(map) if map.is_empty() => "an empty object {}".to_owned(),
        Value::Object(map) => {
            let keys: Vec<String> = map.keys().take(4).map(|k| format!("`{k}`")).collect();
            let more = if map.len() > 4 { ", …" } else { "" };
            format!("an object with the keys {}{more}", keys.join(", "))
        }
    }
}

/// An object schema in words: its required keys in an example, its optional ones named.
pub(crate) fn object_words(schema: &Value) -> String {
    let Some(properties) = schema.get("properties").and_then(Value::as_object) else {
        return "an object {...}".to_owned();
    };
    let required: Vec<&str> = schema
        .get("required")
        .and_then(Value::as_array)
        .map(|r| r.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let optional: Vec<String> = properties
        .keys()
        .filter(|k| !required.contains(&k.as_str()))
        .map(|k| format!("`{k}`"))
        .collect();
    if required.is_empty() {
        return format!(
            "an object with the keys {}, each optional",
            optional.join(", ")
        );
    }
    let example: Vec<String> = required.iter().map(|k| format!("\"{k}\": …")).collect();
    let mut text = format!("an object {{{}}}", example.join(", "));
    if !optional.is_empty() {
        text.push_str(&format!(" and optionally {}", optional.join(", ")));
    }
    text
}

/// serde's name for what it expected, in words (used where the format says no more).
fn from_serde(expected: &str, schema: &Value) -> String {
    match expected {
        "f64" | "a number" => "a number".to_owned(),
        "u32" | "u64" => "a whole number ≥ 0".to_owned(),
        "a boolean" => "`true` or `false`".to_owned(),
        "a string" => "a string \"...\"".to_owned(),
        "a sequence" => "a list [...]".to_owned(),
        "an array of length 2" => "a list of 2 numbers".to_owned(),
        "an array of length 3" => "a list of 3 numbers".to_owned(),
        _ => match expected
            .strip_prefix("struct ")
            .map(|name| &schema["$defs"][name])
        {
            Some(def) if def.is_object() => object_words(def),
            _ => "another kind of value (docs/world-format.md lists each key's form)".to_owned(),
        },
    }
}

/// The message for a serde error `message` at `path`, whose value (if it has one) is
/// `given`; `schema` is the world-file schema, for objects the format does not word.
pub(crate) fn type_message(
    path: &str,
    given: Option<&Value>,
    message: &str,
    schema: &Value,
) -> String {
    let pattern = pattern(path);
    if let (Some(choice), None) = (unknown_choice(message), expectation_for_choice(&pattern)) {
        return choice;
    }
    let expected = message.rsplit_once(", expected ").map_or("", |(_, e)| e);
    let words = expectation(&pattern).unwrap_or_else(|| from_serde(expected, schema));
    assemble(&pattern, &words, given)
}

/// The message for a list given where the object `object_schema` belongs.
pub(crate) fn not_an_object(path: &str, given: &Value, object_schema: &Value) -> String {
    let pattern = pattern(path);
    let words = expectation(&pattern).unwrap_or_else(|| object_words(object_schema));
    assemble(&pattern, &words, Some(given))
}

fn assemble(pattern: &str, words: &str, given: Option<&Value>) -> String {
    let Some(given) = given else {
        return format!("must be {words}");
    };
    let mut text = format!("must be {words} (got {})", describe(given));
    text.push_str(&hint(pattern, given));
    text
}

/// Choices given as a string that are not strings at all (`"obstacles": ["circle"]`) are
/// worded by their forms, not as an unknown name.
fn expectation_for_choice(pattern: &str) -> Option<String> {
    matches!(pattern, "obstacles[]" | "radio.loss")
        .then(|| expectation(pattern).unwrap_or_default())
}

/// `unknown variant `explor`, expected one of ...` → the name, the allowed ones and the
/// closest.
fn unknown_choice(message: &str) -> Option<String> {
    let rest = message.strip_prefix("unknown variant `")?;
    let (given, rest) = rest.split_once('`')?;
    let list = rest.split_once("expected ").map_or("", |(_, l)| l);
    let list = list.strip_prefix("one of ").unwrap_or(list);
    let allowed: Vec<&str> = list
        .split([',', ' '])
        .map(|s| s.trim_matches('`'))
        .filter(|s| !s.is_empty() && *s != "or")
        .collect();
    let quoted: Vec<String> = allowed.iter().map(|a| format!("\"{a}\"")).collect();
    let mut text = format!(
        "\"{given}\" is not a choice here: allowed are {}",
        quoted.join(", ")
    );
    if let Some(best) = suggest(given, &allowed) {
        text.push_str(&format!("; did you mean \"{best}\"?"));
    }
    Some(text)
}

/// A suggestion for the likeliest mistakes: a bare number of robots, poses without
/// `"poses"`, a bare loss probability.
fn hint(pattern: &str, given: &Value) -> String {
    match (pattern, given) {
        ("robots", Value::Number(n)) if n.is_u64() => {
            format!("; for {n} robots placed at random write \"robots\": {{\"count\": {n}}}")
        }
        ("robots", Value::Array(items)) => {
            let arity = items
                .iter()
                .enumerate()
                .find_map(|(i, item)| {
                    let numbers = item.as_array().filter(|a| a.len() != 3)?.len();
                    Some(format!(" (robots[{i}] has {numbers})"))
                })
                .unwrap_or_default();
            format!(
                "; explicit start poses are written \"robots\": {{\"poses\": [[x, y, heading_deg], ...]}}, each pose three numbers: x and y in metres, the heading in degrees counter-clockwise from +x{arity}"
            )
        }
        ("radio.loss", Value::Number(n)) => {
            let p = n
                .as_f64()
                .filter(|p| (0.0..=1.0).contains(p))
                .unwrap_or(0.1);
            format!(
                "; for independent loss write \"loss\": {{\"bernoulli\": {{\"probability\": {p}}}}}"
            )
        }
        _ => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn patterns_leave_out_indices() {
        assert_eq!(pattern("obstacles[2].polygon[10]"), "obstacles[].polygon[]");
        assert_eq!(
            pattern("radio.partitions[0].groups[1][2]"),
            "radio.partitions[].groups[][]"
        );
    }

    #[test]
    fn given_values_are_described_without_serde_words() {
        assert_eq!(describe(&json!(2.5)), "the number 2.5");
        assert_eq!(describe(&json!([[1, 1, 0, 3]])), "a list of 1 item");
        assert_eq!(describe(&json!([1, 2, 3])), "a list of 3 numbers");
        assert_eq!(describe(&json!({"a": 1})), "an object with the keys `a`");
    }
}
