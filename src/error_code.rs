//! The machine-readable error codes of every layer, shared by the API and the CLI.

use serde::{Deserialize, Serialize};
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
            ErrorCode::Internal => "INTERNAL",
        }
    }
}
