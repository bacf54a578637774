//! The point problem's figures against non-sphere obstacles: exact segment collision (eq. 27
//! generalised to any solid), clearance, and the graded penalty with its gradient, on the
//! solids' exact parry3d queries. Spheres keep their own fast path in `fitness.rs`.

use super::ball::MARGIN_RELATIVE;
use super::problem::PointProblem;
use crate::geometry::Solid;
use crate::geometry::segment_sphere::P3;
use crate::math::Real;

/// Penalty margin of a solid (mm): relative to its size plus the clearance, as for spheres.
fn margin(solid: &Solid, clearance: Real) -> Real {
    MARGIN_RELATIVE * (solid.bounding_radius() + clearance)
}

/// Huber penalty of depth `u` with quadratic width `w` and its derivative (see `Ball::penalty`).
#[inline]
fn huber(u: Real, w: Real) -> (Real, Real) {
    if u < w { (u * u / (2.0 * w), u / w) } else { (u - 0.5 * w, 1.0) }
}

impl PointProblem {
    /// Smallest signed distance of segment `a`–`b` to any solid, less the clearance (mm).
    pub(super) fn solids_clearance(&self, a: &P3, b: &P3) -> Real {
        self.solids
            .all()
            .iter()
            .map(|s| s.segment_signed_distance(a, b) - self.clearance)
            .fold(Real::INFINITY, Real::min)
    }

    /// True when segment `a`–`b` comes closer than the clearance to a solid (or enters one).
    pub(super) fn solids_hit(&self, a: &P3, b: &P3) -> bool {
        let mut hit = false;
        self.solids.near_segment(a, b, self.clearance, |s| {
            hit = hit || (!s.segment_beyond(a, b, self.clearance) && s.segment_signed_distance(a, b) < self.clearance);
        });
        hit
    }

    /// True when segment `a`–`b` stays strictly farther than the clearance from every solid.
    pub(crate) fn solids_strictly_clear(&self, a: &P3, b: &P3) -> bool {
        let mut clear = true;
        self.solids.near_segment(a, b, self.clearance, |s| {
            clear =
                clear && (s.segment_beyond(a, b, self.clearance) || s.segment_signed_distance(a, b) > self.clearance);
        });
        clear
    }

    /// Graded penalty of segment `a`–`b` against the solids (mm of depth, Huber-smoothed);
    /// when `grad` is given, adds `∂penalty/∂a` and `∂penalty/∂b` to it.
    pub(super) fn solids_penalty(&self, a: &P3, b: &P3, mut grad: Option<(&mut P3, &mut P3)>) -> Real {
        let mut total = 0.0;
        let reach = self.solids.all().iter().map(|s| margin(s, self.clearance)).fold(0.0, Real::max) + self.clearance;
        self.solids.near_segment(a, b, reach, |s| {
            let w = margin(s, self.clearance);
            let keep = self.clearance + w;
            let Some(c) = s.segment_contact(a, b, keep) else { return };
            if c.distance >= keep {
                return;
            }
            let (p, dp) = huber(keep - c.distance, w);
            total += p;
            if let Some((ga, gb)) = grad.as_mut() {
                for k in 0..3 {
                    ga[k] -= dp * (1.0 - c.t) * c.ascent[k];
                    gb[k] -= dp * c.t * c.ascent[k];
                }
            }
        });
        total
    }
}
