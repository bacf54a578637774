//! `"motion": "lin"` in the pipeline: resolve the start joints and the goal pose, follow the
//! straight tool line ([`crate::motion::delivery::lin`]) and build the [`PlanResult`], or answer
//! `PLANNING_FAILED` with the reason, the fraction achieved and the pose where it stopped.

use serde_json::json;

use super::arm_mode::{polyline_length, tool_points};
use super::context::PlanContext;
use super::{Endpoint, PathReport, PlanError, PlanResult};
use crate::collision::clearance_bound::min_clearance_bound;
use crate::collision::model::CollisionModel;
use crate::kinematics::Robot;
use crate::math::{Iso3, Real, Vec3};
use crate::motion::delivery::deliver::Delivered;
use crate::motion::delivery::lin::{LinFailure, LinReason, LinSettings, Line, plan_lin as plan_line};
use crate::motion::endpoint::{orientation_of, quaternion, resolve_joints};

/// Joints (rad) within which the line's last sample counts as the goal's joint vector.
const GOAL_JOINT_MATCH: Real = 1e-3;

fn failed(f: LinFailure) -> PlanError {
    PlanError::PlanningFailed {
        details: json!({
            "reason": f.reason,
            "fraction": f.fraction,
            "pose": { "position": f.position, "quaternion": f.quaternion },
        }),
        message: f.message,
    }
}

/// The LIN motion from joints `start` (rad) to endpoint `goal` (a position alone keeps the
/// start's orientation): its joint polyline and verified trajectory, the line, or why not.
pub fn lin_motion(
    kin: &Robot,
    model: &CollisionModel,
    start: &[Real],
    goal: &Endpoint,
    settings: &LinSettings,
) -> Result<(Vec<Vec<Real>>, Delivered, Line), PlanError> {
    let start_pose = kin.tool_pose(start);
    let goal_pose = match (&goal.joints, goal.position) {
        (Some(q), _) => kin.tool_pose(q),
        (None, Some(p)) => {
            Iso3::from_parts(Vec3::from(p).into(), goal.quaternion.map_or(start_pose.rotation, quaternion))
        }
        (None, None) => return Err(PlanError::invalid("goal", "needs `joints` or `position`")),
    };
    let line = Line { start: start_pose, goal: goal_pose };
    let (joints, delivered) = plan_line(kin, model, &line, start, settings).map_err(failed)?;
    if let (Some(goal), Some(last)) = (&goal.joints, joints.last()) {
        let off = goal.iter().zip(last).map(|(a, b)| (a - b).abs()).fold(0.0, Real::max);
        if off > GOAL_JOINT_MATCH {
            let c = goal_pose.rotation.coords;
            let t = goal_pose.translation.vector;
            return Err(failed(LinFailure {
                reason: LinReason::BranchChange,
                fraction: 1.0,
                position: [t.x, t.y, t.z],
                quaternion: [c.x, c.y, c.z, c.w],
                message: format!("the line ends {off:.3} rad from the goal's joints (another IK branch)"),
            }));
        }
    }
    Ok((joints, delivered, line))
}

/// Plans `ctx`'s request as a LIN motion.
pub fn plan_lin(ctx: &PlanContext<'_>) -> Result<PlanResult, PlanError> {
    let (request, valid, kin) = (ctx.request, ctx.valid, ctx.robot);
    let model = ctx.model();
    let hint = valid.goal.joints.as_deref().map(|q| orientation_of(kin, q));
    let start = resolve_joints(kin, model, &valid.start, "start", valid.goal.joints.as_deref(), hint)?;
    let settings = LinSettings {
        velocity_scaling: request.velocity_scaling,
        acceleration_scaling: request.acceleration_scaling,
        dt: request.dt,
        max_tool_speed: request.max_tool_speed,
    };
    let (joints, delivered, line) = lin_motion(kin, model, &start, &valid.goal, &settings)?;
    let warnings = super::arm_mode::dt_warning(request.dt, delivered.dt).into_iter().collect();
    let mut pts = Vec::new();
    let path = PathReport {
        points: joints.iter().map(|q| model.tool_point(q, &mut pts).to_array()).collect(),
        length: polyline_length(&tool_points(model, &joints, 2.0)),
        // A lower bound along the joint path, never above the trajectory's samples.
        min_clearance: match (min_clearance_bound(model, &joints), delivered.trajectory.min_clearance) {
            (Some(b), Some(c)) => Some(b.min(c)),
            (b, c) => b.or(c),
        },
        collision_free: true,
        joints: Some(joints),
    };
    Ok(PlanResult {
        algorithm: request.algorithm,
        seed: request.seed,
        mode: valid.mode,
        fitness: line.length(),
        optimizer_path: path.clone(),
        path,
        convergence: Vec::new(),
        evaluations: 0,
        elapsed_ms: ctx.elapsed_ms(),
        jerk_limit: kin.bounds().jerk.as_ref().map(|j| j.iter().map(|x| x * request.acceleration_scaling).collect()),
        trajectory: Some(delivered.trajectory),
        tool_path: Some(delivered.tool_path),
        warnings,
        obstacles: valid.obstacles.clone(),
        refine_evaluations: 0,
        details: None,
        shapes: Vec::new(),
        segments: None,
    })
}
