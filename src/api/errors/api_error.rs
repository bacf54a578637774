//! The one error shape of the API, `{ "error": { code, message, field?, details? } }`, and the
//! HTTP status of every code.
//!
//! | code | status |
//! | --- | --- |
//! | `INVALID_REQUEST` | 400 when the body is not JSON at all (syntax, truncated), 422 when it is JSON that breaks the schema or a limit; 405 for a wrong method |
//! | `START_IN_COLLISION`, `GOAL_IN_COLLISION`, `START_UNREACHABLE`, `GOAL_UNREACHABLE`, `NO_IK_SOLUTION`, `PLANNING_FAILED` | 422: a well-formed request the planner cannot satisfy |
//! | `TIMED_OUT` | 504 |
//! | `CANCELLED` | 409: the work was cancelled (by the caller or by shutdown) before it finished |
//! | `OVERLOADED` | 429 with `Retry-After` (s), or 503 while shutting down |
//! | `UNAUTHORIZED` | 401 with `WWW-Authenticate: Bearer` |
//! | `NOT_FOUND` | 404 |
//! | `PAYLOAD_TOO_LARGE` | 413 |
//! | `UNSUPPORTED_MEDIA_TYPE` | 415 |
//! | `JOB_FAILED`, `NO_TRAJECTORY` | 409: the job exists but has nothing to export |
//! | `INTERNAL` | 500, generic message; the detail goes to the log only |

use axum::Json;
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::error_code::ErrorCode;
use crate::error_code::ErrorDetail;
use crate::jobs::{EnqueueError, SubmitError};
use crate::pipeline::PlanError;

/// Seconds a client is told to wait after `429 OVERLOADED`.
pub const RETRY_AFTER_SECS: u64 = 1;

/// The body of every error response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"error": {"code": "INVALID_REQUEST", "message": "must be at most 64, got 100", "field": "waypoints"}}))]
pub struct ErrorBody {
    /// What went wrong.
    pub error: ErrorDetail,
}

/// An error on its way to becoming an HTTP response.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    /// The HTTP status.
    pub status: StatusCode,
    /// The body's `error` object.
    pub detail: ErrorDetail,
    /// What an `INTERNAL` error was, for the log only ([`log_internal`]), never for the client.
    pub internal: Option<String>,
}

/// The detail of an `INTERNAL` error, carried in the response's extensions to [`log_internal`].
#[derive(Debug, Clone)]
pub struct InternalDetail(pub String);

/// Logs every internal error (500) with its detail, inside the request's span (request id).
pub async fn log_internal(request: axum::extract::Request, next: axum::middleware::Next) -> Response {
    let response = next.run(request).await;
    if let Some(InternalDetail(detail)) = response.extensions().get::<InternalDetail>() {
        tracing::error!(status = response.status().as_u16(), detail = %detail, "internal error");
    }
    response
}

/// The usual HTTP status of a code (see the module docs for the exceptions).
pub fn status_of(code: ErrorCode) -> StatusCode {
    match code {
        ErrorCode::InvalidRequest
        | ErrorCode::StartInCollision
        | ErrorCode::GoalInCollision
        | ErrorCode::StartUnreachable
        | ErrorCode::GoalUnreachable
        | ErrorCode::NoIkSolution
        | ErrorCode::PlanningFailed => StatusCode::UNPROCESSABLE_ENTITY,
        ErrorCode::TimedOut => StatusCode::GATEWAY_TIMEOUT,
        ErrorCode::Cancelled | ErrorCode::JobFailed | ErrorCode::NoTrajectory => StatusCode::CONFLICT,
        ErrorCode::Overloaded => StatusCode::TOO_MANY_REQUESTS,
        ErrorCode::Unauthorized => StatusCode::UNAUTHORIZED,
        ErrorCode::NotFound => StatusCode::NOT_FOUND,
        ErrorCode::PayloadTooLarge => StatusCode::PAYLOAD_TOO_LARGE,
        ErrorCode::UnsupportedMediaType => StatusCode::UNSUPPORTED_MEDIA_TYPE,
        ErrorCode::Internal => StatusCode::INTERNAL_SERVER_ERROR,
    }
}

impl ApiError {
    /// An error with the usual status of its code.
    pub fn new(detail: ErrorDetail) -> Self {
        Self { status: status_of(detail.code), detail, internal: None }
    }

    /// An error with an explicit status.
    pub fn with_status(status: StatusCode, detail: ErrorDetail) -> Self {
        Self { status, detail, internal: None }
    }

    /// `422 INVALID_REQUEST` naming `field`.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::new(ErrorDetail::invalid(field, message))
    }

    /// `404 NOT_FOUND`.
    pub fn not_found(message: impl Into<String>) -> Self {
        Self::new(ErrorDetail::new(ErrorCode::NotFound, message))
    }

    /// `500 INTERNAL`: `detail` goes to the log (by [`log_internal`]), the client gets a
    /// generic message.
    pub fn internal(detail: &str) -> Self {
        Self { internal: Some(detail.to_owned()), ..Self::new(ErrorDetail::internal(detail)) }
    }

    /// `409 CANCELLED`: the client closed its connection while the request waited in the queue
    /// (nobody reads this answer; it ends the handler).
    pub fn client_gone() -> Self {
        Self::with_status(
            StatusCode::CONFLICT,
            ErrorDetail::new(ErrorCode::Cancelled, "the client closed the connection while the request was queued"),
        )
    }

    /// `504 TIMED_OUT` after `deadline_ms`.
    pub fn timed_out(deadline_ms: u64) -> Self {
        Self::from(&PlanError::TimedOut { deadline_ms })
    }
}

impl From<&PlanError> for ApiError {
    fn from(e: &PlanError) -> Self {
        match e {
            PlanError::Internal(detail) => Self::internal(detail),
            _ => Self::new(ErrorDetail::from(e)),
        }
    }
}

impl From<PlanError> for ApiError {
    fn from(e: PlanError) -> Self {
        Self::from(&e)
    }
}

impl From<SubmitError> for ApiError {
    fn from(e: SubmitError) -> Self {
        let detail = ErrorDetail::new(ErrorCode::Overloaded, e.to_string());
        match e {
            SubmitError::Overloaded { workers, queue } => Self::new(ErrorDetail {
                details: Some(
                    serde_json::json!({ "workers": workers, "queue": queue, "retry_after_s": RETRY_AFTER_SECS }),
                ),
                ..detail
            }),
            SubmitError::ShuttingDown => Self::with_status(StatusCode::SERVICE_UNAVAILABLE, detail),
        }
    }
}

impl From<EnqueueError> for ApiError {
    fn from(e: EnqueueError) -> Self {
        match e {
            EnqueueError::Pool(p) => p.into(),
            EnqueueError::Store(s) => Self::new(ErrorDetail::new(ErrorCode::Overloaded, s.to_string())),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let code = self.detail.code;
        let mut response = (self.status, Json(ErrorBody { error: self.detail })).into_response();
        if let Some(detail) = self.internal {
            response.extensions_mut().insert(InternalDetail(detail));
        }
        let headers = response.headers_mut();
        match code {
            ErrorCode::Overloaded => {
                headers.insert(header::RETRY_AFTER, HeaderValue::from(RETRY_AFTER_SECS));
            }
            ErrorCode::Unauthorized => {
                headers.insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
            }
            _ => {}
        }
        response
    }
}

/// The code used for a status that the framework produced on its own (no route, wrong method,
/// body limit, timeout), so that those answers take the same shape.
pub fn code_for_status(status: StatusCode) -> ErrorCode {
    match status {
        StatusCode::NOT_FOUND => ErrorCode::NotFound,
        StatusCode::PAYLOAD_TOO_LARGE => ErrorCode::PayloadTooLarge,
        StatusCode::UNSUPPORTED_MEDIA_TYPE => ErrorCode::UnsupportedMediaType,
        StatusCode::UNAUTHORIZED => ErrorCode::Unauthorized,
        StatusCode::TOO_MANY_REQUESTS | StatusCode::SERVICE_UNAVAILABLE => ErrorCode::Overloaded,
        StatusCode::REQUEST_TIMEOUT | StatusCode::GATEWAY_TIMEOUT => ErrorCode::TimedOut,
        s if s.is_server_error() => ErrorCode::Internal,
        _ => ErrorCode::InvalidRequest,
    }
}
