//! The lockstep scheduler: robot threads, faults and the tick loop of a run.

pub mod agents;
mod applied_faults;
pub mod context;
pub mod controller_clock;
pub mod faults;
pub mod run;
pub mod timings;
pub mod waiting;

pub use crate::metrics::{GridScore, VertexSummary};
pub use run::{
    ACCEPTED_AREA_COVERAGE, FailedRobot, RunOptions, RunOutcome, RunProgress, RunReport,
    controller_context, run, run_observed,
};
pub use timings::PhaseTimes;
