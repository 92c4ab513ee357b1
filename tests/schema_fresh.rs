//! docs/world.schema.json is the schema the code generates; it fails when it is stale.

use e2e_support::repo_root;

#[test]
fn committed_schema_matches_the_generated_one() {
    let path = repo_root().join("docs/world.schema.json");
    let committed = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let generated = trisearch_world::json_schema_string();
    assert!(
        committed == generated,
        "docs/world.schema.json is stale: regenerate it with\n    cargo run -p trisearch -- schema > docs/world.schema.json"
    );
}

#[test]
fn schema_describes_the_core_keys() {
    let schema = trisearch_world::json_schema();
    let required: Vec<&str> = schema["required"]
        .as_array()
        .map(|a| a.iter().filter_map(|v| v.as_str()).collect())
        .unwrap_or_default();
    assert_eq!(required, ["name", "region", "robots"]);
    for key in [
        "obstacles",
        "targets",
        "mission",
        "grid_side_m",
        "comm_range_m",
        "seed",
        "robot",
        "radio",
        "faults",
    ] {
        let description = schema["properties"][key]["description"]
            .as_str()
            .unwrap_or("");
        assert!(
            !description.is_empty(),
            "`{key}` has no description in the schema"
        );
    }
}
