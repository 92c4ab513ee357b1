//! Where the map's pixels lie in the world: the lower-left corner of the lower-left pixel
//! at `origin_m`, the map turned by `yaw_rad` about it (ROS `origin: [x, y, yaw]`), and one
//! pixel `cell_m[0]` wide and `cell_m[1]` tall (different when a Stage bitmap is stretched
//! to a `size` of another aspect ratio).

use trisearch_world::Point;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub origin_m: [f64; 2],
    pub yaw_rad: f64,
    pub cell_m: [f64; 2],
}

impl Frame {
    /// The world point of pixel corner (i, j) (corner (0, 0) is the lower-left corner of
    /// the map), rounded to `decimals` places as it will be written.
    pub fn corner(&self, i: f64, j: f64, decimals: i32) -> Point {
        let (u, v) = (i * self.cell_m[0], j * self.cell_m[1]);
        let (sin, cos) = self.yaw_rad.sin_cos();
        let x = self.origin_m[0] + cos * u - sin * v;
        let y = self.origin_m[1] + sin * u + cos * v;
        Point::new(round(x, decimals), round(y, decimals))
    }

    /// The pixel (i, j) containing world point `p`, if it lies on a `width × height` map.
    pub fn cell_of(&self, p: [f64; 2], width: usize, height: usize) -> Option<(usize, usize)> {
        let (dx, dy) = (p[0] - self.origin_m[0], p[1] - self.origin_m[1]);
        let (sin, cos) = self.yaw_rad.sin_cos();
        let u = (cos * dx + sin * dy) / self.cell_m[0];
        let v = (-sin * dx + cos * dy) / self.cell_m[1];
        let inside = u >= 0.0 && v >= 0.0 && u < width as f64 && v < height as f64;
        inside.then_some((u as usize, v as usize))
    }

    /// Decimal places of written coordinates: millimetres, or finer for pixels under
    /// 1 cm, so that rounding moves a vertex by at most a twentieth of a pixel and cannot
    /// make two traced contours (at least a pixel apart) touch.
    pub fn decimals(&self) -> i32 {
        let smallest_m = self.cell_m[0].min(self.cell_m[1]);
        let wanted = (-(smallest_m / 10.0).log10()).ceil() as i32;
        wanted.clamp(3, 9)
    }

    /// The map's extent in the world, as text for messages: `x 0 … 23.04 m, y 0 … 23.04 m`
    /// (the bounding box of its four corners).
    pub fn extent_text(&self, width: usize, height: usize) -> String {
        let corners = [
            self.corner(0.0, 0.0, 3),
            self.corner(width as f64, 0.0, 3),
            self.corner(0.0, height as f64, 3),
            self.corner(width as f64, height as f64, 3),
        ];
        let fold = |f: fn(f64, f64) -> f64, axis: fn(&Point) -> f64| {
            corners.iter().map(axis).reduce(f).unwrap_or(0.0)
        };
        format!(
            "x {} … {} m, y {} … {} m",
            fold(f64::min, |p| p.x),
            fold(f64::max, |p| p.x),
            fold(f64::min, |p| p.y),
            fold(f64::max, |p| p.y)
        )
    }
}

/// `value` rounded to `decimals` places.
pub fn round(value: f64, decimals: i32) -> f64 {
    let scale = 10f64.powi(decimals);
    let rounded = (value * scale).round() / scale;
    // -0.0 would be written as "-0.0".
    if rounded == 0.0 { 0.0 } else { rounded }
}
