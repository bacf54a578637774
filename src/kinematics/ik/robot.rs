//! IK for a [`RobotModel`] (URDF arms): the numerical solver on the general chain. The closed
//! form needs a D-H arm of the UR pattern, so `analytic` is refused here.

use crate::kinematics::KinematicsError;
use crate::kinematics::ik::numeric::{NumericIk, NumericOptions};
use crate::kinematics::ik::{IkMethod, IkResult};
use crate::kinematics::robot::arm::JointLimit;
use crate::kinematics::robot::model::RobotModel;
use crate::math::{Iso3, Real};

/// Wall-clock budget of one URDF-arm IK solve (ms).
pub const ROBOT_IK_TIMEOUT_MS: u64 = 50;

/// Joint limits of ±4π (rad): wide enough for any joint to reach any angle twice.
pub const FREE_JOINT: JointLimit = JointLimit { min: -2.0 * std::f64::consts::TAU, max: 2.0 * std::f64::consts::TAU };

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
    Ok(solve_within(robot, &robot.joint_limits, target, seed))
}

/// [`solve_robot`] with every joint free over ±4π: tells a joint limit from a pose out of
/// reach. `seed` (rad) need not lie within the robot's limits.
pub fn solve_robot_unlimited(
    robot: &RobotModel,
    target: &Iso3,
    seed: Option<&[Real]>,
) -> Result<IkResult, KinematicsError> {
    let free = vec![FREE_JOINT; robot.dof()];
    Ok(solve_within(robot, &free, target, seed))
}

fn solve_within(robot: &RobotModel, limits: &[JointLimit], target: &Iso3, seed: Option<&[Real]>) -> IkResult {
    let options =
        NumericOptions { timeout: std::time::Duration::from_millis(ROBOT_IK_TIMEOUT_MS), ..NumericOptions::default() };
    let out = NumericIk::for_chain(&robot.chain, limits).solve(target, seed, &options);
    IkResult {
        method: IkMethod::Numeric,
        solutions: out.solution.into_iter().collect(),
        singular: false,
        unreachable: out.unreachable,
    }
}
