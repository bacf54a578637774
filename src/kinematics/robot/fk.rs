//! Forward kinematics: the product of the D-H matrices of eq. (1), never the expanded eq. (2),
//! whose printed terms contain typos.

use super::arm::{ArmSpec, DhConvention, DhJoint};
use super::frame::Frame;
use crate::math::{Iso3, Mat3, Point3, Real, Vec3};

/// `sin_cos` of a twist, exact and without a libm call for the common 0 and ±π/2.
#[inline]
fn alpha_sin_cos(alpha: Real) -> (Real, Real) {
    use std::f64::consts::FRAC_PI_2;
    if alpha == 0.0 {
        (0.0, 1.0)
    } else if alpha == FRAC_PI_2 {
        (1.0, 0.0)
    } else if alpha == -FRAC_PI_2 {
        (-1.0, 0.0)
    } else {
        alpha.sin_cos()
    }
}

/// The transform of one D-H row at joint angle `q` (rad). Eq. (1) for the standard convention.
#[inline]
pub fn dh_transform(row: &DhJoint, convention: DhConvention, q: Real) -> Frame {
    let (st, ct) = (q + row.theta_offset).sin_cos();
    link_transform(convention, row.a, row.d, (st, ct), alpha_sin_cos(row.alpha))
}

/// One D-H link from `a`, `d` (mm) and the sines and cosines of θ and α.
#[inline]
fn link_transform(convention: DhConvention, a: Real, d: Real, (st, ct): (Real, Real), (sa, ca): (Real, Real)) -> Frame {
    match convention {
        DhConvention::Standard => Frame {
            rotation: Mat3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca),
            origin: Vec3::new(a * ct, a * st, d),
        },
        DhConvention::Modified => Frame {
            rotation: Mat3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca),
            origin: Vec3::new(a, -sa * d, ca * d),
        },
    }
}

/// An arm's D-H table with the twist sines and cosines computed once, for fast repeated FK
/// (IK iterations, workspace sweeps). Same product of eq. (1) as [`flange_frame`].
#[derive(Debug, Clone)]
pub struct DhChain {
    rows: Vec<PreparedRow>,
    convention: DhConvention,
}

#[derive(Debug, Clone, Copy)]
struct PreparedRow {
    a: Real,
    d: Real,
    sin_alpha: Real,
    cos_alpha: Real,
    theta_offset: Real,
}

impl DhChain {
    /// Prepares `arm`'s D-H table.
    pub fn new(arm: &ArmSpec) -> Self {
        let rows = arm
            .dh
            .iter()
            .map(|r| {
                let (sin_alpha, cos_alpha) = alpha_sin_cos(r.alpha);
                PreparedRow { a: r.a, d: r.d, sin_alpha, cos_alpha, theta_offset: r.theta_offset }
            })
            .collect();
        Self { rows, convention: arm.convention }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.rows.len()
    }

    /// The D-H convention of the table.
    pub fn convention(&self) -> DhConvention {
        self.convention
    }

    /// `f` times joint `i`'s D-H transform at angle `q` (rad); eq. (1), with the product
    /// written out for the standard convention's sparse matrix.
    #[inline]
    pub fn step(&self, f: &Frame, i: usize, q: Real) -> Frame {
        let r = &self.rows[i];
        let (st, ct) = (q + r.theta_offset).sin_cos();
        match self.convention {
            DhConvention::Standard => {
                let (r0, r1, r2) = (f.rotation.column(0), f.rotation.column(1), f.rotation.column(2));
                let x = r0 * ct + r1 * st;
                let perp = r1 * ct - r0 * st;
                let y = perp * r.cos_alpha + r2 * r.sin_alpha;
                let z = r2 * r.cos_alpha - perp * r.sin_alpha;
                let origin = f.origin + x * r.a + r2 * r.d;
                Frame { rotation: Mat3::from_columns(&[x, y, z]), origin }
            }
            DhConvention::Modified => f.then(&self.local(i, q)),
        }
    }

    /// Joint `i`'s own D-H transform at angle `q` (rad), eq. (1).
    #[inline]
    pub fn local(&self, i: usize, q: Real) -> Frame {
        let r = &self.rows[i];
        let (st, ct) = (q + r.theta_offset).sin_cos();
        link_transform(self.convention, r.a, r.d, (st, ct), (r.sin_alpha, r.cos_alpha))
    }

    /// The flange frame for joint angles `q` (rad), in mm.
    #[inline]
    pub fn flange(&self, q: &[Real]) -> Frame {
        let n = self.rows.len().min(q.len());
        if n == 0 {
            return Frame::identity();
        }
        let mut f = self.local(0, q[0]);
        for (i, &qi) in q.iter().enumerate().take(n).skip(1) {
            f = self.step(&f, i, qi);
        }
        f
    }

    /// Writes the `n + 1` joint frames (base first) into `out`, which must hold at least
    /// `n + 1` frames; returns the flange frame.
    #[inline]
    pub fn frames_into(&self, q: &[Real], out: &mut [Frame]) -> Frame {
        let mut f = Frame::identity();
        out[0] = f;
        for (i, &qi) in q.iter().enumerate().take(self.rows.len()) {
            f = self.step(&f, i, qi);
            out[i + 1] = f;
        }
        f
    }
}

/// The flange frame (joint n, no tool) for joint angles `q` (rad), as a [`Frame`] in mm.
#[inline]
pub fn flange_frame(arm: &ArmSpec, q: &[Real]) -> Frame {
    DhChain::new(arm).flange(q)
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
    fn chain_matches_flange_frame_in_both_conventions() {
        let mut arm = ArmSpec::paper();
        let q = [0.3, -0.2, 0.5, 0.1, -0.7, 0.9];
        for convention in [DhConvention::Standard, DhConvention::Modified] {
            arm.convention = convention;
            let generic = arm
                .dh
                .iter()
                .zip(&q)
                .fold(Frame::identity(), |f, (row, &qi)| f.then(&dh_transform(row, convention, qi)));
            let (a, b) = (DhChain::new(&arm).flange(&q), generic);
            assert!((a.origin - b.origin).norm() < 1e-9 && (a.rotation - b.rotation).norm() < 1e-12);
        }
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
