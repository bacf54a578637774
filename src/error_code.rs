//! The machine-readable error codes of every layer, shared by the API and the CLI, and the
//! error object that carries one ([`ErrorDetail`]).

use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

/// A machine-readable error code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum ErrorCode {
    /// The request is malformed or breaks a limit; `field` names the culprit.
    InvalidRequest,
    /// The start lies inside an obstacle (or, in arm mode, a link does).
    StartInCollision,
    /// The goal lies inside an obstacle (or, in arm mode, a link does).
    GoalInCollision,
    /// The start cannot be reached by the arm.
    StartUnreachable,
    /// The goal cannot be reached by the arm.
    GoalUnreachable,
    /// Inverse kinematics found no configuration for a pose.
    NoIkSolution,
    /// The optimiser found no collision-free path within its budget.
    PlanningFailed,
    /// The deadline passed before a result was ready.
    TimedOut,
    /// The work was cancelled.
    Cancelled,
    /// The worker pool's queue is full; retry later.
    Overloaded,
    /// A bearer token is required and was missing or wrong.
    Unauthorized,
    /// No such resource.
    NotFound,
    /// The body is larger than the limit.
    PayloadTooLarge,
    /// The body is not `application/json`.
    UnsupportedMediaType,
    /// The job failed or was cancelled, so it has nothing to export; its `error` says why.
    JobFailed,
    /// The job succeeded without a trajectory (a point-mode plan, a benchmark).
    NoTrajectory,
    /// An unexpected failure; details go to the log only.
    Internal,
}

impl ErrorCode {
    /// The code as it appears in JSON.
    pub fn as_str(self) -> &'static str {
        match self {
            ErrorCode::InvalidRequest => "INVALID_REQUEST",
            ErrorCode::StartInCollision => "START_IN_COLLISION",
            ErrorCode::GoalInCollision => "GOAL_IN_COLLISION",
            ErrorCode::StartUnreachable => "START_UNREACHABLE",
            ErrorCode::GoalUnreachable => "GOAL_UNREACHABLE",
            ErrorCode::NoIkSolution => "NO_IK_SOLUTION",
            ErrorCode::PlanningFailed => "PLANNING_FAILED",
            ErrorCode::TimedOut => "TIMED_OUT",
            ErrorCode::Cancelled => "CANCELLED",
            ErrorCode::Overloaded => "OVERLOADED",
            ErrorCode::Unauthorized => "UNAUTHORIZED",
            ErrorCode::NotFound => "NOT_FOUND",
            ErrorCode::PayloadTooLarge => "PAYLOAD_TOO_LARGE",
            ErrorCode::UnsupportedMediaType => "UNSUPPORTED_MEDIA_TYPE",
            ErrorCode::JobFailed => "JOB_FAILED",
            ErrorCode::NoTrajectory => "NO_TRAJECTORY",
            ErrorCode::Internal => "INTERNAL",
        }
    }
}

/// An error as the API reports it: the inside of `{ "error": … }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"code": "INVALID_REQUEST", "message": "must be at most 64, got 100", "field": "waypoints"}))]
pub struct ErrorDetail {
    /// Machine-readable code.
    pub code: ErrorCode,
    /// What went wrong, for humans; a long quoted input is cut (`jobs::bounded_text`).
    #[serde(serialize_with = "crate::bounded_text::serialize")]
    pub message: String,
    /// JSON path of the request field at fault, e.g. `obstacles[2].radius`.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "crate::bounded_text::serialize_option"
    )]
    pub field: Option<String>,
    /// Machine-readable numbers about the failure.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Object>)]
    pub details: Option<Value>,
}

/// The message every `INTERNAL` error carries; the detail goes to the log only.
pub const INTERNAL_MESSAGE: &str = "internal error; the details are in the server log";

impl ErrorDetail {
    /// An error with a code and message only.
    pub fn new(code: ErrorCode, message: impl Into<String>) -> Self {
        Self { code, message: message.into(), field: None, details: None }
    }

    /// An `INVALID_REQUEST` naming `field`.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { field: Some(field.into()), ..Self::new(ErrorCode::InvalidRequest, message) }
    }

    /// An `INTERNAL` error: the generic message only. `detail` is for the log, which the
    /// caller writes (the API's middleware for a 500, the job runner for a job).
    pub fn internal(detail: &str) -> Self {
        let _ = detail;
        Self::new(ErrorCode::Internal, INTERNAL_MESSAGE)
    }
}
