//! Seeded random streams. Every stream of a run is derived from (world seed, purpose, robot
//! id) with PCG-64, a portable generator whose output is specified bit for bit, so a seed
//! means the same run on every platform and no stream's draws depend on another's.

use rand_pcg::Pcg64;

/// What a random stream is for. The discriminants are part of the seed derivation: changing
/// one changes every run, so new purposes get new numbers and old ones are never reused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u64)]
pub enum Purpose {
    Sonar = 1,
    Odometry = 2,
    RangeBearing = 3,
    TargetDetector = 4,
    /// The radio medium (one stream for the whole medium: use robot id 0).
    Radio = 5,
    /// Fault injection (random crashes and the like).
    Faults = 6,
    /// A robot controller's own stream (its seed in ControllerContext).
    Controller = 7,
}

/// One round of SplitMix64: a bijective 64-bit mixer, used so that nearby seeds, purposes
/// and ids give unrelated generator states.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The stream of `purpose` for robot `robot` in a run seeded with `seed`.
pub fn stream(seed: u64, purpose: Purpose, robot: u32) -> Pcg64 {
    let a = splitmix64(seed);
    let b = splitmix64(a ^ splitmix64(purpose as u64));
    let c = splitmix64(b ^ splitmix64(u64::from(robot).wrapping_add(0x5851_F42D_4C95_7F2D)));
    let d = splitmix64(c);
    let state = (u128::from(c) << 64) | u128::from(d);
    // PCG's stream selector only needs to differ between streams; it is made odd inside.
    let selector = (u128::from(b) << 64) | u128::from(splitmix64(d ^ a));
    Pcg64::new(state, selector)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_differ_by_seed_purpose_and_robot() {
        let first = |s: u64, p: Purpose, r: u32| stream(s, p, r).next_u64();
        let base = first(1, Purpose::Sonar, 0);
        assert_eq!(base, first(1, Purpose::Sonar, 0));
        assert_ne!(base, first(2, Purpose::Sonar, 0));
        assert_ne!(base, first(1, Purpose::Odometry, 0));
        assert_ne!(base, first(1, Purpose::Sonar, 1));
    }
}
