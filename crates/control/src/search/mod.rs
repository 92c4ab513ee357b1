//! The paper's two-stage search (Sect. 3 and 4) as a [`Controller`]: the paper's rules in
//! [`core`], `trisearch`'s improvements as named [`pieces`] plugged into it. `paper` is the
//! core alone; `trisearch` is the core with every piece, and `--without NAME` drops some.
//! docs/algorithm.md maps the code to the paper's equations and lists every piece.
//!
//! Shared modules: [`params`] (parameters, shared constants), [`wire`] (packets),
//! [`consensus`] (stage 1's frames and rule (1)), [`naming`] (canonical vertex names),
//! [`mapping`] (map making from sonar), [`sharing`] (map gossip), [`planner`] (plans and
//! rule (4)'s goal test), [`motion`] (potential field), [`mission`] (end tests), [`rounds`] (stage 1's round length), and the
//! pieces' own: [`navigation`], [`calibration`], [`revisit`], [`verdicts`].

pub mod bucket_queue;
pub mod calibration;
pub mod consensus;
pub mod core;
pub mod coverage;
pub mod heading_calibration;
pub mod localisation;
pub mod mapping;
pub mod mission;
pub mod motion;
pub mod naming;
pub mod navigation;
pub mod params;
pub mod pieces;
pub mod planner;
pub mod ratio_histogram;
pub mod revisit;
pub mod rounds;
pub mod sharing;
#[cfg(test)]
pub mod synthetic_room;
pub mod verdicts;
pub mod wire;

use trisearch_lattice::{Grid, TopoMap, VertexIndex, VertexState};

use self::core::{Core, Mode};
use crate::controller::{
    Controller, ControllerContext, ControllerEvent, MissionKind, Phase, Reply, Telemetry,
};
use crate::observation::{Command, Observation, Outgoing, Received, RobotId};
pub use params::{Params, arrival_tolerance_m, free_margin_m};
use pieces::Pieces;
use wire::Message;

/// The two variants, each a list of pieces on the same core.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// The paper's rules: the core alone.
    Paper,
    /// The core with every piece.
    Trisearch,
}

impl Variant {
    pub fn pieces(self, context: &ControllerContext) -> Pieces {
        match self {
            Variant::Paper => Pieces::default(),
            Variant::Trisearch => Pieces::trisearch(context, &[]),
        }
    }

    /// The parameters as the variant's pieces tune them.
    pub fn params(self, context: &ControllerContext) -> Params {
        let mut params = Params::new();
        self.pieces(context).tune(&mut params);
        params
    }
}

/// Ticks between beacons in stage 1 (each one a frame sample for every neighbour).
pub(crate) const STAGE1_BEACON_TICKS: u64 = 2;

/// The search controller of one robot: the paper's core and the pieces plugged into it.
#[derive(Debug)]
pub struct Search {
    core: Core,
    pieces: Pieces,
}

impl Search {
    /// The core with `pieces`, the parameters tuned by them.
    pub fn new(context: &ControllerContext, pieces: Pieces) -> Search {
        let mut params = Params::new();
        pieces.tune(&mut params);
        Search {
            core: Core::new(context, params),
            pieces,
        }
    }

    /// The paper's rules with only the departures a simulated robot needs.
    pub fn paper(context: &ControllerContext) -> Box<dyn Controller> {
        Box::new(Search::new(context, Variant::Paper.pieces(context)))
    }

    /// `random-grid` (the paper's ref. [31]): the core whose rule (4) takes a random
    /// unvisited neighbour of the robot's vertex, else a random free one.
    pub fn random_grid(context: &ControllerContext) -> Box<dyn Controller> {
        Box::new(Search::new(context, Pieces::random_grid(context)))
    }

    /// `trisearch`: the core with every piece but those the context leaves out.
    pub fn trisearch(context: &ControllerContext) -> Box<dyn Controller> {
        Box::new(Search::trisearch_without(context, context.pieces_without))
    }

    /// `trisearch-holes`: `trisearch` and `fill-holes`, but the pieces the context leaves out.
    pub fn trisearch_holes(context: &ControllerContext) -> Box<dyn Controller> {
        let pieces = Pieces::trisearch_holes(context, context.pieces_without);
        Box::new(Search::new(context, pieces))
    }

    /// `trisearch` without the pieces named in `without` (see [`pieces::names`]).
    pub fn trisearch_without(context: &ControllerContext, without: &[&str]) -> Search {
        Search::new(context, Pieces::trisearch(context, without))
    }

    /// The robot's grid in its own odometry frame.
    pub fn grid(&self) -> &Grid {
        &self.core.grid
    }

    /// The robot's topological map.
    pub fn map(&self) -> &TopoMap {
        &self.core.map
    }

    /// The robot whose naming this robot uses.
    pub fn anchor(&self) -> RobotId {
        self.core.anchor
    }

    /// The names of the pieces plugged in, in the order they are asked.
    pub fn piece_names(&self) -> Vec<&'static str> {
        self.pieces.0.iter().map(|p| p.name()).collect()
    }

    /// The vertex the robot is heading for, if any.
    pub fn target(&self) -> Option<VertexIndex> {
        match &self.core.mode {
            Mode::Travel(trip) => Some(trip.plan.target),
            _ => None,
        }
    }

    /// One tick on an observation whose odometry is the one the robot believes.
    fn step_believed(&mut self, obs: &Observation, inbox: &[Received]) -> Reply {
        self.sense(obs);
        for r in inbox {
            if let Some(message) = Message::decode(&r.payload) {
                self.handle(r.from, message, obs.tick);
            }
        }
        for t in &obs.targets {
            self.core.targets.insert(t.id);
        }
        let command = self.act(obs);
        let messages = self.outgoing(obs);
        Reply {
            command,
            outbox: messages
                .into_iter()
                .map(|m| Outgoing {
                    payload: m.encode(),
                })
                .collect(),
        }
    }

    /// The frame samples, the sonar's evidence and hits (and the raster, where a piece
    /// keeps one).
    fn sense(&mut self, obs: &Observation) {
        let core = &mut self.core;
        if obs.odometry.x_m.is_finite() && obs.odometry.y_m.is_finite() {
            core.here = Core::position(obs);
        }
        core.believed = obs.odometry;
        core.history
            .record(obs.tick, &obs.odometry, &obs.neighbours);
        core.mapper.record(
            obs.tick,
            &obs.odometry,
            &obs.sonar,
            &obs.neighbours,
            core.limits.radius_m,
            core.limits.sonar_max_m,
            core.params.ray_memory_ticks,
            core.params.hits_per_cell,
            self.pieces.raster_mut(),
        );
        self.pieces.on_sensed(&self.core, obs);
    }

    /// Stage 1 or stage 2, and the end test (rule (4): nothing unvisited; rule (5): every
    /// target found).
    fn act(&mut self, obs: &Observation) -> Command {
        let core = &self.core;
        let targets_mission = core.mission == MissionKind::Targets && core.targets_total > 0;
        match core.phase {
            Phase::Consensus => self.consensus_step(obs),
            Phase::Finished if targets_mission => Command::STOP,
            Phase::Search | Phase::Finished => {
                let command = self.search_step(obs);
                let core = &self.core;
                let done = matches!(core.mode, Mode::Idle { .. })
                    && mission::finished(
                        core.mission,
                        &core.map,
                        self.pieces.out_of_reach(),
                        core.targets.len(),
                        core.targets_total,
                    );
                let all_targets =
                    targets_mission && core.targets.len() >= core.targets_total as usize;
                self.core.phase = if done || all_targets {
                    Phase::Finished
                } else {
                    Phase::Search
                };
                if all_targets { Command::STOP } else { command }
            }
        }
    }

    /// The beacon, the map's deltas and digests, the pieces' packets, the targets found.
    fn outgoing(&mut self, obs: &Observation) -> Vec<Message> {
        let tick = obs.tick;
        let mut messages = Vec::new();
        let offset = u64::from(self.core.id);
        let stage1 = self.core.phase == Phase::Consensus;
        let beacon_every = if stage1 {
            STAGE1_BEACON_TICKS
        } else {
            self.core.params.beacon_ticks
        };
        if (tick + offset).is_multiple_of(beacon_every.max(1)) {
            messages.push(self.beacon(obs));
        }
        let core = &mut self.core;
        if !stage1 {
            core.sharer.outgoing(
                &core.map,
                core.anchor,
                tick,
                offset,
                core.params.delta_ticks,
                core.params.digest_ticks,
                core.params.entries_per_packet,
                &mut messages,
            );
            self.pieces.outgoing(core, tick, &mut messages);
        }
        if core.targets.len() != core.targets_sent
            || (!core.targets.is_empty()
                && (tick + offset).is_multiple_of(core.params.digest_ticks.max(1)))
        {
            core.targets_sent = core.targets.len();
            messages.push(Message::Targets {
                ids: core.targets.iter().copied().collect(),
            });
        }
        messages
    }
}

impl Controller for Search {
    fn step(&mut self, obs: &Observation, inbox: &[Received]) -> Reply {
        match self.pieces.believed_odometry(obs) {
            Some(odometry) => {
                let believed = Observation {
                    odometry,
                    ..obs.clone()
                };
                self.step_believed(&believed, inbox)
            }
            None => self.step_believed(obs, inbox),
        }
    }

    fn telemetry(&self) -> Telemetry {
        let core = &self.core;
        Telemetry {
            phase: core.phase,
            consensus_done_tick: core.consensus_done_tick,
            grid: (core.phase != Phase::Consensus).then_some(core.grid),
            map_vertices: u32::try_from(core.map.len()).unwrap_or(u32::MAX),
            map_visited: u32::try_from(core.map.in_state(VertexState::Visited).count())
                .unwrap_or(u32::MAX),
            targets_known: u32::try_from(core.targets.len()).unwrap_or(u32::MAX),
            belief: Some(core.believed),
            map_digest: core.map.digest(),
            consensus: (core.phase == Phase::Consensus).then_some(core.grid),
        }
    }

    fn drain_events(&mut self) -> Vec<ControllerEvent> {
        std::mem::take(&mut self.core.events)
    }
}
