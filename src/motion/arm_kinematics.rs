//! The kinematics a motion is planned with: a D-H arm (closed-form IK where it applies, the
//! paper's Eqs. 1-3 for FK) or a URDF arm's chain (numerical IK). One interface for the
//! endpoints, the point-mode follower and the LIN follower.

use crate::kinematics::ik::robot::{FREE_JOINT, solve_robot, solve_robot_unlimited};
use crate::kinematics::{ArmSpec, IkMethod, IkResult, JointLimit, KinematicsError, PlanRobot, ik, tool_pose};
use crate::math::{Iso3, Real};

/// The kinematics an endpoint or a path is solved with.
#[derive(Debug, Clone, Copy)]
pub enum Kinematics<'a> {
    /// A D-H arm.
    Dh(&'a ArmSpec),
    /// A URDF arm.
    Robot(&'a PlanRobot),
}

impl<'a> From<&'a ArmSpec> for Kinematics<'a> {
    fn from(arm: &'a ArmSpec) -> Self {
        Self::Dh(arm)
    }
}

impl Kinematics<'_> {
    /// The tool pose (mm) at joints `q` (rad): the D-H tool, or the URDF chain's tip link.
    pub fn tool_pose(&self, q: &[Real]) -> Iso3 {
        match self {
            Self::Dh(arm) => tool_pose(arm, q),
            Self::Robot(r) => r.flange(q).isometry(),
        }
    }

    /// The joint limits (rad).
    pub fn joint_limits(&self) -> &[JointLimit] {
        match self {
            Self::Dh(arm) => &arm.joint_limits,
            Self::Robot(r) => &r.model().joint_limits,
        }
    }

    /// Checks joint vector `q` (rad) against the arm, naming `field`.
    pub fn validate_joints(&self, field: &str, q: &[Real]) -> Result<(), KinematicsError> {
        match self {
            Self::Dh(arm) => arm.validate_joints(field, q),
            Self::Robot(r) => r.model().validate_joints(field, q),
        }
    }

    /// Every IK solution for the tool pose `target` (mm), ordered by `seed` (rad): closed form
    /// where the D-H arm allows it, else numerical from `seed`.
    pub fn solve(&self, target: &Iso3, seed: Option<&[Real]>) -> Result<IkResult, KinematicsError> {
        match self {
            Self::Dh(arm) => ik::solve(arm, target, seed, IkMethod::Auto),
            Self::Robot(r) => solve_robot(r.model(), target, seed, IkMethod::Numeric),
        }
    }

    /// [`Self::solve`] with the joint limits lifted to ±4π: tells a joint limit from a pose
    /// out of reach.
    pub fn solve_unlimited(&self, target: &Iso3, seed: Option<&[Real]>) -> Result<IkResult, KinematicsError> {
        match self {
            Self::Dh(arm) => ik::solve(&unlimited(arm), target, seed, IkMethod::Auto),
            Self::Robot(r) => solve_robot_unlimited(r.model(), target, seed),
        }
    }
}

/// The arm without joint limits (±4π).
fn unlimited(arm: &ArmSpec) -> ArmSpec {
    let mut free = arm.clone();
    free.joint_limits = vec![FREE_JOINT; arm.joint_limits.len()];
    free
}
