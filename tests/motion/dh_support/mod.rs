//! An independent D-H forward kinematics for tests: the standard D-H product of an arm's rows,
//! written from the convention, not from the library's FK.

#![allow(dead_code)]

use eyrie::kinematics::{ArmSpec, DhJoint};
use nalgebra::{Matrix3, Matrix4, UnitQuaternion, Vector3};

/// One standard D-H transform `Rz(θ + offset) Tz(d) Tx(a) Rx(α)` of `row` at joint angle `q`
/// (rad; lengths mm).
pub fn dh_transform(row: &DhJoint, q: f64) -> Matrix4<f64> {
    let (st, ct) = (q + row.theta_offset).sin_cos();
    let (sa, ca) = row.alpha.sin_cos();
    #[rustfmt::skip]
    let a = Matrix4::new(
        ct, -st * ca, st * sa, row.a * ct,
        st, ct * ca, -ct * sa, row.a * st,
        0.0, sa, ca, row.d,
        0.0, 0.0, 0.0, 1.0,
    );
    a
}

/// The tool pose (mm) of joints `q` (rad): product of standard D-H transforms of `arm`'s rows.
pub fn fk(arm: &ArmSpec, q: &[f64]) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let mut t = Matrix4::identity();
    for (row, &qi) in arm.dh.iter().zip(q) {
        t *= dh_transform(row, qi);
    }
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into();
    (Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]), UnitQuaternion::from_matrix(&r))
}
