//! Request validation: resolves the scenario, fills the defaults and checks every field against
//! [`crate::limits`], naming the field at fault (`obstacles[2].radius`, `start.position[1]`).

use super::validated::Validated;
use super::{Bounds, Endpoint, Mode, PlanError, PlanRequest};
use crate::geometry::Obstacle;
use crate::kinematics::{Robot, RobotModel};
use crate::limits::{
    MAX_COORDINATE_MM, MAX_DT, MAX_EVALUATIONS, MAX_ITERATIONS, MAX_POPULATION, MAX_WAYPOINTS, MIN_DT,
};
use crate::math::Real;
use crate::scenarios;

/// Smallest population a plan may ask for (an optimiser needs a flock to compare).
pub const MIN_POPULATION: usize = 2;
/// Largest `max_tool_speed` a request may ask for (mm/s).
pub const MAX_TOOL_SPEED: Real = 10_000.0;
/// Smallest `max_tool_speed` a request may ask for (mm/s): slower lines would take days and
/// their answers would be absurd (a metre at 1 mm/s already takes 17 minutes).
pub const MIN_TOOL_SPEED: Real = 1.0;

fn finite(field: &str, v: Real) -> Result<(), PlanError> {
    if v.is_finite() && v.abs() <= MAX_COORDINATE_MM {
        Ok(())
    } else {
        Err(PlanError::invalid(field, format!("must be a finite number within ±{MAX_COORDINATE_MM} mm, got {v}")))
    }
}

fn finite_all(field: &str, values: &[Real]) -> Result<(), PlanError> {
    values.iter().enumerate().try_for_each(|(k, &v)| finite(&format!("{field}[{k}]"), v))
}

fn count(field: &str, v: usize, min: usize, max: usize) -> Result<(), PlanError> {
    if (min..=max).contains(&v) {
        Ok(())
    } else {
        Err(PlanError::invalid(field, format!("must be between {min} and {max}, got {v}")))
    }
}

fn fraction(field: &str, v: Real) -> Result<(), PlanError> {
    if v.is_finite() && v > 0.0 && v <= 1.0 {
        Ok(())
    } else {
        Err(PlanError::invalid(field, format!("must be in (0, 1], got {v}")))
    }
}

/// Checks the optimiser's size fields against the limits.
pub fn check_budget(request: &PlanRequest) -> Result<(), PlanError> {
    count("waypoints", request.waypoints, 1, MAX_WAYPOINTS)?;
    count("population", request.population, MIN_POPULATION, MAX_POPULATION)?;
    count("iterations", request.iterations, 1, MAX_ITERATIONS)?;
    let evaluations = request.population as u64 * request.iterations as u64;
    if evaluations > MAX_EVALUATIONS {
        return Err(PlanError::invalid(
            "iterations",
            format!("population × iterations = {evaluations} exceeds the budget cap of {MAX_EVALUATIONS} evaluations"),
        ));
    }
    Ok(())
}

fn check_endpoint(field: &str, e: &Endpoint, robot: &Robot) -> Result<[Real; 3], PlanError> {
    if let Some(q) = &e.quaternion {
        let norm = q.iter().map(|c| c * c).sum::<Real>().sqrt();
        if !norm.is_finite() || norm < 1e-9 || q.iter().any(|c| !c.is_finite()) {
            return Err(PlanError::invalid(format!("{field}.quaternion"), "must be a finite, non-zero [x, y, z, w]"));
        }
        // The same rule as `/v1/kinematics/ik`: a unit quaternion within 1e-6.
        if (norm - 1.0).abs() > 1e-6 {
            return Err(PlanError::invalid(
                format!("{field}.quaternion"),
                format!("must be a unit quaternion, |q| = {norm}"),
            ));
        }
        if e.position.is_none() {
            return Err(PlanError::invalid(format!("{field}.quaternion"), "goes with `position`"));
        }
    }
    if let Some(b) = e.branch
        && b > 7
    {
        return Err(PlanError::invalid(format!("{field}.branch"), format!("must be 0 to 7, got {b}")));
    }
    if let Some(name) = &e.named {
        return Err(PlanError::invalid(
            format!("{field}.named"),
            format!("named pose \"{name}\" is for `start` and `goal` of a URDF arm with an SRDF"),
        ));
    }
    match (&e.position, &e.joints) {
        (Some(_), Some(_)) => Err(PlanError::invalid(field, "give either `position` or `joints`, not both")),
        (Some(p), None) => {
            finite_all(&format!("{field}.position"), p)?;
            Ok(*p)
        }
        (None, Some(q)) => {
            robot.validate_joints(&format!("{field}.joints"), q)?;
            let t = robot.tool_pose(q).translation.vector;
            Ok([t.x, t.y, t.z])
        }
        (None, None) => Err(PlanError::invalid(field, "needs `position` or `joints`")),
    }
}

fn check_bounds(bounds: &Bounds) -> Result<(), PlanError> {
    finite_all("bounds.min", &bounds.min)?;
    finite_all("bounds.max", &bounds.max)?;
    match (0..3).find(|&k| bounds.min[k] >= bounds.max[k]) {
        Some(k) => Err(PlanError::invalid(
            format!("bounds.min[{k}]"),
            format!("must be below bounds.max[{k}] ({} ≥ {})", bounds.min[k], bounds.max[k]),
        )),
        None => Ok(()),
    }
}

/// The link carrying the tool point, as collision reports number and name links: for a URDF
/// arm the last link (document order) rigid with the chain's tip frame, for a D-H arm `tool`.
fn tool_link(robot: &Robot) -> Option<(usize, String)> {
    match robot.urdf_model() {
        Some(m) => m.links.iter().enumerate().rev().find(|(_, l)| l.frame == m.dof()).map(|(k, l)| (k, l.name.clone())),
        None => Some((2 * robot.dof(), "tool".to_owned())),
    }
}

/// Replaces a named pose by its joint vector (the SRDF `group_state` of the URDF arm).
fn resolve_named(field: &str, e: Endpoint, model: Option<&RobotModel>) -> Result<Endpoint, PlanError> {
    let Some(name) = &e.named else { return Ok(e) };
    if e.joints.is_some() || e.position.is_some() {
        return Err(PlanError::invalid(field, "give one of `named`, `position` or `joints`"));
    }
    match model.and_then(|m| m.named_pose(name)) {
        Some(q) => Ok(Endpoint { joints: Some(q.to_vec()), named: None, ..e }),
        None => {
            let known: Vec<&str> =
                model.map(|m| m.named_poses.iter().map(|(n, _)| n.as_str()).collect()).unwrap_or_default();
            Err(PlanError::invalid(
                format!("{field}.named"),
                format!(
                    "no named pose \"{name}\": named poses are the SRDF group_states of a URDF arm's group (this arm \
                     has: {})",
                    if known.is_empty() { "none".to_owned() } else { known.join(", ") }
                ),
            ))
        }
    }
}

/// Validates `request` and resolves its scenario, arm and endpoints.
pub fn validate(request: &PlanRequest) -> Result<Validated, PlanError> {
    let scenario = match &request.scenario {
        Some(name) => Some(scenarios::find(name).ok_or_else(|| {
            let known: Vec<&str> = scenarios::all().iter().map(|s| s.name.as_str()).collect();
            PlanError::invalid("scenario", format!("unknown scenario `{name}`; known: {}", known.join(", ")))
        })?),
        None => None,
    };
    check_budget(request)?;
    let robot = Robot::resolve(request.arm.as_ref())?;
    let robot = match &request.limits {
        Some(limits) => {
            let bounds = limits.apply(robot.bounds())?;
            robot.with_bounds(bounds)
        }
        None => robot,
    };
    // A URDF arm plans in arm mode unless told otherwise; `segments` plan in arm mode.
    let default_mode = if robot.urdf_model().is_some() { Mode::Arm } else { Mode::default() };
    let mode = match request.segments {
        Some(_) => Mode::Arm,
        None => request.mode.or(scenario.map(|s| s.mode)).unwrap_or(default_mode),
    };
    let pick = |given: &Option<Endpoint>, preset: Option<&Endpoint>| given.clone().or_else(|| preset.cloned());
    let start = pick(&request.start, scenario.map(|s| &s.start))
        .ok_or_else(|| PlanError::invalid("start", "is required (or give a `scenario`)"))?;
    super::segment::check_segments(request)?;
    let last_segment_goal = request.segments.as_ref().and_then(|s| s.last()).map(|s| &s.goal);
    let goal = pick(&request.goal, last_segment_goal.or(scenario.map(|s| &s.goal)))
        .ok_or_else(|| PlanError::invalid("goal", "is required (or give a `scenario` or `segments`)"))?;
    let obstacles: Vec<Obstacle> = request
        .obstacles
        .clone()
        .or_else(|| scenario.map(|s| s.obstacles.iter().copied().map(Obstacle::from).collect()))
        .unwrap_or_default();
    let mut world = super::obstacles::resolve_for(&obstacles, request.planning_scene.as_ref(), Some(&robot))?;
    let robot = super::scene_arm::apply_scene(robot, &world.robot, &mut world.ignored)?;
    // A built-in arm scenario fixes its capsule radius unless the request brings its own arm.
    let robot = match scenario.and_then(|s| s.link_radius) {
        Some(radius) if request.arm.is_none() => robot.with_dh_arm(|arm| arm.link_radius = radius),
        _ => robot,
    };
    let clearance = request.clearance;
    if !clearance.is_finite() || !(0.0..=MAX_COORDINATE_MM).contains(&clearance) {
        return Err(PlanError::invalid(
            "clearance",
            format!("must be between 0 and {MAX_COORDINATE_MM} mm, got {clearance}"),
        ));
    }
    if let Some(b) = &request.bounds {
        check_bounds(b)?;
    }
    fraction("velocity_scaling", request.velocity_scaling)?;
    fraction("acceleration_scaling", request.acceleration_scaling)?;
    if !request.dt.is_finite() || !(MIN_DT..=MAX_DT).contains(&request.dt) {
        return Err(PlanError::invalid("dt", format!("must be between {MIN_DT} and {MAX_DT} s, got {}", request.dt)));
    }
    if let Some(v) = request.max_tool_speed
        && !(v.is_finite() && (MIN_TOOL_SPEED..=MAX_TOOL_SPEED).contains(&v))
    {
        return Err(PlanError::invalid(
            "max_tool_speed",
            format!("must be between {MIN_TOOL_SPEED} and {MAX_TOOL_SPEED} mm/s, got {v}"),
        ));
    }
    let start = resolve_named("start", start, robot.urdf_model())?;
    let goal = resolve_named("goal", goal, robot.urdf_model())?;
    super::size::check_limits(request, robot.bounds())?;
    let start_point = check_endpoint("start", &start, &robot)?;
    let goal_field = match &request.segments {
        Some(s) => format!("segments[{}].goal", s.len() - 1),
        None => "goal".to_owned(),
    };
    let goal_point = check_endpoint(&goal_field, &goal, &robot)?;
    for (i, s) in request.segments.iter().flatten().enumerate() {
        let point = check_endpoint(&format!("segments[{i}].goal"), &s.goal, &robot)?;
        if let Some((sphere, distance)) = world.containing(&point, clearance) {
            return Err(PlanError::invalid(
                format!("segments[{i}].goal"),
                format!("the tool point is inside obstacle {sphere} ({distance:.3} mm from its surface)"),
            ));
        }
    }
    if let (Some(s), Some(g)) = (&start.joints, &goal.joints) {
        super::size::check_samples(request, robot.bounds(), s, g)?;
    }
    // In arm mode the tool point is on a link of the arm: name it.
    let (link, link_name) = match mode {
        Mode::Arm => tool_link(&robot).map_or((None, None), |(k, name)| (Some(k), Some(name))),
        Mode::Point => (None, None),
    };
    if let Some((sphere, distance)) = world.containing(&start_point, clearance) {
        return Err(PlanError::StartInCollision { sphere, link, link_name, distance });
    }
    if let Some((sphere, distance)) = world.containing(&goal_point, clearance) {
        return Err(PlanError::GoalInCollision { sphere, link, link_name, distance });
    }
    Ok(Validated {
        mode,
        start,
        goal,
        start_point,
        goal_point,
        obstacles: world.spheres,
        bounds: request.bounds,
        solids: world.solids,
        scene_ignored: world.ignored,
        robot,
    })
}
