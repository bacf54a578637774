//! Orthographic views of 3-D points for the path figure: top (XY), front (XZ), side (YZ) and
//! an isometric view from the (+1, +1, +1) octant.

use std::f64::consts::SQRT_2;

/// One view: how a world point (mm) maps to the panel's horizontal and vertical coordinate (mm).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// Looking down −z: horizontal x, vertical y.
    Top,
    /// Looking along +y: horizontal x, vertical z.
    Front,
    /// Looking along −x: horizontal y, vertical z.
    Side,
    /// Looking from (1, 1, 1) towards the origin, z up: right = (−1, 1, 0)/√2,
    /// up = (−1, −1, 2)/√6.
    Isometric,
}

impl View {
    /// The four views, in panel order (left to right, top to bottom).
    pub const ALL: [View; 4] = [View::Top, View::Front, View::Side, View::Isometric];

    /// The panel caption.
    pub fn caption(self) -> &'static str {
        match self {
            View::Top => "Top view (XY)",
            View::Front => "Front view (XZ)",
            View::Side => "Side view (YZ)",
            View::Isometric => "Isometric view",
        }
    }

    /// Horizontal and vertical axis descriptions, with units.
    pub fn axis_names(self) -> (&'static str, &'static str) {
        match self {
            View::Top => ("x (mm)", "y (mm)"),
            View::Front => ("x (mm)", "z (mm)"),
            View::Side => ("y (mm)", "z (mm)"),
            View::Isometric => ("screen right (mm)", "screen up (mm)"),
        }
    }

    /// The point `p` (mm) in this view's panel coordinates (mm).
    pub fn project(self, p: [f64; 3]) -> (f64, f64) {
        let [x, y, z] = p;
        match self {
            View::Top => (x, y),
            View::Front => (x, z),
            View::Side => (y, z),
            View::Isometric => ((y - x) / SQRT_2, (2.0 * z - x - y) / 6f64.sqrt()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_isometric_view_keeps_lengths_along_its_screen_axes() {
        // The unit vector (−1, 1, 0)/√2 lies along "right": it maps to (1, 0).
        let (u, v) = View::Isometric.project([-1.0 / SQRT_2, 1.0 / SQRT_2, 0.0]);
        assert!((u - 1.0).abs() < 1e-12 && v.abs() < 1e-12);
        // The z axis is foreshortened by cos(35.26°) = √(2/3).
        let (u, v) = View::Isometric.project([0.0, 0.0, 1.0]);
        assert!(u.abs() < 1e-12 && (v - (2.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(View::Side.project([1.0, 2.0, 3.0]), (2.0, 3.0));
    }
}
