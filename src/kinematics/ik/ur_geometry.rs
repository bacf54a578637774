//! Detection of the UR arm geometry in a D-H table: the pattern the closed-form IK
//! (`ik_analytic`) and the exact reach (`reach`) need.

use std::f64::consts::FRAC_PI_2;

use crate::kinematics::robot::arm::{ArmSpec, DhConvention};
use crate::math::{PI, Real, TAU};

/// Tolerance of the pattern match, on twists (rad) and on the lengths that must vanish (mm).
/// With deviations this small the closed form still reproduces a pose to about 1e-6 mm.
pub const PATTERN_TOLERANCE: Real = 1e-9;

/// The twists of a UR-type arm, joints 1-6 (rad).
const UR_ALPHAS: [Real; 6] = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];

/// The lengths of a UR-type arm that the closed form uses (mm), and the joint offsets (rad).
///
/// The pattern: 6 joints, standard D-H, twists `π/2, 0, 0, π/2, −π/2, 0`, zero `a1, a4, a5, a6`,
/// zero `d2, d3`, and non-zero `a2, a3`. Signs of `a2, a3, d4` are free, so the paper's table
/// (positive `a2, a3`) and UR's own (negative) both fit without remapping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UrGeometry {
    /// Shoulder height `d1` (mm).
    pub d1: Real,
    /// Upper-arm length `a2` (mm).
    pub a2: Real,
    /// Forearm length `a3` (mm).
    pub a3: Real,
    /// Wrist-1 offset `d4` along the shoulder axis (mm).
    pub d4: Real,
    /// Wrist-2 offset `d5` (mm).
    pub d5: Real,
    /// Wrist-3 offset `d6` (mm).
    pub d6: Real,
    /// D-H angle offsets `θ_i = q_i + offset_i` (rad).
    pub offsets: [Real; 6],
}

impl UrGeometry {
    /// The geometry if `arm` has the UR pattern, else why not (one sentence with the number).
    pub fn detect(arm: &ArmSpec) -> Result<Self, String> {
        if arm.dof() != 6 {
            return Err(format!("the closed form needs 6 joints, the arm has {}", arm.dof()));
        }
        if arm.convention != DhConvention::Standard {
            return Err("the closed form needs a standard D-H table".to_owned());
        }
        for (i, (row, want)) in arm.dh.iter().zip(UR_ALPHAS).enumerate() {
            let off = wrap_pi(row.alpha - want);
            if off.abs() > PATTERN_TOLERANCE {
                return Err(format!("dh[{i}].alpha is {} rad, the UR pattern needs {want}", row.alpha));
            }
        }
        let zero = [(0, "a", arm.dh[0].a), (3, "a", arm.dh[3].a), (4, "a", arm.dh[4].a), (5, "a", arm.dh[5].a)];
        let zero_d = [(1, "d", arm.dh[1].d), (2, "d", arm.dh[2].d)];
        for (i, name, v) in zero.into_iter().chain(zero_d) {
            if v.abs() > PATTERN_TOLERANCE {
                return Err(format!("dh[{i}].{name} is {v} mm, the UR pattern needs 0"));
            }
        }
        for i in [1, 2] {
            if arm.dh[i].a.abs() <= PATTERN_TOLERANCE {
                return Err(format!("dh[{i}].a is 0 mm, the UR pattern needs a non-zero link"));
            }
        }
        let mut offsets = [0.0; 6];
        for (o, row) in offsets.iter_mut().zip(&arm.dh) {
            *o = row.theta_offset;
        }
        Ok(Self {
            d1: arm.dh[0].d,
            a2: arm.dh[1].a,
            a3: arm.dh[2].a,
            d4: arm.dh[3].d,
            d5: arm.dh[4].d,
            d6: arm.dh[5].d,
            offsets,
        })
    }

    /// Longest reach of joint 4's origin from joint 2's axis, `|a2| + |a3|` (mm).
    pub fn elbow_reach(&self) -> Real {
        self.a2.abs() + self.a3.abs()
    }

    /// Shortest reach of joint 4's origin from joint 2's axis, `||a2| − |a3||` (mm).
    pub fn elbow_min_reach(&self) -> Real {
        (self.a2.abs() - self.a3.abs()).abs()
    }
}

/// `x` wrapped into `(−π, π]` (rad).
#[inline]
pub fn wrap_pi(x: Real) -> Real {
    let y = x - TAU * (x / TAU).round();
    if y <= -PI { y + TAU } else { y }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_arm_has_the_ur_pattern() {
        let g = UrGeometry::detect(&ArmSpec::paper()).expect("paper arm is UR-type");
        assert_eq!((g.d1, g.a2, g.a3, g.d4, g.d5, g.d6), (144.0, 264.0, 236.0, 106.0, 114.0, 68.0));
        assert_eq!(g.elbow_reach(), 500.0);
    }

    #[test]
    fn broken_patterns_are_named() {
        let mut arm = ArmSpec::paper();
        arm.dh[3].a = 5.0;
        assert!(UrGeometry::detect(&arm).unwrap_err().contains("dh[3].a"));
        let mut arm = ArmSpec::paper();
        arm.dh[4].alpha = 0.3;
        assert!(UrGeometry::detect(&arm).unwrap_err().contains("dh[4].alpha"));
        let mut arm = ArmSpec::paper();
        arm.dh.pop();
        assert!(UrGeometry::detect(&arm).is_err());
    }

    #[test]
    fn wrap_pi_lands_in_half_open_interval() {
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(7.0) - (7.0 - TAU)).abs() < 1e-12);
    }
}
