//! IK for a [`RobotModel`] (URDF arms): the numerical solver on the general chain. The closed
//! form needs a D-H arm of the UR pattern, so `analytic` is refused here.

use super::KinematicsError;
use super::ik::{IkMethod, IkResult};
use super::ik_numeric::{NumericIk, NumericOptions};
use super::robot::RobotModel;
use crate::math::{Iso3, Real};

/// Wall-clock budget of one URDF-arm IK solve (ms).
pub const ROBOT_IK_TIMEOUT_MS: u64 = 50;

/// Every solution found for the flange pose `target` (mm); `seed` (rad) starts the search.
pub fn solve_robot(
    robot: &RobotModel,
    target: &Iso3,
    seed: Option<&[Real]>,
    method: IkMethod,
) -> Result<IkResult, KinematicsError> {
    if method == IkMethod::Analytic {
        return Err(KinematicsError::field(
            "method",
            "the closed form needs a UR-type D-H arm; use numeric for a URDF arm",
        ));
    }
    if let Some(seed) = seed {
        robot.validate_joints("seed", seed)?;
    }
    let finite = target.translation.vector.iter().chain(target.rotation.coords.iter()).all(|v| v.is_finite());
    if !finite {
        return Err(KinematicsError::field("target", "position and orientation must be finite"));
    }
    let options =
        NumericOptions { timeout: std::time::Duration::from_millis(ROBOT_IK_TIMEOUT_MS), ..NumericOptions::default() };
    let out = NumericIk::for_chain(&robot.chain, &robot.joint_limits).solve(target, seed, &options);
    Ok(IkResult {
        method: IkMethod::Numeric,
        solutions: out.solution.into_iter().collect(),
        singular: false,
        unreachable: out.unreachable,
    })
}
