//! When a robot is done (rule (4): no unvisited vertex left; rule (5): every target known to
//! be found; patrol: never), and the patrol period in ticks.

use trisearch_lattice::TopoMap;

use crate::controller::MissionKind;

/// Whether the robot has nothing left to do.
/// `out_of_reach`: the unvisited vertices the map still has are ones this robot found no
/// way to (trisearch).
pub fn finished(
    mission: MissionKind,
    map: &TopoMap,
    out_of_reach: bool,
    targets_known: usize,
    targets_total: u32,
) -> bool {
    let explored = !map.has_unvisited() || out_of_reach;
    match mission {
        MissionKind::Explore => explored,
        // Rule (5); with no targets to find it is the explore rule.
        MissionKind::Targets if targets_total > 0 => targets_known >= targets_total as usize,
        MissionKind::Targets => explored,
        MissionKind::Patrol => false,
    }
}

/// Ticks after which a visited vertex is due again (patrol only; 0 means never).
pub fn patrol_period_ticks(mission: MissionKind, period_s: f64, tick_s: f64) -> u64 {
    if mission == MissionKind::Patrol {
        (period_s / tick_s.max(1e-3)).round().max(1.0) as u64
    } else {
        0
    }
}
