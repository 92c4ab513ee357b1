//! Which robots a transmission can physically reach this tick: the deterministic part of the
//! medium (range, blackouts, partitions, line of sight), and the receivers in range found
//! with a uniform spatial hash so that a thousand robots do not cost N² distance checks.

use std::collections::HashMap;

use trisearch_control::RobotId;
use trisearch_world::Point;
use trisearch_world::spec::{PartitionSpec, TimeWindowSpec};

/// Answers whether walls or obstacles block the straight segment between two points.
pub trait LineOfSight {
    fn blocked(&self, from: Point, to: Point) -> bool;
}

/// Line of sight in an empty plane: nothing is ever blocked.
#[derive(Debug, Clone, Copy, Default)]
pub struct OpenSpace;

impl LineOfSight for OpenSpace {
    fn blocked(&self, _from: Point, _to: Point) -> bool {
        false
    }
}

/// Robots bucketed into square cells of the communication range.
#[derive(Debug, Default)]
pub struct RangeIndex {
    cell_m: f64,
    cells: HashMap<(i64, i64), Vec<RobotId>>,
}

impl RangeIndex {
    /// Rebuilds the index for this tick's positions of the robots that can receive.
    pub fn rebuild(&mut self, cell_m: f64, positions: &[Point], listening: &[bool]) {
        self.cell_m = cell_m;
        for bucket in self.cells.values_mut() {
            bucket.clear();
        }
        for (id, position) in positions.iter().enumerate() {
            if listening.get(id).copied().unwrap_or(false) {
                let key = self.cell_of(position);
                // Robot ids are u32 throughout the simulator.
                self.cells.entry(key).or_default().push(id as RobotId);
            }
        }
    }

    fn cell_of(&self, p: &Point) -> (i64, i64) {
        (
            (p.x / self.cell_m).floor() as i64,
            (p.y / self.cell_m).floor() as i64,
        )
    }

    /// Ids of listening robots other than `sender` within `range_m` of `center`, ascending.
    pub fn within(
        &self,
        sender: RobotId,
        center: &Point,
        range_m: f64,
        positions: &[Point],
        out: &mut Vec<RobotId>,
    ) {
        out.clear();
        let (cx, cy) = self.cell_of(center);
        for dx in -1..=1 {
            for dy in -1..=1 {
                let Some(bucket) = self.cells.get(&(cx + dx, cy + dy)) else {
                    continue;
                };
                out.extend(bucket.iter().copied().filter(|&id| {
                    id != sender && (positions[id as usize] - center).norm() <= range_m
                }));
            }
        }
        // Bucket order depends on the map; sorting makes every later random draw happen in
        // receiver-id order.
        out.sort_unstable();
    }
}

/// Whether `t_s` lies in any of the half-open windows.
pub fn in_any_window(windows: &[TimeWindowSpec], t_s: f64) -> bool {
    windows.iter().any(|w| w.start_s <= t_s && t_s < w.end_s)
}

/// Whether a scheduled partition active at `t_s` separates the two robots.
pub fn partitioned(partitions: &[PartitionSpec], t_s: f64, a: RobotId, b: RobotId) -> bool {
    partitions
        .iter()
        .filter(|p| p.start_s <= t_s && t_s < p.end_s)
        .any(|p| group_of(p, a) != group_of(p, b))
}

/// The group index of a robot in a partition; robots in no listed group share one extra group.
fn group_of(partition: &PartitionSpec, robot: RobotId) -> usize {
    partition
        .groups
        .iter()
        .position(|g| g.contains(&robot))
        .unwrap_or(partition.groups.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_index_finds_exactly_the_robots_in_range() {
        let positions: Vec<Point> = (0..50)
            .map(|i| Point::new(f64::from(i) * 0.7, f64::from(i % 7) * 1.3))
            .collect();
        let listening = vec![true; positions.len()];
        let mut index = RangeIndex::default();
        index.rebuild(4.0, &positions, &listening);
        let mut found = Vec::new();
        for sender in 0..positions.len() {
            index.within(
                sender as RobotId,
                &positions[sender],
                4.0,
                &positions,
                &mut found,
            );
            let brute: Vec<RobotId> = (0..positions.len())
                .filter(|&j| j != sender && (positions[j] - positions[sender]).norm() <= 4.0)
                .map(|j| j as RobotId)
                .collect();
            assert_eq!(found, brute, "sender {sender}");
        }
    }

    #[test]
    fn robots_in_no_group_form_their_own_group() {
        let partition = PartitionSpec {
            start_s: 10.0,
            end_s: 20.0,
            groups: vec![vec![0, 1], vec![2]],
        };
        let partitions = [partition];
        assert!(!partitioned(&partitions, 15.0, 0, 1));
        assert!(partitioned(&partitions, 15.0, 0, 2));
        assert!(partitioned(&partitions, 15.0, 2, 3));
        assert!(!partitioned(&partitions, 15.0, 3, 4));
        assert!(!partitioned(&partitions, 20.0, 0, 2), "heals at end_s");
        assert!(!partitioned(&partitions, 9.9, 0, 2), "not before start_s");
    }
}
