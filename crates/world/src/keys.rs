//! Key checks driven by the generated JSON Schema: unknown keys (with a "did you mean"),
//! missing required keys, and externally tagged choices (`{"circle": ...}`) with no or
//! several tags. Walking the schema rather than a hand-written key list keeps these checks
//! in step with the serde types, and unlike serde it reports every problem, not the first.

use serde_json::{Map, Value};

use crate::diagnostics::Problem;
use crate::spans::{child_index, child_key};

/// Checks every object in `value` against `schema` (the world-file schema).
pub(crate) fn check_keys(value: &Value, schema: &Value) -> Vec<Problem> {
    let mut walker = Walker {
        root: schema,
        problems: Vec::new(),
    };
    walker.walk(value, schema, "");
    walker.problems
}

/// Removes every object member whose value is `null`, whose key is a key of the format
/// and is required nowhere in the schema: an optional key given as `null` means its
/// default (the docs promise it for every optional key, and serde accepts `null` only for
/// `Option`s). A required key (or a choice's tag) keeps its `null`, which the type checks
/// then refuse; an unknown key keeps it too, for the key checks to report.
pub(crate) fn strip_optional_nulls(value: &mut Value, schema: &Value) {
    let mut names = Names::default();
    names.collect(schema, 0);
    strip(value, &names, 0);
}

/// Every property name of the schema, and those some object requires.
#[derive(Default)]
struct Names<'s> {
    known: Vec<&'s str>,
    required: Vec<&'s str>,
}

impl<'s> Names<'s> {
    fn collect(&mut self, schema: &'s Value, depth: usize) {
        if depth > 64 {
            return;
        }
        match schema {
            Value::Object(map) => {
                if let Some(Value::Array(names)) = map.get("required") {
                    self.required.extend(names.iter().filter_map(Value::as_str));
                }
                if let Some(Value::Object(properties)) = map.get("properties") {
                    self.known.extend(properties.keys().map(String::as_str));
                }
                for child in map.values() {
                    self.collect(child, depth + 1);
                }
            }
            Value::Array(items) => {
                for child in items {
                    self.collect(child, depth + 1);
                }
            }
            _ => {}
        }
    }

    fn optional(&self, key: &str) -> bool {
        self.known.contains(&key) && !self.required.contains(&key)
    }
}

fn strip(value: &mut Value, names: &Names<'_>, depth: usize) {
    // serde_json refuses nesting deeper than 128, so this only keeps the recursion finite.
    if depth > 256 {
        return;
    }
    match value {
        Value::Object(map) => {
            map.retain(|key, v| !(v.is_null() && names.optional(key)));
            for child in map.values_mut() {
                strip(child, names, depth + 1);
            }
        }
        Value::Array(items) => {
            for child in items {
                strip(child, names, depth + 1);
            }
        }
        _ => {}
    }
}

/// The closest allowed key, when it is close enough to be a likely typo.
pub(crate) fn suggest<'a>(key: &str, allowed: &[&'a str]) -> Option<&'a str> {
    let lower = key.to_lowercase();
    let limit = (key.chars().count() / 3).clamp(1, 3);
    allowed
        .iter()
        .map(|candidate| {
            let distance = strsim::damerau_levenshtein(&lower, &candidate.to_lowercase());
            (distance, *candidate)
        })
        .filter(|(distance, _)| *distance <= limit)
        .min_by_key(|(distance, _)| *distance)
        .map(|(_, candidate)| candidate)
}

fn quoted_list(names: &[&str]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// First sentence of a schema description, to say what a missing key is.
fn first_sentence(schema: &Value) -> Option<String> {
    let text = schema.get("description")?.as_str()?;
    let flat = text.split_whitespace().collect::<Vec<_>>().join(" ");
    let sentence = flat.split(". ").next().unwrap_or(&flat);
    Some(sentence.trim_end_matches('.').to_owned())
}

/// Keys of earlier versions of the format that are gone: (object path, old key, what to
/// write instead). Their meaning changed too, so they are not silent aliases.
const RENAMED: [(&str, &str, &str); 2] = [
    (
        "robot.odometry",
        "distance_error_m_per_m",
        "`distance_error`, the bound of a uniform error fraction (docs/world-format.md)",
    ),
    (
        "robot.odometry",
        "heading_error_deg_per_deg",
        "`heading_error`, the bound of a uniform error fraction (docs/world-format.md)",
    ),
];

struct Walker<'s> {
    root: &'s Value,
    problems: Vec<Problem>,
}

impl<'s> Walker<'s> {
    /// Follows `$ref`s into `$defs` (a bounded number of times, in case of a cycle).
    fn resolve(&self, mut schema: &'s Value) -> &'s Value {
        for _ in 0..16 {
            let Some(reference) = schema.get("$ref").and_then(Value::as_str) else {
                break;
            };
            let Some(name) = reference.strip_prefix("#/$defs/") else {
                break;
            };
            match self.root.get("$defs").and_then(|defs| defs.get(name)) {
                Some(target) => schema = target,
                None => break,
            }
        }
        schema
    }

    /// The object-shaped alternatives of a `oneOf`/`anyOf`, looking through nested
    /// choices (an `Option` of an enum is an `anyOf` holding a `oneOf`).
    fn object_variants(&self, variants: &'s [Value], out: &mut Vec<&'s Value>, depth: usize) {
        for variant in variants {
            let variant = self.resolve(variant);
            if variant.get("properties").is_some() {
                out.push(variant);
            } else if let Some(nested) = variant
                .get("oneOf")
                .or_else(|| variant.get("anyOf"))
                .and_then(Value::as_array)
                .filter(|_| depth < 8)
            {
                self.object_variants(nested, out, depth + 1);
            }
        }
    }

    /// Whether some alternative of a choice (looking through nested choices) is a list.
    fn takes_lists(&self, variants: &'s [Value], depth: usize) -> bool {
        variants.iter().any(|variant| {
            let variant = self.resolve(variant);
            let nested = variant.get("oneOf").or_else(|| variant.get("anyOf"));
            variant.get("items").is_some()
                || variant.get("type") == Some(&Value::from("array"))
                || nested
                    .and_then(Value::as_array)
                    .is_some_and(|n| depth < 8 && self.takes_lists(n, depth + 1))
        })
    }

    fn walk(&mut self, value: &Value, schema: &'s Value, path: &str) {
        let schema = self.resolve(schema);
        if let Some(variants) = schema
            .get("oneOf")
            .or_else(|| schema.get("anyOf"))
            .and_then(Value::as_array)
        {
            let mut objects: Vec<&'s Value> = Vec::new();
            self.object_variants(variants, &mut objects, 0);
            let takes_lists = self.takes_lists(variants, 0);
            if let (Value::Array(_), [object], false) = (value, objects.as_slice(), takes_lists) {
                self.problems.push(Problem::new(
                    path,
                    crate::expected::not_an_object(path, value, object),
                ));
                return;
            }
            if let (Value::Object(map), false) = (value, objects.is_empty()) {
                if objects.len() == 1 {
                    self.walk_object(map, objects[0], path);
                } else {
                    self.walk_choice(map, &objects, path);
                }
            }
            return;
        }
        match value {
            Value::Object(map) if schema.get("properties").is_some() => {
                self.walk_object(map, schema, path);
            }
            Value::Array(items) => {
                if let Some(item_schema) = schema.get("items").filter(|s| s.is_object()) {
                    for (i, item) in items.iter().enumerate() {
                        self.walk(item, item_schema, &child_index(path, i));
                    }
                } else if schema.get("properties").is_some() {
                    // serde would read the list's items as the object's keys in order and
                    // report the first that does not fit, somewhere inside the list.
                    self.problems.push(Problem::new(
                        path,
                        crate::expected::not_an_object(path, value, schema),
                    ));
                }
            }
            _ => {}
        }
    }

    fn walk_object(&mut self, map: &Map<String, Value>, schema: &'s Value, path: &str) {
        let Some(properties) = schema.get("properties").and_then(Value::as_object) else {
            return;
        };
        let closed = schema.get("additionalProperties") == Some(&Value::Bool(false));
        let allowed: Vec<&str> = properties.keys().map(String::as_str).collect();
        for (key, child) in map {
            match properties.get(key) {
                Some(child_schema) => self.walk(child, child_schema, &child_key(path, key)),
                None if closed => self.unknown_key(key, &allowed, path),
                None => {}
            }
        }
        if let Some(required) = schema.get("required").and_then(Value::as_array) {
            for key in required.iter().filter_map(Value::as_str) {
                if !map.contains_key(key) {
                    let what = properties
                        .get(key)
                        .and_then(|s| first_sentence(s).or_else(|| first_sentence(self.resolve(s))))
                        .map(|s| format!(" ({s})"))
                        .unwrap_or_default();
                    self.problems.push(Problem::new(
                        path,
                        format!("missing required key `{key}`{what}"),
                    ));
                }
            }
        }
    }

    /// An externally tagged enum: exactly one key, naming the variant.
    fn walk_choice(&mut self, map: &Map<String, Value>, variants: &[&'s Value], path: &str) {
        let mut tags: Vec<&str> = Vec::new();
        for variant in variants {
            if let Some(props) = variant.get("properties").and_then(Value::as_object) {
                tags.extend(props.keys().map(String::as_str));
            }
        }
        let mut known = Vec::new();
        for key in map.keys() {
            if tags.contains(&key.as_str()) {
                known.push(key.as_str());
            } else {
                self.unknown_key(key, &tags, path);
            }
        }
        match known.as_slice() {
            [tag] => {
                // Only the tag's value is left to check: the other keys were reported.
                let tag_schema = variants.iter().find_map(|v| {
                    v.get("properties")
                        .and_then(Value::as_object)
                        .and_then(|p| p.get(*tag))
                });
                if let (Some(tag_schema), Some(child)) = (tag_schema, map.get(*tag)) {
                    self.walk(child, tag_schema, &child_key(path, tag));
                }
            }
            [] if map.is_empty() => self.problems.push(Problem::new(
                path,
                format!("empty object: give exactly one of {}", quoted_list(&tags)),
            )),
            [] => {}
            several => self.problems.push(Problem::new(
                path,
                format!(
                    "give exactly one of {}, not several ({})",
                    quoted_list(&tags),
                    quoted_list(several)
                ),
            )),
        }
    }

    fn unknown_key(&mut self, key: &str, allowed: &[&str], path: &str) {
        let renamed = RENAMED
            .iter()
            .find(|(at, old, _)| *at == path && *old == key);
        let mut hint = match (renamed, suggest(key, allowed)) {
            (Some((_, _, now)), _) => format!("; it was replaced by {now}"),
            (None, Some(best)) => format!("; did you mean `{best}`?"),
            (None, None) => String::new(),
        };
        if renamed.is_none() {
            hint.push_str(&elsewhere(self.root, key, &crate::expected::pattern(path)));
        }
        self.problems.push(Problem::at_key(
            child_key(path, key),
            format!(
                "unknown key `{key}`{hint} (allowed here: {})",
                quoted_list(allowed)
            ),
        ));
    }
}

/// Where else `key` is a key of the format (sections as [`crate::expected::pattern`]
/// writes them: `radio`, `faults.crashes[]`, `` for the top level), in schema order.
fn sections_with_key(root: &Value, key: &str) -> Vec<String> {
    let mut found = Vec::new();
    collect_sections(root, root, key, "", 0, &mut found);
    found.dedup();
    found
}

fn collect_sections(
    root: &Value,
    schema: &Value,
    key: &str,
    path: &str,
    depth: usize,
    found: &mut Vec<String>,
) {
    if depth > 32 {
        return;
    }
    let mut schema = schema;
    for _ in 0..16 {
        let Some(name) = schema
            .get("$ref")
            .and_then(Value::as_str)
            .and_then(|r| r.strip_prefix("#/$defs/"))
        else {
            break;
        };
        match root.get("$defs").and_then(|defs| defs.get(name)) {
            Some(target) => schema = target,
            None => return,
        }
    }
    for choice in ["oneOf", "anyOf"] {
        for variant in schema
            .get(choice)
            .and_then(Value::as_array)
            .into_iter()
            .flatten()
        {
            collect_sections(root, variant, key, path, depth + 1, found);
        }
    }
    if let Some(properties) = schema.get("properties").and_then(Value::as_object) {
        if properties.contains_key(key) && !found.iter().any(|f| f == path) {
            found.push(path.to_owned());
        }
        for (name, child) in properties {
            collect_sections(root, child, key, &child_key(path, name), depth + 1, found);
        }
    }
    if let Some(items) = schema.get("items").filter(|i| i.is_object()) {
        collect_sections(root, items, key, &format!("{path}[]"), depth + 1, found);
    }
}

/// "; `partitions` is a key of `radio`: ..." when the key belongs to another section.
fn elsewhere(root: &Value, key: &str, here: &str) -> String {
    let mut sections: Vec<String> = sections_with_key(root, key)
        .into_iter()
        .filter(|s| s != here)
        .collect();
    // Nearest first: the sections sharing most of this one's path.
    let shared = |s: &String| {
        s.chars()
            .zip(here.chars())
            .take_while(|(a, b)| a == b)
            .count()
    };
    sections.sort_by_key(|s| std::cmp::Reverse(shared(s)));
    sections.truncate(3);
    let shown = |section: &str| section.replace("[]", "[i]");
    let Some(first) = sections.first() else {
        return String::new();
    };
    let spelled = |section: &str| match section {
        "" => format!("`{key}` at the top level"),
        s => match s.strip_suffix("[]") {
            Some(list) => format!("`{key}` in each entry of `{}`", shown(list)),
            None => format!("`{}.{key}`", shown(s)),
        },
    };
    let what = match first.strip_suffix("[]") {
        _ if first.is_empty() => "a top-level key".to_owned(),
        Some(list) => format!("a key of the entries of `{}`", shown(list)),
        None => format!("a key of `{}`", shown(first)),
    };
    let places: Vec<String> = sections.iter().map(|s| spelled(s)).collect();
    format!(
        "; `{key}` is {what}, not of this section: it belongs as {}",
        places.join(" or ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn problems(value: Value) -> Vec<Problem> {
        check_keys(&value, &crate::schema::json_schema())
    }

    #[test]
    fn unknown_keys_everywhere_are_all_reported_with_suggestions() {
        let found = problems(json!({
            "name": "x", "region": [[0, 0], [1, 0], [0, 1]], "robots": {"cuont": 3},
            "comm_rnage_m": 3,
            "obstacles": [{"circle": {"center": [0, 0], "radius_m": 1}}],
            "radio": {"loss": {"bernoulli": {"probabilty": 0.1}}}
        }));
        let paths: Vec<&str> = found.iter().map(|p| p.path.as_str()).collect();
        assert_eq!(
            paths,
            [
                "comm_rnage_m",
                "obstacles[0].circle.radius_m",
                "obstacles[0].circle",
                "radio.loss.bernoulli.probabilty",
                "radio.loss.bernoulli",
                "robots.cuont",
            ],
            "{found:#?}"
        );
        assert!(found[0].message.contains("did you mean `comm_range_m`?"));
        assert!(found[1].message.contains("did you mean `radius`?"));
        assert!(found[2].message.contains("missing required key `radius`"));
        assert!(found[5].message.contains("did you mean `count`?"));
    }

    #[test]
    fn missing_top_level_keys() {
        let found = problems(json!({"name": "x"}));
        let messages: Vec<&str> = found.iter().map(|p| p.message.as_str()).collect();
        assert_eq!(messages.len(), 2, "{messages:?}");
        assert!(messages[0].starts_with("missing required key `region`"));
        assert!(messages[1].starts_with("missing required key `robots`"));
    }

    #[test]
    fn a_choice_needs_exactly_one_tag() {
        let found = problems(json!({
            "name": "x", "region": [[0, 0], [1, 0], [0, 1]],
            "robots": {"count": 1},
            "obstacles": [{}, {"polygon": [], "circle": {"center": [0, 0], "radius": 1}}]
        }));
        assert_eq!(found.len(), 2, "{found:#?}");
        assert!(found[0].message.contains("empty object"));
        assert!(found[1].message.contains("not several"));
    }

    #[test]
    fn removed_odometry_keys_say_what_replaced_them() {
        let found = problems(json!({
            "name": "x", "region": [[0, 0], [1, 0], [0, 1]], "robots": {"count": 1},
            "robot": {"odometry": {"distance_error_m_per_m": 0.01, "heading_error_deg_per_deg": 0.01}}
        }));
        assert_eq!(found.len(), 2, "{found:#?}");
        assert!(found[0].message.contains("replaced by `distance_error`"));
        assert!(found[1].message.contains("replaced by `heading_error`"));
    }

    #[test]
    fn nulls_of_optional_keys_go_but_unknown_and_required_ones_stay() {
        let mut value = json!({
            "name": null, "obstacles": null, "comm_rnage_m": null,
            "robot": {"radius_m": null}, "faults": {"crashes": [{"robot": 0, "at_s": null}]}
        });
        strip_optional_nulls(&mut value, &crate::schema::json_schema());
        assert_eq!(
            value,
            json!({
                "name": null, "comm_rnage_m": null, "robot": {},
                "faults": {"crashes": [{"robot": 0, "at_s": null}]}
            })
        );
    }

    #[test]
    fn a_key_of_another_section_says_where_it_belongs() {
        let found = problems(json!({
            "name": "x", "region": [[0, 0], [1, 0], [0, 1]], "robots": {"count": 1},
            "faults": {"partitions": []}, "radius_m": 0.3,
            "radio": {"line_of_sight": true, "at_s": 1}
        }));
        let messages: Vec<&str> = found.iter().map(|p| p.message.as_str()).collect();
        assert_eq!(messages.len(), 3, "{found:#?}");
        assert!(messages.iter().any(|m| m.contains("`partitions` is a key of `radio`, not of this section: it belongs as `radio.partitions`")), "{messages:?}");
        assert!(
            messages
                .iter()
                .any(|m| m.contains("it belongs as `robot.radius_m`")),
            "{messages:?}"
        );
        assert!(
            messages
                .iter()
                .any(|m| m.contains("`at_s` in each entry of `faults.crashes`")),
            "{messages:?}"
        );
    }

    #[test]
    fn suggestions_only_for_near_misses() {
        assert_eq!(suggest("Seed", &["seed", "name"]), Some("seed"));
        assert_eq!(suggest("colour", &["count", "poses"]), None);
    }
}
