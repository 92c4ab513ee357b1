//! Ground-truth recording: the true poses of every robot sampled every N ticks, stored
//! compactly (f32 triples, about 1 cm and 0.1 µrad resolution at these scales) for figures,
//! replays and metrics, and a digest of the trajectory for determinism checks.

use trisearch_world::Pose;

/// A sampled trajectory of the whole team.
#[derive(Debug, Clone)]
pub struct Recorder {
    period_ticks: u64,
    robot_count: usize,
    ticks: Vec<u64>,
    /// `[x_m, y_m, heading_rad]` per robot per sample, sample-major.
    poses: Vec<[f32; 3]>,
}

impl Recorder {
    /// A recorder sampling every `period_ticks` ticks (at least 1).
    pub fn new(robot_count: usize, period_ticks: u64) -> Recorder {
        Recorder {
            period_ticks: period_ticks.max(1),
            robot_count,
            ticks: Vec::new(),
            poses: Vec::new(),
        }
    }

    pub fn period_ticks(&self) -> u64 {
        self.period_ticks
    }

    pub fn robot_count(&self) -> usize {
        self.robot_count
    }

    /// Records `poses` if `tick` falls on the sampling period.
    pub fn offer(&mut self, tick: u64, poses: &[Pose]) {
        if tick.is_multiple_of(self.period_ticks) {
            self.record(tick, poses);
        }
    }

    /// Records `poses` at `tick` unconditionally (e.g. the final state of a run).
    pub fn record(&mut self, tick: u64, poses: &[Pose]) {
        if self.ticks.last() == Some(&tick) {
            return;
        }
        self.ticks.push(tick);
        self.poses.extend(
            poses
                .iter()
                .take(self.robot_count)
                .map(|p| [p.x_m as f32, p.y_m as f32, p.heading_rad as f32]),
        );
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.ticks.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ticks.is_empty()
    }

    /// The tick of each sample.
    pub fn ticks(&self) -> &[u64] {
        &self.ticks
    }

    /// The team's poses at sample `k`, in robot-id order.
    pub fn sample(&self, k: usize) -> Option<&[[f32; 3]]> {
        let start = k.checked_mul(self.robot_count)?;
        self.poses.get(start..start + self.robot_count)
    }

    /// One robot's trajectory, sample by sample.
    pub fn trajectory(&self, robot: usize) -> impl Iterator<Item = [f32; 3]> + '_ {
        self.poses
            .iter()
            .skip(robot)
            .step_by(self.robot_count.max(1))
            .copied()
    }

    /// A 64-bit FNV-1a digest of every sample's tick and pose bits. Equal digests mean
    /// bit-identical recorded trajectories.
    pub fn digest(&self) -> u64 {
        let mut h = Fnv::new();
        for (k, tick) in self.ticks.iter().enumerate() {
            h.write(&tick.to_le_bytes());
            for pose in self.sample(k).unwrap_or(&[]) {
                for v in pose {
                    h.write(&v.to_bits().to_le_bytes());
                }
            }
        }
        h.finish()
    }
}

/// FNV-1a, 64-bit: tiny, stable across Rust versions and platforms (unlike `DefaultHasher`).
struct Fnv(u64);

impl Fnv {
    fn new() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    fn finish(&self) -> u64 {
        self.0
    }
}
