//! The loader never panics: random bytes, and shipped worlds mutated byte by byte or with
//! hostile numbers, all come back as a `World` or as diagnostics.

use proptest::prelude::*;
use trisearch_world::{World, parse_bytes};

fn worlds_text() -> Vec<Vec<u8>> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../worlds");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .map(|entries| entries.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.retain(|p: &std::path::PathBuf| p.extension().is_some_and(|e| e == "json"));
    files.sort();
    files.iter().filter_map(|p| std::fs::read(p).ok()).collect()
}

/// Parses and validates; any outcome but a panic is fine.
fn load(bytes: &[u8]) -> bool {
    match parse_bytes(bytes, "fuzz.json") {
        Ok((file, source)) => World::from_file_with_source(file, &source).is_ok(),
        Err(diagnostics) => {
            assert!(!diagnostics.is_empty(), "an error without diagnostics");
            false
        }
    }
}

const ALPHABET: &[u8] = b"{}[],:\"-+.0123456789eE \n\\tnul";
const NUMBERS: &[&str] = &[
    "-1",
    "0",
    "-0",
    "1e308",
    "1e-320",
    "99999999999999999999",
    "3.5",
    "-1e6",
    "4294967296",
    "1000",
    "\"x\"",
    "null",
    "[]",
    "{}",
    "true",
];

#[derive(Debug, Clone)]
enum Edit {
    Delete(usize),
    Insert(usize, u8),
    Replace(usize, u8),
    Number(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), 0..ALPHABET.len()).prop_map(|(i, c)| Edit::Insert(i, ALPHABET[c])),
        (any::<usize>(), 0..ALPHABET.len()).prop_map(|(i, c)| Edit::Replace(i, ALPHABET[c])),
        (any::<usize>(), 0..NUMBERS.len()).prop_map(|(i, n)| Edit::Number(i, n)),
    ]
}

/// Replaces the `which`-th number of the text (modulo their count) by `NUMBERS[n]`.
fn replace_number(text: &mut Vec<u8>, which: usize, n: usize) {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if text[i].is_ascii_digit() && (i == 0 || !text[i - 1].is_ascii_alphanumeric()) {
            let start = if i > 0 && text[i - 1] == b'-' {
                i - 1
            } else {
                i
            };
            let mut end = i;
            while end < text.len() && (text[end].is_ascii_digit() || b".eE+-".contains(&text[end]))
            {
                end += 1;
            }
            spans.push((start, end));
            i = end;
        } else {
            i += 1;
        }
    }
    if let Some(&(start, end)) = spans.get(which % spans.len().max(1)) {
        text.splice(start..end, NUMBERS[n].bytes());
    }
}

fn apply(mut text: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for edit in edits {
        let len = text.len().max(1);
        match *edit {
            Edit::Delete(i) if !text.is_empty() => {
                text.remove(i % len);
            }
            Edit::Insert(i, c) => text.insert(i % (text.len() + 1), c),
            Edit::Replace(i, c) if !text.is_empty() => text[i % len] = c,
            Edit::Number(i, n) => replace_number(&mut text, i, n),
            _ => {}
        }
    }
    text
}

#[test]
fn the_shipped_worlds_load() {
    let worlds = worlds_text();
    assert!(worlds.len() >= 5);
    for text in &worlds {
        assert!(load(text), "{}", String::from_utf8_lossy(text));
    }
}

#[test]
fn number_mutations_hit_every_hostile_value() {
    // Guards the fuzzing below: the mutation really lands in the text.
    let worlds = worlds_text();
    for (n, value) in NUMBERS.iter().enumerate() {
        let mut text = worlds[0].clone();
        replace_number(&mut text, 3, n);
        assert!(
            String::from_utf8_lossy(&text).contains(value),
            "`{value}` not inserted"
        );
        load(&text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        load(&bytes);
    }

    #[test]
    fn random_json_like_text_never_panics(
        text in proptest::collection::vec(proptest::sample::select(ALPHABET.to_vec()), 0..200)
    ) {
        load(&text);
    }

    #[test]
    fn mutated_worlds_never_panic(
        which in 0usize..5,
        edits in proptest::collection::vec(edit(), 1..6),
    ) {
        let worlds = worlds_text();
        let text = apply(worlds[which % worlds.len()].clone(), &edits);
        load(&text);
    }
}
