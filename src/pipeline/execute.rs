//! The planning pipeline's entry point: validate → build the problem → run the optimiser →
//! refine → report both paths → (motion) follow the path with the arm.

use std::time::Instant;

use rand::SeedableRng;
use rand::rngs::StdRng;

use super::context::PlanContext;
use super::validated::Validated;
use super::{Mode, PathReport, PlanError, PlanRequest, PlanResult, PlanSpec};
use crate::geometry::segment_sphere::P3;
use crate::math::Real;
use crate::optimize::local::refine::RefineOptions;
use crate::optimize::local::refine_select::{SelectOptions, refine_candidates};
use crate::optimize::{Budget, PointProblem, RunControl, registry};

/// Plans `request`: point mode (the paper's problem) here; arm mode through [`plan_arm_mode`].
/// Checks `control`'s cancellation flag and reports each optimiser iteration to its observer.
/// `deadline_ms` past → [`PlanError::TimedOut`]; flag raised → [`PlanError::Cancelled`].
pub fn execute(request: &PlanRequest, control: &mut RunControl<'_>) -> Result<PlanResult, PlanError> {
    let started = Instant::now();
    let spec = PlanSpec::new(request.clone())?;
    run_spec(&spec, control, started)
}

/// Plans a spec validated earlier (a job's): the pipeline's only input, never validated again.
/// The deadline counts from now.
pub fn execute_spec(spec: &PlanSpec, control: &mut RunControl<'_>) -> Result<PlanResult, PlanError> {
    run_spec(spec, control, Instant::now())
}

fn run_spec(spec: &PlanSpec, control: &mut RunControl<'_>, started: Instant) -> Result<PlanResult, PlanError> {
    let ctx = PlanContext::new(spec, started);
    let (request, valid) = (ctx.request, ctx.valid);
    let mut result = match (request.motion, valid.mode) {
        _ if request.segments.is_some() => super::segments_mode::plan_sequence(&ctx, control),
        (super::Motion::Lin, _) => super::lin_mode::plan_lin(&ctx),
        (_, Mode::Point) => plan_point_mode(&ctx, control),
        (_, Mode::Arm) => super::arm_mode::plan_arm_mode(&ctx, control),
    }?;
    result.shapes = valid.solids.specs().to_vec();
    // The world objects the allowed-collision matrix lets some links touch are shapes too.
    let world_objects = valid.robot.scene().map_or(&[][..], |s| &s.world_objects[..]);
    result.shapes.extend(world_objects.iter().flat_map(|o| o.shapes.iter().cloned()));
    if !valid.scene_ignored.is_empty() {
        result.warnings.push(super::Warning {
            code: "PLANNING_SCENE_FIELDS_IGNORED".into(),
            message: format!(
                "Eyrie reads world.collision_objects, robot_state.joint_state, robot_state.attached_collision_objects, allowed_collision_matrix and link_padding of a planning scene; ignored: {}",
                valid.scene_ignored.join(", ")
            ),
            details: serde_json::json!({ "ignored": valid.scene_ignored }),
        });
    }
    Ok(result)
}

/// The point problem of a validated request.
pub fn point_problem(request: &PlanRequest, valid: &Validated) -> PointProblem {
    let problem = PointProblem::with_solids(
        valid.start_point,
        valid.goal_point,
        valid.obstacles.clone(),
        valid.solids.clone(),
        request.clearance,
        request.waypoints,
    );
    match valid.bounds {
        Some(b) => problem.with_bounds(b.min, b.max),
        None => problem,
    }
}

/// The report of path `points` against `problem`'s spheres and clearance.
pub fn path_report(problem: &PointProblem, points: &[P3]) -> PathReport {
    let inner: Vec<Real> = points[1..points.len() - 1].iter().flatten().copied().collect();
    let p = problem.with_waypoints(points.len() - 2);
    let min_clearance = p.min_clearance(&inner);
    PathReport {
        points: points.to_vec(),
        length: p.length(&inner),
        // No spheres: nothing to hit, no clearance to report.
        min_clearance: min_clearance.is_finite().then_some(min_clearance),
        collision_free: p.collision_free(&inner),
        joints: None,
    }
}

fn plan_point_mode(ctx: &PlanContext<'_>, control: &mut RunControl<'_>) -> Result<PlanResult, PlanError> {
    let (request, valid, deadline) = (ctx.request, ctx.valid, ctx.deadline);
    let problem = point_problem(request, valid);
    let optimizer = registry::optimizer(request.algorithm)?;
    let budget = Budget {
        population: request.population,
        iterations: request.iterations,
        max_evaluations: Some(request.population as u64 * (request.iterations as u64 + 1)),
        deadline,
    };
    let mut rng = StdRng::seed_from_u64(request.seed);
    let outcome = optimizer.run(&problem, &budget, &mut rng, control);
    PlanError::check_stop(outcome.stop, request.deadline_ms)?;
    let optimizer_points = problem.points(&outcome.best);
    let optimizer_path = path_report(&problem, &optimizer_points);
    let mut refine_evaluations = 0;
    let path = if request.refine {
        let refined = refine_candidates(
            &problem,
            &outcome.candidates,
            &RefineOptions::default(),
            &SelectOptions::default(),
            control,
            deadline,
        );
        let points = match refined {
            Ok(r) => {
                refine_evaluations = r.evaluations;
                r.points
            }
            Err(stop) => PlanError::check_stop(stop, request.deadline_ms).map(|()| optimizer_points.clone())?,
        };
        path_report(&problem, &points)
    } else {
        optimizer_path.clone()
    };
    if !path.collision_free {
        return Err(PlanError::PlanningFailed {
            message: format!(
                "the best path found comes {:.3} mm too close to a sphere",
                -path.min_clearance.unwrap_or_default()
            ),
            details: serde_json::json!({
                "min_clearance_mm": path.min_clearance,
                "length_mm": path.length,
                "evaluations": outcome.evaluations,
            }),
        });
    }
    let mut result = PlanResult {
        algorithm: request.algorithm,
        seed: request.seed,
        mode: Mode::Point,
        fitness: problem.paper_fitness(&outcome.best),
        optimizer_path,
        path,
        convergence: outcome.curve,
        evaluations: outcome.evaluations,
        elapsed_ms: 0.0,
        trajectory: None,
        tool_path: None,
        warnings: Vec::new(),
        obstacles: valid.obstacles.clone(),
        jerk_limit: None,
        refine_evaluations,
        shapes: Vec::new(),
        segments: None,
        details: None,
    };
    super::motion_step::attach_motion(ctx, &mut result)?;
    result.elapsed_ms = ctx.elapsed_ms();
    Ok(result)
}
