//! A YAML document as a small tree of scalars, sequences and mappings, each node with the
//! line and column where it starts, so that a problem in a ROS map file can be reported
//! where it is. Built from yaml-rust2's parser events; only the first document is read.

use yaml_rust2::parser::{Event, MarkedEventReceiver, Parser};
use yaml_rust2::scanner::Marker;

/// A 1-based line and column (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Position {
    pub line: usize,
    pub column: usize,
}

impl Position {
    fn of(mark: Marker) -> Position {
        // yaml-rust2 counts lines from 1 and columns from 0.
        Position {
            line: mark.line(),
            column: mark.col() + 1,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    Scalar(String, Position),
    Sequence(Vec<Node>, Position),
    Mapping(Vec<(Node, Node)>, Position),
    /// An alias (`*name`): not something a map file needs, reported as such.
    Alias(Position),
}

impl Node {
    pub fn position(&self) -> Position {
        match self {
            Node::Scalar(_, at)
            | Node::Sequence(_, at)
            | Node::Mapping(_, at)
            | Node::Alias(at) => *at,
        }
    }
}

/// Parses `text`; a syntax error comes back with its position and yaml-rust2's words.
pub fn parse(text: &str) -> Result<Option<Node>, (Position, String)> {
    let mut builder = Builder::default();
    Parser::new_from_str(text)
        .load(&mut builder, false)
        .map_err(|error| (Position::of(*error.marker()), error.info().to_owned()))?;
    Ok(builder.root)
}

/// A collection whose end has not come yet.
#[derive(Debug)]
enum Open {
    Sequence(Vec<Node>, Position),
    /// Keys and values alternate.
    Mapping(Vec<Node>, Position),
}

#[derive(Debug, Default)]
struct Builder {
    open: Vec<Open>,
    root: Option<Node>,
}

impl Builder {
    fn add(&mut self, node: Node) {
        match self.open.last_mut() {
            Some(Open::Sequence(items, _) | Open::Mapping(items, _)) => items.push(node),
            None => {
                if self.root.is_none() {
                    self.root = Some(node);
                }
            }
        }
    }
}

impl MarkedEventReceiver for Builder {
    fn on_event(&mut self, event: Event, mark: Marker) {
        let at = Position::of(mark);
        match event {
            Event::Scalar(text, ..) => self.add(Node::Scalar(text, at)),
            Event::Alias(_) => self.add(Node::Alias(at)),
            Event::SequenceStart(..) => self.open.push(Open::Sequence(Vec::new(), at)),
            Event::MappingStart(..) => self.open.push(Open::Mapping(Vec::new(), at)),
            Event::SequenceEnd | Event::MappingEnd => {
                let node = match self.open.pop() {
                    Some(Open::Sequence(items, at)) => Node::Sequence(items, at),
                    Some(Open::Mapping(items, at)) => Node::Mapping(pairs(items), at),
                    None => return,
                };
                self.add(node);
            }
            _ => {}
        }
    }
}

fn pairs(items: Vec<Node>) -> Vec<(Node, Node)> {
    let mut pairs = Vec::with_capacity(items.len() / 2);
    let mut items = items.into_iter();
    while let (Some(key), Some(value)) = (items.next(), items.next()) {
        pairs.push((key, value));
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nodes_carry_their_line_and_column() {
        let root = parse("image: map.pgm\norigin: [-1.5, 2, 0]\n")
            .expect("parsed")
            .expect("a document");
        let Node::Mapping(entries, _) = root else {
            panic!("not a mapping: {root:?}");
        };
        assert_eq!(
            entries[0].1,
            Node::Scalar("map.pgm".into(), Position { line: 1, column: 8 })
        );
        let Node::Sequence(items, at) = &entries[1].1 else {
            panic!("not a sequence");
        };
        assert_eq!(*at, Position { line: 2, column: 9 });
        assert_eq!(
            items[0],
            Node::Scalar(
                "-1.5".into(),
                Position {
                    line: 2,
                    column: 10
                }
            )
        );
    }

    #[test]
    fn syntax_errors_have_a_position() {
        let (at, _) = parse("image: map.pgm\norigin: [1, 2\n").expect_err("unclosed");
        assert_eq!(at.line, 3);
    }
}
