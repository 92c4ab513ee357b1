//! The JSON Schema of world-file format v1, generated from the serde types in
//! [`crate::spec`] (their doc comments become the descriptions).

use crate::spec::WorldFile;

/// The schema as a JSON value.
pub fn json_schema() -> serde_json::Value {
    schemars::schema_for!(WorldFile).to_value()
}

/// The schema as `trisearch schema` prints it and `docs/world.schema.json` stores it:
/// pretty-printed, with a final newline.
pub fn json_schema_string() -> String {
    let mut text = serde_json::to_string_pretty(&json_schema()).unwrap_or_default();
    text.push('\n');
    text
}
