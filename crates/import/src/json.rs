//! A world file as JSON text laid out for people: serde_json's pretty printing (keys in
//! the order of the format, two-space indents) with every list of numbers (a point) on
//! one line, as the shipped worlds are written.

use trisearch_world::spec::WorldFile;

/// `file` as indented JSON text ending with a newline.
pub fn to_text(file: &WorldFile) -> Result<String, serde_json::Error> {
    let pretty = serde_json::to_string_pretty(file)?;
    let mut text = inline_number_lists(&pretty);
    text.push('\n');
    Ok(text)
}

/// `text` with each `[` … `]` that holds only numbers written on one line.
fn inline_number_lists(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_string = false;
    let mut escaped = false;
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if in_string {
            in_string = escaped || c != '"';
            escaped = !escaped && c == '\\';
        } else if c == '"' {
            in_string = true;
        } else if c == '['
            && let Some(end) = rest.find(']')
            && rest[1..end]
                .chars()
                .all(|c| c.is_ascii_digit() || "-+.eE,".contains(c) || c.is_whitespace())
        {
            let numbers: Vec<&str> = rest[1..end].split(',').map(str::trim).collect();
            out.push('[');
            out.push_str(&numbers.join(", "));
            out.push(']');
            rest = &rest[end + 1..];
            continue;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_go_on_one_line_and_strings_are_left_alone() {
        let text =
            "{\n  \"a\": [\n    1.5,\n    -2\n  ],\n  \"b\": \"[\\\"3,\\n 4]\",\n  \"c\": []\n}";
        assert_eq!(
            inline_number_lists(text),
            "{\n  \"a\": [1.5, -2],\n  \"b\": \"[\\\"3,\\n 4]\",\n  \"c\": []\n}"
        );
    }
}
