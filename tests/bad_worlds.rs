//! Every file of tests/bad-worlds/ is refused by `trisearch validate` with exit code 2, no
//! panic, and a message containing each line of its `.expected` file, none of them in
//! serde's words.

use std::path::Path;

use e2e_support::{repo_root, run_trisearch};

/// serde's vocabulary, which means nothing to a world-file author (its type names,
/// variants, maps and sequences).
const JARGON: [&str; 12] = [
    "invalid type",
    "invalid value",
    "invalid length",
    "string or map",
    "untagged",
    "variant",
    "struct ",
    "sequence",
    "u32",
    "f64",
    "Spec",
    "missing field",
];

#[test]
fn every_bad_world_is_refused_with_its_expected_message() {
    let dir = repo_root().join("tests/bad-worlds");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|ext| ext == "json"))
        .collect();
    files.sort();
    assert!(
        files.len() >= 25,
        "only {} bad worlds in {}",
        files.len(),
        dir.display()
    );

    let mut failures = Vec::new();
    for file in &files {
        if let Err(why) = check(file) {
            failures.push(why);
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} bad worlds misbehaved:\n\n{}",
        failures.len(),
        files.len(),
        failures.join("\n\n")
    );
}

fn check(file: &Path) -> Result<(), String> {
    let relative = file.strip_prefix(repo_root()).unwrap_or(file);
    let expected_path = file.with_extension("expected");
    let expected = std::fs::read_to_string(&expected_path)
        .map_err(|e| format!("{}: no expected file ({e})", relative.display()))?;
    let output = run_trisearch([Path::new("validate"), relative]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    let all = format!("{stdout}{stderr}");
    let mut problems = Vec::new();
    if output.status.code() != Some(2) {
        problems.push(format!("exit code {:?}, expected 2", output.status.code()));
    }
    if stderr.contains("panicked") || stderr.contains("RUST_BACKTRACE") {
        problems.push("it panicked".to_owned());
    }
    if stdout.contains("ok ") {
        problems.push("it printed an `ok` line".to_owned());
    }
    if let Some(word) = JARGON.iter().find(|word| all.contains(*word)) {
        problems.push(format!("it speaks serde: `{word}`"));
    }
    for wanted in expected.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if !all.contains(wanted) {
            problems.push(format!("missing: {wanted}"));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{}:\n  {}\n  --- actual output ---\n{}",
            relative.display(),
            problems.join("\n  "),
            all.trim_end()
        ))
    }
}
