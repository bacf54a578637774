//! A robot collision body placed in the world, as arm-mode checks see it: a link capsule (the
//! D-H model's) or any parry3d shape at a pose (a URDF link's geometry). The obstacle queries
//! take this, so every kind of robot geometry is checked against every obstacle shape.

use parry3d_f64::math::Pose as ParryPose;
use parry3d_f64::query;
use parry3d_f64::shape::Shape;

use super::segment_sphere::P3;
use super::{Solid, Solids};
use crate::math::Real;

/// One robot collision body, in world coordinates (mm).
#[derive(Clone, Copy)]
pub enum RobotBody<'a> {
    /// The segment `a`–`b` swept by `radius`.
    Capsule {
        /// Axis start (mm).
        a: P3,
        /// Axis end (mm).
        b: P3,
        /// Radius (mm).
        radius: Real,
    },
    /// A parry shape at a pose.
    Shape {
        /// The shape in the body's frame.
        shape: &'a dyn Shape,
        /// The body's pose in the world.
        pose: ParryPose,
    },
}

impl Solid {
    /// Signed distance from `body` to this solid (mm, negative penetrating).
    pub fn body_signed_distance(&self, body: &RobotBody<'_>) -> Real {
        match *body {
            RobotBody::Capsule { a, b, radius } => self.segment_signed_distance(&a, &b) - radius,
            RobotBody::Shape { shape, pose } => {
                let (g, iso) = self.parry();
                let d = query::distance(&pose, shape, iso, g).map_or(0.0, |d| d.distance);
                if d > 0.0 {
                    let inside = self.is_solid_mesh() && self.contains(&pose.translation.to_array());
                    if inside { -d } else { d }
                } else {
                    query::contact(&pose, shape, iso, g, 0.0).ok().flatten().map_or(0.0, |c| c.dist.min(0.0))
                }
            }
        }
    }
}

impl RobotBody<'_> {
    /// World-space bounding box corners (mm).
    fn bounds(&self) -> (P3, P3) {
        match self {
            RobotBody::Capsule { a, b, radius } => {
                let lo = [0, 1, 2].map(|k| a[k].min(b[k]) - radius);
                let hi = [0, 1, 2].map(|k| a[k].max(b[k]) + radius);
                (lo, hi)
            }
            RobotBody::Shape { shape, pose } => {
                let bb = shape.compute_aabb(pose);
                (bb.mins.to_array(), bb.maxs.to_array())
            }
        }
    }
}

impl Solids {
    /// The closest solid to `body`: its signed distance (mm) and request index. With a BVH,
    /// only solids whose boxes come within `cap` mm are measured, and the distance is at most
    /// `cap`: still a lower bound of the true distance, as the certificate needs.
    pub fn closest_to_body(&self, body: &RobotBody<'_>, cap: Real) -> Option<(Real, usize)> {
        let (lo, hi) = body.bounds();
        let mut best: Option<(Real, usize)> = None;
        let mut keep = |d: Real, i: usize| {
            if best.is_none_or(|(b, _)| d < b) {
                best = Some((d, i));
            }
        };
        if self.has_bvh() {
            self.near_segment(&lo, &hi, cap, |s| keep(s.body_signed_distance(body).min(cap), s.index));
            if best.is_none() && !self.is_empty() {
                best = Some((cap, self.all()[0].index));
            }
        } else {
            for s in self.all() {
                keep(s.body_signed_distance(body), s.index);
            }
        }
        best
    }
}
