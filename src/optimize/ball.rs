//! A sphere as the point objective sees it: centre, collision radius and where the graded
//! penalty starts (mm).

use crate::geometry::Sphere;
use crate::geometry::segment_sphere::{P3, closest};
use crate::math::Real;

/// Safety margin of the graded objective, relative to radius + clearance: the penalty starts
/// this far outside the collision radius, so its minimisers stay strictly collision-free.
pub const MARGIN_RELATIVE: Real = 1e-4;

/// A sphere as the objective sees it: centre and the radii that matter (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ball {
    pub center: P3,
    /// Radius plus clearance: closer than this is a collision (eq. 27).
    pub hit_radius: Real,
    /// Where the graded penalty starts: `hit_radius` plus the margin.
    pub keep_radius: Real,
    /// Width of the quadratic start of the penalty (mm), equal to the margin.
    pub smoothing: Real,
}

impl Ball {
    pub fn new(sphere: &Sphere, clearance: Real) -> Self {
        let hit_radius = sphere.radius + clearance;
        let margin = MARGIN_RELATIVE * hit_radius;
        Self { center: sphere.center, hit_radius, keep_radius: hit_radius + margin, smoothing: margin }
    }

    pub fn point_distance(&self, p: &P3) -> Real {
        closest(p, p, &self.center).distance()
    }

    /// Penalty for depth `u = keep_radius - d` (mm) and its derivative: zero outside, quadratic
    /// over the first `smoothing` mm, then linear (a Huber function), so it is C¹.
    #[inline]
    pub(super) fn penalty(&self, u: Real) -> (Real, Real) {
        if u < self.smoothing {
            (u * u / (2.0 * self.smoothing), u / self.smoothing)
        } else {
            (u - 0.5 * self.smoothing, 1.0)
        }
    }
}
