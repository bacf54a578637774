//! Inverse kinematics, one entry point: [`solve`] picks the closed form for UR-type arms and the
//! numerical solver otherwise (or the one asked for), and returns every solution it found.
//!
//! ```
//! use eyrie::kinematics::{ArmSpec, ik, tool_pose};
//! let arm = ArmSpec::paper();
//! let q = [0.4, -0.9, 1.1, 0.5, 0.8, -1.3];
//! let result = ik::solve(&arm, &tool_pose(&arm, &q), Some(&q), ik::IkMethod::Auto).unwrap();
//! assert_eq!(result.method, ik::IkMethod::Analytic);
//! assert!(result.solutions[0].joints.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
//! ```

pub mod analytic;
pub mod joint_wrap;
pub mod numeric;
pub mod pose_error;
pub mod robot;
pub mod types;
pub mod ur_geometry;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::KinematicsError;
use crate::kinematics::ik::analytic::AnalyticIk;
use crate::kinematics::ik::numeric::{NumericIk, NumericOptions};
use crate::kinematics::ik::types::{IkSolution, Unreachable};
use crate::kinematics::robot::arm::ArmSpec;
use crate::math::{Iso3, Real};

/// Which solver to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum IkMethod {
    /// The closed form when the arm is UR-type, else the numerical solver.
    #[default]
    Auto,
    /// The closed form (up to 8 solutions); an error for arms that are not UR-type.
    Analytic,
    /// Damped least squares with seeded restarts (one solution).
    Numeric,
}

/// The outcome of [`solve`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct IkResult {
    /// The solver that ran (`analytic` or `numeric`, never `auto`).
    pub method: IkMethod,
    /// Solutions within the joint limits, nearest the seed first; empty when unreachable.
    pub solutions: Vec<IkSolution>,
    /// The pose is at the wrist singularity (`|sin θ5| ≈ 0`): θ6 was taken from the seed.
    pub singular: bool,
    /// Why there is no solution (code, message and numbers), when `solutions` is empty.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unreachable: Option<Unreachable>,
}

impl IkResult {
    /// The solution nearest the seed (the first), if any.
    pub fn best(&self) -> Option<&IkSolution> {
        self.solutions.first()
    }

    /// The solution of closed-form branch `index` (0-7, `4·shoulder + 2·wrist + elbow`), if found.
    pub fn branch(&self, index: u8) -> Option<&IkSolution> {
        self.solutions.iter().find(|s| s.branch.is_some_and(|b| b.index == index))
    }
}

/// Every joint solution (rad) of a validated `arm` for the tool pose `target` (mm), with the
/// default numerical budget ([`NumericOptions::default`]). `seed` (rad, one per joint, within
/// the limits) orders the solutions, picks θ6 at the wrist singularity and starts the
/// numerical search. Errors name the field: `seed`, `target` or `method`.
pub fn solve(
    arm: &ArmSpec,
    target: &Iso3,
    seed: Option<&[Real]>,
    method: IkMethod,
) -> Result<IkResult, KinematicsError> {
    solve_with(arm, target, seed, method, &NumericOptions::default())
}

/// [`solve`] with an explicit numerical budget.
pub fn solve_with(
    arm: &ArmSpec,
    target: &Iso3,
    seed: Option<&[Real]>,
    method: IkMethod,
    numeric: &NumericOptions,
) -> Result<IkResult, KinematicsError> {
    if let Some(seed) = seed {
        arm.validate_joints("seed", seed)?;
    }
    let finite = target.translation.vector.iter().chain(target.rotation.coords.iter()).all(|v| v.is_finite());
    if !finite {
        return Err(KinematicsError::field("target", "position and orientation must be finite"));
    }
    let analytic =
        match method {
            IkMethod::Numeric => None,
            IkMethod::Auto => AnalyticIk::new(arm).ok(),
            IkMethod::Analytic => Some(AnalyticIk::new(arm).map_err(|why| {
                KinematicsError::field("method", format!("the closed form needs a UR-type arm: {why}"))
            })?),
        };
    Ok(match analytic {
        Some(solver) => {
            let out = solver.solve(target, seed);
            IkResult {
                method: IkMethod::Analytic,
                solutions: out.solutions,
                singular: out.singular,
                unreachable: out.unreachable,
            }
        }
        None => {
            let out = NumericIk::new(arm).solve(target, seed, numeric);
            IkResult {
                method: IkMethod::Numeric,
                solutions: out.solution.into_iter().collect(),
                singular: false,
                unreachable: out.unreachable,
            }
        }
    })
}

/// How many `±2π` variants of each solution to return.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum IkVariants {
    /// One per branch: the in-limit variant nearest the seed (what motion planning wants).
    #[default]
    Nearest,
    /// Every `±2π` variant that fits the joint limits (MoveIt's UR plugin's behaviour), nearest
    /// the seed first, at most [`crate::limits::MAX_IK_SOLUTIONS`].
    All,
}

/// Replaces each solution by all of its `±2π` variants inside the joint limits and sorts the
/// lot by distance to `seed` (or to the middle of the ranges), keeping the branch labels.
pub fn expand_variants(result: &mut IkResult, arm: &ArmSpec, seed: Option<&[Real]>) {
    use crate::kinematics::ik::joint_wrap::{all_variants, distance_squared, mid_range};
    let reference = seed.map_or_else(|| mid_range(&arm.joint_limits), <[Real]>::to_vec);
    let max = crate::limits::MAX_IK_SOLUTIONS;
    let mut all: Vec<(Real, IkSolution)> = Vec::new();
    for s in &result.solutions {
        for joints in all_variants(&s.joints, &arm.joint_limits, max) {
            all.push((distance_squared(&joints, &reference), IkSolution { joints, branch: s.branch }));
        }
    }
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    all.truncate(max);
    result.solutions = all.into_iter().map(|(_, s)| s).collect();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::robot::fk::tool_pose;

    #[test]
    fn auto_picks_numeric_for_a_non_ur_arm() {
        let mut arm = ArmSpec::paper();
        arm.dh[4].a = 20.0;
        let q = [0.4, -0.9, 1.1, 0.5, 0.8, -1.3];
        let r = solve(&arm, &tool_pose(&arm, &q), None, IkMethod::Auto).expect("valid");
        assert_eq!(r.method, IkMethod::Numeric);
        assert_eq!(r.solutions.len(), 1);
        let err = solve(&arm, &tool_pose(&arm, &q), None, IkMethod::Analytic).expect_err("not UR");
        assert!(err.to_string().starts_with("method: "), "{err}");
    }

    #[test]
    fn tool_transform_is_subtracted_first() {
        let mut arm = ArmSpec::paper();
        arm.tool = Some(crate::kinematics::ToolTransform {
            position: [10.0, -5.0, 80.0],
            quaternion: [0.0, 0.0, 0.38268343236508984, 0.9238795325112867],
        });
        let q = [0.4, -0.9, 1.1, 0.5, 0.8, -1.3];
        let target = tool_pose(&arm, &q);
        for method in [IkMethod::Analytic, IkMethod::Numeric] {
            let r = solve(&arm, &target, Some(&q), method).expect("valid");
            let got = &r.best().expect("reachable").joints;
            assert!(got.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-6), "{method:?} {got:?}");
        }
    }

    #[test]
    fn all_variants_reproduce_the_pose_and_fit_the_limits() {
        let arm = ArmSpec::paper();
        let q = [0.4, -0.9, 1.1, 0.5, 0.8, -1.3];
        let target = tool_pose(&arm, &q);
        let mut r = solve(&arm, &target, Some(&q), IkMethod::Analytic).expect("valid");
        let branches = r.solutions.len();
        expand_variants(&mut r, &arm, Some(&q));
        // Limits of ±2π give every joint exactly two variants: 2^6 per branch.
        assert_eq!(r.solutions.len(), branches * 64);
        for s in &r.solutions {
            assert!(arm.validate_joints("q", &s.joints).is_ok());
            let got = tool_pose(&arm, &s.joints);
            assert!((got.translation.vector - target.translation.vector).norm() < 1e-6);
        }
        assert!(r.solutions[0].joints.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
    }

    #[test]
    fn bad_seed_names_the_field() {
        let arm = ArmSpec::paper();
        let err = solve(&arm, &Iso3::identity(), Some(&[0.0; 5]), IkMethod::Auto).expect_err("short");
        assert!(err.to_string().starts_with("seed"));
    }

    #[test]
    fn method_serialises_snake_case() {
        assert_eq!(serde_json::to_string(&IkMethod::Analytic).ok().as_deref(), Some("\"analytic\""));
    }
}
