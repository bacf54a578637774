//! The geometric Jacobian of a D-H arm: per joint, the tool point's linear velocity (mm/rad)
//! and the flange's angular velocity (rad/rad), both in the base frame.

use super::arm::{ArmSpec, DhConvention};
use super::fk::DhChain;
use super::frame::Frame;
use crate::math::{Real, Vec3};

/// One Jacobian column: `[v_x, v_y, v_z, ω_x, ω_y, ω_z]` for a unit rate of one joint.
pub type JacobianColumn = [Real; 6];

/// The columns for joint frames `frames` (base first, as [`DhChain::frames_into`] writes
/// them) and the point `p` (mm): `v_i = z_i × (p − o_i)`, `ω_i = z_i`, where joint i turns
/// about `z_{i−1}` through `o_{i−1}` (standard D-H) or `z_i` through `o_i` (modified).
#[inline]
pub fn columns_into(convention: DhConvention, frames: &[Frame], p: &Vec3, out: &mut [JacobianColumn]) {
    let shift = usize::from(convention == DhConvention::Modified);
    for (i, col) in out.iter_mut().enumerate() {
        let f = &frames[i + shift];
        let z: Vec3 = f.rotation.column(2).into();
        let v = z.cross(&(p - f.origin));
        *col = [v.x, v.y, v.z, z.x, z.y, z.z];
    }
}

/// The geometric Jacobian of `arm` at `q` (rad) for the flange origin, one column per joint.
pub fn jacobian(arm: &ArmSpec, q: &[Real]) -> Vec<JacobianColumn> {
    let chain = DhChain::new(arm);
    let mut frames = vec![Frame::identity(); chain.dof() + 1];
    let flange = chain.frames_into(q, &mut frames);
    let mut cols = vec![[0.0; 6]; chain.dof()];
    columns_into(chain.convention(), &frames, &flange.origin, &mut cols);
    cols
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::robot::fk::flange_frame;

    /// Compares each column with a central finite difference of FK (independent of the cross
    /// products above).
    #[test]
    fn matches_finite_differences_in_both_conventions() {
        let mut arm = ArmSpec::paper();
        let q = [0.3, -0.8, 1.2, 0.4, -0.6, 0.9];
        for convention in [DhConvention::Standard, DhConvention::Modified] {
            arm.convention = convention;
            let cols = jacobian(&arm, &q);
            let h = 1e-6;
            for (i, col) in cols.iter().enumerate() {
                let (mut qp, mut qm) = (q, q);
                qp[i] += h;
                qm[i] -= h;
                let (fp, fm) = (flange_frame(&arm, &qp), flange_frame(&arm, &qm));
                let v = (fp.origin - fm.origin) / (2.0 * h);
                let dr = (fp.rotation - fm.rotation) / (2.0 * h) * flange_frame(&arm, &q).rotation.transpose();
                let w = Vec3::new(dr[(2, 1)], dr[(0, 2)], dr[(1, 0)]);
                assert!((v - Vec3::new(col[0], col[1], col[2])).norm() < 1e-4, "{convention:?} joint {i} v");
                assert!((w - Vec3::new(col[3], col[4], col[5])).norm() < 1e-7, "{convention:?} joint {i} w");
            }
        }
    }
}
