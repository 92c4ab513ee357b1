//! The Controller trait an algorithm implements, and what it is told at start.

use crate::observation::{Command, Observation, Outgoing, Received, RobotId};

/// What the team is asked to do (mirrors the world file's `mission`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MissionKind {
    Explore,
    Targets,
    Patrol,
}

/// What a robot knows about itself and its task when it starts: its own specification and
/// the mission parameters, never the world.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerContext {
    pub id: RobotId,
    /// Seed of this robot's own random stream (derived from the world seed and the id).
    pub seed: u64,
    pub tick_s: f64,
    pub radius_m: f64,
    pub wheel_base_m: f64,
    pub max_speed_m_s: f64,
    pub max_turn_rate_rad_s: f64,
    pub sonar_min_range_m: f64,
    pub sonar_max_range_m: f64,
    pub comm_range_m: f64,
    pub grid_side_m: f64,
    pub sensing_range_m: f64,
    pub mission: MissionKind,
    /// Number of targets to find (mission `targets`), 0 otherwise.
    pub targets_total: u32,
}

/// One tick's reply of a controller: what to drive and what to broadcast.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Reply {
    pub command: Command,
    pub outbox: Vec<Outgoing>,
}

/// An algorithm driving one robot. It runs on its own thread and owns all its state.
pub trait Controller: Send {
    /// One control tick: read the observation and the packets delivered this tick, return
    /// the drive command and the broadcasts.
    fn step(&mut self, observation: &Observation, inbox: &[Received]) -> Reply;
}

/// Builds a controller for one robot.
pub type ControllerFactory = fn(&ControllerContext) -> Box<dyn Controller>;
