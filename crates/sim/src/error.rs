//! Errors of building and driving the physical simulation.

use thiserror::Error;

/// Why the simulator cannot run a world or a request.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    #[error("the world has no robots")]
    NoRobots,
    #[error("robot model: {field} must be finite and positive, got {value}")]
    BadRobotModel { field: &'static str, value: f64 },
    #[error("{what} must be finite and positive, got {value}")]
    BadParameter { what: &'static str, value: f64 },
    #[error("{what}: polygon needs at least 3 vertices, got {count}")]
    DegeneratePolygon { what: String, count: usize },
    #[error("{what} has a non-finite coordinate")]
    NonFiniteGeometry { what: String },
    #[error("expected {expected} commands (one per robot, in id order), got {got}")]
    CommandCount { expected: usize, got: usize },
    #[error("no robot with id {id} (the team has {count})")]
    UnknownRobot { id: u32, count: usize },
    /// A robot thread could not be started or vanished (scheduler).
    #[error("robot threads: {0}")]
    Thread(String),
    /// A run was configured inconsistently (scheduler).
    #[error("run configuration: {0}")]
    Config(String),
}
