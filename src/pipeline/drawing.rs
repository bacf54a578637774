//! What a drawing of an arm plan needs from the pipeline: the arm as planned, its robot model
//! (the collision bodies on the chain), the collision model the motion was checked with, and
//! the endpoints' joints resolved as the planner resolved them.

use std::time::Instant;

use super::PlanSpec;
use super::context::PlanContext;
use crate::collision::model::CollisionModel;
use crate::kinematics::{Robot, RobotModel};
use crate::math::Real;
use crate::motion::endpoint::{orientation_of, resolve_joints};

/// An arm plan's geometry.
#[derive(Debug, Clone)]
pub struct PlanGeometry {
    /// The robot as planned (the scenario's link radius applied).
    pub robot: Robot,
    /// Its links: a URDF arm's model, or [`RobotModel::from_dh`] of the D-H arm.
    pub links: RobotModel,
    /// The collision model of every motion (clearance, self pairs, solids).
    pub model: CollisionModel,
    /// The start's joints (rad), when they resolve.
    pub start: Option<Vec<Real>>,
    /// The goal's joints (rad), when they resolve.
    pub goal: Option<Vec<Real>>,
}

impl PlanGeometry {
    /// The geometry of `spec`'s top-level start and goal (IK for a pose, with the planner's
    /// seeds, so the same joints it planned from).
    pub fn of(spec: &PlanSpec) -> Self {
        let ctx = PlanContext::new(spec, Instant::now());
        let valid = ctx.valid;
        let links = ctx.robot.link_model().into_owned();
        let (kin, model) = (ctx.robot, ctx.model());
        let hint = valid.goal.joints.as_deref().map(|q| orientation_of(kin, q));
        let start = resolve_joints(kin, model, &valid.start, "start", valid.goal.joints.as_deref(), hint).ok();
        let goal = start.as_ref().and_then(|s| {
            let hint = Some(orientation_of(kin, s));
            resolve_joints(kin, model, &valid.goal, "goal", Some(s), hint).ok()
        });
        let (robot, model) = ctx.into_robot_and_model();
        Self { robot, links, model, start, goal }
    }
}
