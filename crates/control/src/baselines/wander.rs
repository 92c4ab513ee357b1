//! The `wander` controller: a random walk with sonar obstacle avoidance.
//!
//! It drives forward; when a front transducer sees something closer than a safety distance
//! it turns towards the side with more room; otherwise, now and then, it picks a new random
//! turn. Once a second it broadcasts a small heartbeat so the radio carries traffic.

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::controller::{Controller, ControllerContext, Reply};
use crate::observation::{Command, Observation, Outgoing, Received, RobotId};

/// Obstacles closer than this in front make the robot turn away.
const SAFETY_DISTANCE_M: f64 = 0.9;
/// Transducers within this angle of straight ahead count as "front".
const FRONT_HALF_ANGLE_RAD: f64 = 0.6;
/// Mean time between random heading changes.
const MEAN_TURN_INTERVAL_S: f64 = 4.0;
/// Fraction of the maximum speed used when the way is clear.
const CRUISE_FRACTION: f64 = 0.8;

/// The heartbeat a wandering robot broadcasts once a second.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Heartbeat {
    pub id: RobotId,
    pub tick: u64,
}

impl Heartbeat {
    const MAGIC: u8 = 0x48; // 'H'
    pub const BYTES: usize = 13;

    pub fn encode(&self) -> Vec<u8> {
        let mut bytes = Vec::with_capacity(Self::BYTES);
        bytes.push(Self::MAGIC);
        bytes.extend_from_slice(&self.id.to_le_bytes());
        bytes.extend_from_slice(&self.tick.to_le_bytes());
        bytes
    }

    pub fn decode(bytes: &[u8]) -> Option<Heartbeat> {
        if bytes.len() != Self::BYTES || bytes[0] != Self::MAGIC {
            return None;
        }
        Some(Heartbeat {
            id: RobotId::from_le_bytes(bytes[1..5].try_into().ok()?),
            tick: u64::from_le_bytes(bytes[5..13].try_into().ok()?),
        })
    }
}

#[derive(Debug)]
pub struct Wander {
    id: RobotId,
    rng: Pcg64,
    cruise_m_s: f64,
    max_turn_rad_s: f64,
    heartbeat_every_ticks: u64,
    /// Turn rate of the current random leg and the ticks it lasts.
    leg_turn_rad_s: f64,
    leg_ticks_left: u64,
    tick_s: f64,
    /// Heartbeats heard, by sender (a liveness view a test can check).
    heard: Vec<Heartbeat>,
}

impl Wander {
    pub fn new(context: &ControllerContext) -> Wander {
        let tick_s = context.tick_s.max(1e-3);
        Wander {
            id: context.id,
            rng: Pcg64::seed_from_u64(context.seed),
            cruise_m_s: CRUISE_FRACTION * context.max_speed_m_s,
            max_turn_rad_s: context.max_turn_rate_rad_s,
            heartbeat_every_ticks: (1.0 / tick_s).round().max(1.0) as u64,
            leg_turn_rad_s: 0.0,
            leg_ticks_left: 0,
            tick_s,
            heard: Vec::new(),
        }
    }

    pub fn boxed(context: &ControllerContext) -> Box<dyn Controller> {
        Box::new(Wander::new(context))
    }

    fn avoidance_turn(&self, observation: &Observation) -> Option<f64> {
        let blocked = observation
            .sonar
            .iter()
            .any(|s| s.bearing_rad.abs() <= FRONT_HALF_ANGLE_RAD && s.range_m < SAFETY_DISTANCE_M);
        if !blocked {
            return None;
        }
        // Turn towards the side whose transducers report more room in total.
        let room = |left: bool| -> f64 {
            observation
                .sonar
                .iter()
                .filter(|s| s.bearing_rad.abs() < std::f64::consts::FRAC_PI_2 + 1e-6)
                .filter(|s| (s.bearing_rad > 0.0) == left)
                .map(|s| s.range_m)
                .sum()
        };
        let direction = if room(true) >= room(false) { 1.0 } else { -1.0 };
        Some(direction * self.max_turn_rad_s)
    }

    fn next_leg(&mut self) {
        let mean_ticks = MEAN_TURN_INTERVAL_S / self.tick_s;
        self.leg_ticks_left = self.rng.random_range(1..=(2.0 * mean_ticks) as u64 + 1);
        self.leg_turn_rad_s = self.rng.random_range(-0.5..=0.5) * self.max_turn_rad_s;
    }
}

impl Controller for Wander {
    fn step(&mut self, observation: &Observation, inbox: &[Received]) -> Reply {
        self.heard
            .extend(inbox.iter().filter_map(|r| Heartbeat::decode(&r.payload)));
        let command = match self.avoidance_turn(observation) {
            Some(turn) => Command {
                linear_m_s: 0.0,
                angular_rad_s: turn,
            },
            None => {
                if self.leg_ticks_left == 0 {
                    self.next_leg();
                }
                self.leg_ticks_left -= 1;
                Command {
                    linear_m_s: self.cruise_m_s,
                    angular_rad_s: self.leg_turn_rad_s,
                }
            }
        };
        let mut outbox = Vec::new();
        if observation.tick.is_multiple_of(self.heartbeat_every_ticks) {
            let beat = Heartbeat {
                id: self.id,
                tick: observation.tick,
            };
            outbox.push(Outgoing {
                payload: beat.encode(),
            });
        }
        Reply { command, outbox }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observation::SonarReading;

    fn context() -> ControllerContext {
        ControllerContext::pioneer(2, 9)
    }

    fn observation(tick: u64, front_range_m: f64) -> Observation {
        let sonar = [90.0f64, 50.0, 30.0, 10.0, -10.0, -30.0, -50.0, -90.0]
            .iter()
            .map(|deg| SonarReading {
                bearing_rad: deg.to_radians(),
                range_m: if deg.abs() < 35.0 { front_range_m } else { 5.0 },
            })
            .collect();
        Observation {
            tick,
            tick_s: 0.1,
            sonar,
            ..Observation::default()
        }
    }

    #[test]
    fn stops_and_turns_in_front_of_a_wall() {
        let mut wander = Wander::new(&context());
        let reply = wander.step(&observation(3, 0.4), &[]);
        assert_eq!(reply.command.linear_m_s, 0.0);
        assert!(reply.command.angular_rad_s.abs() > 0.0);
    }

    #[test]
    fn drives_when_clear_and_beats_once_a_second() {
        let mut wander = Wander::new(&context());
        let mut beats = 0;
        for tick in 0..50 {
            let reply = wander.step(&observation(tick, 5.0), &[]);
            assert!(reply.command.linear_m_s > 0.0);
            for out in &reply.outbox {
                let beat = Heartbeat::decode(&out.payload).expect("heartbeat decodes");
                assert_eq!(beat, Heartbeat { id: 2, tick });
                beats += 1;
            }
        }
        assert_eq!(beats, 5, "one heartbeat per second over 5 s");
    }
}
