//! A [`RobotModel`] for a D-H arm: the D-H table as a [`KinematicChain`], and per link the
//! capsules along its `d` and `a` offsets (the segments of [`crate::kinematics::link_polyline`]), with the
//! tool's capsule on the last link. Self-collision skips capsules on one link and on links
//! joined by one joint. Tool geometry (`tool_shapes` on the flange, `payload_shapes` on the
//! tool frame) is one link per shape on the last moving frame, named `tool_shapes[i]` /
//! `payload_shapes[i]`: checked against the obstacles, and for self-collision against every
//! link but the last two (`link_{n-1}`, `link_n`), the `tool` capsule and the other tool shapes
//! (all joined to it by at most one joint).

use parry3d_f64::math::Vector;
use parry3d_f64::shape::SharedShape;

use super::arm::{ArmSpec, DhConvention};
use super::chain::KinematicChain;
use super::fk::link_polyline;
use super::frame::Frame;
use super::tool_shapes::{self, ToolPart};
use crate::kinematics::robot::model::{LinkShape, RobotLink, RobotModel};
use crate::math::Real;

/// Fraction of a capsule's radius by which the link's own surface is taken to lie inside it in
/// self-collision checks: the capsule radius is an envelope for obstacles, and a full-radius
/// check flags poses the real arm takes (the arm scenario `a3`'s goal, forearm against flange).
const SELF_INSET: Real = 0.5;

/// Segments shorter than this (mm) carry no capsule.
const MIN_CAPSULE_LENGTH: Real = 1e-9;

/// The moving frame that carries polyline segment `s` of an `n`-joint arm.
fn segment_frame(convention: DhConvention, s: usize, n: usize) -> usize {
    if s >= 2 * n {
        return n;
    }
    match convention {
        DhConvention::Standard => s / 2 + 1,
        DhConvention::Modified => s / 2 + s % 2,
    }
}

impl RobotModel {
    /// The D-H arm `arm` (validated) with its link capsules.
    pub fn from_dh(arm: &ArmSpec) -> Self {
        let chain = KinematicChain::from_dh(arm);
        let n = chain.dof();
        let q0 = vec![0.0; n];
        let (frames, _) = chain.frames(&q0);
        let pts = link_polyline(arm, &q0);
        let mut links: Vec<RobotLink> = (0..=n)
            .map(|k| RobotLink {
                name: format!("link_{k}"),
                frame: k,
                offset: Frame::identity(),
                shapes: Vec::new(),
                self_inset: SELF_INSET * arm.capsule_radius(k.saturating_sub(1).min(n - 1)),
            })
            .collect();
        links.push(RobotLink {
            name: "tool".into(),
            frame: n,
            offset: Frame::identity(),
            shapes: Vec::new(),
            self_inset: SELF_INSET * arm.capsule_radius(n - 1),
        });
        for (s, w) in pts.windows(2).enumerate() {
            if (w[1] - w[0]).norm() <= MIN_CAPSULE_LENGTH {
                continue;
            }
            let k = segment_frame(arm.convention, s, n);
            let inv = frames[k].inverse();
            let (a, b) = (inv.rotation * w[0].coords + inv.origin, inv.rotation * w[1].coords + inv.origin);
            let radius = arm.capsule_radius(k.saturating_sub(1).min(n - 1));
            let shape = SharedShape::capsule(Vector::new(a.x, a.y, a.z), Vector::new(b.x, b.y, b.z), radius);
            let link = if s >= 2 * n { n + 1 } else { k };
            links[link].shapes.push(LinkShape { local: Frame::identity(), shape });
        }
        let flange = chain.tip;
        for (part, shapes, offset) in [
            (ToolPart::Gripper, &arm.tool_shapes, flange),
            (ToolPart::Payload, &arm.payload_shapes, flange.then(&Frame::from_isometry(&arm.tool_isometry()))),
        ] {
            // The arm is validated: the shapes build.
            for (i, (local, shape)) in
                tool_shapes::build("arm", part, shapes).unwrap_or_default().into_iter().enumerate()
            {
                links.push(RobotLink {
                    name: format!("{}[{i}]", part.field()),
                    frame: n,
                    offset,
                    shapes: vec![LinkShape { local, shape }],
                    self_inset: 0.0,
                });
            }
        }
        let body = |l: usize| links[l].frame;
        let mut self_pairs = Vec::new();
        for a in 0..links.len() {
            for b in a + 1..links.len() {
                let (fa, fb) = (body(a), body(b));
                if !links[a].shapes.is_empty() && !links[b].shapes.is_empty() && fa.abs_diff(fb) > 1 {
                    self_pairs.push((a, b));
                }
            }
        }
        Self {
            name: arm.name.clone(),
            chain,
            joint_limits: arm.joint_limits.clone(),
            max_velocity: arm.max_velocity.clone(),
            max_acceleration: arm.max_acceleration.clone(),
            max_jerk: None,
            links,
            self_pairs,
            obstacle_pairs: Vec::new(),
            named_poses: Vec::new(),
        }
    }
}
