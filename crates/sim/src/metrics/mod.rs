//! Ground-truth metrics of a run, computed by the simulator from the world and the true
//! poses alone, never by the robots and never from a controller's parameters: area coverage
//! of the searchable area, target detection times, vertex coverage grid by grid, and how
//! far each robot's belief lies from the truth.

pub mod area;
pub mod belief;
pub mod grids;
pub mod scoring;
pub mod targets;
pub mod vertices;

pub use area::{AreaCoverage, CellOutcome, CoverageMap, THRESHOLDS};
pub use grids::{distinct_grids, grid_in_world, same_grid};
pub use scoring::{GridScore, VertexSummary, score_vertices};
pub use targets::TargetLog;
pub use vertices::{VertexArrival, VertexTruth, required_vertices_at_first_start};
