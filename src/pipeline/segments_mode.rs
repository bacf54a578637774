//! `segments` in the pipeline: plan every segment in order from the previous goal (PTP with the
//! arm-mode planner, LIN along the straight tool line), time each rest to rest, and compose them
//! into one continuous trajectory that stops at zero-radius goals and blends past the others
//! ([`crate::motion::delivery::sequence`]); the result says where each segment lies in it. The deadline
//! and the cancel flag are checked before every segment (the error names the segment) and by
//! the composer.

use serde_json::{Value, json};

use super::arm_mode::{check_self_collision, polyline_length};
use super::context::PlanContext;
use super::lin_mode::lin_motion;
use super::segment::motion_of;
use super::{Mode, Motion, PathReport, PlanError, PlanRequest, PlanResult, Segment, SegmentReport, Warning};
use crate::limits::MAX_TRAJECTORY_POINTS;
use crate::math::Real;
use crate::motion::delivery::deliver::{Delivered, deliver};
use crate::motion::delivery::lin::LinSettings;
use crate::motion::delivery::sequence::{BLEND_SCALE, ComposeError, Composition, Part, SequenceLimits, compose};
use crate::motion::endpoint::{orientation_of, resolve_joints};
use crate::motion::search::arm_plan::plan_arm;
use crate::optimize::RunControl;

/// One planned segment: its joint polyline, its rest-to-rest trajectory, its search figures.
struct Planned {
    joints: Vec<Vec<Real>>,
    /// Timed at the request's scalings.
    full: Delivered,
    /// Timed at [`BLEND_SCALE`] × `acceleration_scaling`, for a segment next to a blend.
    half: Option<Delivered>,
    curve: Vec<Real>,
    evaluations: u64,
}

/// `error` of segment `index`, naming the segment: in the field of a `goal` field's
/// `INVALID_REQUEST` (`segments[i].goal…`) and in the message of any other; in the message and
/// the details of the errors that carry details; every other error (an endpoint in collision,
/// a deadline or a cancel while the segment was planned) wrapped in [`PlanError::InSegment`],
/// whose field names the segment's goal (or the previous one's, for the segment's start).
/// The code is always the error's own.
fn in_segment(index: usize, error: PlanError) -> PlanError {
    let tag = |details: Value| {
        let mut d = match details {
            Value::Object(m) => m,
            other => serde_json::Map::from_iter([("detail".to_owned(), other)]),
        };
        d.insert("segment".into(), json!(index));
        Value::Object(d)
    };
    let named = |message: String| format!("segment {index}: {message}");
    match error {
        PlanError::InvalidRequest { field, message } if field.starts_with("goal") => {
            PlanError::InvalidRequest { field: format!("segments[{index}].{field}"), message }
        }
        PlanError::InvalidRequest { field, message } => PlanError::InvalidRequest { field, message: named(message) },
        PlanError::PlanningFailed { message, details } => {
            PlanError::PlanningFailed { message: named(message), details: tag(details) }
        }
        PlanError::GoalUnreachable { message, details } => {
            PlanError::GoalUnreachable { message: named(message), details: tag(details) }
        }
        PlanError::StartUnreachable { message, details } => {
            PlanError::StartUnreachable { message: named(message), details: tag(details) }
        }
        PlanError::NoIkSolution { endpoint, message, details } => {
            PlanError::NoIkSolution { endpoint, message: named(message), details: tag(details) }
        }
        PlanError::Internal(message) => PlanError::Internal(named(message)),
        e @ PlanError::InSegment { .. } => e,
        other => {
            let field = other.field().map(|f| match (f, index) {
                ("goal", _) => format!("segments[{index}].goal"),
                ("start", 0) => "start".to_owned(),
                ("start", _) => format!("segments[{}].goal", index - 1),
                (f, _) => f.to_owned(),
            });
            PlanError::InSegment { index, field, error: Box::new(other) }
        }
    }
}

fn too_many_samples(request: &PlanRequest, samples: usize) -> PlanError {
    PlanError::invalid(
        "dt",
        format!(
            "the sequence needs more than {samples} samples of {} s; at most {MAX_TRAJECTORY_POINTS} are allowed \
             (raise `dt` or the scalings, or use fewer segments)",
            request.dt
        ),
    )
}

/// Plans `request`'s `segments` (validated) as one trajectory.
pub fn plan_sequence(ctx: &PlanContext<'_>, control: &mut RunControl<'_>) -> Result<PlanResult, PlanError> {
    let (request, valid, kin) = (ctx.request, ctx.valid, ctx.robot);
    let segments = request.segments.as_deref().unwrap_or_default();
    let model = ctx.model();
    let first_goal = segments.first().and_then(|s| s.goal.joints.as_deref());
    let hint = first_goal.map(|q| orientation_of(kin, q));
    let start = resolve_joints(kin, model, &valid.start, "start", first_goal, hint)?;
    let mut previous = start.clone();
    let mut planned: Vec<Planned> = Vec::with_capacity(segments.len());
    let mut samples = 1usize;
    let timed_out = || PlanError::TimedOut { deadline_ms: request.deadline_ms.unwrap_or(0) };
    for (index, segment) in segments.iter().enumerate() {
        if ctx.deadline_passed() {
            return Err(in_segment(index, timed_out()));
        }
        if control.cancelled() {
            return Err(in_segment(index, PlanError::Cancelled));
        }
        let blend_next = segment.blend_radius > 0.0;
        let blend_prev = index > 0 && segments[index - 1].blend_radius > 0.0;
        let step = plan_segment(ctx, &previous, segment, blend_next || blend_prev, control)
            .map_err(|e| in_segment(index, e))?;
        for d in std::iter::once(&step.full).chain(&step.half) {
            if d.dt != request.dt {
                return Err(too_many_samples(request, MAX_TRAJECTORY_POINTS));
            }
        }
        samples += step.half.as_ref().unwrap_or(&step.full).trajectory.points.len() - 1;
        if samples > MAX_TRAJECTORY_POINTS {
            return Err(too_many_samples(request, samples));
        }
        previous = step.joints.last().cloned().unwrap_or_else(|| previous.clone());
        planned.push(step);
    }
    let jerk: Option<Vec<Real>> =
        kin.bounds().jerk.as_ref().map(|j| j.iter().map(|x| x * request.acceleration_scaling).collect());
    let limits = SequenceLimits {
        velocity_scaling: request.velocity_scaling,
        acceleration_scaling: request.acceleration_scaling,
        dt: request.dt,
        jerk: jerk.as_deref(),
    };
    // Candidates: every segment at the full limits (blends only where the sum stays within
    // them); the segments next to a blend the full one lost at [`BLEND_SCALE`]; every segment
    // next to a blend at [`BLEND_SCALE`]. The one keeping more blends wins, then the shorter.
    let compose_with = |half: &dyn Fn(usize) -> bool| {
        let parts: Vec<Part<'_>> = planned
            .iter()
            .zip(segments)
            .enumerate()
            .map(|(k, (p, s))| Part {
                trajectory: &(if half(k) { p.half.as_ref().unwrap_or(&p.full) } else { &p.full }).trajectory,
                blend_radius: s.blend_radius,
            })
            .collect();
        compose(kin.bounds(), model, &parts, &limits, ctx.deadline)
    };
    let score = |c: &Composition| {
        let kept = c.overlaps.iter().zip(segments).filter(|(m, s)| **m > 0 && s.blend_radius > 0.0).count();
        (kept, -c.trajectory.duration)
    };
    let mut best = compose_with(&|_| false);
    if matches!(best, Err(ComposeError::Deadline)) {
        return Err(timed_out());
    }
    if planned.iter().any(|p| p.half.is_some()) {
        let lost: Vec<usize> = match &best {
            Ok(c) => (0..segments.len()).filter(|&i| segments[i].blend_radius > 0.0 && c.overlaps[i] == 0).collect(),
            Err(_) => (0..segments.len()).filter(|&i| segments[i].blend_radius > 0.0).collect(),
        };
        let near_lost = |k: usize| lost.contains(&k) || (k > 0 && lost.contains(&(k - 1)));
        for half in [&near_lost as &dyn Fn(usize) -> bool, &|_| true] {
            let candidate = compose_with(half);
            if matches!(candidate, Err(ComposeError::Deadline)) {
                return Err(timed_out());
            }
            best = match (best, candidate) {
                (Ok(b), Ok(c)) => Ok(if score(&c) > score(&b) { c } else { b }),
                (Err(_), c) => c,
                (b, Err(_)) => b,
            };
        }
    }
    let composed = best.map_err(|e| PlanError::PlanningFailed {
        details: json!({ "stage": "sequence", "segments": segments.len() }),
        message: e.to_string(),
    })?;
    let dt = request.dt;
    let mut warnings = Vec::new();
    let reports: Vec<SegmentReport> = segments
        .iter()
        .enumerate()
        .map(|(index, s)| {
            let blended = composed.overlaps[index] > 0;
            if s.blend_radius > 0.0 && !blended {
                warnings.push(Warning {
                    code: "BLEND_REMOVED".into(),
                    message: format!(
                        "segment {index}: no blend within {} mm kept every limit and the collision certificate; \
                         the motion stops at its goal",
                        s.blend_radius
                    ),
                    details: json!({ "segment": index, "blend_radius": s.blend_radius }),
                });
            }
            let blend_start = (index + 1 < segments.len() && blended).then(|| composed.starts[index + 1]);
            SegmentReport {
                index,
                motion: motion_of(request, s),
                start_time: composed.starts[index] as Real * dt,
                end_time: composed.ends[index] as Real * dt,
                start_sample: composed.starts[index],
                end_sample: composed.ends[index],
                blend_radius: s.blend_radius,
                blended,
                blend_start_time: blend_start.map(|k| k as Real * dt),
                blend_distance: composed.blend_distances[index].map(|(near, _)| near),
                goal_joints: planned[index].joints.last().cloned().unwrap_or_default(),
            }
        })
        .collect();
    let mut joints: Vec<Vec<Real>> = vec![start];
    for p in &planned {
        joints.extend(p.joints.iter().skip(1).cloned());
    }
    let mut pts = Vec::new();
    let path = PathReport {
        points: joints.iter().map(|q| model.tool_point(q, &mut pts).to_array()).collect(),
        length: polyline_length(&composed.tool_path),
        min_clearance: composed.trajectory.min_clearance,
        collision_free: true,
        joints: Some(joints),
    };
    Ok(PlanResult {
        algorithm: request.algorithm,
        seed: request.seed,
        mode: Mode::Arm,
        fitness: path.length,
        optimizer_path: path.clone(),
        path,
        convergence: planned.iter().flat_map(|p| p.curve.iter().copied()).collect(),
        evaluations: planned.iter().map(|p| p.evaluations).sum(),
        elapsed_ms: ctx.elapsed_ms(),
        trajectory: Some(composed.trajectory),
        tool_path: Some(composed.tool_path),
        warnings,
        obstacles: valid.obstacles.clone(),
        jerk_limit: jerk,
        refine_evaluations: 0,
        shapes: Vec::new(),
        segments: Some(reports),
        details: None,
    })
}

/// Plans one segment from joints `previous` (rad): its joint path (PTP: goal by IK seeded from
/// `previous`, a certified path; LIN: the line) and its rest-to-rest timings (the half one
/// when `near_blend`).
fn plan_segment(
    ctx: &PlanContext<'_>,
    previous: &[Real],
    segment: &Segment,
    near_blend: bool,
    control: &mut RunControl<'_>,
) -> Result<Planned, PlanError> {
    let (request, kin, model) = (ctx.request, ctx.robot, ctx.model());
    let bounds = kin.bounds();
    let scalings = std::iter::once(1.0).chain(near_blend.then_some(BLEND_SCALE));
    if motion_of(request, segment) == Motion::Lin {
        let mut timed = Vec::new();
        let mut joints = Vec::new();
        for factor in scalings {
            let settings = LinSettings {
                velocity_scaling: request.velocity_scaling,
                acceleration_scaling: request.acceleration_scaling * factor,
                dt: request.dt,
                max_tool_speed: request.max_tool_speed,
            };
            let (j, delivered, _) = lin_motion(kin, model, previous, &segment.goal, &settings)?;
            joints = j;
            timed.push(delivered);
        }
        let half = (timed.len() > 1).then(|| timed.pop()).flatten();
        let full = timed.pop().ok_or_else(|| PlanError::Internal("no LIN timing".into()))?;
        return Ok(Planned { joints, full, half, curve: Vec::new(), evaluations: 0 });
    }
    let orientation = Some(orientation_of(kin, previous));
    let goal = resolve_joints(kin, model, &segment.goal, "goal", Some(previous), orientation)?;
    if request.self_collision {
        check_self_collision(&kin.link_model(), previous, &goal)?;
    }
    let plan = plan_arm(bounds, model, previous, &goal, &ctx.arm_settings(), control)?;
    let mut timed = Vec::new();
    for factor in scalings {
        let acc = request.acceleration_scaling * factor;
        let delivered =
            deliver(bounds, model, &plan.joints, request.velocity_scaling, acc, request.dt).map_err(|message| {
                PlanError::PlanningFailed {
                    details: json!({ "stage": "trajectory", "waypoints": plan.joints.len() }),
                    message,
                }
            })?;
        timed.push(delivered);
    }
    let half = (timed.len() > 1).then(|| timed.pop()).flatten();
    let full = timed.pop().ok_or_else(|| PlanError::Internal("no PTP timing".into()))?;
    Ok(Planned { joints: plan.joints, full, half, curve: plan.curve, evaluations: plan.evaluations })
}
