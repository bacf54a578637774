//! `POST /v1/benchmarks` with `problems`: a MotionBenchMaker run sent as JSON, validated once
//! when submitted and stored with the job.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{MbmProblem, MbmSettings};
use crate::geometry::scene::from_planning_scene;
use crate::geometry::solids::Split;
use crate::kinematics::{ArmInput, RobotModel};
use crate::limits::{MAX_COORDINATE_MM, MAX_MBM_PROBLEMS, MAX_OBSTACLES};
use crate::pipeline::PlanError;

/// Deadline of each plan of a benchmark when the spec gives none (ms).
pub const DEFAULT_PROBLEM_DEADLINE_MS: u64 = 10_000;
/// Longest family name.
const MAX_FAMILY_CHARS: usize = 64;

/// A MotionBenchMaker run: an arm and its problems, each planned in arm mode as `POST /v1/plan`
/// would plan it, summarised as VAMP's table with one row per problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct MbmSpec {
    /// The arm: a URDF robot (with its SRDF and planning group), a D-H arm, or a name.
    pub arm: ArmInput,
    /// The problems, 1 to `limits::MAX_MBM_PROBLEMS` (1,000).
    pub problems: Vec<MbmProblem>,
    /// Seed of every plan.
    #[serde(default)]
    pub seed: u64,
    /// Deadline of the whole run (ms, from its start); past it the job fails `TIMED_OUT`. A job
    /// takes the server's maximum when absent and refuses one above it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 1)]
    pub deadline_ms: Option<u64>,
    /// Deadline of each plan (ms), default 10,000; a problem not solved within it counts as
    /// unsolved.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 1)]
    pub problem_deadline_ms: Option<u64>,
}

impl MbmSpec {
    /// Checks every field, naming the first that is wrong, and builds the robot.
    pub fn validate(&self) -> Result<RobotModel, PlanError> {
        let n = self.problems.len();
        if !(1..=MAX_MBM_PROBLEMS).contains(&n) {
            return Err(PlanError::invalid("problems", format!("must hold 1 to {MAX_MBM_PROBLEMS} problems, got {n}")));
        }
        for (field, v) in [("deadline_ms", self.deadline_ms), ("problem_deadline_ms", self.problem_deadline_ms)] {
            if v == Some(0) {
                return Err(PlanError::invalid(field, "must be at least 1 ms"));
            }
        }
        let robot = self.arm.robot()?;
        for (i, p) in self.problems.iter().enumerate() {
            let at = format!("problems[{i}]");
            if let Some(f) = &p.family
                && (f.is_empty() || f.chars().count() > MAX_FAMILY_CHARS)
            {
                return Err(PlanError::invalid(
                    format!("{at}.family"),
                    format!("must be 1 to {MAX_FAMILY_CHARS} characters"),
                ));
            }
            robot.validate_joints(&format!("{at}.start"), &p.start)?;
            robot.validate_joints(&format!("{at}.goal"), &p.goal)?;
            let field = format!("{at}.planning_scene");
            let scene = from_planning_scene(&field, &p.planning_scene)?;
            if scene.obstacles.len() > MAX_OBSTACLES {
                return Err(PlanError::invalid(
                    field,
                    format!("at most {MAX_OBSTACLES} obstacles, got {}", scene.obstacles.len()),
                ));
            }
            Split::build(&scene.obstacles, MAX_COORDINATE_MM)?;
        }
        Ok(robot)
    }

    /// The run's settings.
    pub fn settings(&self) -> MbmSettings {
        MbmSettings {
            seed: self.seed,
            problem_deadline_ms: self.problem_deadline_ms.unwrap_or(DEFAULT_PROBLEM_DEADLINE_MS),
            deadline_ms: self.deadline_ms,
        }
    }
}
