//! Arm mode in the pipeline: resolve the joint endpoints, plan a certified joint path
//! ([`crate::motion::search::arm_plan`]), time it, verify it and build the [`PlanResult`].

use serde_json::json;

use super::context::PlanContext;
use super::{Mode, PathReport, PlanError, PlanResult};
use crate::collision::clearance_bound::min_clearance_bound;
use crate::collision::model::CollisionModel;
use crate::kinematics::RobotModel;
use crate::math::Real;
use crate::motion::delivery::deliver::deliver_certified;
use crate::motion::endpoint::{orientation_of, resolve_joints};
use crate::motion::search::arm_plan::plan_arm;
use crate::optimize::RunControl;

/// Tool positions (mm) along the joint polyline `joints` (rad), about one per `step_mm`.
pub fn tool_points(model: &CollisionModel, joints: &[Vec<Real>], step_mm: Real) -> Vec<[Real; 3]> {
    let mut pts = Vec::new();
    let mut out = Vec::new();
    for (e, w) in joints.windows(2).enumerate() {
        let a = model.tool_point(&w[0], &mut pts);
        let b = model.tool_point(&w[1], &mut pts);
        let steps = ((a.distance(b) / step_mm).ceil() as usize).clamp(1, 1000) * 4;
        for k in usize::from(e > 0)..=steps {
            let t = k as Real / steps as Real;
            let q: Vec<Real> = w[0].iter().zip(&w[1]).map(|(x, y)| x + t * (y - x)).collect();
            out.push(model.tool_point(&q, &mut pts).to_array());
        }
    }
    out
}

/// Step (mm) of [`tool_points`] for the reported tool-path length of a joint path: chords of
/// about a quarter of it (5 mm) measure the tool's arc within a few µm per metre, at a tenth of
/// the forward kinematics of a 2 mm step.
pub const REPORT_STEP_MM: Real = 20.0;

/// Length of the polyline `points` (mm).
pub fn polyline_length(points: &[[Real; 3]]) -> Real {
    points.windows(2).map(|w| (0..3).map(|k| (w[1][k] - w[0][k]).powi(2)).sum::<Real>().sqrt()).sum()
}

/// The report of a certified joint path: tool points at the waypoints, the tool's arc length.
fn joint_path_report(model: &CollisionModel, joints: &[Vec<Real>], min_clearance: Real, free: bool) -> PathReport {
    let mut pts = Vec::new();
    // A lower bound along the straight joint motions, never above the planner's samples.
    let bound = min_clearance_bound(model, joints).map_or(min_clearance, |b| b.min(min_clearance));
    PathReport {
        points: joints.iter().map(|q| model.tool_point(q, &mut pts).to_array()).collect(),
        length: polyline_length(&tool_points(model, joints, REPORT_STEP_MM)),
        min_clearance: bound.is_finite().then_some(bound),
        collision_free: free,
        joints: Some(joints.to_vec()),
    }
}

/// `DT_INCREASED` when the trajectory was sampled every `used` s instead of the `requested`
/// period (s), to keep within [`crate::limits::MAX_TRAJECTORY_POINTS`] samples.
pub(super) fn dt_warning(requested: Real, used: Real) -> Option<super::Warning> {
    (used > requested).then(|| super::Warning {
        code: "DT_INCREASED".into(),
        message: format!(
            "the sample period grew from {requested} s to {used:.6} s to keep within {} samples",
            crate::limits::MAX_TRAJECTORY_POINTS
        ),
        details: json!({ "dt": requested, "dt_used": used }),
    })
}

/// Refuses a start or goal in which the arm's links overlap (pairs of the robot model: for
/// [`RobotModel::from_dh`] not on one link, not on links joined by one joint; for a URDF arm
/// also not SRDF-disabled).
pub(super) fn check_self_collision(robot: &RobotModel, start: &[Real], goal: &[Real]) -> Result<(), PlanError> {
    for (endpoint, q) in [("start", start), ("goal", goal)] {
        if let Some(c) = robot.self_distance(q).filter(|c| c.distance < 0.0) {
            return Err(PlanError::SelfCollision { endpoint, link: c.link, other: c.other, depth: -c.distance });
        }
    }
    Ok(())
}

/// Plans `ctx`'s request in arm mode.
pub fn plan_arm_mode(ctx: &PlanContext<'_>, control: &mut RunControl<'_>) -> Result<PlanResult, PlanError> {
    let (request, valid, kin) = (ctx.request, ctx.valid, ctx.robot);
    let bounds = kin.bounds();
    let model = ctx.model();
    let start_hint = valid.goal.joints.as_deref().map(|q| orientation_of(kin, q));
    let start = resolve_joints(kin, model, &valid.start, "start", valid.goal.joints.as_deref(), start_hint)?;
    let goal = resolve_joints(kin, model, &valid.goal, "goal", Some(&start), Some(orientation_of(kin, &start)))?;
    super::size::check_samples(request, bounds, &start, &goal)?;
    if request.self_collision {
        check_self_collision(&kin.link_model(), &start, &goal)?;
    }
    let plan = plan_arm(bounds, model, &start, &goal, &ctx.arm_settings(), control)?;
    let delivered = deliver_certified(
        bounds,
        model,
        &plan.joints,
        plan.min_clearance,
        (request.velocity_scaling, request.acceleration_scaling, request.dt),
    )
    .map_err(|message| PlanError::PlanningFailed {
        details: json!({ "stage": "trajectory", "waypoints": plan.joints.len() }),
        message,
    })?;
    let warnings: Vec<_> = dt_warning(request.dt, delivered.dt).into_iter().collect();
    let path = joint_path_report(model, &plan.joints, plan.min_clearance, true);
    let optimizer_path = if plan.optimizer_joints == plan.joints && plan.optimizer_free {
        path.clone()
    } else {
        joint_path_report(model, &plan.optimizer_joints, plan.optimizer_min_clearance, plan.optimizer_free)
    };
    Ok(PlanResult {
        algorithm: request.algorithm,
        seed: request.seed,
        mode: Mode::Arm,
        // Eq. (28) on the optimiser's own path: L + collision·L with collision 0 (certified).
        fitness: optimizer_path.length,
        optimizer_path,
        path,
        convergence: plan.curve,
        evaluations: plan.evaluations,
        elapsed_ms: ctx.elapsed_ms(),
        trajectory: Some(delivered.trajectory),
        tool_path: Some(delivered.tool_path),
        warnings,
        obstacles: valid.obstacles.clone(),
        jerk_limit: bounds.jerk.as_ref().map(|j| j.iter().map(|x| x * request.acceleration_scaling).collect()),
        refine_evaluations: 0,
        shapes: Vec::new(),
        segments: None,
        details: Some(plan.details),
    })
}
