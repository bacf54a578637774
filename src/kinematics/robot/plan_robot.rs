//! The robot a plan runs with: a D-H [`ArmSpec`] (the capsule model), or a URDF arm as a built
//! [`RobotModel`] together with an `ArmSpec` that carries only its joint limits and names (the
//! timing and verification read limits from an `ArmSpec`; its D-H table is all zero and must
//! not be used for FK: use [`PlanRobot::flange`]).

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::arm::{ArmSpec, DhJoint};
use super::arm_input::{ArmInput, UrdfArm, planning_arm};
use crate::geometry::scene_robot::SceneRobot;
use crate::kinematics::robot::model::RobotModel;
use crate::kinematics::{Frame, KinematicsError};
use crate::math::Real;

/// A URDF arm for planning: its input (what a job stores), the robot part of the request's
/// planning scene (attached objects, allowed collisions, padding), and the model built from both.
#[derive(Debug, Clone)]
pub struct PlanRobot {
    input: UrdfArm,
    scene: Option<SceneRobot>,
    model: Arc<RobotModel>,
}

impl PartialEq for PlanRobot {
    fn eq(&self, other: &Self) -> bool {
        self.input == other.input && self.scene == other.scene
    }
}

/// How a job stores a [`PlanRobot`]: the input alone, or with its scene part.
#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum Stored {
    WithScene { input: UrdfArm, scene: SceneRobot },
    Plain(UrdfArm),
}

impl Serialize for PlanRobot {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match &self.scene {
            Some(scene) => Stored::WithScene { input: self.input.clone(), scene: scene.clone() }.serialize(s),
            None => self.input.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for PlanRobot {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let built = match Stored::deserialize(d)? {
            Stored::Plain(input) => Self::build(input),
            Stored::WithScene { input, scene } => Self::build(input).and_then(|r| r.with_scene(&scene)),
        };
        built.map_err(|e| serde::de::Error::custom(e.to_string()))
    }
}

impl PlanRobot {
    /// Builds the model of `input` (or takes it from [`crate::kinematics::robot::cache`] when an equal
    /// input was built lately).
    pub fn build(input: UrdfArm) -> Result<Self, KinematicsError> {
        let model = crate::kinematics::robot::cache::build_cached(&input)?;
        Ok(Self { input, scene: None, model })
    }

    /// The same robot with the scene's robot part applied: the joints off the chain at the
    /// scene's `robot_state.joint_state`, then [`super::scene::apply`].
    pub fn with_scene(self, scene: &SceneRobot) -> Result<Self, KinematicsError> {
        if scene.is_empty() {
            return Ok(self);
        }
        // A joint at 0 is held as when it is not named: a state of zeros changes nothing.
        let model = if scene.joint_values.iter().all(|(_, v)| *v == 0.0) {
            Arc::new(super::scene::apply(&self.model, scene)?)
        } else {
            let held = self.input.build_held(&scene.joint_values, &self.model)?;
            Arc::new(super::scene::apply(&held, scene)?)
        };
        Ok(Self { input: self.input, scene: Some(scene.clone()), model })
    }

    /// The scene's robot part applied by [`Self::with_scene`], if any.
    pub fn scene(&self) -> Option<&SceneRobot> {
        self.scene.as_ref()
    }

    /// The robot model.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The flange frame for `q` (rad), mm: FK through the model's chain.
    pub fn flange(&self, q: &[Real]) -> Frame {
        self.model.chain.flange(q)
    }

    /// The `ArmSpec` carrying this robot's limits and joint names for the timing and
    /// verification stages (its D-H rows are zero: never FK).
    pub fn limits_arm(&self) -> ArmSpec {
        let m = &self.model;
        let zero = DhJoint { a: 0.0, alpha: 0.0, d: 0.0, theta_offset: 0.0 };
        ArmSpec {
            name: m.name.clone(),
            dh: vec![zero; m.dof()],
            joint_limits: m.joint_limits.clone(),
            max_velocity: m.max_velocity.clone(),
            max_acceleration: m.max_acceleration.clone(),
            max_jerk: m.max_jerk.clone(),
            joint_names: Some(m.joint_names()),
            ..ArmSpec::paper()
        }
    }
}

/// The arm a plan runs with, and for a URDF arm its model ([`PlanRobot`]; the `ArmSpec` then
/// carries only its limits and joint names): the paper's when absent, a built-in by name, a
/// D-H arm (validated) or a URDF arm (built).
pub fn planning_robot(arm: Option<&ArmInput>) -> Result<(ArmSpec, Option<PlanRobot>), KinematicsError> {
    match arm {
        Some(ArmInput::Urdf(u)) => {
            let robot = PlanRobot::build(u.clone())?;
            Ok((robot.limits_arm(), Some(robot)))
        }
        other => planning_arm(other).map(|a| (a, None)),
    }
}
