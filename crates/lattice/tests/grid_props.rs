//! Property tests of the grid geometry: nearest vertex, index/point round trips, disc
//! queries, frames, the 60° symmetry and lattice-equivalent descriptions.

use nalgebra::{Point2, Vector2};
use proptest::prelude::*;
use trisearch_lattice::{
    Frame2, Grid, IndexMap, SYMMETRY_RAD, VertexIndex, angle_representative_near, canonical_angle,
    lattice_angle_difference, normalize_angle, reindex, relative_frame_from_range_bearing,
};

fn grid() -> impl Strategy<Value = Grid> {
    (-50.0..50.0f64, -50.0..50.0f64, -10.0..10.0f64, 0.1..5.0f64)
        .prop_map(|(x, y, angle_rad, side_m)| Grid::new(Point2::new(x, y), angle_rad, side_m))
}

fn point() -> impl Strategy<Value = Point2<f64>> {
    (-100.0..100.0f64, -100.0..100.0f64).prop_map(|(x, y)| Point2::new(x, y))
}

fn frame() -> impl Strategy<Value = Frame2> {
    (-100.0..100.0f64, -100.0..100.0f64, -7.0..7.0f64)
        .prop_map(|(x, y, a)| Frame2::from_pose(x, y, a))
}

fn index(range: i32) -> impl Strategy<Value = VertexIndex> {
    (-range..=range, -range..=range).prop_map(|(i, j)| VertexIndex::new(i, j))
}

/// Every vertex within `reach` lattice rows of the rounded lattice coordinates of `p`.
fn brute_vertices(g: &Grid, p: Point2<f64>, reach: i32) -> Vec<VertexIndex> {
    let (u, v) = g.lattice_coords(p);
    let (ci, cj) = (u.round() as i32, v.round() as i32);
    let mut all = Vec::new();
    for i in ci - reach..=ci + reach {
        for j in cj - reach..=cj + reach {
            all.push(VertexIndex::new(i, j));
        }
    }
    all
}

fn dist(a: Point2<f64>, b: Point2<f64>) -> f64 {
    (a - b).norm()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn nearest_vertex_is_nearest(g in grid(), p in point()) {
        let got = g.nearest_vertex(p);
        let d = g.distance_to_vertex_m(p, got);
        for v in brute_vertices(&g, p, 3) {
            prop_assert!(d <= g.distance_to_vertex_m(p, v) + 1e-9, "{v:?} is nearer than {got:?}");
        }
        prop_assert!(dist(g.nearest_point(p), g.point(got)) == 0.0);
        // No point is farther than the circumradius r/√3 from its nearest vertex.
        prop_assert!(d <= g.side_m / 3f64.sqrt() + 1e-9);
    }

    #[test]
    fn index_point_round_trip(g in grid(), idx in index(10_000)) {
        prop_assert_eq!(g.nearest_vertex(g.point(idx)), idx);
        let (u, v) = g.lattice_coords(g.point(idx));
        prop_assert!((u - f64::from(idx.i)).abs() < 1e-6 && (v - f64::from(idx.j)).abs() < 1e-6);
    }

    #[test]
    fn neighbours_are_at_distance_r_counter_clockwise(g in grid(), idx in index(1000)) {
        let centre = g.point(idx);
        for (m, n) in idx.neighbours().iter().enumerate() {
            let d = g.point(*n) - centre;
            prop_assert!((d.norm() - g.side_m).abs() < 1e-6);
            let expected = g.angle_rad + m as f64 * SYMMETRY_RAD;
            prop_assert!(normalize_angle(d.y.atan2(d.x) - expected).abs() < 1e-6);
        }
    }

    #[test]
    fn distance_helpers_agree_with_points(g in grid(), a in index(200), b in index(200)) {
        let euclid = dist(g.point(a), g.point(b));
        prop_assert!((g.vertex_distance_m(a, b) - euclid).abs() < 1e-6);
        prop_assert!(g.lattice_path_m(a, b) + 1e-9 >= euclid);
    }

    #[test]
    fn vertices_within_matches_brute_force(g in grid(), c in point(), k in 0.0..4.0f64) {
        let radius_m = k * g.side_m;
        let got = g.vertices_within(c, radius_m);
        let ds: Vec<f64> = got.iter().map(|v| g.distance_to_vertex_m(c, *v)).collect();
        prop_assert!(ds.windows(2).all(|w| w[0] <= w[1] + 1e-9), "not nearest first");
        for v in brute_vertices(&g, c, 7) {
            let d = g.distance_to_vertex_m(c, v);
            if (d - radius_m).abs() < 1e-9 {
                continue; // on the boundary: rounding decides, either answer is right
            }
            prop_assert_eq!(got.contains(&v), d < radius_m, "{:?} at {} m", v, d);
        }
    }

    #[test]
    fn frame_round_trips(f in frame(), h in frame(), p in point()) {
        prop_assert!(dist(f.inverse().apply_point(f.apply_point(p)), p) < 1e-9);
        prop_assert!(dist(f.compose(&f.inverse()).apply_point(p), p) < 1e-9);
        prop_assert!(dist(f.compose(&h).apply_point(p), f.apply_point(h.apply_point(p))) < 1e-9);
        let a = 1.234;
        prop_assert!(normalize_angle(f.inverse().apply_angle(f.apply_angle(a)) - a).abs() < 1e-9);
    }

    #[test]
    fn nearest_vertex_commutes_with_frame_change(g in grid(), f in frame(), p in point(), idx in index(500)) {
        let moved = g.transformed(&f);
        prop_assert!(dist(moved.point(idx), f.apply_point(g.point(idx))) < 1e-6);
        let here = g.nearest_vertex(p);
        let there = moved.nearest_vertex(f.apply_point(p));
        // Equal, unless p is on a Voronoi edge where rounding may pick either vertex.
        prop_assert!(
            here == there
                || (g.distance_to_vertex_m(p, here) - g.distance_to_vertex_m(p, there)).abs() < 1e-9
        );
    }

    #[test]
    fn relative_frame_from_measurements_is_the_true_relative_pose(me in frame(), them in frame()) {
        let them_in_me = me.inverse().apply_point(Point2::from(them.translation));
        let me_in_them = them.inverse().apply_point(Point2::from(me.translation));
        prop_assume!(them_in_me.coords.norm() > 1e-6);
        let rel = relative_frame_from_range_bearing(
            them_in_me.coords.norm(),
            them_in_me.y.atan2(them_in_me.x),
            me_in_them.y.atan2(me_in_them.x),
        );
        let truth = me.inverse().compose(&them);
        prop_assert!((rel.translation - truth.translation).norm() < 1e-6);
        prop_assert!(normalize_angle(rel.rotation_rad - truth.rotation_rad).abs() < 1e-9);
    }

    #[test]
    fn rotating_by_sixty_degrees_and_shifting_by_lattice_vectors_is_the_same_lattice(
        g in grid(), k in -6i32..=6, shift in index(30), probe in index(300),
    ) {
        let other = Grid {
            origin: g.point(shift),
            angle_rad: g.angle_rad + f64::from(k) * SYMMETRY_RAD,
            side_m: g.side_m,
        };
        prop_assert!(g.same_lattice(&other, 1e-6, 1e-9));
        prop_assert!(other.same_lattice(&g, 1e-6, 1e-9));
        let map = g.index_map_to(&other, 1e-6, 1e-9);
        prop_assert!(map.is_some());
        let map = map.unwrap_or(IndexMap::IDENTITY);
        // The exact map names the same physical vertex...
        prop_assert!(dist(other.point(map.apply(probe)), g.point(probe)) < 1e-6);
        prop_assert_eq!(map.inverse().apply(map.apply(probe)), probe);
        prop_assert_eq!(reindex(&g, &other, probe, 1e-6, 1e-9), Some(map.apply(probe)));
        // ...and agrees with looking the point up in the other description.
        prop_assert_eq!(other.nearest_vertex(g.point(probe)), map.apply(probe));
    }

    #[test]
    fn canonical_forms_of_equivalent_descriptions_agree(g in grid(), k in -6i32..=6, shift in index(30)) {
        let other = Grid {
            origin: g.point(shift),
            angle_rad: g.angle_rad + f64::from(k) * SYMMETRY_RAD,
            side_m: g.side_m,
        };
        let (ca, cb) = (g.canonical(), other.canonical());
        prop_assert!(ca.angle_rad >= 0.0 && ca.angle_rad < SYMMETRY_RAD);
        prop_assert!(ca.same_lattice(&g, 1e-6, 1e-9));
        // The canonical origin is the vertex nearest to the frame origin.
        let d0 = dist(ca.origin, Point2::origin());
        for v in brute_vertices(&g, Point2::origin(), 3) {
            prop_assert!(d0 <= dist(g.point(v), Point2::origin()) + 1e-9);
        }
        // Equal up to rounding, except where the reduction jumps (θ at a multiple of 60°,
        // the frame origin on a Voronoi edge): there both candidates are right.
        let origin_tie = (d0 - dist(cb.origin, Point2::origin())).abs() < 1e-6;
        prop_assert!(dist(ca.origin, cb.origin) < 1e-6 || origin_tie);
        prop_assert!((ca.angle_rad - cb.angle_rad).abs() < 1e-9
            || lattice_angle_difference(ca.angle_rad, cb.angle_rad) < 1e-9);
    }

    #[test]
    fn other_angles_and_offsets_are_other_lattices(
        g in grid(), turn in 0.01..(SYMMETRY_RAD - 0.01), du in 0.05..0.95f64, dv in 0.05..0.95f64,
    ) {
        let turned = Grid { angle_rad: g.angle_rad + turn, ..g };
        prop_assert!(!g.same_lattice(&turned, 1e-3, 1e-3));
        let (a, b) = g.basis();
        let shifted = Grid { origin: g.origin + a * du + b * dv, ..g };
        // A fractional shift moves the origin at least min(du, dv, ...)·r·√3/2 off the lattice;
        // stay well above the tolerance.
        prop_assume!(dist(g.nearest_point(shifted.origin), shifted.origin) > 1e-2);
        prop_assert!(!g.same_lattice(&shifted, 1e-3, 1e-3));
        prop_assert!(g.index_map_to(&shifted, 1e-3, 1e-3).is_none());
    }

    #[test]
    fn reexpressing_keeps_the_lattice_and_renames_exactly(
        g in grid(), near in point(), angle_near in -10.0..10.0f64, probe in index(300),
    ) {
        let (h, rename) = g.reexpressed_near(near, angle_near);
        prop_assert!(h.same_lattice(&g, 1e-6, 1e-9));
        prop_assert!((h.angle_rad - angle_near).abs() <= SYMMETRY_RAD / 2.0 + 1e-9);
        prop_assert!(dist(h.origin, g.nearest_point(near)) < 1e-9);
        prop_assert!(dist(h.point(rename.apply(probe)), g.point(probe)) < 1e-6);
    }

    #[test]
    fn a_robot_adopts_a_neighbours_naming_through_a_noisy_relative_pose(
        lattice in grid(),
        a_start in frame(), b_start in frame(),
        a_pose in frame(), b_offset in (-4.0..4.0f64, -4.0..4.0f64, -3.2..3.2f64),
        a_desc in (-6i32..6, index(50)), b_desc in (-6i32..6, index(50)),
        noise in (-0.15..0.15f64, -0.15..0.15f64, -0.02..0.02f64),
        probe in index(10),
    ) {
        let r = lattice.side_m;
        // World poses of A and B, within a few cells of each other.
        let a_world = a_start.compose(&a_pose);
        let b_world = a_world.compose(&Frame2::from_pose(b_offset.0 * r, b_offset.1 * r, b_offset.2));
        let b_pose = b_start.inverse().compose(&b_world);
        // Each robot's own description of the common lattice in its odometry frame, with an
        // arbitrary 60° turn and lattice shift; A sends its grid with the origin near itself.
        let describe = |start: &Frame2, (k, shift): (i32, VertexIndex)| {
            let g = lattice.transformed(&start.inverse());
            Grid { origin: g.point(shift), angle_rad: g.angle_rad + f64::from(k) * SYMMETRY_RAD, ..g }
        };
        let a_grid = describe(&a_start, a_desc).with_origin_near(Point2::from(a_pose.translation));
        let b_grid = describe(&b_start, b_desc);
        // B's estimate of A's body in B's body frame, with measurement noise.
        let truth = b_world.inverse().compose(&a_world);
        let measured = Frame2::new(
            truth.translation + Vector2::new(noise.0, noise.1) * r,
            truth.rotation_rad + noise.2,
        );
        let b_odom_from_a_odom =
            trisearch_lattice::odometry_frame_from_neighbour(&b_pose, &measured, &a_pose);
        let theirs = a_grid.transformed(&b_odom_from_a_odom);
        let (renamed, _) = b_grid.reexpressed_near(theirs.origin, theirs.angle_rad);
        // The same name is the same physical vertex for both robots.
        let a_vertex = a_start.apply_point(a_grid.point(probe));
        let b_vertex = b_start.apply_point(renamed.point(probe));
        prop_assert!(dist(a_vertex, b_vertex) < 1e-6, "{:?} vs {:?}", a_vertex, b_vertex);
    }

    #[test]
    fn origin_representative_is_the_nearest_equivalent_origin(g in grid(), reference in point()) {
        let q = g.origin_representative_near(reference);
        let moved = g.with_origin_near(reference);
        prop_assert!(moved.same_lattice(&g, 1e-6, 1e-12));
        for v in brute_vertices(&g, reference, 3) {
            prop_assert!(dist(q, reference) <= dist(g.point(v), reference) + 1e-9);
        }
    }

    #[test]
    fn angle_representative_is_equivalent_and_near(a in -20.0..20.0f64, reference in -20.0..20.0f64) {
        let r = angle_representative_near(a, reference);
        prop_assert!(lattice_angle_difference(r, a) < 1e-9);
        prop_assert!((r - reference).abs() <= SYMMETRY_RAD / 2.0 + 1e-9);
        let c = canonical_angle(a);
        prop_assert!((0.0..SYMMETRY_RAD).contains(&c));
        prop_assert!(lattice_angle_difference(c, a) < 1e-9);
        let g = Grid::new(Point2::new(1.0, 2.0), a, 1.0);
        prop_assert!(g.with_angle_near(reference).same_lattice(&g, 1e-9, 1e-9));
    }
}

#[test]
fn averaging_representatives_keeps_nearby_grids_together() {
    // Rule (1) with two robots whose grids are 58° and 2° (4° apart modulo 60°): averaging
    // raw values would give 30°, the worst possible; representatives give 0° ≡ 60°.
    let mine = 2f64.to_radians();
    let theirs = angle_representative_near(58f64.to_radians(), mine);
    let mean = 0.5 * (mine + theirs);
    assert!(lattice_angle_difference(mean, 0.0) < 1e-12);
    // The same for origins: their q is a lattice vector away from mine physically.
    let g = Grid::new(Point2::new(0.1, 0.0), mean, 1.0);
    let (a, _) = g.basis();
    let theirs_q = Grid {
        origin: g.origin + a * 3.0 + Vector2::new(0.02, 0.0),
        ..g
    };
    let rep = theirs_q.origin_representative_near(g.origin);
    assert!(dist(rep, g.origin) < 0.021);
}
