//! The lockstep scheduler: robot threads, faults and the tick loop of a run.

pub mod agents;
pub mod faults;
pub mod run;

pub use run::{
    FailedRobot, RunOptions, RunOutcome, RunReport, VertexSummary, controller_context, run,
};
