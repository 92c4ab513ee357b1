//! Ground-truth target detection: the time each target first lay within the sensing range
//! of some robot's true position (and in its line of sight when the detector needs it).

use trisearch_world::Point;

/// When each target was first sensed.
#[derive(Debug, Clone)]
pub struct TargetLog {
    targets: Vec<Point>,
    found_at_s: Vec<Option<f64>>,
}

impl TargetLog {
    pub fn new(targets: &[Point]) -> TargetLog {
        TargetLog {
            targets: targets.to_vec(),
            found_at_s: vec![None; targets.len()],
        }
    }

    /// Checks every unfound target against the robots' positions at time `t_s`;
    /// `visible(robot_position, target)` says whether nothing blocks the view.
    pub fn update(
        &mut self,
        t_s: f64,
        positions: &[Point],
        sensing_range_m: f64,
        visible: impl Fn(Point, Point) -> bool,
    ) {
        for (target, found) in self.targets.iter().zip(self.found_at_s.iter_mut()) {
            if found.is_some() {
                continue;
            }
            if positions
                .iter()
                .any(|p| (p - target).norm() <= sensing_range_m && visible(*p, *target))
            {
                *found = Some(t_s);
            }
        }
    }

    pub fn found_count(&self) -> usize {
        self.found_at_s.iter().filter(|f| f.is_some()).count()
    }

    pub fn all_found(&self) -> bool {
        !self.targets.is_empty() && self.found_count() == self.targets.len()
    }

    /// Per target, the time it was first sensed (None if never).
    pub fn times_s(&self) -> &[Option<f64>] {
        &self.found_at_s
    }
}
