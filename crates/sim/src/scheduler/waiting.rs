//! How a thread of the lockstep handshake waits for its turn: for a small team, a short
//! spin that gives its core away at every try, then parking; for a large team, parking
//! at once.
//!
//! Why: on the virtual machines this runs on, a parked thread takes tens of microseconds
//! to run again after `unpark` (a futex wake, an interrupt to the other core, that core
//! coming out of idle), and each tick of a small team needs two of those on its critical path,
//! more than its physics and controllers together (docs/benchmarks.md, "Waiting for a
//! turn"). A thread that keeps checking for a short while catches most of its wake-ups
//! awake. It calls `yield_now` between checks, so a runnable thread that has real work
//! (the scheduler's physics, the next robot of a wake chain) gets the core first. With
//! many threads it is the other way round: every spinning thread is one more runnable
//! thread for the kernel to cycle through, and the wake chains exist to keep that number
//! near the core count, so a large team parks at once; so do the runs of a sweep that
//! runs as many at once as there are cores.

use std::time::{Duration, Instant};

/// Teams of at most this many robots per core spin before parking (measured with
/// `wander`: spinning paid off at 8 and 15 robots on 2 cores, broke even at 30 and cost
/// a third at 100 and more than half at 1000).
pub const SPIN_ROBOTS_PER_CORE: usize = 8;

/// Fewest cores a run must have to itself for its threads to spin: on one core the
/// thread waited for can only run when the waiter gives its core away, so the spin saves
/// no wake-up and costs switches (measured: the Table I sweep, two runs at a time on
/// 2 cores, took 8 % longer spinning).
pub const SPIN_MIN_CORES: usize = 2;

/// How long a waiting thread of a small team keeps checking before it parks: longer than
/// the scheduler's own work between two ticks of a 15-robot team (about 0.1 ms), so that
/// a robot thread is still awake when its next request comes.
pub const SPIN: Duration = Duration::from_micros(200);

/// A way of waiting, fixed for the whole run (the default parks at once).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Waiting {
    spin: Duration,
}

impl Waiting {
    /// Park at once.
    pub const PARK: Waiting = Waiting {
        spin: Duration::ZERO,
    };

    /// Spin for [`SPIN`] first, then park.
    pub const SPIN_THEN_PARK: Waiting = Waiting { spin: SPIN };

    /// The way a team of `robots` threads waits when `runs_at_once` runs share `cores`.
    pub fn for_team(robots: usize, cores: usize, runs_at_once: usize) -> Waiting {
        let own_cores = cores / runs_at_once.max(1);
        if own_cores >= SPIN_MIN_CORES && robots <= SPIN_ROBOTS_PER_CORE * own_cores {
            Waiting::SPIN_THEN_PARK
        } else {
            Waiting::PARK
        }
    }

    /// Whether this way spins before parking.
    pub fn spins(&self) -> bool {
        !self.spin.is_zero()
    }

    /// Returns once `ready` is true. The thread is woken by `Thread::unpark`; whoever
    /// makes `ready` true must unpark it afterwards (a wake-up that comes while it spins
    /// only makes a later park return at once, and `ready` is checked again then).
    pub fn until(&self, mut ready: impl FnMut() -> bool) {
        if ready() {
            return;
        }
        if self.spins() {
            let deadline = Instant::now() + self.spin;
            loop {
                std::thread::yield_now();
                if ready() {
                    return;
                }
                if Instant::now() >= deadline {
                    break;
                }
            }
        }
        while !ready() {
            std::thread::park();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};

    #[test]
    fn small_teams_spin_and_large_ones_park() {
        assert_eq!(Waiting::for_team(3, 2, 1), Waiting::SPIN_THEN_PARK);
        assert_eq!(Waiting::for_team(16, 2, 1), Waiting::SPIN_THEN_PARK);
        assert_eq!(Waiting::for_team(17, 2, 1), Waiting::PARK);
        assert_eq!(Waiting::for_team(1000, 8, 1), Waiting::PARK);
        assert_eq!(Waiting::for_team(3, 2, 2), Waiting::PARK, "a core per run");
        assert_eq!(Waiting::for_team(3, 4, 2), Waiting::SPIN_THEN_PARK);
        assert_eq!(Waiting::for_team(3, 1, 1), Waiting::PARK, "one core");
        assert_eq!(Waiting::for_team(3, 2, 0), Waiting::SPIN_THEN_PARK);
    }

    /// Both ways return once the flag is set, whether the wake-up comes while the waiter
    /// spins (at once) or after it parked (past the spin).
    #[test]
    fn every_way_returns_once_ready_and_woken() {
        for waiting in [Waiting::PARK, Waiting::SPIN_THEN_PARK] {
            for delay_us in [0, 2 * SPIN.as_micros() as u64] {
                let flag = Arc::new(AtomicBool::new(false));
                let waiter = {
                    let flag = Arc::clone(&flag);
                    std::thread::spawn(move || waiting.until(|| flag.load(Ordering::Acquire)))
                };
                std::thread::sleep(Duration::from_micros(delay_us));
                flag.store(true, Ordering::Release);
                waiter.thread().unpark();
                waiter.join().expect("the waiter returns");
            }
        }
    }
}
