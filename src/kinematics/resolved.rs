//! The robot a plan runs with, resolved once from the request's `arm` (and its scene) into an
//! [`Arc`]: its joint bounds apart from its geometry, and its kinematics as a D-H arm (closed-form
//! IK where it applies, the paper's Eqs. 1-3 for FK) or a URDF model (numerical IK). Every stage
//! after validation reads this one type.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::geometry::scene_robot::SceneRobot;
use crate::kinematics::ik::robot::{FREE_JOINT, solve_robot, solve_robot_unlimited};
use crate::kinematics::robot::arm_input::planning_arm;
use crate::kinematics::robot::joint_bounds::JointBounds;
use crate::kinematics::{ArmInput, ArmSpec, IkMethod, IkResult, JointLimit, KinematicsError, RobotModel, UrdfArm};
use crate::kinematics::{ik, tool_pose};
use crate::math::{Iso3, Real};

/// What a robot is made of, to match on: a D-H arm, or a URDF model (with the scene's part).
#[derive(Debug, Clone, Copy)]
pub enum RobotForm<'a> {
    /// A D-H arm.
    Dh(&'a ArmSpec),
    /// A URDF arm's model.
    Urdf(&'a RobotModel),
}

/// A resolved robot; cloning shares it.
#[derive(Debug, Clone)]
pub struct Robot(Arc<Parts>);

#[derive(Debug, Clone)]
struct Parts {
    bounds: JointBounds,
    form: Form,
}

#[derive(Debug, Clone)]
enum Form {
    /// A D-H arm: its table, tool and capsules (its limit fields are the input's; the plan
    /// reads [`Robot::bounds`]).
    Dh(ArmSpec),
    /// A URDF arm: its input (what a job stores), the scene's robot part, the model of both.
    Urdf { input: UrdfArm, scene: Option<SceneRobot>, model: Arc<RobotModel> },
}

impl Robot {
    /// The robot of a request's `arm`: the paper's when absent, a built-in by name, a D-H arm
    /// (validated) or a URDF arm (built, or taken from [`crate::kinematics::robot::cache`]).
    pub fn resolve(arm: Option<&ArmInput>) -> Result<Self, KinematicsError> {
        match arm {
            Some(ArmInput::Urdf(u)) => Self::urdf(u.clone()),
            other => planning_arm(other).map(Self::dh),
        }
    }

    /// A D-H arm as it is (the caller has validated it).
    pub fn dh(arm: ArmSpec) -> Self {
        Self::of(JointBounds::of_arm(&arm), Form::Dh(arm))
    }

    /// A URDF arm, built (or taken from the cache when an equal input was built lately).
    pub fn urdf(input: UrdfArm) -> Result<Self, KinematicsError> {
        let model = crate::kinematics::robot::cache::build_cached(&input)?;
        Ok(Self::of(JointBounds::of_model(&model), Form::Urdf { input, scene: None, model }))
    }

    fn of(bounds: JointBounds, form: Form) -> Self {
        Self(Arc::new(Parts { bounds, form }))
    }

    /// A URDF arm with the scene's robot part applied: the joints off the chain at the scene's
    /// `robot_state.joint_state`, then [`crate::kinematics::robot::scene::apply`]. A D-H arm,
    /// or an empty scene part, is returned as it is.
    pub fn with_scene(self, part: &SceneRobot) -> Result<Self, KinematicsError> {
        let Form::Urdf { input, model, .. } = &self.0.form else { return Ok(self) };
        if part.is_empty() {
            return Ok(self);
        }
        use crate::kinematics::robot::scene::apply;
        // A joint at 0 is held as when it is not named: a state of zeros changes nothing.
        let model = if part.joint_values.iter().all(|(_, v)| *v == 0.0) {
            Arc::new(apply(model, part)?)
        } else {
            Arc::new(apply(&input.build_held(&part.joint_values, model)?, part)?)
        };
        let form = Form::Urdf { input: input.clone(), scene: Some(part.clone()), model };
        Ok(Self::of(self.0.bounds.clone(), form))
    }

    /// The same robot with other joint bounds (the request's `limits`).
    pub fn with_bounds(self, bounds: JointBounds) -> Self {
        let parts = Arc::unwrap_or_clone(self.0);
        Self::of(bounds, parts.form)
    }

    /// A D-H arm's geometry changed by `edit` (its capsules, tool parts), keeping the robot's
    /// bounds; a URDF arm is returned as it is.
    pub fn with_dh_arm(self, edit: impl FnOnce(&mut ArmSpec)) -> Self {
        let mut parts = Arc::unwrap_or_clone(self.0);
        if let Form::Dh(arm) = &mut parts.form {
            edit(arm);
        }
        Self(Arc::new(parts))
    }

    /// The joint bounds every stage times and verifies with.
    pub fn bounds(&self) -> &JointBounds {
        &self.0.bounds
    }

    /// Number of planning joints.
    pub fn dof(&self) -> usize {
        self.0.bounds.dof()
    }

    /// What the robot is made of.
    pub fn form(&self) -> RobotForm<'_> {
        match &self.0.form {
            Form::Dh(arm) => RobotForm::Dh(arm),
            Form::Urdf { model, .. } => RobotForm::Urdf(model),
        }
    }

    /// The D-H arm, when the robot is one.
    pub fn dh_arm(&self) -> Option<&ArmSpec> {
        match &self.0.form {
            Form::Dh(arm) => Some(arm),
            Form::Urdf { .. } => None,
        }
    }

    /// The URDF model (with the scene's robot part), when the robot is a URDF arm.
    pub fn urdf_model(&self) -> Option<&RobotModel> {
        match &self.0.form {
            Form::Urdf { model, .. } => Some(model),
            Form::Dh(_) => None,
        }
    }

    /// The scene's robot part applied by [`Self::with_scene`], if any.
    pub fn scene(&self) -> Option<&SceneRobot> {
        match &self.0.form {
            Form::Urdf { scene, .. } => scene.as_ref(),
            Form::Dh(_) => None,
        }
    }

    /// The robot as links and shapes: the URDF model, or the D-H arm's capsules.
    pub fn link_model(&self) -> std::borrow::Cow<'_, RobotModel> {
        match &self.0.form {
            Form::Urdf { model, .. } => std::borrow::Cow::Borrowed(model),
            Form::Dh(arm) => std::borrow::Cow::Owned(RobotModel::from_dh(arm)),
        }
    }

    /// The tool pose (mm) at joints `q` (rad): the D-H tool, or the URDF chain's tip link.
    pub fn tool_pose(&self, q: &[Real]) -> Iso3 {
        match &self.0.form {
            Form::Dh(arm) => tool_pose(arm, q),
            Form::Urdf { model, .. } => model.chain.flange(q).isometry(),
        }
    }

    /// The joint position limits (rad, m).
    pub fn joint_limits(&self) -> &[JointLimit] {
        &self.0.bounds.position
    }

    /// Checks joint vector `q` (rad) against the robot, naming `field`.
    pub fn validate_joints(&self, field: &str, q: &[Real]) -> Result<(), KinematicsError> {
        match &self.0.form {
            Form::Dh(arm) => arm.validate_joints(field, q),
            Form::Urdf { model, .. } => model.validate_joints(field, q),
        }
    }

    /// Every IK solution for the tool pose `target` (mm), ordered by `seed` (rad): closed form
    /// where the D-H arm allows it, else numerical from `seed`.
    pub fn solve(&self, target: &Iso3, seed: Option<&[Real]>) -> Result<IkResult, KinematicsError> {
        match &self.0.form {
            Form::Dh(arm) => ik::solve(arm, target, seed, IkMethod::Auto),
            Form::Urdf { model, .. } => solve_robot(model, target, seed, IkMethod::Numeric),
        }
    }

    /// [`Self::solve`] with the joint limits lifted to ±4π: tells a joint limit from a pose
    /// out of reach.
    pub fn solve_unlimited(&self, target: &Iso3, seed: Option<&[Real]>) -> Result<IkResult, KinematicsError> {
        match &self.0.form {
            Form::Dh(arm) => {
                let mut free = arm.clone();
                free.joint_limits = vec![FREE_JOINT; arm.joint_limits.len()];
                ik::solve(&free, target, seed, IkMethod::Auto)
            }
            Form::Urdf { model, .. } => solve_robot_unlimited(model, target, seed),
        }
    }
}

impl PartialEq for Robot {
    fn eq(&self, other: &Self) -> bool {
        self.0.bounds == other.0.bounds
            && match (&self.0.form, &other.0.form) {
                (Form::Dh(a), Form::Dh(b)) => a == b,
                (Form::Urdf { input: a, scene: sa, .. }, Form::Urdf { input: b, scene: sb, .. }) => a == b && sa == sb,
                _ => false,
            }
    }
}

/// How a job stores a [`Robot`]: its input (and scene part), and its bounds.
#[derive(Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Stored {
    Dh { arm: ArmSpec, bounds: JointBounds },
    Urdf { input: UrdfArm, scene: Option<SceneRobot>, bounds: JointBounds },
}

impl Serialize for Robot {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let bounds = self.0.bounds.clone();
        match &self.0.form {
            Form::Dh(arm) => Stored::Dh { arm: arm.clone(), bounds },
            Form::Urdf { input, scene, .. } => Stored::Urdf { input: input.clone(), scene: scene.clone(), bounds },
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Robot {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let built = match Stored::deserialize(d)? {
            Stored::Dh { arm, bounds } => Ok(Self::dh(arm).with_bounds(bounds)),
            Stored::Urdf { input, scene, bounds } => Self::urdf(input)
                .and_then(|r| match &scene {
                    Some(part) => r.with_scene(part),
                    None => Ok(r),
                })
                .map(|r| r.with_bounds(bounds)),
        };
        built.map_err(|e| serde::de::Error::custom(e.to_string()))
    }
}
