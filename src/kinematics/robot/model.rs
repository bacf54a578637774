//! A robot for planning: its [`KinematicChain`], limits, and per-link collision geometry as
//! parry3d-f64 shapes rigidly attached to the chain's moving frames. [`RobotModel::shapes_at`]
//! gives every shape's world pose for a configuration (what obstacle checks consume), and
//! [`RobotModel::self_distance`] checks the allowed link pairs against each other.

use parry3d_f64::math::{Matrix, Pose, Rotation, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::SharedShape;

use super::arm::JointLimit;
use super::chain::KinematicChain;
use super::frame::Frame;
use crate::math::Real;

/// One collision shape of a link, fixed in the link frame.
#[derive(Clone)]
pub struct LinkShape {
    /// Shape pose in the link frame (mm).
    pub local: Frame,
    /// The shape (mm).
    pub shape: SharedShape,
}

impl std::fmt::Debug for LinkShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinkShape").field("local", &self.local).field("shape", &self.shape.shape_type()).finish()
    }
}

/// A link: where it sits on the chain and the shapes it carries.
#[derive(Debug, Clone)]
pub struct RobotLink {
    /// The link's name (the URDF's, or `link_i` / `tool` for D-H arms).
    pub name: String,
    /// Which moving frame of the chain carries it: 0 = world, `k` = after joint `k`.
    pub frame: usize,
    /// The link frame in that moving frame (mm).
    pub offset: Frame,
    /// Its collision shapes.
    pub shapes: Vec<LinkShape>,
    /// How far (mm) the link's own surface lies inside its shapes, for self-collision only: 0
    /// for URDF geometry; half the capsule radius for D-H capsules, whose radius is an envelope
    /// for obstacles rather than the link's housing.
    pub self_inset: Real,
}

/// A robot: chain, limits, links and the link pairs checked for self-collision.
#[derive(Debug, Clone)]
pub struct RobotModel {
    /// A label for logs and responses.
    pub name: String,
    /// The planning chain.
    pub chain: KinematicChain,
    /// Position limits per chain joint (rad).
    pub joint_limits: Vec<JointLimit>,
    /// Speed limit per chain joint (rad/s).
    pub max_velocity: Vec<Real>,
    /// Acceleration limit per chain joint (rad/s²).
    pub max_acceleration: Vec<Real>,
    /// Jerk limit per chain joint (rad/s³), when given.
    pub max_jerk: Option<Vec<Real>>,
    /// Every link with collision geometry (and the chain's links without).
    pub links: Vec<RobotLink>,
    /// Link index pairs checked for self-collision.
    pub self_pairs: Vec<(usize, usize)>,
    /// Link index pairs `(robot link, world object)` checked as obstacle contacts (with the
    /// request's clearance, with or without self-collision): the world objects that the
    /// allowed-collision matrix lets touch some links, against every other link.
    pub obstacle_pairs: Vec<(usize, usize)>,
    /// Named joint vectors (an SRDF's `group_state`s), usable as `start`/`goal` by name.
    pub named_poses: Vec<(String, Vec<Real>)>,
}

/// A shape at its world pose for one configuration.
#[derive(Clone, Copy)]
pub struct PlacedShape<'a> {
    /// Index of the link in [`RobotModel::links`].
    pub link: usize,
    /// World pose (mm).
    pub pose: Pose,
    /// The shape.
    pub shape: &'a SharedShape,
}

/// The closest pair of links of one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct SelfContact {
    /// First link's name.
    pub link: String,
    /// Second link's name.
    pub other: String,
    /// Surface distance (mm), negative when they overlap (the penetration depth).
    pub distance: Real,
}

/// A frame as a parry pose.
pub fn frame_pose(f: &Frame) -> Pose {
    let r = &f.rotation;
    let col = |k: usize| Vector::new(r[(0, k)], r[(1, k)], r[(2, k)]);
    let m = Matrix::from_cols(col(0), col(1), col(2));
    Pose::from_parts(Vector::new(f.origin.x, f.origin.y, f.origin.z), Rotation::from_mat3(&m).normalize())
}

/// Signed distance between two placed shapes (mm): parry's distance, or minus the
/// penetration depth when they overlap.
pub fn signed_distance(a: &PlacedShape<'_>, b: &PlacedShape<'_>) -> Real {
    let d = query::distance(&a.pose, a.shape.as_ref(), &b.pose, b.shape.as_ref()).map_or(0.0, |d| d.distance);
    if d > 0.0 {
        return d;
    }
    match query::contact(&a.pose, a.shape.as_ref(), &b.pose, b.shape.as_ref(), 0.0) {
        Ok(Some(c)) => c.dist.min(0.0),
        _ => 0.0,
    }
}

impl RobotModel {
    /// Number of chain joints.
    pub fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// The joint names of the chain.
    pub fn joint_names(&self) -> Vec<String> {
        self.chain.joint_names()
    }

    /// The named pose `name` (an SRDF `group_state`), one value per chain variable.
    pub fn named_pose(&self, name: &str) -> Option<&[Real]> {
        self.named_poses.iter().find(|(n, _)| n == name).map(|(_, q)| q.as_slice())
    }

    /// Each link's world frame for joint angles `q` (rad), mm.
    pub fn link_frames(&self, q: &[Real]) -> Vec<Frame> {
        let (frames, _) = self.chain.frames(q);
        self.links.iter().map(|l| frames[l.frame].then(&l.offset)).collect()
    }

    /// Every collision shape at its world pose for joint angles `q` (rad): the robot's
    /// collision geometry for obstacle checks, from the same chain as FK.
    pub fn shapes_at(&self, q: &[Real]) -> Vec<PlacedShape<'_>> {
        let frames = self.link_frames(q);
        let mut out = Vec::new();
        for (i, (link, f)) in self.links.iter().zip(&frames).enumerate() {
            for s in &link.shapes {
                out.push(PlacedShape { link: i, pose: frame_pose(&f.then(&s.local)), shape: &s.shape });
            }
        }
        out
    }

    /// The closest checked link pair at `q` (rad), `None` when no pair is checked.
    pub fn self_distance(&self, q: &[Real]) -> Option<SelfContact> {
        if self.self_pairs.is_empty() {
            return None;
        }
        let placed = self.shapes_at(q);
        let mut by_link: Vec<Vec<usize>> = vec![Vec::new(); self.links.len()];
        for (k, p) in placed.iter().enumerate() {
            by_link[p.link].push(k);
        }
        let mut best: Option<SelfContact> = None;
        for &(a, b) in &self.self_pairs {
            for &i in &by_link[a] {
                for &j in &by_link[b] {
                    let d =
                        signed_distance(&placed[i], &placed[j]) + self.links[a].self_inset + self.links[b].self_inset;
                    if best.as_ref().is_none_or(|c| d < c.distance) {
                        best = Some(SelfContact {
                            link: self.links[a].name.clone(),
                            other: self.links[b].name.clone(),
                            distance: d,
                        });
                    }
                }
            }
        }
        best
    }

    /// Checks a joint vector: one finite value per chain joint, within the limits.
    pub fn validate_joints(&self, field: &str, q: &[Real]) -> Result<(), crate::kinematics::KinematicsError> {
        use crate::kinematics::KinematicsError;
        if q.len() != self.dof() {
            return Err(KinematicsError::field(
                field,
                format!("must have one entry per joint ({}), got {}", self.dof(), q.len()),
            ));
        }
        super::arm::check_joint_values(field, q, &self.joint_limits)
    }

    /// Index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
}
