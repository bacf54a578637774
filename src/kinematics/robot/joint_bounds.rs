//! A robot's joint bounds, apart from its geometry: names, position limits and the speed,
//! acceleration and jerk limits that the timing and verification stages read.

use serde::{Deserialize, Serialize};

use super::arm::{ArmSpec, JointLimit};
use super::model::RobotModel;
use crate::math::Real;

/// The bounds of each planning joint, in chain order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointBounds {
    /// Joint names (the trajectory's `joint_names`).
    pub names: Vec<String>,
    /// Position limits (rad, m for a prismatic joint).
    pub position: Vec<JointLimit>,
    /// Speed limits (rad/s, m/s).
    pub velocity: Vec<Real>,
    /// Acceleration limits (rad/s², m/s²).
    pub acceleration: Vec<Real>,
    /// Jerk limits (rad/s³, m/s³), when known: trajectories are then jerk-limited.
    pub jerk: Option<Vec<Real>>,
}

impl JointBounds {
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.position.len()
    }

    /// The bounds of a D-H arm.
    pub fn of_arm(arm: &ArmSpec) -> Self {
        Self {
            names: arm.joint_names(),
            position: arm.joint_limits.clone(),
            velocity: arm.max_velocity.clone(),
            acceleration: arm.max_acceleration.clone(),
            jerk: arm.max_jerk.clone(),
        }
    }

    /// The bounds of a robot model's chain.
    pub fn of_model(model: &RobotModel) -> Self {
        Self {
            names: model.joint_names(),
            position: model.joint_limits.clone(),
            velocity: model.max_velocity.clone(),
            acceleration: model.max_acceleration.clone(),
            jerk: model.max_jerk.clone(),
        }
    }
}

impl From<&ArmSpec> for JointBounds {
    fn from(arm: &ArmSpec) -> Self {
        Self::of_arm(arm)
    }
}
