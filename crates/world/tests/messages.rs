//! No message a world file can cause speaks serde: every value of a world that uses every
//! section is replaced in turn by values of every JSON kind, and no diagnostic may contain
//! serde's vocabulary (its type names, "variant", "map", "sequence", "untagged", ...).

use serde_json::{Value, json};
use trisearch_world::parse_text;

/// Words of serde's (and Rust's) that mean nothing to a world-file author.
const JARGON: [&str; 19] = [
    "another kind of value",
    "invalid type",
    "invalid value",
    "invalid length",
    "string or map",
    "untagged",
    "variant",
    "struct",
    "sequence",
    "u32",
    "u64",
    "f64",
    "Spec",
    "expected unit",
    " map",
    "data did not match",
    "missing field",
    "unknown field",
    "fewer elements",
];

/// A world with every section and every kind of obstacle.
fn full_world() -> Value {
    json!({
        "name": "full",
        "description": "every section",
        "region": [[0, 0], [20, 0], [20, 20], [0, 20]],
        "obstacles": [
            {"polygon": [[5, 5], [6, 5], [6, 6]]},
            {"circle": {"center": [10, 10], "radius": 1}},
            {"wall": {"from": [15, 0], "to": [15, 10], "thickness_m": 0.1, "doors": [{"at": [15, 5], "width_m": 1}]}},
            {"walls": {"path": [[0, 15], [5, 15], [5, 20]], "doors": [{"at": [2, 15], "width_m": 1}]}}
        ],
        "robots": {"count": 3, "start_area": {"center": [3, 3], "radius": 2}},
        "targets": [[12, 12]],
        "mission": "explore",
        "grid_side_m": 2.0,
        "seed": 1,
        "robot": {
            "radius_m": 0.25,
            "sonar": {"max_range_m": 5, "rays_per_beam": 1},
            "odometry": {"mode": "random_init", "distance_error": 0.01},
            "range_bearing": {"line_of_sight": true},
            "target_detector": {"range_noise_std_m": 0.02}
        },
        "radio": {
            "line_of_sight": false,
            "path_loss": {"tx_power_dbm": 0, "exponent": 2, "threshold_dbm": -90, "shadowing_std_db": 1},
            "loss": {"gilbert_elliott": {"p_good_to_bad": 0.1, "p_bad_to_good": 0.5, "loss_good": 0, "loss_bad": 0.9}},
            "blackouts": [{"start_s": 1, "end_s": 2}],
            "partitions": [{"start_s": 0, "end_s": 10, "groups": [[0, 1], [2]]}],
            "latency": {"min_ticks": 1, "max_ticks": 2},
            "bandwidth_bytes_per_tick": 1000,
            "queue_packets": 64
        },
        "faults": {
            "crashes": [{"robot": 0, "at_s": 10}],
            "stuck": [{"robot": 1, "at_s": 10}],
            "mute": [{"robot": 2, "at_s": 10}],
            "sonar_dropouts": [{"robot": 0, "start_s": 1, "end_s": 2}],
            "odometry_noise": [{"robot": 0, "from_s": 1, "factor": 2}]
        }
    })
}

/// Every JSON pointer of a value, the root's first.
fn pointers(value: &Value, at: String, out: &mut Vec<String>) {
    out.push(at.clone());
    match value {
        Value::Object(map) => {
            for (key, child) in map {
                pointers(child, format!("{at}/{key}"), out);
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                pointers(child, format!("{at}/{i}"), out);
            }
        }
        _ => {}
    }
}

#[test]
fn the_full_world_parses() {
    let text = full_world().to_string();
    parse_text(&text, "w.json").unwrap_or_else(|d| panic!("{d}"));
}

#[test]
fn no_type_error_anywhere_speaks_serde() {
    let world = full_world();
    let mut all = Vec::new();
    pointers(&world, String::new(), &mut all);
    let replacements = [
        json!(null),
        json!(true),
        json!(7),
        json!(-1),
        json!(2.5),
        json!("x"),
        json!([]),
        json!([1, 2, 3]),
        json!([[1, 1, 0, 3]]),
        json!({}),
        json!({"zz": 1}),
        json!({"circle": 1}),
    ];
    let mut leaks = Vec::new();
    let mut messages = 0;
    for pointer in all.iter().skip(1) {
        for replacement in &replacements {
            let mut mutated = world.clone();
            if let Some(slot) = mutated.pointer_mut(pointer) {
                *slot = replacement.clone();
            }
            let Err(diagnostics) = parse_text(&mutated.to_string(), "w.json") else {
                continue;
            };
            for d in diagnostics.iter() {
                messages += 1;
                if let Some(word) = JARGON.iter().find(|w| d.message.contains(*w)) {
                    leaks.push(format!("{pointer} = {replacement}: `{word}` in {d}"));
                }
            }
        }
    }
    assert!(
        messages > 500,
        "only {messages} messages: the mutations hardly failed"
    );
    assert!(
        leaks.is_empty(),
        "{} messages speak serde:\n{}",
        leaks.len(),
        leaks.join("\n")
    );
}
