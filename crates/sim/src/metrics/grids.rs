//! Which robots share a grid: a robot's grid in the world, and whether two lattices are
//! one within [`SAME_GRID_TOLERANCE_M`] over the whole region.

use trisearch_lattice::{Frame2, Grid};
use trisearch_world::geometry::bounding_box;
use trisearch_world::{Point, Pose, World};

/// Two robots share a grid only when their lattices agree this well everywhere in the
/// region's bounding box, metres: one cell of the reachability raster (the finest distance
/// the ground truth resolves), so a grid a few centimetres off, let alone a quarter side
/// (the old 0.5 m), is a grid of its own.
pub const SAME_GRID_TOLERANCE_M: f64 = 0.05;

/// A robot's grid, reported in its odometry frame, expressed in world coordinates through its
/// true start pose (the odometry frame's origin and x-axis).
pub fn grid_in_world(grid: &Grid, start: &Pose) -> Grid {
    grid.transformed(&Frame2::from_pose(start.x_m, start.y_m, start.heading_rad))
}

/// Whether two world-frame lattices agree within [`SAME_GRID_TOLERANCE_M`] at every point of
/// the bounding box. Two lattices of one side differ by a rigid motion: their angle gap
/// (modulo the lattice's 60° symmetry) times the box's diagonal is how much the gaps at two
/// opposite corners differ, so it can be at most twice the tolerance (this also stops a probe
/// from matching through another lattice vector); and the vertex of `b` nearest each vertex
/// of `a` near a corner or the centre must be within the tolerance.
pub fn same_grid(a: &Grid, b: &Grid, min: Point, max: Point) -> bool {
    if (a.side_m - b.side_m).abs() > 1e-9 * a.side_m.abs().max(1.0) {
        return false;
    }
    let sixty = std::f64::consts::FRAC_PI_3;
    let gap_rad = (a.angle_rad - b.angle_rad).rem_euclid(sixty);
    let gap_rad = gap_rad.min(sixty - gap_rad);
    if gap_rad * (max - min).norm() > 2.0 * SAME_GRID_TOLERANCE_M {
        return false;
    }
    let centre = Point::new(0.5 * (min.x + max.x), 0.5 * (min.y + max.y));
    let probes = [
        min,
        max,
        Point::new(min.x, max.y),
        Point::new(max.x, min.y),
        centre,
    ];
    probes.iter().all(|&p| {
        let on_a = a.nearest_point(p);
        (b.nearest_point(on_a) - on_a).norm() <= SAME_GRID_TOLERANCE_M
    })
}

/// Groups world-frame grids into distinct lattices ([`same_grid`] with the first member of
/// each group); returns the groups' members (robot indices as given), largest group first,
/// ties by lowest member.
pub fn distinct_grids(world: &World, grids: &[(usize, Grid)]) -> Vec<Vec<usize>> {
    let (min, max) = bounding_box(&world.region.vertices);
    let mut groups: Vec<(Grid, Vec<usize>)> = Vec::new();
    for (robot, grid) in grids {
        match groups
            .iter_mut()
            .find(|(g, _)| same_grid(g, grid, min, max))
        {
            Some((_, members)) => members.push(*robot),
            None => groups.push((*grid, vec![*robot])),
        }
    }
    let mut members: Vec<Vec<usize>> = groups.into_iter().map(|(_, m)| m).collect();
    members.sort_by(|a, b| b.len().cmp(&a.len()).then(a[0].cmp(&b[0])));
    members
}

#[cfg(test)]
mod tests {
    use trisearch_lattice::VertexIndex;

    use super::*;

    #[test]
    fn grids_are_one_only_when_they_agree_within_centimetres_over_the_whole_box() {
        let (min, max) = (Point::new(0.0, 0.0), Point::new(30.0, 20.0));
        let team = Grid::new(Point::new(1.0, 1.0), 0.3, 2.0);
        // The same lattice described from another vertex and another 60° representative.
        let renamed = Grid::new(
            team.point(VertexIndex::new(3, -2)),
            0.3 + 60f64.to_radians(),
            2.0,
        );
        assert!(same_grid(&team, &renamed, min, max));
        let nudged = Grid::new(Point::new(1.03, 1.02), 0.3, 2.0);
        assert!(same_grid(&team, &nudged, min, max));
        let pushed = Grid::new(Point::new(1.06, 1.03), 0.3, 2.0);
        assert!(!same_grid(&team, &pushed, min, max));
        // A quarter side off (the old tolerance) is another grid, and so is 0.3° off: it
        // agrees at the origin but is 0.19 m off at the far corner.
        let shifted = Grid::new(Point::new(1.39, 1.0), 0.3, 2.0);
        assert!(!same_grid(&team, &shifted, min, max));
        let turned = Grid::new(Point::new(1.0, 1.0), 0.3 + 0.3f64.to_radians(), 2.0);
        assert!(!same_grid(&team, &turned, min, max));
        assert!(same_grid(&team, &turned, min, Point::new(3.0, 3.0)));
        // Turned 3.22° about the corner of a 61.63 × 35.6 m box, every probe finds a vertex
        // close by through some other lattice vector, yet mid-edge the lattices are 1.1 m
        // apart: the angle gap alone rules it out.
        let corner = Point::new(0.0, 0.0);
        let a = Grid::new(corner, 0.0, 2.0);
        let b = Grid::new(corner, 3.22f64.to_radians(), 2.0);
        assert!(!same_grid(&a, &b, corner, Point::new(61.63, 35.6)));
    }
}
