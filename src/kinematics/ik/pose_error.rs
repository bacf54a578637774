//! How far one pose is from another: position distance (mm) and rotation vector (rad), computed
//! without the precision loss of `acos` near the identity.

use crate::kinematics::robot::frame::Frame;
use crate::math::{Mat3, Real, UnitQuat, Vec3};

/// The rotation vector (axis × angle, rad, angle in `[0, π]`) of a rotation matrix, accurate
/// to round-off for small angles (`2·atan2(|v|, w)` on the quaternion, not `acos`).
#[inline]
pub fn rotation_vector(m: &Mat3) -> Vec3 {
    let q = UnitQuat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(*m));
    let (mut w, mut v) = (q.w, q.imag());
    if w < 0.0 {
        w = -w;
        v = -v;
    }
    let n = v.norm();
    if n < 1e-12 { v * (2.0 / w) } else { v * (2.0 * n.atan2(w) / n) }
}

/// The error that takes `current` to `target`: position `target − current` (mm) and the
/// rotation vector of `R_target · R_currentᵀ` (rad), both in the base frame.
#[inline]
pub fn pose_error(current: &Frame, target: &Frame) -> (Vec3, Vec3) {
    let dp = target.origin - current.origin;
    let dr = rotation_vector(&(target.rotation * current.rotation.transpose()));
    (dp, dr)
}

/// Position distance (mm) and rotation angle (rad) between two poses.
pub fn pose_distance(a: &Frame, b: &Frame) -> (Real, Real) {
    let (dp, dr) = pose_error(a, b);
    (dp.norm(), dr.norm())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_and_large_angles_are_exact() {
        for angle in [1e-12, 1e-9, 0.3, 3.0, std::f64::consts::PI - 1e-9] {
            let axis = nalgebra::Unit::new_normalize(Vec3::new(0.3, -0.5, 0.8));
            let m = nalgebra::Rotation3::from_axis_angle(&axis, angle).into_inner();
            let v = rotation_vector(&m);
            assert!((v.norm() - angle).abs() < 1e-15_f64.max(angle * 1e-12), "{angle}: {}", v.norm());
            assert!((v.normalize() - axis.into_inner()).norm() < 1e-6);
        }
    }
}
