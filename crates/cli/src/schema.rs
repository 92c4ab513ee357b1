//! `trisearch schema`: the JSON Schema of the world-file format, as committed in
//! docs/world.schema.json.

use crate::failure::{Failure, emit};

pub fn main() -> Result<(), Failure> {
    emit(&trisearch_world::json_schema_string())
}
