//! Why a plan was refused or failed: one variant per error code, each with its numbers.

use serde_json::{Value, json};
use thiserror::Error;

use crate::error_code::ErrorCode;
use crate::kinematics::KinematicsError;
use crate::motion::MotionError;
use crate::optimize::StopReason;
use crate::optimize::baseline::ParameterError;

/// A planning error, carrying what the caller needs to fix the request.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    /// A field is malformed or breaks a limit.
    #[error("{field}: {message}")]
    InvalidRequest {
        /// JSON path of the field, e.g. `obstacles[3].radius`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The start is inside an obstacle.
    #[error("the start is in collision with sphere {sphere}{}", link_text(*.link))]
    StartInCollision {
        /// Index of the sphere in `obstacles`.
        sphere: usize,
        /// In arm mode, the index of the link that carries the tool point inside it.
        link: Option<usize>,
        /// That link's name: the URDF link, or `tool` for a D-H arm.
        link_name: Option<String>,
        /// Distance from the sphere's surface (mm, negative inside).
        distance: f64,
    },
    /// The goal is inside an obstacle.
    #[error("the goal is in collision with sphere {sphere}{}", link_text(*.link))]
    GoalInCollision {
        /// Index of the sphere in `obstacles`.
        sphere: usize,
        /// In arm mode, the index of the link that carries the tool point inside it.
        link: Option<usize>,
        /// That link's name: the URDF link, or `tool` for a D-H arm.
        link_name: Option<String>,
        /// Distance from the sphere's surface (mm, negative inside).
        distance: f64,
    },
    /// The start cannot be reached.
    #[error("the start is out of reach: {message}")]
    StartUnreachable {
        /// The reason, with numbers.
        message: String,
        /// The numbers, machine-readable.
        details: Value,
    },
    /// The goal cannot be reached.
    #[error("the goal is out of reach: {message}")]
    GoalUnreachable {
        /// The reason, with numbers.
        message: String,
        /// The numbers, machine-readable.
        details: Value,
    },
    /// IK found no configuration for a pose.
    #[error("no inverse-kinematics solution for the {endpoint}: {message}")]
    NoIkSolution {
        /// `start` or `goal`.
        endpoint: &'static str,
        /// The reason, with numbers.
        message: String,
        /// The numbers, machine-readable.
        details: Value,
    },
    /// No collision-free path within the budget.
    #[error("no collision-free path found: {message}")]
    PlanningFailed {
        /// The reason, with numbers.
        message: String,
        /// The numbers, machine-readable.
        details: Value,
    },
    /// The deadline passed.
    #[error("the deadline of {deadline_ms} ms passed before the plan was ready")]
    TimedOut {
        /// The deadline (ms).
        deadline_ms: u64,
    },
    /// Cancelled by the caller.
    #[error("the plan was cancelled")]
    Cancelled,
    /// A bug; the message goes to the log only.
    #[error("internal error: {0}")]
    Internal(String),
    /// The start or goal has the arm in collision with itself (`START_IN_COLLISION` or
    /// `GOAL_IN_COLLISION`).
    #[error("the {endpoint} is in self-collision: link {link} against link {other}, {depth:.3} mm deep")]
    SelfCollision {
        /// `start` or `goal`.
        endpoint: &'static str,
        /// One link of the closest pair.
        link: String,
        /// The other link.
        other: String,
        /// Penetration depth (mm, positive).
        depth: f64,
    },
    /// An error of one segment of a `segments` request whose own shape cannot name the
    /// segment (a collision of its endpoint, a deadline or a cancel while it was planned): the
    /// inner error's code, the segment in the message, the field and the details.
    #[error("segment {index}: {error}")]
    InSegment {
        /// The segment's index in `segments`.
        index: usize,
        /// The request field at fault, e.g. `segments[2].goal`, when there is one.
        field: Option<String>,
        /// The error as the segment's planning gave it.
        error: Box<PlanError>,
    },
    /// Arm mode: a link of the start or goal configuration touches an obstacle
    /// (`START_IN_COLLISION` / `GOAL_IN_COLLISION`), the pair named.
    #[error("the {endpoint} is in collision: link {link_name} against obstacle {obstacle}{}, {:.3} mm deep",
        obstacle_id.as_ref().map(|i| format!(" (\"{i}\")")).unwrap_or_default(), -distance)]
    EndpointContact {
        /// `start` or `goal`.
        endpoint: &'static str,
        /// The link's index (a D-H polyline segment, or a URDF link).
        link: usize,
        /// The link's name.
        link_name: String,
        /// The obstacle's index (request `obstacles`, then the planning scene's objects).
        obstacle: usize,
        /// The obstacle's `id`, when it has one.
        obstacle_id: Option<String>,
        /// Signed distance less the clearance (mm, negative: the depth).
        distance: f64,
    },
}

fn link_text(link: Option<usize>) -> String {
    link.map(|l| format!(" (link capsule {l})")).unwrap_or_default()
}

impl PlanError {
    /// Shorthand for [`PlanError::InvalidRequest`].
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::InvalidRequest { field: field.into(), message: message.into() }
    }

    /// The one mapping from an optimiser's stop reason to an error: a raised cancel flag is
    /// [`PlanError::Cancelled`], a passed deadline [`PlanError::TimedOut`] (`deadline_ms` as the
    /// caller gave it); any other stop leaves the run's best as the answer.
    pub fn check_stop(stop: StopReason, deadline_ms: Option<u64>) -> Result<(), PlanError> {
        match stop {
            StopReason::Cancelled => Err(PlanError::Cancelled),
            StopReason::Deadline => Err(PlanError::TimedOut { deadline_ms: deadline_ms.unwrap_or(0) }),
            StopReason::Completed | StopReason::EvaluationBudget | StopReason::Converged => Ok(()),
        }
    }

    /// The same error with the deadline of a [`PlanError::TimedOut`] (also one inside a
    /// segment) set to `deadline_ms` (ms), e.g. the caller's rather than what was left of it.
    pub fn with_deadline_ms(self, deadline_ms: u64) -> Self {
        match self {
            PlanError::TimedOut { .. } => PlanError::TimedOut { deadline_ms },
            PlanError::InSegment { index, field, error } => {
                PlanError::InSegment { index, field, error: Box::new(error.with_deadline_ms(deadline_ms)) }
            }
            other => other,
        }
    }

    /// The machine-readable code.
    pub fn code(&self) -> ErrorCode {
        match self {
            PlanError::InSegment { error, .. } => error.code(),
            PlanError::InvalidRequest { .. } => ErrorCode::InvalidRequest,
            PlanError::StartInCollision { .. } => ErrorCode::StartInCollision,
            PlanError::GoalInCollision { .. } => ErrorCode::GoalInCollision,
            PlanError::StartUnreachable { .. } => ErrorCode::StartUnreachable,
            PlanError::GoalUnreachable { .. } => ErrorCode::GoalUnreachable,
            PlanError::NoIkSolution { .. } => ErrorCode::NoIkSolution,
            PlanError::PlanningFailed { .. } => ErrorCode::PlanningFailed,
            PlanError::TimedOut { .. } => ErrorCode::TimedOut,
            PlanError::Cancelled => ErrorCode::Cancelled,
            PlanError::Internal(_) => ErrorCode::Internal,
            PlanError::SelfCollision { endpoint: "start", .. } => ErrorCode::StartInCollision,
            PlanError::SelfCollision { .. } => ErrorCode::GoalInCollision,
            PlanError::EndpointContact { endpoint: "start", .. } => ErrorCode::StartInCollision,
            PlanError::EndpointContact { .. } => ErrorCode::GoalInCollision,
        }
    }

    /// The request field at fault, when there is one.
    pub fn field(&self) -> Option<&str> {
        match self {
            PlanError::InSegment { field, .. } => field.as_deref(),
            PlanError::InvalidRequest { field, .. } => Some(field),
            PlanError::StartInCollision { .. } | PlanError::StartUnreachable { .. } => Some("start"),
            PlanError::GoalInCollision { .. } | PlanError::GoalUnreachable { .. } => Some("goal"),
            PlanError::NoIkSolution { endpoint, .. }
            | PlanError::SelfCollision { endpoint, .. }
            | PlanError::EndpointContact { endpoint, .. } => Some(endpoint),
            _ => None,
        }
    }

    /// Machine-readable numbers for the caller.
    pub fn details(&self) -> Option<Value> {
        match self {
            PlanError::InSegment { index, error, .. } => {
                let mut details = match error.details() {
                    Some(Value::Object(m)) => m,
                    Some(other) => serde_json::Map::from_iter([("detail".to_owned(), other)]),
                    None => serde_json::Map::new(),
                };
                details.insert("segment".into(), json!(index));
                Some(Value::Object(details))
            }
            PlanError::StartInCollision { sphere, link, link_name, distance }
            | PlanError::GoalInCollision { sphere, link, link_name, distance } => {
                Some(json!({ "sphere": sphere, "link": link, "link_name": link_name, "distance_mm": distance }))
            }
            PlanError::StartUnreachable { details, .. }
            | PlanError::GoalUnreachable { details, .. }
            | PlanError::NoIkSolution { details, .. }
            | PlanError::PlanningFailed { details, .. } => Some(details.clone()),
            PlanError::TimedOut { deadline_ms } => Some(json!({ "deadline_ms": deadline_ms })),
            PlanError::SelfCollision { link, other, depth, .. } => {
                Some(json!({ "pair": [link, other], "kind": "self", "depth_mm": depth, "distance_mm": -depth }))
            }
            PlanError::EndpointContact { link, link_name, obstacle, obstacle_id, distance, .. } => Some(json!({
                "sphere": obstacle, "link": link, "distance_mm": distance, "kind": "obstacle",
                "pair": [link_name, obstacle_id.clone().unwrap_or_else(|| format!("obstacles[{obstacle}]"))],
                "link_name": link_name, "obstacle": obstacle, "obstacle_id": obstacle_id, "depth_mm": -distance,
            })),
            _ => None,
        }
    }
}

impl From<KinematicsError> for PlanError {
    fn from(e: KinematicsError) -> Self {
        match e {
            KinematicsError::InvalidField { field, message } => PlanError::InvalidRequest { field, message },
        }
    }
}

impl From<ParameterError> for PlanError {
    /// An optimiser's parameter out of range: the defaults are fixed, so a bug.
    fn from(e: ParameterError) -> Self {
        PlanError::Internal(e.to_string())
    }
}

impl From<MotionError> for PlanError {
    /// Motion's error in the pipeline's words: the same codes, messages and details the API
    /// has always given.
    fn from(e: MotionError) -> Self {
        match e {
            MotionError::InvalidField { field, message } => PlanError::InvalidRequest { field, message },
            MotionError::EndpointInCollision { endpoint, link, link_name, obstacle, obstacle_id, distance } => {
                PlanError::EndpointContact { endpoint, link, link_name, obstacle, obstacle_id, distance }
            }
            MotionError::SelfCollision { endpoint, link, other, depth } => {
                PlanError::SelfCollision { endpoint, link, other, depth }
            }
            MotionError::Unreachable { endpoint: "goal", message, details } => {
                PlanError::GoalUnreachable { message, details }
            }
            MotionError::Unreachable { message, details, .. } => PlanError::StartUnreachable { message, details },
            MotionError::NoIkSolution { endpoint, message, details } => {
                PlanError::NoIkSolution { endpoint, message, details }
            }
            MotionError::PlanningFailed { message, details } => PlanError::PlanningFailed { message, details },
            MotionError::Interrupted { stop, deadline_ms } => PlanError::check_stop(stop, deadline_ms)
                .err()
                .unwrap_or_else(|| PlanError::Internal(format!("a run that {stop:?} reported as interrupted"))),
            MotionError::Kinematics(e) => e.into(),
            MotionError::Parameter(e) => e.into(),
            MotionError::Internal(message) => PlanError::Internal(message),
        }
    }
}
