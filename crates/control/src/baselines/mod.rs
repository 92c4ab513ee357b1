//! Simple controllers kept as baselines and as radio/physics load for tests: `idle` stands
//! still and says nothing; `wander` drives, avoids obstacles with its sonar, turns at random
//! and broadcasts a heartbeat once a second.

mod idle;
mod wander;

pub use idle::Idle;
pub use wander::{Heartbeat, Wander};
