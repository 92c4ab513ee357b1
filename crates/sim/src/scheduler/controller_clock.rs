//! How much CPU time the controllers take, for `trisearch bench`: each robot thread
//! reads its CPU clock around one step in [`SAMPLE_EVERY`], and the pool scales the
//! sampled time up to every step.
//!
//! Why CPU time: with thousands of robot threads runnable, a thread is often descheduled
//! inside `step`, and wall time would count the other threads' work as its own. Why
//! sampled: the thread CPU clock is a system call here, not a vDSO read (about 1 µs, with
//! the run queue's lock), and read twice around every step it was a tenth of the robot
//! threads' wake-up time at 10 000 threads (docs/benchmarks.md, "controllers").
//! Which steps are timed comes from a per-thread generator of its own, never from the
//! run's random streams, so measuring changes no run; it is not every k-th tick, which
//! could fall in step with a controller's own periods (re-plans every few ticks).

use std::time::Duration;

/// One step in this many is timed, on average.
pub const SAMPLE_EVERY: u64 = 4;

/// CPU time of the calling thread.
pub fn thread_cpu_time() -> Duration {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

/// Picks the steps a robot thread times.
#[derive(Debug, Clone)]
pub struct Sampler {
    state: u64,
}

impl Sampler {
    /// The sampler of robot `robot`'s thread.
    pub fn new(robot: u32) -> Sampler {
        Sampler {
            state: u64::from(robot).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03,
        }
    }

    /// Whether to time the next step.
    pub fn due(&mut self) -> bool {
        // splitmix64: cheap, and good enough to pick one step in four without a pattern.
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)).is_multiple_of(SAMPLE_EVERY)
    }
}

/// The sampled steps' CPU time and how many steps there were.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ControllerTime {
    sampled: Duration,
    sampled_steps: u64,
    steps: u64,
}

impl ControllerTime {
    /// One step, with its CPU time if it was timed.
    pub fn add(&mut self, spent: Option<Duration>) {
        self.steps += 1;
        if let Some(spent) = spent {
            self.sampled += spent;
            self.sampled_steps += 1;
        }
    }

    /// The estimated CPU time of every step: the sampled steps' mean times the steps
    /// (zero when none was timed).
    pub fn estimate(&self) -> Duration {
        if self.sampled_steps == 0 {
            return Duration::ZERO;
        }
        self.sampled
            .mul_f64(self.steps as f64 / self.sampled_steps as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn about_one_step_in_four_is_timed_on_every_thread() {
        for robot in [0, 1, 7, 9999] {
            let mut sampler = Sampler::new(robot);
            let timed = (0..40_000).filter(|_| sampler.due()).count();
            assert!((9_000..11_000).contains(&timed), "robot {robot}: {timed}");
        }
    }

    #[test]
    fn the_sampled_time_is_scaled_to_every_step() {
        let mut time = ControllerTime::default();
        assert_eq!(time.estimate(), Duration::ZERO);
        for k in 0..8 {
            time.add((k % 4 == 0).then_some(Duration::from_micros(10)));
        }
        // Two steps timed at 10 µs each, out of eight.
        assert_eq!(time.estimate(), Duration::from_micros(80));
    }
}
