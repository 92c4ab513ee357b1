//! The run as it happened, for the output files of `trisearch run --out` (docs/outputs.md):
//! what each robot believed and which stage it was in at every tick, what it reported
//! (stage changes, grids adopted, its own [`ControllerEvent`]s) and the radio counters once
//! a second. Recorded only when [`RunOptions::timeline`](crate::scheduler::RunOptions) asks
//! for it; the ground truth (poses, coverage, vertex visits) lives in the report as always.
//!
//! Everything is recorded on the scheduler's thread in robot-id order, so the timeline is as
//! deterministic as the run.

use trisearch_control::{ControllerEvent, OdometryPose, Phase, RobotId, Telemetry};
use trisearch_lattice::{Frame2, Grid};
use trisearch_world::geometry::bounding_box;
use trisearch_world::{Point, Pose, World};

use crate::metrics::belief::{in_world, odometry_frame};
use crate::metrics::{grid_in_world, same_grid};
use crate::radio::RobotRadioStats;

/// What a robot reported, as the event log shows it.
#[derive(Debug, Clone, PartialEq)]
pub enum ReportedKind {
    /// Its telemetry's stage changed.
    StageChanged { from: Phase, to: Phase },
    /// It reported a grid that is not the one it reported last (lattices differing by
    /// more than the ground truth's 5 cm anywhere in the region), in world coordinates.
    GridAdopted { grid: Grid },
    /// One of its own events, with its grid (world coordinates) at the time, if it had one.
    Controller {
        event: ControllerEvent,
        grid: Option<Grid>,
    },
}

/// One reported event: at the end of tick `tick`'s step of robot `robot`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportedEvent {
    pub tick: u64,
    pub robot: RobotId,
    pub kind: ReportedKind,
}

/// A robot's stage-1 consensus value (`Telemetry::consensus`) in world coordinates, from
/// tick `tick` on (recorded when it changes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConsensusSample {
    pub tick: u64,
    pub robot: RobotId,
    pub grid: Grid,
}

/// The radio counters of every robot (cumulative since the start) at `time_s`.
#[derive(Debug, Clone, PartialEq)]
pub struct RadioSample {
    pub time_s: f64,
    pub per_robot: Vec<RobotRadioStats>,
}

/// Beliefs, stages, reported events and radio counters of a run.
#[derive(Debug, Clone)]
pub struct Timeline {
    starts: Vec<Frame2>,
    region_box: (Point, Point),
    /// `[x_m, y_m, heading_rad]` in world coordinates per robot per tick, tick-major.
    beliefs: Vec<[f32; 3]>,
    /// The stage per robot per tick, tick-major.
    stages: Vec<Phase>,
    /// The digest of each robot's map per tick, tick-major (`Telemetry::map_digest`).
    map_digests: Vec<u64>,
    /// Per robot per tick, tick-major: the lowest robot id of its radio component at the
    /// end of the tick ([`crate::radio::Medium::components`]).
    components: Vec<RobotId>,
    last_grid: Vec<Option<Grid>>,
    consensus: Vec<ConsensusSample>,
    last_consensus: Vec<Option<Grid>>,
    events: Vec<ReportedEvent>,
    radio: Vec<RadioSample>,
}

impl Timeline {
    pub fn new(world: &World) -> Timeline {
        let robots = world.robot_poses.len();
        Timeline {
            starts: world.robot_poses.iter().map(odometry_frame).collect(),
            region_box: bounding_box(&world.region.vertices),
            beliefs: Vec::new(),
            stages: Vec::new(),
            map_digests: Vec::new(),
            components: Vec::new(),
            last_grid: vec![None; robots],
            consensus: Vec::new(),
            last_consensus: vec![None; robots],
            events: Vec::new(),
            radio: Vec::new(),
        }
    }

    pub fn robot_count(&self) -> usize {
        self.starts.len()
    }

    /// Number of ticks recorded (rows of [`Timeline::belief`]).
    pub fn ticks(&self) -> usize {
        self.stages
            .len()
            .checked_div(self.robot_count())
            .unwrap_or(0)
    }

    /// Opens tick `tick`'s row: every robot keeps its last belief and stage (a robot that
    /// is not stepped, crashed or failed, stays where it believed it was), its start pose
    /// and stage 1 at tick 0.
    pub fn begin_tick(&mut self, tick: u64) {
        let robots = self.robot_count();
        if tick == 0 || self.stages.len() < robots {
            self.beliefs
                .extend(self.starts.iter().map(|f| belief_at(f, None)));
            self.stages
                .extend(std::iter::repeat_n(Phase::Consensus, robots));
            self.map_digests.extend(std::iter::repeat_n(0, robots));
        } else {
            let last = self.stages.len() - robots;
            self.beliefs.extend_from_within(last..);
            self.stages.extend_from_within(last..);
            self.map_digests.extend_from_within(last..);
        }
        // Alone until the medium says otherwise.
        self.components.extend(0..robots as RobotId);
    }

    /// The radio components at the end of the open tick, a label per robot (see
    /// [`Timeline::component`]).
    pub fn record_components(&mut self, labels: &[RobotId]) {
        let robots = self.robot_count();
        let row = self.components.len().saturating_sub(robots);
        for (slot, label) in self.components[row..].iter_mut().zip(labels) {
            *slot = *label;
        }
    }

    /// What robot `robot` reported after its step in the open tick: its belief (the
    /// telemetry's, else the odometry it observed), its stage, a new grid and its events.
    pub fn record_step(
        &mut self,
        tick: u64,
        robot: RobotId,
        odometry: OdometryPose,
        telemetry: &Telemetry,
        events: Vec<ControllerEvent>,
    ) {
        let id = robot as usize;
        let Some(start) = self.starts.get(id).copied() else {
            return;
        };
        let row = self.stages.len() - self.robot_count();
        let belief = telemetry.belief.unwrap_or(odometry);
        self.beliefs[row + id] = belief_at(&start, Some(belief));
        let from = self.stages[row + id];
        if from != telemetry.phase {
            self.push(
                tick,
                robot,
                ReportedKind::StageChanged {
                    from,
                    to: telemetry.phase,
                },
            );
        }
        self.stages[row + id] = telemetry.phase;
        self.map_digests[row + id] = telemetry.map_digest;
        let world_grid = telemetry.grid.map(|g| grid_in_world(&g, &pose_of(&start)));
        if let Some(grid) = world_grid
            && !self.last_grid[id].is_some_and(|last| self.same(&last, &grid))
        {
            self.last_grid[id] = Some(grid);
            self.push(tick, robot, ReportedKind::GridAdopted { grid });
        }
        self.record_consensus(tick, robot, &start, telemetry.consensus);
        for event in events {
            let grid = world_grid;
            self.push(tick, robot, ReportedKind::Controller { event, grid });
        }
    }

    fn record_consensus(&mut self, tick: u64, robot: RobotId, start: &Frame2, own: Option<Grid>) {
        let Some(grid) = own.map(|g| grid_in_world(&g, &pose_of(start))) else {
            return;
        };
        let id = robot as usize;
        if self.last_consensus[id] != Some(grid) {
            self.last_consensus[id] = Some(grid);
            self.consensus.push(ConsensusSample { tick, robot, grid });
        }
    }

    /// Records the radio counters at `time_s`.
    pub fn sample_radio(&mut self, time_s: f64, per_robot: &[RobotRadioStats]) {
        if self.radio.last().is_some_and(|s| s.time_s >= time_s) {
            return;
        }
        self.radio.push(RadioSample {
            time_s,
            per_robot: per_robot.to_vec(),
        });
    }

    /// Robot `robot`'s belief `[x_m, y_m, heading_rad]` (world coordinates) at tick `tick`.
    pub fn belief(&self, tick: usize, robot: usize) -> Option<[f32; 3]> {
        self.beliefs.get(tick * self.robot_count() + robot).copied()
    }

    /// Robot `robot`'s stage during tick `tick`.
    pub fn stage(&self, tick: usize, robot: usize) -> Option<Phase> {
        self.stages.get(tick * self.robot_count() + robot).copied()
    }

    /// The digest of robot `robot`'s map after its step in tick `tick`.
    pub fn map_digest(&self, tick: usize, robot: usize) -> Option<u64> {
        self.map_digests
            .get(tick * self.robot_count() + robot)
            .copied()
    }

    /// The lowest robot id of robot `robot`'s radio component at the end of tick `tick`:
    /// two robots with the same label could hear each other then, directly or over
    /// other robots.
    pub fn component(&self, tick: usize, robot: usize) -> Option<RobotId> {
        self.components
            .get(tick * self.robot_count() + robot)
            .copied()
    }

    /// The robots' stage-1 consensus values (world coordinates) each time they changed,
    /// ordered by (tick, robot).
    pub fn consensus(&self) -> &[ConsensusSample] {
        &self.consensus
    }

    /// Reported events ordered by (tick, robot, order emitted).
    pub fn events(&self) -> &[ReportedEvent] {
        &self.events
    }

    /// Radio counters once a second (and at the end), in time order.
    pub fn radio(&self) -> &[RadioSample] {
        &self.radio
    }

    fn same(&self, a: &Grid, b: &Grid) -> bool {
        same_grid(a, b, self.region_box.0, self.region_box.1)
    }

    fn push(&mut self, tick: u64, robot: RobotId, kind: ReportedKind) {
        self.events.push(ReportedEvent { tick, robot, kind });
    }
}

fn pose_of(frame: &Frame2) -> Pose {
    let origin = frame.apply_point(Point::origin());
    Pose {
        x_m: origin.x,
        y_m: origin.y,
        heading_rad: frame.apply_angle(0.0),
    }
}

/// An odometry-frame pose (None: the frame's origin) in world coordinates: the odometry
/// frame's origin and x-axis are the robot's true start pose.
fn belief_at(start: &Frame2, pose: Option<OdometryPose>) -> [f32; 3] {
    let (p, heading) = in_world(start, &pose.unwrap_or_default());
    [p.x as f32, p.y as f32, heading as f32]
}

#[cfg(test)]
mod tests {
    use super::*;
    use trisearch_world::Polygon;

    fn world() -> World {
        let region = Polygon {
            vertices: vec![
                Point::new(0.0, 0.0),
                Point::new(10.0, 0.0),
                Point::new(10.0, 10.0),
                Point::new(0.0, 10.0),
            ],
        };
        let start = Pose {
            x_m: 2.0,
            y_m: 3.0,
            heading_rad: std::f64::consts::FRAC_PI_2,
        };
        World::from_geometry("square", region, Vec::new(), vec![start])
    }

    #[test]
    fn a_belief_is_put_in_world_coordinates_through_the_true_start_pose() {
        let mut timeline = Timeline::new(&world());
        timeline.begin_tick(0);
        let odometry = OdometryPose {
            x_m: 1.0,
            y_m: 0.0,
            heading_rad: 0.0,
        };
        timeline.record_step(0, 0, odometry, &Telemetry::default(), Vec::new());
        let [x, y, heading] = timeline.belief(0, 0).unwrap_or_default();
        // One metre ahead of a robot facing +y is one metre up.
        assert!((x - 2.0).abs() < 1e-5 && (y - 4.0).abs() < 1e-5, "{x} {y}");
        assert!((heading - std::f32::consts::FRAC_PI_2).abs() < 1e-5);
    }

    #[test]
    fn stage_1_values_are_kept_in_world_coordinates_each_time_they_change() {
        let mut timeline = Timeline::new(&world());
        let own = Grid::new(Point::new(1.0, 0.0), 0.0, 2.0);
        let agreeing = Telemetry {
            consensus: Some(own),
            ..Telemetry::default()
        };
        for tick in 0..3 {
            timeline.begin_tick(tick);
            timeline.record_step(tick, 0, OdometryPose::default(), &agreeing, Vec::new());
        }
        let samples = timeline.consensus();
        assert_eq!(
            samples.len(),
            1,
            "an unchanged value is kept once: {samples:?}"
        );
        // The start pose faces +y from (2, 3): one metre ahead is (2, 4), θ turns by 90°.
        let grid = samples[0].grid;
        assert!(
            (grid.origin - Point::new(2.0, 4.0)).norm() < 1e-9,
            "{grid:?}"
        );
        assert!((grid.angle_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    }

    #[test]
    fn stage_changes_and_new_grids_are_reported_once() {
        let mut timeline = Timeline::new(&world());
        let grid = Grid::new(Point::origin(), 0.0, 2.0);
        let searching = Telemetry {
            phase: Phase::Search,
            grid: Some(grid),
            ..Telemetry::default()
        };
        for tick in 0..3 {
            timeline.begin_tick(tick);
            timeline.record_step(tick, 0, OdometryPose::default(), &searching, Vec::new());
        }
        let kinds: Vec<&ReportedKind> = timeline.events().iter().map(|e| &e.kind).collect();
        assert_eq!(kinds.len(), 2, "{kinds:?}");
        assert!(matches!(
            kinds[0],
            ReportedKind::StageChanged {
                from: Phase::Consensus,
                to: Phase::Search
            }
        ));
        assert!(matches!(kinds[1], ReportedKind::GridAdopted { .. }));
        assert_eq!(timeline.ticks(), 3);
        assert_eq!(timeline.stage(2, 0), Some(Phase::Search));
    }
}
