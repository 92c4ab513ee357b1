//! The `idle` controller: stands still and never transmits.

use crate::controller::{Controller, ControllerContext, Reply};
use crate::observation::{Observation, Received};

#[derive(Debug, Default)]
pub struct Idle;

impl Idle {
    pub fn boxed(_context: &ControllerContext) -> Box<dyn Controller> {
        Box::new(Idle)
    }
}

impl Controller for Idle {
    fn step(&mut self, _observation: &Observation, _inbox: &[Received]) -> Reply {
        Reply::default()
    }
}
