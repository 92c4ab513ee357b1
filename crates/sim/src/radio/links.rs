//! The deterministic part of the medium: line of sight, blackout windows and scheduled
//! partitions. (Receivers in range come from the simulator's neighbour grid.)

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
pub fn group_of(partition: &PartitionSpec, robot: RobotId) -> usize {
    partition
        .groups
        .iter()
        .position(|g| g.contains(&robot))
        .unwrap_or(partition.groups.len())
}

/// Robots joined into components, one link at a time (union-find).
#[derive(Debug, Clone)]
pub struct Components {
    parent: Vec<usize>,
}

impl Components {
    /// Every robot alone.
    pub fn new(robots: usize) -> Components {
        Components {
            parent: (0..robots).collect(),
        }
    }

    fn root(&mut self, mut robot: usize) -> usize {
        while self.parent[robot] != robot {
            // Halving the path keeps later lookups short.
            self.parent[robot] = self.parent[self.parent[robot]];
            robot = self.parent[robot];
        }
        robot
    }

    /// Whether `a` and `b` are in one component already.
    pub fn joined(&mut self, a: usize, b: usize) -> bool {
        self.root(a) == self.root(b)
    }

    /// Joins the components of `a` and `b`; the lower root stays the root, so that a
    /// component's root is its lowest robot id whatever the order of the links.
    pub fn join(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.root(a), self.root(b));
        let (low, high) = (ra.min(rb), ra.max(rb));
        self.parent[high] = low;
    }

    /// Per robot, the lowest robot id of its component.
    pub fn labels(mut self) -> Vec<RobotId> {
        (0..self.parent.len())
            .map(|r| self.root(r) as RobotId)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn a_component_is_labelled_by_its_lowest_robot_whatever_the_order_of_links() {
        let mut components = Components::new(6);
        components.join(5, 3);
        components.join(3, 4);
        components.join(1, 2);
        components.join(4, 1);
        assert!(components.joined(2, 5));
        assert!(!components.joined(0, 5));
        assert_eq!(components.labels(), vec![0, 1, 1, 1, 1, 1]);
    }
}
