//! The lockstep scheduler: robot threads, faults and the tick loop of a run.

pub mod agents;
