//! The robot side of trisearch: what a real robot senses ([`Observation`]), what it may
//! command ([`Command`]) and broadcast ([`Outgoing`]), the [`Controller`] trait an algorithm
//! implements, and the algorithms themselves.
//!
//! This crate never depends on the simulator, the world files or rapier: a controller sees
//! only what a robot would, so it is unit-testable without physics.

pub mod controller;
pub mod observation;

pub use controller::*;
pub use observation::*;
