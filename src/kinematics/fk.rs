//! Forward kinematics: the product of the D-H matrices of eq. (1), never the expanded eq. (2),
//! whose printed terms contain typos.

use super::arm::{ArmSpec, DhConvention, DhJoint};
use crate::math::{Iso3, Mat3, Point3, Real, UnitQuat, Vec3};

/// A rigid frame as a rotation matrix and a translation (mm); cheaper to chain than `Iso3`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Orientation: columns are the frame's x, y, z axes in the base frame.
    pub rotation: Mat3,
    /// Origin in the base frame (mm).
    pub origin: Vec3,
}

impl Frame {
    /// The base frame.
    pub fn identity() -> Self {
        Self { rotation: Mat3::identity(), origin: Vec3::zeros() }
    }

    /// `self * other`.
    #[inline]
    pub fn then(&self, other: &Frame) -> Frame {
        Frame { rotation: self.rotation * other.rotation, origin: self.origin + self.rotation * other.origin }
    }

    /// As an isometry.
    pub fn isometry(&self) -> Iso3 {
        let q = UnitQuat::from_matrix(&self.rotation);
        Iso3::from_parts(self.origin.into(), q)
    }

    /// From an isometry.
    pub fn from_isometry(iso: &Iso3) -> Self {
        Self { rotation: iso.rotation.to_rotation_matrix().into_inner(), origin: iso.translation.vector }
    }
}

/// The transform of one D-H row at joint angle `q` (rad). Eq. (1) for the standard convention.
#[inline]
pub fn dh_transform(row: &DhJoint, convention: DhConvention, q: Real) -> Frame {
    let (st, ct) = (q + row.theta_offset).sin_cos();
    let (sa, ca) = row.alpha.sin_cos();
    match convention {
        DhConvention::Standard => Frame {
            rotation: Mat3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca),
            origin: Vec3::new(row.a * ct, row.a * st, row.d),
        },
        DhConvention::Modified => Frame {
            rotation: Mat3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca),
            origin: Vec3::new(row.a, -sa * row.d, ca * row.d),
        },
    }
}

/// The flange frame (joint n, no tool) for joint angles `q` (rad), as a [`Frame`] in mm.
#[inline]
pub fn flange_frame(arm: &ArmSpec, q: &[Real]) -> Frame {
    let mut f = Frame::identity();
    for (row, &qi) in arm.dh.iter().zip(q) {
        f = f.then(&dh_transform(row, arm.convention, qi));
    }
    f
}

/// Flange pose for joint angles `q` (rad), in mm. Eq. (1)-(2) of the paper.
pub fn flange_pose(arm: &ArmSpec, q: &[Real]) -> Iso3 {
    flange_frame(arm, q).isometry()
}

/// Tool pose (flange pose times the tool transform) for joint angles `q` (rad), in mm.
pub fn tool_pose(arm: &ArmSpec, q: &[Real]) -> Iso3 {
    flange_pose(arm, q) * arm.tool_isometry()
}

/// Every joint frame, base first: `n + 1` frames for `n` joints (mm).
pub fn joint_frames(arm: &ArmSpec, q: &[Real]) -> Vec<Frame> {
    let mut frames = Vec::with_capacity(arm.dof() + 1);
    let mut f = Frame::identity();
    frames.push(f);
    for (row, &qi) in arm.dh.iter().zip(q) {
        f = f.then(&dh_transform(row, arm.convention, qi));
        frames.push(f);
    }
    frames
}

/// The arm's skeleton as a polyline (mm): base origin, then for each joint the point after its
/// first offset and its frame origin, then the tool origin. `2n + 2` points; consecutive points
/// bound the link capsules (standard D-H: the `d` segment along `z_{i-1}`, then the `a` segment
/// to frame i's origin; modified D-H: the `a` segment along `x_{i-1}`, then `d` along `z_i`).
pub fn link_polyline(arm: &ArmSpec, q: &[Real]) -> Vec<Point3> {
    let mut pts = Vec::with_capacity(2 * arm.dof() + 2);
    let mut f = Frame::identity();
    pts.push(Point3::origin());
    for (row, &qi) in arm.dh.iter().zip(q) {
        let mid = match arm.convention {
            DhConvention::Standard => f.origin + f.rotation.column(2) * row.d,
            DhConvention::Modified => f.origin + f.rotation.column(0) * row.a,
        };
        pts.push(mid.into());
        f = f.then(&dh_transform(row, arm.convention, qi));
        pts.push(f.origin.into());
    }
    let tool = f.isometry() * arm.tool_isometry();
    pts.push(tool.translation.vector.into());
    pts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_pose_matches_paper_findings() {
        let arm = ArmSpec::paper();
        let f = flange_frame(&arm, &[0.0; 6]);
        assert!((f.origin - Vec3::new(0.0, -174.0, 530.0)).norm() < 1e-9, "{:?}", f.origin);
        let want = Mat3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
        assert!((f.rotation - want).norm() < 1e-12, "{}", f.rotation);
    }

    #[test]
    fn known_pose_matches_paper_findings() {
        let arm = ArmSpec::paper();
        let f = flange_frame(&arm, &[0.1, -0.5, 1.0, 0.3, 1.2, -0.4]);
        assert!((f.origin - Vec3::new(63.833, -124.892, 457.902)).norm() < 2e-3, "{:?}", f.origin);
    }

    #[test]
    fn polyline_ends_at_flange_without_tool() {
        let arm = ArmSpec::paper();
        let q = [0.3, -0.2, 0.5, 0.1, -0.7, 0.9];
        let pts = link_polyline(&arm, &q);
        assert_eq!(pts.len(), 14);
        assert!((pts[13].coords - flange_frame(&arm, &q).origin).norm() < 1e-9);
    }
}
