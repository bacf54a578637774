//! Running the problems: each valid one is planned in arm mode by [`crate::pipeline::execute`], the
//! pipeline of `POST /v1/plan`, on the calling thread (one planning thread), one after the other.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use super::validity::configuration_free;
use super::{MbmProblem, MbmReport, MbmRow, joint_path_length, summarise};
use crate::kinematics::Robot;
use crate::kinematics::{ArmInput, RobotModel};
use crate::math::Real;
use crate::optimize::RunControl;
use crate::pipeline::obstacles::{World, resolve_for};
use crate::pipeline::{Endpoint, Mode, PlanError, PlanRequest, PlanResult, execute};

/// How the problems are planned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MbmSettings {
    /// The seed of every plan; the same seed gives the same joints bit for bit.
    pub seed: u64,
    /// Deadline of each plan (ms).
    pub problem_deadline_ms: u64,
    /// Deadline of the whole run (ms, from its start); past it the run stops with `TIMED_OUT`.
    pub deadline_ms: Option<u64>,
}

/// How far a run has got, after every problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MbmProgress {
    /// Problems done.
    pub completed: usize,
    /// Problems in all.
    pub total: usize,
}

/// The plan request of a problem: arm mode, joint endpoints, the scene as `planning_scene`.
fn plan_request(arm: &ArmInput, problem: &MbmProblem, seed: u64, deadline_ms: u64) -> PlanRequest {
    let joints = |q: &[Real]| Some(Endpoint { joints: Some(q.to_vec()), ..Endpoint::default() });
    PlanRequest {
        arm: Some(arm.clone()),
        mode: Some(Mode::Arm),
        start: joints(&problem.start),
        goal: joints(&problem.goal),
        planning_scene: Some(problem.planning_scene.clone()),
        seed,
        deadline_ms: Some(deadline_ms),
        ..PlanRequest::default()
    }
}

fn describe(e: &PlanError) -> String {
    format!("{}: {e}", e.code().as_str())
}

/// The scene's world, and for a URDF arm the robot with the scene's robot part applied, as
/// the plan resolves them.
fn scene_world(arm: &ArmInput, problem: &MbmProblem) -> Result<(World, Robot), PlanError> {
    let robot = Robot::resolve(Some(arm))?;
    let world = resolve_for(&[], Some(&problem.planning_scene), Some(&robot))?;
    let scened = robot.with_scene(&world.robot)?;
    Ok((world, scened))
}

/// Why a problem is not valid, or `None` when its start and goal are collision-free.
fn invalid_reason(arm: &ArmInput, robot: &RobotModel, problem: &MbmProblem) -> Option<String> {
    let (world, scened) = match scene_world(arm, problem) {
        Ok(resolved) => resolved,
        Err(e) => return Some(describe(&e)),
    };
    let model = scened.urdf_model().unwrap_or(robot);
    for (name, q) in [("start", &problem.start), ("goal", &problem.goal)] {
        if let Err(e) = robot.validate_joints(name, q) {
            return Some(describe(&e.into()));
        }
        if !configuration_free(model, &world, q) {
            let code = if name == "start" { "START_IN_COLLISION" } else { "GOAL_IN_COLLISION" };
            return Some(format!("{code}: the {name} is in collision (with itself or the scene)"));
        }
    }
    None
}

/// How far (rad or m) a start or goal value may lie beyond a joint limit and be moved onto it:
/// the benchmark files round limits (3.14159 for π) and MoveIt moves a start up to 0.05 rad
/// into its bounds (`FixStartStateBounds`).
pub const LIMIT_ROUNDING: Real = 1e-4;

/// `problem` with every start and goal value within [`LIMIT_ROUNDING`] beyond a limit moved
/// onto it.
fn onto_limits(robot: &RobotModel, problem: &MbmProblem) -> MbmProblem {
    let fit = |q: &[Real]| -> Vec<Real> {
        q.iter()
            .zip(&robot.joint_limits)
            .map(|(&v, l)| {
                if v > l.max && v <= l.max + LIMIT_ROUNDING {
                    l.max
                } else if v < l.min && v >= l.min - LIMIT_ROUNDING {
                    l.min
                } else {
                    v
                }
            })
            .chain(q.iter().skip(robot.joint_limits.len()).copied())
            .collect()
    };
    MbmProblem { start: fit(&problem.start), goal: fit(&problem.goal), ..problem.clone() }
}

/// Plans every valid problem with `arm` (whose model is `robot`) and returns the table and the
/// rows. `progress` hears of every problem done; `on_plan` sees every plan's outcome (the
/// trajectory, for checks). A raised `cancel` flag ends the run with `PlanError::Cancelled`,
/// the run's deadline with `PlanError::TimedOut`.
pub fn run_problems(
    arm: &ArmInput,
    robot: &RobotModel,
    problems: &[MbmProblem],
    settings: &MbmSettings,
    cancel: Option<&AtomicBool>,
    progress: &dyn Fn(MbmProgress),
    on_plan: &mut dyn FnMut(&MbmProblem, &Result<PlanResult, PlanError>),
) -> Result<MbmReport, PlanError> {
    let deadline = settings.deadline_ms.map(|ms| (Instant::now() + Duration::from_millis(ms), ms));
    // Every problem's plan and validity check resolve the same arm: pinned, it is built once,
    // at any size (a mesh robot's input is often above the cache's size for unpinned ones).
    let _pinned = match arm {
        ArmInput::Urdf(input) => Some(crate::kinematics::robot::cache::pin(input)?),
        _ => None,
    };
    let mut rows: Vec<MbmRow> = Vec::with_capacity(problems.len());
    for (k, problem) in problems.iter().enumerate() {
        if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(PlanError::Cancelled);
        }
        let family = problem.family_name().to_owned();
        let index = problem.index.unwrap_or_else(|| rows.iter().filter(|r| r.family == family).count() + 1);
        let mut row = MbmRow { family, index, valid: false, solved: false, ms: None, path_length: None, error: None };
        let problem = &onto_limits(robot, problem);
        if let Some(reason) = invalid_reason(arm, robot, problem) {
            row.error = Some(reason);
        } else {
            row.valid = true;
            let mut budget = settings.problem_deadline_ms;
            if let Some((at, total_ms)) = deadline {
                let left = at.saturating_duration_since(Instant::now());
                if left.is_zero() {
                    return Err(PlanError::TimedOut { deadline_ms: total_ms });
                }
                budget = budget.min(u64::try_from(left.as_millis()).unwrap_or(u64::MAX).max(1));
            }
            let request = plan_request(arm, problem, settings.seed, budget);
            let mut control = RunControl::new(cancel, None);
            let started = Instant::now();
            let outcome = execute(&request, &mut control);
            row.ms = Some(started.elapsed().as_secs_f64() * 1e3);
            on_plan(problem, &outcome);
            match outcome {
                Ok(result) => {
                    row.solved = result.trajectory.is_some();
                    row.path_length = result.path.joints.as_deref().map(joint_path_length);
                }
                Err(PlanError::Cancelled) => return Err(PlanError::Cancelled),
                Err(PlanError::TimedOut { .. }) if deadline.is_some_and(|(at, _)| Instant::now() >= at) => {
                    return Err(PlanError::TimedOut { deadline_ms: deadline.map_or(0, |(_, ms)| ms) });
                }
                Err(e) => row.error = Some(describe(&e)),
            }
        }
        rows.push(row);
        progress(super::MbmProgress { completed: k + 1, total: problems.len() });
    }
    Ok(MbmReport { seed: settings.seed, table: summarise(&rows), rows })
}
