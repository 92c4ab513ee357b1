//! Stage 1's round length, paced to the link's delay.
//!
//! Rule (1) is synchronous: θ_i(k+1) is the mean of θ_i(k) and the neighbours' θ_j(k).
//! On a link that delivers a beacon several rounds late, averaging the newest value heard
//! mixes the own value of round k with the neighbours' of round k − 2 or older; each robot
//! then overshoots (two robots swap sides every round) and the team's spread can grow. So
//! a round lasts at least as long as a beacon takes to arrive: every robot measures the age
//! of the beacons it hears (the send tick travels in the beacon, against the own clock),
//! rounds are the shortest multiple of the base round that covers that age plus one beacon
//! period, and the length spreads through the team as a maximum (each beacon carries the
//! sender's), so that every robot's round boundaries fall on the same ticks. With no delay
//! the round is the base round.

/// How long one stage-1 round lasts, and what was heard that lengthens it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RoundClock {
    base_ticks: u64,
    longest_ticks: u64,
    ticks: u64,
}

impl RoundClock {
    /// Rounds of `base_ticks`, never longer than `longest_ticks` (rounded up to a whole
    /// number of base rounds).
    pub fn new(base_ticks: u64, longest_ticks: u64) -> RoundClock {
        let base_ticks = base_ticks.max(1);
        RoundClock {
            base_ticks,
            longest_ticks: longest_ticks.div_ceil(base_ticks).max(1) * base_ticks,
            ticks: base_ticks,
        }
    }

    /// The current round length.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// A beacon that took `age_ticks` to arrive, from a robot that sends one every
    /// `beacon_every_ticks` and whose rounds last `advertised_ticks`.
    pub fn hear(&mut self, age_ticks: u64, beacon_every_ticks: u64, advertised_ticks: u64) {
        let needed = age_ticks.saturating_add(beacon_every_ticks);
        let wanted = needed.max(advertised_ticks);
        let whole = wanted
            .div_ceil(self.base_ticks)
            .saturating_mul(self.base_ticks);
        self.ticks = self.ticks.max(whole.min(self.longest_ticks));
    }

    /// Whether `tick` ends a round (rule (1) is applied on it).
    pub fn is_boundary(&self, tick: u64) -> bool {
        tick.is_multiple_of(self.ticks)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_undelayed_link_keeps_the_base_round() {
        let mut clock = RoundClock::new(5, 128);
        // Sent in one tick, heard in the next, a beacon every 2 ticks.
        clock.hear(1, 2, 5);
        clock.hear(2, 2, 0);
        assert_eq!(clock.ticks(), 5);
        assert!(clock.is_boundary(10) && !clock.is_boundary(12));
    }

    #[test]
    fn a_late_link_lengthens_the_round_to_cover_the_delay() {
        let mut clock = RoundClock::new(5, 128);
        clock.hear(10, 2, 5);
        assert_eq!(clock.ticks(), 15);
        clock.hear(50, 2, 5);
        assert_eq!(clock.ticks(), 55);
        // Never shorter again: a fresh beacon does not undo a slow link seen before.
        clock.hear(1, 2, 5);
        assert_eq!(clock.ticks(), 55);
    }

    #[test]
    fn the_longest_round_spreads_and_is_capped() {
        let mut clock = RoundClock::new(5, 128);
        clock.hear(1, 2, 33);
        assert_eq!(
            clock.ticks(),
            35,
            "a neighbour's longer round, in whole base rounds"
        );
        clock.hear(u64::MAX, 2, u64::MAX);
        assert_eq!(
            clock.ticks(),
            130,
            "capped at the longest, in whole base rounds"
        );
    }
}
