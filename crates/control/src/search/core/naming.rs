//! Messages between robots: the beacon (θ, q and the frame samples of Remark 3.1), the
//! map (Sect. 4.1: "extracts the new vertices from the received map"), the targets found,
//! and the adoption of a neighbour's naming so that maps can merge.

use trisearch_lattice::lattice_angle_difference;

use crate::controller::Phase;
use crate::observation::{Observation, RobotId};
use crate::search::consensus::grid_near;
use crate::search::core::{Core, Mode};
use crate::search::naming::{self, Adoption};
use crate::search::pieces::{BeaconHeard, LatticeGap};
use crate::search::planner::Plan;
use crate::search::wire::{Beacon, FLAG_SETTLED, Message, NO_ALIGN_HOPS};
use crate::search::{STAGE1_BEACON_TICKS, Search};

/// Frame samples a settled neighbour needs before its naming is adopted.
const MIN_NAMING_SAMPLES: u32 = 8;

impl Search {
    pub(crate) fn handle(&mut self, from: RobotId, message: Message, tick: u64) {
        let core = &mut self.core;
        let stage2 = core.phase != Phase::Consensus;
        match &message {
            Message::Beacon(beacon) => {
                if from == core.id {
                    return;
                }
                // A settled sender's grid is frozen, so its beacons count whatever their
                // age (stage 1's average) and say nothing about how long a round must be;
                // in stage 2 they also queue behind map packets on a capped link.
                if !stage2 && beacon.flags & FLAG_SETTLED == 0 {
                    core.rounds.hear(
                        tick.saturating_sub(beacon.tick),
                        STAGE1_BEACON_TICKS,
                        beacon.round_ticks,
                    );
                }
                core.neighbours.receive(
                    core.id,
                    from,
                    beacon,
                    core.side_m,
                    &core.history,
                    core.params.frame_filter_min_weight,
                    tick,
                );
                let heard = BeaconHeard {
                    from,
                    settled: beacon.flags & FLAG_SETTLED != 0,
                    sent_tick: beacon.tick,
                };
                self.pieces.on_beacon(&heard, tick);
                if stage2 && beacon.anchor < self.core.anchor {
                    self.maybe_adopt(from, tick);
                }
                if stage2 && beacon.anchor == self.core.anchor {
                    self.pieces
                        .on_beacon_same_naming(&mut self.core, from, tick);
                }
                return;
            }
            Message::Map { anchor, entries } if *anchor == core.anchor && stage2 => {
                core.map.join_entries(entries.iter().copied());
            }
            Message::Digest { anchor, digest, .. } if *anchor == core.anchor && stage2 => {
                core.sharer.on_digest(
                    &core.map,
                    *digest,
                    tick,
                    core.params.full_map_cooldown_ticks,
                    core.params.entries_per_packet,
                );
            }
            Message::Targets { ids } => core.targets.extend(ids.iter().copied()),
            _ => {}
        }
        self.pieces.on_message(&self.core, from, &message, tick);
    }

    /// Takes the naming of settled neighbour `from` when its anchor is lower than the
    /// own one: the map renamed onto it, or, on another lattice, a new map.
    pub(crate) fn maybe_adopt(&mut self, from: RobotId, tick: u64) {
        let core = &mut self.core;
        let Some(n) = core.neighbours.by_id.get(&from) else {
            return;
        };
        if !n.settled || n.samples < MIN_NAMING_SAMPLES || n.anchor >= core.anchor {
            return;
        }
        let n = n.clone();
        // How far the neighbour's lattice is from the own one near the robot (before the
        // own one is re-expressed).
        let theirs = n.grid_in_my_frame();
        let near = core.grid.nearest_point(core.here);
        let gap = LatticeGap {
            angle_rad: lattice_angle_difference(theirs.angle_rad, core.grid.angle_rad),
            origin_m: (theirs.nearest_point(near) - near).norm(),
        };
        let keep_own = self.pieces.keeps_own_lattice(core, gap);
        let new_lattice = !(keep_own
            && core.grid.same_lattice(
                &theirs,
                core.params.naming_tol_m,
                core.params.naming_tol_rad,
            ));
        if new_lattice && self.pieces.declines_new_lattice(core, from, tick) {
            return;
        }
        let adoption = naming::adopt(
            &mut core.grid,
            &mut core.map,
            &n,
            core.params.naming_tol_m,
            core.params.naming_tol_rad,
            keep_own,
        );
        core.anchor = n.anchor;
        core.sharer.reset();
        self.pieces.on_adopted(&adoption);
        // Names changed: plan afresh from the vertex the robot is nearest to.
        let far = adoption == Adoption::NewLattice
            || gap.angle_rad > core.params.agree_tol_rad / 3.0
            || gap.origin_m > core.params.agree_tol_m * 2.0;
        let settle_ticks = self.pieces.settle_ticks_after_adoption(far);
        if settle_ticks > 0 {
            core.settle_until_tick = tick + settle_ticks;
        }
        core.mode = match adoption {
            Adoption::Renamed(_) => Mode::Idle { since_tick: tick },
            Adoption::NewLattice => travel_to_nearest(core, tick),
        };
    }

    pub(crate) fn beacon(&self, obs: &Observation) -> Message {
        let core = &self.core;
        let here = Core::position(obs);
        let (near, name) = grid_near(&core.grid, here);
        // A settled robot's frozen grid is what everyone converges to anyway.
        let stage1 = core.phase == Phase::Consensus;
        let reference = if stage1 {
            grid_near(&core.leadership.reference, here).0
        } else {
            near
        };
        Message::Beacon(Beacon {
            tick: obs.tick,
            anchor: core.anchor,
            flags: if stage1 { 0 } else { FLAG_SETTLED },
            pose_x_m: obs.odometry.x_m as f32,
            pose_y_m: obs.odometry.y_m as f32,
            pose_heading_rad: obs.odometry.heading_rad as f32,
            origin_x_m: near.origin.x as f32,
            origin_y_m: near.origin.y as f32,
            angle_rad: near.angle_rad as f32,
            origin_name: name,
            leader: core.leadership.leader,
            leader_hops: core.leadership.hops,
            round_ticks: core.rounds.ticks(),
            align_hops: self
                .pieces
                .align_hops(core, obs.tick)
                .unwrap_or(NO_ALIGN_HOPS),
            ref_origin_x_m: reference.origin.x as f32,
            ref_origin_y_m: reference.origin.y as f32,
            ref_angle_rad: reference.angle_rad as f32,
            bearings: obs
                .neighbours
                .iter()
                .map(|n| (n.id, n.bearing_rad as f32))
                .collect(),
        })
    }
}

/// A new lattice: drive to its vertex nearest the robot, as at the end of stage 1.
fn travel_to_nearest(core: &Core, tick: u64) -> Mode {
    let p = core.here;
    let at = core.grid.nearest_vertex(p);
    Mode::Travel(crate::search::core::Trip {
        plan: Plan::straight(&core.grid, p, at),
        next: 0,
        started_tick: tick,
        budget_ticks: core.budget_ticks(core.side_m),
        errand: None,
        best_m: core.side_m,
        best_tick: tick,
    })
}
