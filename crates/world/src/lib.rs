//! World files for trisearch: the serde types of format v1 (`spec`), the validated
//! [`World`] every other crate consumes (`model`), and free-space geometry queries.
//!
//! This crate knows nothing about physics, robots' controllers or the simulator.

pub mod model;
pub mod spec;

pub use model::*;
