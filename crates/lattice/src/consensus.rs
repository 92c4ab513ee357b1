//! Rule (1) of the paper, the consensus update of a robot's grid variables θ_i and q_i,
//! with the representatives that make the averages meaningful on a 60°-symmetric lattice.

use nalgebra::Vector2;

use crate::angle::angle_representative_near;
use crate::grid::Grid;

/// How rule (1) averages the origins q.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OriginAveraging {
    /// The paper's linear average of the received q_j as they are. It converges for any
    /// connected team (the linear consensus behind Theorem 3.1), but the q_j start as far
    /// apart as the robots, so reaching a tolerance of centimetres takes more rounds.
    Raw,
    /// Each q_j replaced by the vertex of its own grid nearest to the own q_i, so the
    /// differences start below one cell and a tolerance is reached in fewer rounds. Like
    /// any averaging on a torus it has unstable non-agreeing equilibria (e.g. three q
    /// spread evenly across a cell), which noise breaks; the agreement test should catch a
    /// team that lingers.
    NearestRepresentative,
}

impl Grid {
    /// One step of rule (1): the average of this grid's θ and q with the neighbours' (all
    /// expressed in this robot's frame already, see [`crate::odometry_frame_from_neighbour`]).
    ///
    /// Each neighbour's θ_j is first replaced by its representative θ_j + k·60° nearest to
    /// the own θ_i. This is needed, not an optimisation: frame changes wrap angles at 360°
    /// (a multiple of 60°), and descriptions of nearly the same lattice, like 58° and 2°,
    /// would otherwise average to 30°, a very different one. The origins are averaged as
    /// `origins` says. The side stays the own side: all robots are configured with the same
    /// r. With no neighbours the grid is unchanged.
    pub fn consensus_mean<'a>(
        &self,
        neighbours: impl IntoIterator<Item = &'a Grid>,
        origins: OriginAveraging,
    ) -> Grid {
        let mut angle_sum_rad = self.angle_rad;
        let mut origin_sum = self.origin.coords;
        let mut count = 1.0;
        for n in neighbours {
            angle_sum_rad += angle_representative_near(n.angle_rad, self.angle_rad);
            origin_sum += match origins {
                OriginAveraging::Raw => n.origin.coords,
                OriginAveraging::NearestRepresentative => {
                    n.origin_representative_near(self.origin).coords
                }
            };
            count += 1.0;
        }
        Grid {
            origin: (origin_sum / count).into(),
            angle_rad: angle_sum_rad / count,
            side_m: self.side_m,
        }
    }

    /// The displacement of `self`'s origin to the nearest vertex of `other`: how far apart
    /// two robots' grids still are (zero once they describe the same lattice).
    pub fn origin_gap(&self, other: &Grid) -> Vector2<f64> {
        other.nearest_point(self.origin) - self.origin
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::angle::{SYMMETRY_RAD, lattice_angle_difference};
    use nalgebra::Point2;

    #[test]
    fn nearly_equal_grids_average_to_nearly_the_same_grid() {
        let mine = Grid::new(Point2::new(0.0, 0.0), 2f64.to_radians(), 1.0);
        // Their description: 58° (≡ −2°), origin three cells away plus 4 cm.
        let theirs_base = Grid::new(Point2::new(0.0, 0.0), 58f64.to_radians(), 1.0);
        let (a, _) = theirs_base.basis();
        let theirs = Grid {
            origin: Point2::from(a * 3.0) + Vector2::new(0.04, 0.0),
            ..theirs_base
        };
        let mean = mine.consensus_mean([&theirs], OriginAveraging::NearestRepresentative);
        assert!(lattice_angle_difference(mean.angle_rad, 0.0) < 1e-12);
        assert!(mean.origin.coords.norm() < 0.03);
    }

    /// Four robots a few metres apart; `spread_rad` scales how far their angles differ.
    fn team(spread_rad: f64) -> Vec<Grid> {
        vec![
            Grid::new(Point2::new(0.3, 0.0), 0.1, 1.0),
            Grid::new(Point2::new(-2.2, 4.4), 0.1 + spread_rad + SYMMETRY_RAD, 1.0),
            Grid::new(
                Point2::new(3.1, -0.3),
                0.1 - spread_rad - 2.0 * SYMMETRY_RAD,
                1.0,
            ),
            Grid::new(
                Point2::new(1.0, 1.7),
                0.1 + 0.5 * spread_rad + 3.0 * SYMMETRY_RAD,
                1.0,
            ),
        ]
    }

    /// One synchronous round of rule (1) on a line of robots 0 - 1 - 2 - 3.
    fn round(team: &[Grid], origins: OriginAveraging) -> Vec<Grid> {
        (0..team.len())
            .map(|k| {
                let near = team
                    .iter()
                    .enumerate()
                    .filter(|(n, _)| n.abs_diff(k) == 1)
                    .map(|(_, g)| g);
                team[k].consensus_mean(near, origins)
            })
            .collect()
    }

    fn rounds_to_agree(spread_rad: f64, origins: OriginAveraging) -> usize {
        let mut team = team(spread_rad);
        for rounds in 0..500 {
            if team[1..]
                .iter()
                .all(|g| g.same_lattice(&team[0], 1e-3, 1e-6))
            {
                return rounds;
            }
            team = round(&team, origins);
        }
        usize::MAX
    }

    #[test]
    fn a_connected_team_agrees_with_either_origin_averaging() {
        for origins in [OriginAveraging::Raw, OriginAveraging::NearestRepresentative] {
            let rounds = rounds_to_agree(0.05, origins);
            assert!(rounds < 500, "{origins:?}: {rounds} rounds");
        }
        // With the angles agreeing from the start only the origins matter: starting below
        // one cell apart, the representatives reach 1 mm sooner.
        let raw = rounds_to_agree(0.0, OriginAveraging::Raw);
        let reps = rounds_to_agree(0.0, OriginAveraging::NearestRepresentative);
        assert!(reps < raw, "raw {raw}, representatives {reps}");
    }

    #[test]
    fn alone_nothing_changes() {
        let g = Grid::new(Point2::new(1.0, 2.0), 0.5, 0.8);
        assert_eq!(g.consensus_mean([], OriginAveraging::Raw), g);
    }
}
