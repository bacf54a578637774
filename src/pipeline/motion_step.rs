//! Point mode's last stage: follow the returned point path with the arm
//! ([`crate::motion::delivery::follow`]) and fill `trajectory`, `tool_path` and `path.joints`, or say in
//! `warnings` why the arm cannot follow it (with the numbers).

use super::context::PlanContext;
use super::{PlanError, PlanResult};
use crate::motion::delivery::follow::{FollowSettings, follow_point_path_among};

/// Attaches the arm's motion along `result.path` to `result`.
pub fn attach_motion(ctx: &PlanContext<'_>, result: &mut PlanResult) -> Result<(), PlanError> {
    let (request, valid, robot) = (ctx.request, ctx.valid, ctx.robot);
    let settings = FollowSettings {
        velocity_scaling: request.velocity_scaling,
        acceleration_scaling: request.acceleration_scaling,
        dt: request.dt,
        clearance: request.clearance,
    };
    match follow_point_path_among(robot, &result.path.points, &valid.start, &valid.goal, ctx.model(), &settings) {
        Ok(motion) => {
            result.path.joints = Some(motion.joints);
            result.trajectory = Some(motion.delivered.trajectory);
            result.tool_path = Some(motion.delivered.tool_path);
            let scaling = request.acceleration_scaling;
            result.jerk_limit = robot.bounds().jerk.as_ref().map(|j| j.iter().map(|x| x * scaling).collect());
        }
        Err(warning) => result.warnings.push(warning),
    }
    Ok(())
}
