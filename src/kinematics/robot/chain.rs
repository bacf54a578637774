//! The general serial kinematic chain: per joint a fixed origin transform followed by a turn
//! about a unit axis, `T_i = O_i · Rot(axis_i, q_i)`, then a fixed tip transform. URDF revolute
//! joints are exactly this; a D-H row maps onto it (see [`KinematicChain::from_dh`]). FK, the
//! Jacobian, numerical IK and the robot collision model of [`crate::kinematics::robot::model`] all use it.

use super::arm::{ArmSpec, DhConvention};
use super::fk::dh_transform;
use super::frame::Frame;
use super::jacobian::JacobianColumn;
use crate::math::{Mat3, Real, Vec3};

/// One revolute joint of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainJoint {
    /// The joint's name (the URDF's, or `joint_i` for D-H).
    pub name: String,
    /// Fixed transform from the previous joint's moving frame to this joint's frame (mm).
    pub origin: Frame,
    /// Unit rotation axis in this joint's frame.
    pub axis: Vec3,
}

/// A serial chain of revolute joints from the world frame to the flange (mm, rad).
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicChain {
    /// The joints, base first.
    pub joints: Vec<ChainJoint>,
    /// Fixed transform from the last joint's moving frame to the flange (mm).
    pub tip: Frame,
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
    /// The D-H arm as a chain. Standard rows `Rz(θ+q) Tz(d) Tx(a) Rx(α)` become a turn about z
    /// followed by the row's fixed part, which is the next joint's origin (the last one is the
    /// tip); modified rows `Rx(α) Tx(a) Rz(θ) Tz(d) Rz(q)` put the fixed part before the turn.
    /// The arm's tool transform is not part of the chain (as for [`super::fk::flange_frame`]).
    pub fn from_dh(arm: &ArmSpec) -> Self {
        let names = arm.joint_names();
        let fixed: Vec<Frame> = arm.dh.iter().map(|row| dh_transform(row, arm.convention, 0.0)).collect();
        let z = Vec3::z();
        let (joints, tip) = match arm.convention {
            DhConvention::Standard => {
                let joints = names
                    .into_iter()
                    .enumerate()
                    .map(|(i, name)| ChainJoint {
                        name,
                        origin: if i == 0 { Frame::identity() } else { fixed[i - 1] },
                        axis: z,
                    })
                    .collect();
                (joints, fixed.last().copied().unwrap_or_else(Frame::identity))
            }
            DhConvention::Modified => {
                let joints =
                    names.into_iter().zip(fixed).map(|(name, origin)| ChainJoint { name, origin, axis: z }).collect();
                (joints, Frame::identity())
            }
        };
        Self { joints, tip }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joint names, base first.
    pub fn joint_names(&self) -> Vec<String> {
        self.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// Writes the `n + 1` moving frames into `out` (the world frame first, then each joint's
    /// frame after its turn, mm) and returns the flange frame. `out` must hold `n + 1` frames.
    #[inline]
    pub fn frames_into(&self, q: &[Real], out: &mut [Frame]) -> Frame {
        let mut f = Frame::identity();
        out[0] = f;
        for (i, (j, &qi)) in self.joints.iter().zip(q).enumerate() {
            let o = f.then(&j.origin);
            f = Frame { rotation: o.rotation * axis_rotation(&j.axis, qi), origin: o.origin };
            out[i + 1] = f;
        }
        f.then(&self.tip)
    }

    /// The moving frames as a vector (`n + 1`, world first), and the flange frame.
    pub fn frames(&self, q: &[Real]) -> (Vec<Frame>, Frame) {
        let mut out = vec![Frame::identity(); self.dof() + 1];
        let flange = self.frames_into(q, &mut out);
        (out, flange)
    }

    /// The flange frame for joint angles `q` (rad), in mm.
    pub fn flange(&self, q: &[Real]) -> Frame {
        let mut f = Frame::identity();
        for (j, &qi) in self.joints.iter().zip(q) {
            let o = f.then(&j.origin);
            f = Frame { rotation: o.rotation * axis_rotation(&j.axis, qi), origin: o.origin };
        }
        f.then(&self.tip)
    }

    /// The geometric Jacobian at `q` (rad) for the world point `p` (mm): per joint
    /// `v_i = a_i × (p − o_i)`, `ω_i = a_i`, with `a_i` the joint axis in the world frame.
    pub fn jacobian_at(&self, frames: &[Frame], p: &Vec3) -> Vec<JacobianColumn> {
        self.joints
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let f = &frames[i + 1];
                let a = f.rotation * j.axis;
                let v = a.cross(&(p - f.origin));
                [v.x, v.y, v.z, a.x, a.y, a.z]
            })
            .collect()
    }

    /// The geometric Jacobian of the flange origin at `q` (rad), one column per joint.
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
