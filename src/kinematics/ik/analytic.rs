//! Closed-form IK for UR-type arms: up to 8 solutions, derived directly in the standard D-H
//! frames of the paper's Table 1 (the order of the paper's eqs. (8)-(13) and of Hawkins' UR
//! derivation, without remapping `a2, a3` to UR's signs).
//!
//! 1. Wrist centre `p5 = p − d6·z6`. Frame 1's `z` axis is horizontal, and `p5·z1 = d4`, so
//!    `θ1 = atan2(p5y, p5x) + π/2 ± acos(d4 / r)` with `r = |p5_xy|` (eq. (8); none if `r < |d4|`).
//! 2. `cos θ5 = z6·z1`, `sin θ5 = ±|(x6·z1, y6·z1)|` (eq. (9)).
//! 3. `θ6 = atan2(−y6·z1 / s5, x6·z1 / s5)` (eq. (10)); free when `|sin θ5| ≈ 0`, taken from the seed.
//! 4. Joint 4's origin `o4 = p5 − d5·z4` in frame 1 gives a planar 2R problem: `θ3 = ±acos(c3)`,
//!    then `θ2`, and `θ4 = θ234 − θ2 − θ3` (eqs. (11)-(13)).

use serde_json::json;

use super::joint_wrap::{distance_squared, mid_range, nearest_variant};
use super::ur_geometry::UrGeometry;
use crate::kinematics::ik::types::{Branch, IkSolution, Unreachable, UnreachableCode};
use crate::kinematics::robot::arm::{ArmSpec, JointLimit};
use crate::kinematics::robot::frame::Frame;
use crate::math::{Iso3, Real, Vec3};

/// `|sin θ5|` below this is the wrist singularity: θ6 comes from the seed. The pose error that
/// choice can cause is below `π ×` this, i.e. under 1e-9 in rotation.
pub const WRIST_SINGULAR_TOLERANCE: Real = 1e-10;
/// Cosines up to this far beyond ±1 are snapped to ±1: round-off only. The reference solver
/// snaps at 1e-8, but near the folded elbow (|a2| − |a3| = 28 mm from the shoulder) a cosine
/// 1e-8 beyond −1 is a wrist centre about 2e-5 mm off, so a snapped "solution" would miss the
/// pose by more than the 1e-6 mm the property test demands; at 1e-12 it is about 2e-9 mm.
const SNAP: Real = 1e-12;
/// Two solutions closer than this in every joint (rad) are one.
const SAME_SOLUTION: Real = 1e-9;

/// What the closed form found for one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyticOutcome {
    /// Solutions within the joint limits, nearest the seed first (branch order without a seed).
    pub solutions: Vec<IkSolution>,
    /// The pose is at the wrist singularity (`|sin θ5| ≈ 0`): θ6 was taken from the seed.
    pub singular: bool,
    /// Why there is no solution, when `solutions` is empty.
    pub unreachable: Option<Unreachable>,
}

/// A prepared closed-form solver for one UR-type arm.
#[derive(Debug, Clone)]
pub struct AnalyticIk {
    geometry: UrGeometry,
    tool_inverse: Frame,
    limits: Vec<JointLimit>,
    mid_range: Vec<Real>,
}

/// The raw branches of one pose, before limits.
struct RawSolutions {
    joints: [[Real; 6]; 8],
    branches: [Branch; 8],
    count: usize,
    singular: bool,
    failure: Option<Unreachable>,
}

impl AnalyticIk {
    /// The solver for `arm`, or why its D-H table is not UR-type.
    pub fn new(arm: &ArmSpec) -> Result<Self, String> {
        let geometry = UrGeometry::detect(arm)?;
        let tool_inverse = Frame::from_isometry(&arm.tool_isometry()).inverse();
        Ok(Self { geometry, tool_inverse, limits: arm.joint_limits.clone(), mid_range: mid_range(&arm.joint_limits) })
    }

    /// The arm's UR geometry.
    pub fn geometry(&self) -> &UrGeometry {
        &self.geometry
    }

    /// Every solution for a tool pose (mm); `seed` (rad, 6 values) picks θ6 at the wrist
    /// singularity, the `±2π` variant of each joint, and the order.
    pub fn solve(&self, tool_target: &Iso3, seed: Option<&[Real]>) -> AnalyticOutcome {
        let flange = Frame::from_isometry(tool_target).then(&self.tool_inverse);
        self.solve_flange(&flange, seed)
    }

    /// Every solution for a flange pose (mm), as [`AnalyticIk::solve`].
    pub fn solve_flange(&self, flange: &Frame, seed: Option<&[Real]>) -> AnalyticOutcome {
        let seed = seed.filter(|s| s.len() == 6);
        let mut reference = [0.0; 6];
        match seed {
            Some(s) => reference.copy_from_slice(s),
            None => reference.copy_from_slice(&self.mid_range),
        }
        let raw = self.branches(flange, &reference);
        let mut solutions: Vec<IkSolution> = Vec::with_capacity(raw.count);
        for (q, branch) in raw.joints.iter().zip(raw.branches).take(raw.count) {
            let mut joints = Vec::with_capacity(6);
            for ((&qi, limit), &r) in q.iter().zip(&self.limits).zip(&reference) {
                match nearest_variant(qi, limit, r) {
                    Some(v) => joints.push(v),
                    None => break,
                }
            }
            let duplicate =
                solutions.iter().any(|s| s.joints.iter().zip(&joints).all(|(a, b)| (a - b).abs() < SAME_SOLUTION));
            if joints.len() == 6 && !duplicate {
                solutions.push(IkSolution { joints, branch: Some(branch) });
            }
        }
        if let Some(seed) = seed {
            solutions.sort_by(|a, b| distance_squared(&a.joints, seed).total_cmp(&distance_squared(&b.joints, seed)));
        }
        let unreachable =
            if solutions.is_empty() { Some(raw.failure.unwrap_or_else(|| outside_limits(raw.count))) } else { None };
        AnalyticOutcome { solutions, singular: raw.singular, unreachable }
    }

    /// The up-to-8 raw branches (rad, not yet fitted to limits) for a flange pose.
    fn branches(&self, f: &Frame, reference: &[Real]) -> RawSolutions {
        let g = &self.geometry;
        let o = &g.offsets;
        let mut out = RawSolutions {
            joints: [[0.0; 6]; 8],
            branches: [Branch::new(0, 0, 0); 8],
            count: 0,
            singular: false,
            failure: None,
        };
        let (x6, y6, z6): (Vec3, Vec3, Vec3) =
            (f.rotation.column(0).into(), f.rotation.column(1).into(), f.rotation.column(2).into());
        let p5 = f.origin - z6 * g.d6;
        let r = p5.x.hypot(p5.y);
        let (phi, spread) = if r > 1e-12 && (g.d4 / r).abs() <= 1.0 + SNAP {
            (p5.y.atan2(p5.x) + std::f64::consts::FRAC_PI_2, (g.d4 / r).clamp(-1.0, 1.0).acos())
        } else if r <= 1e-12 && g.d4.abs() <= 1e-12 {
            out.singular = true;
            (reference[0] + o[0], 0.0)
        } else {
            out.failure = Some(inside_d4_cylinder(r, g.d4));
            return out;
        };
        let mut too_far: Option<Real> = None;
        let mut too_close: Option<Real> = None;
        for shoulder in 0..2u8 {
            let t1 = if shoulder == 0 { phi + spread } else { phi - spread };
            let (s1, c1) = t1.sin_cos();
            let z1 = Vec3::new(s1, -c1, 0.0);
            let (c5, a, b) = (z6.dot(&z1), x6.dot(&z1), y6.dot(&z1));
            let s5_abs = a.hypot(b);
            let singular = s5_abs < WRIST_SINGULAR_TOLERANCE;
            out.singular |= singular;
            for wrist in 0..2u8 {
                let sign = if wrist == 0 { 1.0 } else { -1.0 };
                let norm5 = s5_abs.hypot(c5);
                let (s5, c5) = (sign * s5_abs / norm5, c5 / norm5);
                let t5 = s5.atan2(c5);
                let (t6, s6, c6) = if singular {
                    let t6 = reference[5] + o[5];
                    let (s6, c6) = t6.sin_cos();
                    (t6, s6, c6)
                } else {
                    let (s6, c6) = (-sign * b / s5_abs, sign * a / s5_abs);
                    (s6.atan2(c6), s6, c6)
                };
                let z4 = -(x6 * s6 + y6 * c6);
                let x4 = (x6 * c6 - y6 * s6) * c5 - z6 * s5;
                let o4 = p5 - z4 * g.d5;
                let (px, py) = ((o4.x * c1 + o4.y * s1), o4.z - g.d1);
                let t234 = x4.z.atan2(x4.x * c1 + x4.y * s1);
                let dist2 = px * px + py * py;
                let c3 = (dist2 - g.a2 * g.a2 - g.a3 * g.a3) / (2.0 * g.a2 * g.a3);
                if c3.abs() > 1.0 + SNAP {
                    let dist = dist2.sqrt();
                    if c3 > 0.0 {
                        too_far = Some(too_far.map_or(dist, |d| d.min(dist)));
                    } else {
                        too_close = Some(too_close.map_or(dist, |d| d.max(dist)));
                    }
                    continue;
                }
                let c3 = c3.clamp(-1.0, 1.0);
                let s3_abs = (1.0 - c3 * c3).sqrt();
                let (t3_abs, to_o4) = (s3_abs.atan2(c3), py.atan2(px));
                for elbow in 0..2u8 {
                    let (s3, t3) = if elbow == 0 { (s3_abs, t3_abs) } else { (-s3_abs, -t3_abs) };
                    let t2 = to_o4 - (g.a3 * s3).atan2(g.a2 + g.a3 * c3);
                    let t4 = t234 - t2 - t3;
                    let thetas = [t1, t2, t3, t4, t5, t6];
                    let k = out.count;
                    for (j, (t, off)) in thetas.iter().zip(o).enumerate() {
                        out.joints[k][j] = t - off;
                    }
                    out.branches[k] = Branch::new(shoulder, wrist, elbow);
                    out.count += 1;
                }
            }
        }
        if out.count == 0 {
            out.failure = Some(self.elbow_failure(too_far, too_close, p5));
        }
        out
    }

    fn elbow_failure(&self, too_far: Option<Real>, too_close: Option<Real>, p5: Vec3) -> Unreachable {
        let g = &self.geometry;
        let wrist_from_shoulder = (p5 - Vec3::new(0.0, 0.0, g.d1)).norm();
        match (too_far, too_close) {
            (Some(d), _) => Unreachable::new(
                UnreachableCode::OutOfReach,
                format!(
                    "joint 4's origin would be {d:.3} mm from joint 2's axis, beyond the reach |a2| + |a3| = {:.3} mm \
                     (wrist centre {wrist_from_shoulder:.3} mm from the shoulder)",
                    g.elbow_reach()
                ),
                json!({ "distance_mm": d, "reach_mm": g.elbow_reach(), "wrist_centre_from_shoulder_mm": wrist_from_shoulder }),
            ),
            (None, d) => {
                let d = d.unwrap_or(0.0);
                Unreachable::new(
                    UnreachableCode::TooClose,
                    format!(
                        "joint 4's origin would be {d:.3} mm from joint 2's axis, inside the folded-elbow radius \
                         ||a2| − |a3|| = {:.3} mm",
                        g.elbow_min_reach()
                    ),
                    json!({ "distance_mm": d, "min_reach_mm": g.elbow_min_reach() }),
                )
            }
        }
    }
}

fn inside_d4_cylinder(r: Real, d4: Real) -> Unreachable {
    Unreachable::new(
        UnreachableCode::WristInsideD4Cylinder,
        format!(
            "the wrist centre is {r:.3} mm from joint 1's axis, inside the d4 cylinder of radius {:.3} mm",
            d4.abs()
        ),
        json!({ "wrist_centre_radius_mm": r, "d4_mm": d4.abs() }),
    )
}

fn outside_limits(found: usize) -> Unreachable {
    Unreachable::new(
        UnreachableCode::OutsideJointLimits,
        format!("{found} closed-form solutions reach the pose, but none fits the joint limits"),
        json!({ "solutions_outside_limits": found }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::robot::fk::flange_frame;

    fn solver() -> AnalyticIk {
        AnalyticIk::new(&ArmSpec::paper()).expect("UR-type")
    }

    fn max_pose_error(arm: &ArmSpec, q: &[Real], target: &Frame) -> (Real, Real) {
        let f = flange_frame(arm, q);
        ((f.origin - target.origin).norm(), (f.rotation - target.rotation).abs().max())
    }

    #[test]
    fn eight_solutions_reproduce_a_generic_pose() {
        let arm = ArmSpec::paper();
        let q = [0.4, -0.9, 1.1, 0.5, 0.8, -1.3];
        let target = flange_frame(&arm, &q);
        let out = solver().solve_flange(&target, None);
        assert_eq!(out.solutions.len(), 8, "{out:?}");
        assert!(!out.singular);
        for s in &out.solutions {
            let (dp, dr) = max_pose_error(&arm, &s.joints, &target);
            assert!(dp < 1e-9 && dr < 1e-12, "{dp} {dr}");
        }
        assert!(out.solutions.iter().any(|s| s.joints.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9)));
    }

    #[test]
    fn wrist_singularity_takes_theta6_from_seed() {
        let arm = ArmSpec::paper();
        let q = [0.2, -0.7, 0.9, 0.3, 0.0, 0.6];
        let target = flange_frame(&arm, &q);
        let out = solver().solve_flange(&target, Some(&q));
        assert!(out.singular);
        let best = &out.solutions[0].joints;
        assert!(best.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9), "{best:?}");
        for s in &out.solutions {
            let (dp, dr) = max_pose_error(&arm, &s.joints, &target);
            assert!(dp < 1e-9 && dr < 1e-12);
        }
    }

    #[test]
    fn far_pose_reports_distance_and_reach() {
        let mut target = flange_frame(&ArmSpec::paper(), &[0.0; 6]);
        target.origin = Vec3::new(900.0, 0.0, 300.0);
        let out = solver().solve_flange(&target, None);
        let why = out.unreachable.expect("out of reach");
        assert_eq!(why.code, UnreachableCode::OutOfReach);
        assert!(why.details["distance_mm"].as_f64().unwrap_or(0.0) > 500.0);
        assert_eq!(why.details["reach_mm"].as_f64(), Some(500.0));
    }

    #[test]
    fn wrist_on_the_base_axis_is_inside_the_d4_cylinder() {
        // z6 = -z0 and p = (0, 0, 500) + d6 z6 puts the wrist centre on joint 1's axis.
        let mut target = flange_frame(&ArmSpec::paper(), &[0.0; 6]);
        target.rotation = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
        target.origin = Vec3::new(0.0, 0.0, 432.0);
        let why = solver().solve_flange(&target, None).unreachable.expect("unreachable");
        assert_eq!(why.code, UnreachableCode::WristInsideD4Cylinder);
        assert!(why.details["wrist_centre_radius_mm"].as_f64().unwrap_or(1.0) < 1e-9);
    }

    #[test]
    fn narrow_limits_drop_solutions_and_say_so() {
        let mut arm = ArmSpec::paper();
        let q = [0.4, -0.9, 1.1, 0.5, 0.8, -1.3];
        let target = flange_frame(&arm, &q);
        for l in &mut arm.joint_limits {
            *l = JointLimit { min: 2.0, max: 2.1 };
        }
        let why = AnalyticIk::new(&arm).expect("UR").solve_flange(&target, None).unreachable.expect("none fit");
        assert_eq!(why.code, UnreachableCode::OutsideJointLimits);
    }
}
