//! The general serial kinematic chain: per joint a fixed origin transform followed by its
//! motion, `T_i = O_i · Rot(axis_i, v_i)` (revolute, `v` in rad) or `T_i = O_i · Trans(axis_i
//! · 1000 v_i)` (prismatic, `v` in m, the frames in mm), then a fixed tip transform. Each joint
//! reads one planned variable, `v_i = scale_i · q[var_i] + offset_i` (a URDF `<mimic>` joint
//! follows its master this way; every other joint has scale 1 and offset 0). URDF revolute,
//! continuous and prismatic joints are exactly this; a D-H row maps onto it (see
//! [`KinematicChain::from_dh`]). FK, the Jacobian, numerical IK and the robot collision model
//! of [`crate::kinematics::robot::model`] all use it.

use super::arm::{ArmSpec, DhConvention};
use super::fk::dh_transform;
use super::frame::Frame;
use super::jacobian::JacobianColumn;
use crate::math::{Mat3, Real, Vec3};

/// Millimetres of frame motion per metre of a prismatic joint's position.
pub const MM_PER_M: Real = 1000.0;

/// How a chain joint moves its child frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JointMotion {
    /// A turn about the axis (position in rad).
    #[default]
    Revolute,
    /// A slide along the axis (position in m).
    Prismatic,
}

/// One moving joint of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainJoint {
    /// The joint's name (the URDF's, or `joint_i` for D-H).
    pub name: String,
    /// Fixed transform from the previous joint's moving frame to this joint's frame (mm).
    pub origin: Frame,
    /// Unit axis (of rotation or of sliding) in this joint's frame.
    pub axis: Vec3,
    /// Revolute or prismatic.
    pub motion: JointMotion,
    /// Index of the planned variable this joint reads.
    pub var: usize,
    /// Multiplier on that variable (1 unless the joint mimics another).
    pub scale: Real,
    /// Offset added (rad or m; 0 unless the joint mimics another).
    pub offset: Real,
}

impl ChainJoint {
    /// A joint reading variable `var` directly.
    pub fn direct(name: String, origin: Frame, axis: Vec3, motion: JointMotion, var: usize) -> Self {
        Self { name, origin, axis, motion, var, scale: 1.0, offset: 0.0 }
    }

    /// This joint's position (rad or m) for the planned variables `q`.
    #[inline]
    pub fn value(&self, q: &[Real]) -> Real {
        self.scale * q[self.var] + self.offset
    }

    /// The moving frame after this joint, from the previous one `f`, at position `v`.
    #[inline]
    pub fn apply(&self, f: &Frame, v: Real) -> Frame {
        let o = f.then(&self.origin);
        match self.motion {
            JointMotion::Revolute => Frame { rotation: o.rotation * axis_rotation(&self.axis, v), origin: o.origin },
            JointMotion::Prismatic => {
                Frame { rotation: o.rotation, origin: o.origin + o.rotation * (self.axis * (v * MM_PER_M)) }
            }
        }
    }
}

/// A serial chain of revolute and prismatic joints from the world frame to the flange (mm;
/// variables in rad or m).
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicChain {
    /// The moving joints, base first (mimic joints included: one moving frame each).
    pub joints: Vec<ChainJoint>,
    /// Fixed transform from the last joint's moving frame to the flange (mm).
    pub tip: Frame,
    /// The planned variables' names, in the order of `q` (the non-mimic joints).
    pub variables: Vec<String>,
    /// Per variable, prismatic (m) rather than revolute (rad).
    pub prismatic: Vec<bool>,
}

/// Rotation of angle `q` (rad) about the unit axis `k` (Rodrigues), exact for the axes ±x, ±y, ±z.
#[inline]
pub fn axis_rotation(k: &Vec3, q: Real) -> Mat3 {
    let (s, c) = q.sin_cos();
    if k.x == 0.0 && k.y == 0.0 {
        let s = s * k.z.signum();
        return Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    }
    let v = 1.0 - c;
    let (x, y, z) = (k.x, k.y, k.z);
    Mat3::new(
        c + x * x * v,
        x * y * v - z * s,
        x * z * v + y * s,
        y * x * v + z * s,
        c + y * y * v,
        y * z * v - x * s,
        z * x * v - y * s,
        z * y * v + x * s,
        c + z * z * v,
    )
}

impl KinematicChain {
    /// A chain where joint `i` reads variable `i` directly (no mimic joints).
    pub fn direct(joints: Vec<ChainJoint>, tip: Frame) -> Self {
        let variables = joints.iter().map(|j| j.name.clone()).collect();
        let prismatic = joints.iter().map(|j| j.motion == JointMotion::Prismatic).collect();
        Self { joints, tip, variables, prismatic }
    }

    /// The D-H arm as a chain. Standard rows `Rz(θ+q) Tz(d) Tx(a) Rx(α)` become a turn about z
    /// followed by the row's fixed part, which is the next joint's origin (the last one is the
    /// tip); modified rows `Rx(α) Tx(a) Rz(θ) Tz(d) Rz(q)` put the fixed part before the turn.
    /// The arm's tool transform is not part of the chain (as for [`super::fk::flange_frame`]).
    pub fn from_dh(arm: &ArmSpec) -> Self {
        let names = arm.joint_names();
        let fixed: Vec<Frame> = arm.dh.iter().map(|row| dh_transform(row, arm.convention, 0.0)).collect();
        let z = Vec3::z();
        let turn =
            |i: usize, name: String, origin: Frame| ChainJoint::direct(name, origin, z, JointMotion::Revolute, i);
        let (joints, tip) = match arm.convention {
            DhConvention::Standard => {
                let joints = names
                    .into_iter()
                    .enumerate()
                    .map(|(i, name)| turn(i, name, if i == 0 { Frame::identity() } else { fixed[i - 1] }))
                    .collect();
                (joints, fixed.last().copied().unwrap_or_else(Frame::identity))
            }
            DhConvention::Modified => {
                let joints = names.into_iter().zip(fixed).enumerate().map(|(i, (name, o))| turn(i, name, o)).collect();
                (joints, Frame::identity())
            }
        };
        Self::direct(joints, tip)
    }

    /// Number of planned variables (the degrees of freedom).
    pub fn dof(&self) -> usize {
        self.variables.len()
    }

    /// Number of moving frames, the world frame included: one per chain joint, plus one.
    pub fn frame_count(&self) -> usize {
        self.joints.len() + 1
    }

    /// The planned variables' names, base first.
    pub fn joint_names(&self) -> Vec<String> {
        self.variables.clone()
    }

    /// Writes the [`Self::frame_count`] moving frames into `out` (the world frame first, then
    /// each joint's frame after its motion, mm) and returns the flange frame. `q` holds one
    /// value per variable (rad or m); `out` must hold [`Self::frame_count`] frames.
    #[inline]
    pub fn frames_into(&self, q: &[Real], out: &mut [Frame]) -> Frame {
        let mut f = Frame::identity();
        out[0] = f;
        for (i, j) in self.joints.iter().enumerate() {
            f = j.apply(&f, j.value(q));
            out[i + 1] = f;
        }
        f.then(&self.tip)
    }

    /// The moving frames as a vector ([`Self::frame_count`], world first), and the flange frame.
    pub fn frames(&self, q: &[Real]) -> (Vec<Frame>, Frame) {
        let mut out = vec![Frame::identity(); self.frame_count()];
        let flange = self.frames_into(q, &mut out);
        (out, flange)
    }

    /// The flange frame for the variables `q` (rad or m), in mm.
    pub fn flange(&self, q: &[Real]) -> Frame {
        let mut f = Frame::identity();
        for j in &self.joints {
            f = j.apply(&f, j.value(q));
        }
        f.then(&self.tip)
    }

    /// The geometric Jacobian, one column per variable, into `out` (length [`Self::dof`]) for
    /// the moving `frames` and the world point `p` (mm). A revolute joint gives
    /// `v = a × (p − o)` (mm/rad), `ω = a`; a prismatic one `v = 1000 a` (mm/m), `ω = 0`, with
    /// `a` its axis in the world frame; a mimic joint adds its column times its multiplier.
    #[inline]
    pub fn columns_into(&self, frames: &[Frame], p: &Vec3, out: &mut [JacobianColumn]) {
        out.iter_mut().for_each(|c| *c = [0.0; 6]);
        for (i, j) in self.joints.iter().enumerate() {
            let f = &frames[i + 1];
            let a = f.rotation * j.axis;
            let col = match j.motion {
                JointMotion::Revolute => {
                    let v = a.cross(&(p - f.origin));
                    [v.x, v.y, v.z, a.x, a.y, a.z]
                }
                JointMotion::Prismatic => [a.x * MM_PER_M, a.y * MM_PER_M, a.z * MM_PER_M, 0.0, 0.0, 0.0],
            };
            let out = &mut out[j.var];
            for k in 0..6 {
                out[k] += j.scale * col[k];
            }
        }
    }

    /// [`Self::columns_into`] as a vector.
    pub fn jacobian_at(&self, frames: &[Frame], p: &Vec3) -> Vec<JacobianColumn> {
        let mut out = vec![[0.0; 6]; self.dof()];
        self.columns_into(frames, p, &mut out);
        out
    }

    /// The geometric Jacobian of the flange origin at `q` (rad or m), one column per variable.
    pub fn jacobian(&self, q: &[Real]) -> Vec<JacobianColumn> {
        let (frames, flange) = self.frames(q);
        self.jacobian_at(&frames, &flange.origin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::robot::fk::flange_frame;
    use crate::kinematics::robot::jacobian::jacobian;

    #[test]
    fn dh_chain_matches_dh_product_in_both_conventions() {
        let mut arm = ArmSpec::paper();
        let qs = [[0.0; 6], [0.3, -0.2, 0.5, 0.1, -0.7, 0.9], [3.0, -2.5, 1.7, -0.4, 2.2, -3.1]];
        for convention in [DhConvention::Standard, DhConvention::Modified] {
            arm.convention = convention;
            let chain = KinematicChain::from_dh(&arm);
            for q in &qs {
                let (a, b) = (chain.flange(q), flange_frame(&arm, q));
                assert!((a.origin - b.origin).norm() < 1e-9, "{convention:?} {q:?}");
                assert!((a.rotation - b.rotation).norm() < 1e-12, "{convention:?} {q:?}");
                let (ja, jb) = (chain.jacobian(q), jacobian(&arm, q));
                for (ca, cb) in ja.iter().zip(&jb) {
                    for k in 0..6 {
                        assert!((ca[k] - cb[k]).abs() < 1e-9, "{convention:?} {q:?} {ca:?} {cb:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn axis_rotation_is_rodrigues() {
        let k = Vec3::new(1.0, 2.0, -2.0) / 3.0;
        let r = axis_rotation(&k, 0.7);
        let want = nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(k), 0.7).into_inner();
        assert!((r - want).norm() < 1e-14);
        let rz = axis_rotation(&-Vec3::z(), 0.4);
        let want = nalgebra::Rotation3::from_axis_angle(&-Vec3::z_axis(), 0.4).into_inner();
        assert!((rz - want).norm() < 1e-15);
    }
}
