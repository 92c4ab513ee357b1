//! Ground-truth metrics of a run, computed by the simulator from the true poses, never by
//! the robots: area coverage, target detection times.

pub mod area;
pub mod targets;
pub mod vertices;

pub use area::AreaCoverage;
pub use targets::TargetLog;
pub use vertices::{VertexTruth, distinct_grids, grid_in_world};
