//! `trisearch schema`: the JSON Schema of the world-file format, as committed in
//! docs/world.schema.json.

use std::process::ExitCode;

pub fn main() -> ExitCode {
    print!("{}", trisearch_world::json_schema_string());
    ExitCode::SUCCESS
}
