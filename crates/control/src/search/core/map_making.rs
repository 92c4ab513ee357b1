//! Map making (Fig. 5): at a vertex the robot marks it visited (rule (4)), sweeps its
//! sonar and adds the free candidates around it to its map.

use nalgebra::Point2;
use trisearch_lattice::VertexIndex;

use crate::observation::Observation;
use crate::search::Search;
use crate::search::core::{Core, Mode};
use crate::search::mapping::{self, Verdict};

impl Search {
    /// Reached vertex `at`: mark it visited (rule (4)), then map making.
    pub(crate) fn arrive(&mut self, at: VertexIndex, obs: &Observation) {
        self.core.map.mark_visited(at, obs.tick);
        self.pieces.on_arrived(at, self.core.here);
        if self.pieces.looks_instead_of_sweeping() {
            self.look_or_choose(at, Vec::new(), obs);
            return;
        }
        // The paper maps at every vertex with a sweep.
        self.survey(at);
        self.core.mode = Mode::Scan {
            at,
            goal_heading_rad: obs.odometry.heading_rad + self.core.params.scan_sweep_rad,
            started_tick: obs.tick,
            aimed: Vec::new(),
        };
    }

    /// Map making at `at`; then, where a piece aims beams, aim a transducer at the next
    /// one-step neighbour the sonar has not settled (least rotation first); when all are
    /// settled or looked at, choose the next target.
    pub(crate) fn look_or_choose(
        &mut self,
        at: VertexIndex,
        mut aimed: Vec<VertexIndex>,
        obs: &Observation,
    ) {
        let unsettled = self.survey(at);
        let here = Core::position(obs);
        let heading = obs.odometry.heading_rad;
        let grid = &self.core.grid;
        let next = unsettled
            .iter()
            .filter(|v| !aimed.contains(v))
            .map(|v| {
                let d = grid.point(*v) - here;
                let goal = mapping::aim_heading(heading, d.y.atan2(d.x), &obs.sonar);
                let turn = trisearch_lattice::normalize_angle(goal - heading).abs();
                (turn, *v, goal)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        match next {
            Some((_, v, goal))
                if aimed.len() < mapping::LOOKS_PER_VERTEX
                    && self.pieces.looks_instead_of_sweeping() =>
            {
                aimed.push(v);
                self.core.mode = Mode::Scan {
                    at,
                    goal_heading_rad: goal,
                    started_tick: obs.tick,
                    aimed,
                };
            }
            _ => self.choose_next(obs),
        }
    }

    /// Adds the free candidates around `at`; returns the one-step neighbours that are not
    /// in the map and that the sonar left unknown (neither free nor blocked).
    pub(crate) fn survey(&mut self, at: VertexIndex) -> Vec<VertexIndex> {
        let radius_sides = self.core.params.detect_radius_sides;
        let from = self.core.grid.point(at);
        let verdicts = self.verdicts_from(from, radius_sides, |c| c == at);
        let core = &mut self.core;
        let mut unsettled = Vec::new();
        for (v, verdict) in verdicts {
            match verdict {
                Verdict::Free => {
                    core.map.insert_detected(v);
                }
                Verdict::Unknown if v.is_neighbour(at) && !core.map.contains(v) => {
                    unsettled.push(v);
                }
                _ => {}
            }
        }
        unsettled
    }

    /// Map making from where the robot stands rather than from a vertex.
    pub(crate) fn survey_here(&mut self) {
        let radius_sides = self.core.params.drive_detect_radius_sides;
        let here = self.core.here;
        let map = &self.core.map;
        let verdicts = self.verdicts_from(here, radius_sides, |v| map.contains(v));
        for (v, verdict) in verdicts {
            if verdict == Verdict::Free {
                self.core.map.insert_detected(v);
            }
        }
    }

    /// Map making's verdicts on the candidates within the detection radius of `from`, the
    /// occluded ones settled.
    fn verdicts_from(
        &self,
        from: Point2<f64>,
        radius_sides: f64,
        skip: impl Fn(VertexIndex) -> bool,
    ) -> Vec<(VertexIndex, Verdict)> {
        let core = &self.core;
        let mut verdicts = core.mapper.survey(
            &core.grid,
            from,
            radius_sides * core.side_m,
            core.margin_m,
            core.limits.radius_m + mapping::EDGE_MARGIN_EXTRA_M,
            core.params.evidence_width_m,
            skip,
        );
        self.settle_occluded(&mut verdicts);
        verdicts
    }

    /// Occluded candidates (no straight way) count as blocked (Fig. 5: "blocked by an
    /// obstacle"); a piece may map those a ray showed empty after all.
    fn settle_occluded(&self, verdicts: &mut [(VertexIndex, Verdict)]) {
        let core = &self.core;
        let seen: Vec<usize> = verdicts
            .iter()
            .enumerate()
            .filter_map(|(i, (v, verdict))| match verdict {
                Verdict::Occluded { seen: true } if !core.map.contains(*v) => Some(i),
                _ => None,
            })
            .collect();
        for (_, verdict) in verdicts.iter_mut() {
            if matches!(verdict, Verdict::Occluded { .. }) {
                *verdict = Verdict::Blocked;
            }
        }
        if seen.is_empty() {
            return;
        }
        let points: Vec<Point2<f64>> = seen
            .iter()
            .map(|i| core.grid.point(verdicts[*i].0))
            .collect();
        let Some(reached) = self.pieces.reachable_occluded(core, &points) else {
            return;
        };
        for (i, ok) in seen.into_iter().zip(reached) {
            if ok {
                verdicts[i].1 = Verdict::Free;
            }
        }
    }
}
