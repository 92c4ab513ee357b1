//! Queries on the free space of a validated [`World`]: the region minus the obstacles.
//!
//! `contains`, `clearance` and `segment_free` are linear in the number of edges and
//! allocate nothing, so the simulator may call them thousands of times per tick;
//! `free_area_m2` integrates over the whole area and is meant for summaries.

use crate::area;
use crate::geometry::{edges, point_segment_distance, segment_segment_distance};
use crate::model::{Point, World};

impl World {
    /// Whether p lies in the free space: inside the region and inside no obstacle.
    pub fn contains(&self, p: Point) -> bool {
        self.region.contains(p) && !self.obstacles.iter().any(|o| o.contains(p))
    }

    /// Distance from p to the nearest wall or obstacle boundary, metres; 0 for points
    /// outside the free space.
    pub fn clearance(&self, p: Point) -> f64 {
        if !self.contains(p) {
            return 0.0;
        }
        self.boundary_distance(p)
    }

    /// Distance from p to the nearest boundary (region edge or obstacle boundary), whether
    /// or not p is in the free space.
    pub fn boundary_distance(&self, p: Point) -> f64 {
        let walls = edges(&self.region.vertices)
            .map(|(a, b)| point_segment_distance(p, a, b))
            .fold(f64::INFINITY, f64::min);
        self.obstacles
            .iter()
            .map(|o| o.boundary_distance(p))
            .fold(walls, f64::min)
    }

    /// Whether the whole segment ab lies in the free space with at least `margin_m` of
    /// clearance at every point (0 for just "does not touch a wall").
    pub fn segment_free(&self, a: Point, b: Point, margin_m: f64) -> bool {
        if !self.contains(a) || !self.contains(b) {
            return false;
        }
        // Both ends are free, so the segment leaves the free space only by meeting a
        // boundary: it is free when every boundary is strictly and sufficiently away.
        let far_enough = |d: f64| d > 0.0 && d >= margin_m;
        edges(&self.region.vertices).all(|(c, d)| far_enough(segment_segment_distance(a, b, c, d)))
            && self
                .obstacles
                .iter()
                .all(|o| far_enough(o.segment_boundary_distance(a, b)))
    }

    /// Free area (region minus the union of obstacles), m². Accurate to well under 0.1 %;
    /// costs a few milliseconds, so compute it once.
    pub fn free_area_m2(&self) -> f64 {
        area::free_area_m2(&self.region.vertices, &self.obstacles)
    }

    /// Approximate number of grid vertices in the free space: free area over the area of
    /// one triangular-grid cell, √3/2·r².
    pub fn approx_grid_vertices(&self) -> u64 {
        let cell_m2 = 3f64.sqrt() / 2.0 * self.grid_side_m * self.grid_side_m;
        (self.free_area_m2() / cell_m2).round() as u64
    }

    /// Number of robots.
    pub fn robot_count(&self) -> usize {
        self.robot_poses.len()
    }

    /// Area of obstacle `index` inside the region, m² (0 for an index out of range).
    pub fn obstacle_area_inside_m2(&self, index: usize) -> f64 {
        self.obstacles
            .get(index)
            .map_or(0.0, |o| area::area_inside_m2(&self.region.vertices, o))
    }
}
