//! The triangular grid `T[q, θ]` of the paper (Sect. 2–3): its metric placement, the
//! nearest-vertex map `C[q, θ](p)` of Definition 3.1 / rule (2), and disc queries used for
//! map making ("probable neighbouring vertices", Sect. 4.1).

use nalgebra::{Point2, Vector2};
use thiserror::Error;

use crate::index::VertexIndex;

/// √3 / 2: the height of an equilateral triangle of side 1, i.e. the spacing of lattice rows.
pub(crate) const ROW_HEIGHT: f64 = 0.866_025_403_784_438_6;

/// A triangular grid `T[q, θ]` with side r: the vertex set `{ q + i·a + j·b }` with
/// `a = r(cos θ, sin θ)` and `b = r(cos(θ+60°), sin(θ+60°))`.
///
/// A `Grid` is a description in some frame (a robot's odometry frame, usually); the same
/// physical lattice has many descriptions (θ modulo 60°, q modulo lattice vectors, any
/// frame). See [`crate::symmetry`] for comparing and re-indexing them and [`crate::frame`]
/// for changing frames. The methods assume [`Grid::is_valid`]; on an invalid grid they
/// return meaningless but deterministic values and never panic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// q: the vertex named `VertexIndex { i: 0, j: 0 }`.
    pub origin: Point2<f64>,
    /// θ: the direction of the basis vector `a`, counter-clockwise from the frame's x-axis.
    pub angle_rad: f64,
    /// r: the side of the triangles (the paper suggests r = √3·r_s).
    pub side_m: f64,
}

/// Why a grid description was rejected by [`Grid::try_new`].
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum GridError {
    #[error("grid side must be a finite positive length, got {0} m")]
    BadSide(f64),
    #[error(
        "grid origin and angle must be finite, got origin ({x}, {y}) m and angle {angle_rad} rad"
    )]
    NotFinite { x: f64, y: f64, angle_rad: f64 },
}

impl Grid {
    /// A grid from q, θ and r, unchecked (see [`Grid::try_new`] for input from outside).
    pub const fn new(origin: Point2<f64>, angle_rad: f64, side_m: f64) -> Self {
        Self {
            origin,
            angle_rad,
            side_m,
        }
    }

    /// A grid from q, θ and r, rejecting non-finite values and a non-positive side.
    pub fn try_new(origin: Point2<f64>, angle_rad: f64, side_m: f64) -> Result<Self, GridError> {
        let grid = Self::new(origin, angle_rad, side_m);
        grid.check()?;
        Ok(grid)
    }

    /// Checks the invariant every query relies on: finite values and a positive side.
    pub fn check(&self) -> Result<(), GridError> {
        if !(self.side_m.is_finite() && self.side_m > 0.0) {
            return Err(GridError::BadSide(self.side_m));
        }
        if !(self.origin.x.is_finite() && self.origin.y.is_finite() && self.angle_rad.is_finite()) {
            return Err(GridError::NotFinite {
                x: self.origin.x,
                y: self.origin.y,
                angle_rad: self.angle_rad,
            });
        }
        Ok(())
    }

    /// Whether [`Grid::check`] passes.
    pub fn is_valid(&self) -> bool {
        self.check().is_ok()
    }

    /// The basis vectors `(a, b)`, of length r, 60° apart.
    pub fn basis(&self) -> (Vector2<f64>, Vector2<f64>) {
        let (sa, ca) = self.angle_rad.sin_cos();
        // b = a rotated by +60°: (cos θ·½ − sin θ·√3/2, sin θ·½ + cos θ·√3/2).
        let a = Vector2::new(ca, sa) * self.side_m;
        let b = Vector2::new(0.5 * ca - ROW_HEIGHT * sa, 0.5 * sa + ROW_HEIGHT * ca) * self.side_m;
        (a, b)
    }

    /// The position of vertex `idx`: `q + i·a + j·b`.
    pub fn point(&self, idx: VertexIndex) -> Point2<f64> {
        let (a, b) = self.basis();
        self.origin + a * f64::from(idx.i) + b * f64::from(idx.j)
    }

    /// Real lattice coordinates `(u, v)` with `p = q + u·a + v·b`.
    pub fn lattice_coords(&self, p: Point2<f64>) -> (f64, f64) {
        let d = p - self.origin;
        let (s, c) = self.angle_rad.sin_cos();
        // Rotate d by −θ so that a lies on the x-axis, then solve the 2×2 triangular system.
        let x = d.x * c + d.y * s;
        let y = -d.x * s + d.y * c;
        let v = y / (self.side_m * ROW_HEIGHT);
        let u = x / self.side_m - 0.5 * v;
        (u, v)
    }

    /// `C[q, θ](p)` as an index: the vertex nearest to `p` (Definition 3.1, rule (2)).
    ///
    /// Exact for the triangular lattice: p lies in the rhombus cell spanned by the four
    /// vertices `(⌊u⌋ + {0,1}, ⌊v⌋ + {0,1})`, which splits into two equilateral triangles,
    /// and the nearest vertex of a point inside an equilateral triangle of the lattice is
    /// one of that triangle's corners. Ties (p on a Voronoi edge) go to the smaller squared
    /// distance as computed, then to the smaller index, so the choice is deterministic.
    pub fn nearest_vertex(&self, p: Point2<f64>) -> VertexIndex {
        let (u, v) = self.lattice_coords(p);
        let (fu, fv) = (u.floor(), v.floor());
        // `as` saturates (NaN becomes 0): garbage in gives a deterministic answer, no panic.
        let base = VertexIndex::new(fu as i32, fv as i32);
        let (du, dv) = (u - fu, v - fv);
        let mut best = (f64::INFINITY, base);
        for (ci, cj) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let (x, y) = (du - f64::from(ci), dv - f64::from(cj));
            let d2 = x * x + x * y + y * y;
            let idx = base.offset(VertexIndex::new(ci, cj));
            if d2.total_cmp(&best.0).then_with(|| idx.cmp(&best.1)).is_lt() {
                best = (d2, idx);
            }
        }
        best.1
    }

    /// `C[q, θ](p)` as a point: the position of the vertex nearest to `p`.
    pub fn nearest_point(&self, p: Point2<f64>) -> Point2<f64> {
        self.point(self.nearest_vertex(p))
    }

    /// Euclidean distance from `p` to vertex `idx`.
    pub fn distance_to_vertex_m(&self, p: Point2<f64>, idx: VertexIndex) -> f64 {
        (self.point(idx) - p).norm()
    }

    /// Euclidean distance between two vertices, `r·√(di² + di·dj + dj²)`.
    pub fn vertex_distance_m(&self, a: VertexIndex, b: VertexIndex) -> f64 {
        // i128 → f64 is exact for any realistic index difference.
        self.side_m * (a.norm2_to(b) as f64).sqrt()
    }

    /// Length of a shortest path along lattice edges on the full lattice (no obstacles):
    /// r times the hexagonal step count.
    pub fn lattice_path_m(&self, a: VertexIndex, b: VertexIndex) -> f64 {
        self.side_m * a.steps_to(b) as f64
    }

    /// All vertices within `radius_m` of `center` (boundary included), nearest first; ties
    /// in distance are ordered by index, so the order is deterministic.
    ///
    /// Robots use this at each vertex to propose the probable neighbouring vertices they
    /// then check with the sonar (Sect. 4.1, map making). The cost is proportional to
    /// `(radius / r)²`; a negative or non-finite radius, or an invalid grid, gives nothing.
    pub fn vertices_within(&self, center: Point2<f64>, radius_m: f64) -> Vec<VertexIndex> {
        if !(radius_m.is_finite() && radius_m >= 0.0 && self.is_valid()) {
            return Vec::new();
        }
        let (u, v) = self.lattice_coords(center);
        if !(u.is_finite() && v.is_finite()) {
            return Vec::new();
        }
        let rr = radius_m / self.side_m;
        let rr2 = rr * rr;
        let clamp = |x: f64| x.clamp(f64::from(i32::MIN), f64::from(i32::MAX)) as i64;
        let v_lo = clamp((v - rr / ROW_HEIGHT).floor());
        let v_hi = clamp((v + rr / ROW_HEIGHT).ceil());
        let mut found: Vec<(f64, VertexIndex)> = Vec::new();
        for j in v_lo..=v_hi {
            let dv = j as f64 - v;
            // The row's x offset from the centre, in units of r, is (i − u) + dv/2.
            let i_lo = clamp((u - dv * 0.5 - rr).floor());
            let i_hi = clamp((u - dv * 0.5 + rr).ceil());
            for i in i_lo..=i_hi {
                let du = i as f64 - u;
                let d2 = du * du + du * dv + dv * dv;
                if d2 <= rr2 {
                    // i and j are within the i32 range by the clamp above.
                    found.push((d2, VertexIndex::new(i as i32, j as i32)));
                }
            }
        }
        found.sort_by(|x, y| x.0.total_cmp(&y.0).then_with(|| x.1.cmp(&y.1)));
        found.into_iter().map(|(_, idx)| idx).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Grid {
        Grid::new(Point2::origin(), 0.0, 1.0)
    }

    #[test]
    fn basis_is_sixty_degrees_apart_and_of_length_r() {
        let g = Grid::new(Point2::new(1.0, 2.0), 0.7, 2.5);
        let (a, b) = g.basis();
        assert!((a.norm() - 2.5).abs() < 1e-12);
        assert!((b.norm() - 2.5).abs() < 1e-12);
        assert!((a.angle(&b) - std::f64::consts::FRAC_PI_3).abs() < 1e-12);
        assert!((a.y.atan2(a.x) - 0.7).abs() < 1e-12);
    }

    #[test]
    fn nearest_vertex_of_triangle_centroid_region() {
        let g = unit();
        // Slightly toward (1, 0) from the centroid of the triangle (0,0), (1,0), (0,1).
        let centroid = Point2::new(0.5, ROW_HEIGHT / 3.0);
        assert_eq!(
            g.nearest_vertex(centroid + Vector2::new(0.01, -0.001)),
            VertexIndex::new(1, 0)
        );
        assert_eq!(
            g.nearest_vertex(Point2::new(0.4, 0.8)),
            VertexIndex::new(0, 1)
        );
        assert_eq!(
            g.nearest_vertex(Point2::new(-0.6, -0.1)),
            VertexIndex::new(-1, 0)
        );
    }

    #[test]
    fn disc_of_radius_r_holds_centre_and_six_neighbours() {
        let g = Grid::new(Point2::new(0.3, -0.2), 0.4, 1.5);
        let c = VertexIndex::new(2, -1);
        let found = g.vertices_within(g.point(c), 1.5 + 1e-9);
        assert_eq!(found.len(), 7);
        assert_eq!(found[0], c);
        let mut rest = found[1..].to_vec();
        rest.sort();
        let mut expected = c.neighbours().to_vec();
        expected.sort();
        assert_eq!(rest, expected);
    }

    #[test]
    fn invalid_input_gives_nothing_or_deterministic_answers() {
        let g = unit();
        assert!(g.vertices_within(Point2::origin(), f64::NAN).is_empty());
        assert!(g.vertices_within(Point2::origin(), -1.0).is_empty());
        let bad = Grid::new(Point2::origin(), 0.0, 0.0);
        assert!(bad.vertices_within(Point2::origin(), 3.0).is_empty());
        assert_eq!(
            g.nearest_vertex(Point2::new(f64::NAN, 1.0)),
            g.nearest_vertex(Point2::new(f64::NAN, 1.0))
        );
        let far = g.nearest_vertex(Point2::new(1e300, -1e300));
        assert_eq!(far, g.nearest_vertex(Point2::new(1e300, -1e300)));
        assert!(Grid::try_new(Point2::origin(), 0.0, -1.0).is_err());
        assert!(Grid::try_new(Point2::new(f64::INFINITY, 0.0), 0.0, 1.0).is_err());
    }
}
