//! The world side of trisearch: the rapier2d world built from a validated World,
//! differential-drive bodies, sensors with noise, the radio medium, faults, the lockstep
//! scheduler running each robot's controller on its own thread, the recorder and the
//! ground-truth metrics.

pub mod radio;
pub mod error;
pub mod scheduler;

pub use error::SimError;
