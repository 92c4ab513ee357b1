//! Diagnostics: what is wrong with a world file, where, and what is allowed.
//!
//! A loader or validator never stops at the first problem; it collects every
//! [`Diagnostic`] it can find into [`Diagnostics`], which is the error type of the crate.

use std::fmt;

/// One problem in one world file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// The file (or source name) the problem is in.
    pub file: String,
    /// JSON path of the offending value, e.g. `obstacles[2].circle.radius`; empty when the
    /// problem concerns the whole file (unreadable, empty, not UTF-8).
    pub json_path: String,
    /// 1-based line of the offending value, when known.
    pub line: Option<usize>,
    /// 1-based column (in characters) of the offending value, when known.
    pub column: Option<usize>,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for Diagnostic {
    /// `FILE:LINE:COL: PATH: MESSAGE`, leaving out the parts that are unknown.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(column) = self.column {
                write!(f, ":{column}")?;
            }
        }
        if !self.json_path.is_empty() {
            write!(f, ": {}", self.json_path)?;
        }
        write!(f, ": {}", self.message)
    }
}

/// Every problem found in a world file, in the order of the file where possible.
#[derive(Debug, Clone, PartialEq, Eq, Default, thiserror::Error)]
pub struct Diagnostics {
    pub items: Vec<Diagnostic>,
}

impl Diagnostics {
    /// A single problem about a whole file (no path, no position).
    pub fn file_level(file: &str, message: impl Into<String>) -> Self {
        Self {
            items: vec![Diagnostic {
                file: file.to_owned(),
                json_path: String::new(),
                line: None,
                column: None,
                message: message.into(),
            }],
        }
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn iter(&self) -> std::slice::Iter<'_, Diagnostic> {
        self.items.iter()
    }

    /// Sorts by position (problems without a position last, keeping their order), so that
    /// a reader goes through the file from top to bottom.
    pub(crate) fn sort_by_position(&mut self) {
        self.items
            .sort_by_key(|d| (d.line.is_none(), d.line.unwrap_or(0), d.column.unwrap_or(0)));
    }
}

impl fmt::Display for Diagnostics {
    /// One diagnostic per line.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.items.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{d}")?;
        }
        Ok(())
    }
}

impl<'a> IntoIterator for &'a Diagnostics {
    type Item = &'a Diagnostic;
    type IntoIter = std::slice::Iter<'a, Diagnostic>;
    fn into_iter(self) -> Self::IntoIter {
        self.items.iter()
    }
}

/// A problem found by validation, before it is given a file name and a position.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Problem {
    pub path: String,
    pub message: String,
    /// Whether the position to show is the key naming the value (unknown keys) rather
    /// than the value itself.
    pub at_key: bool,
}

impl Problem {
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            message: message.into(),
            at_key: false,
        }
    }

    pub fn at_key(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            at_key: true,
            ..Self::new(path, message)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_has_file_line_column_path_message() {
        let d = Diagnostic {
            file: "w.json".into(),
            json_path: "obstacles[2].circle.radius".into(),
            line: Some(7),
            column: Some(42),
            message: "radius must be > 0 m (got -1)".into(),
        };
        assert_eq!(
            d.to_string(),
            "w.json:7:42: obstacles[2].circle.radius: radius must be > 0 m (got -1)"
        );
    }

    #[test]
    fn display_leaves_out_unknown_parts() {
        let d = Diagnostics::file_level("w.json", "the file is empty");
        assert_eq!(d.to_string(), "w.json: the file is empty");
    }
}
