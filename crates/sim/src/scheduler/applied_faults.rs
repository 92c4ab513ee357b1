//! The fault flags last pushed into the arena, so the arena is only told about changes.

use trisearch_control::RobotId;

use crate::arena::Arena;
use crate::error::SimError;
use crate::scheduler::faults::Faults;

/// The fault flags last pushed into the arena, so the arena is only told about changes.
#[derive(Debug)]
pub struct AppliedFaults {
    immobile: Vec<bool>,
    sonar_out: Vec<bool>,
    odometry_factor: Vec<f64>,
}

impl AppliedFaults {
    pub fn new(robots: usize) -> AppliedFaults {
        AppliedFaults {
            immobile: vec![false; robots],
            sonar_out: vec![false; robots],
            odometry_factor: vec![1.0; robots],
        }
    }

    pub fn sync(&mut self, faults: &Faults, arena: &mut Arena) -> Result<(), SimError> {
        for id in 0..self.immobile.len() {
            let robot = id as RobotId;
            let immobile = faults.is_immobile(robot);
            if immobile != self.immobile[id] {
                arena.set_wheels_locked(robot, immobile)?;
                self.immobile[id] = immobile;
            }
            let sonar_out = faults.sonar_dropped(robot);
            if sonar_out != self.sonar_out[id] {
                arena.set_sonar_dropout(robot, sonar_out)?;
                self.sonar_out[id] = sonar_out;
            }
            let factor = faults.odometry_factor(robot);
            if factor != self.odometry_factor[id] {
                arena.set_odometry_noise_factor(robot, factor)?;
                self.odometry_factor[id] = factor;
            }
        }
        Ok(())
    }
}
