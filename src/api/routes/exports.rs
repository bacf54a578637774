//! `GET /v1/jobs/{id}/trajectory.csv` and `GET /v1/jobs/{id}/trajectory.urscript`: a finished
//! plan job's trajectory as CSV (`text/csv`) or as a URScript program (`text/plain`).

use axum::extract::{Path, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde_json::json;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::jobs::job_id;
use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::error_code::ErrorCode;
use crate::jobs::{ErrorDetail, JobOutput};
use crate::motion::Trajectory;
use crate::motion::delivery::export::{to_csv, to_urscript};

/// `404 NOT_FOUND` with the reason in `details`.
fn missing(message: String, reason: &str) -> ApiError {
    ApiError::new(ErrorDetail {
        details: Some(json!({ "reason": reason })),
        ..ErrorDetail::new(ErrorCode::NotFound, message)
    })
}

/// `409` with `code` and the reason in `details`: the job exists but has nothing to export.
fn conflict(code: ErrorCode, message: String, reason: &str) -> ApiError {
    ApiError::new(ErrorDetail { details: Some(json!({ "reason": reason })), ..ErrorDetail::new(code, message) })
}

/// The trajectory of job `raw`, or why there is none: `404` for an unknown job or one still
/// queued or running, `409 JOB_FAILED` for a failed or cancelled one, `409 NO_TRAJECTORY` for a
/// success without a trajectory.
fn trajectory_of(state: &AppState, raw: &str) -> Result<Trajectory, ApiError> {
    let id = job_id(raw)?;
    let job = state.store().get(id).ok_or_else(|| ApiError::not_found(format!("no job with id `{id}`")))?;
    match &job.result {
        None if job.status.is_finished() => {
            let why = job.error.as_ref().map_or(String::new(), |e| format!(" ({}: {})", e.code.as_str(), e.message));
            Err(conflict(
                ErrorCode::JobFailed,
                format!("job `{id}` is {}{why}; only a succeeded plan job has a trajectory", job.status.as_str()),
                job.status.as_str(),
            ))
        }
        None => Err(missing(
            format!("job `{id}` is {}; its trajectory exists once it has succeeded", job.status.as_str()),
            "NOT_FINISHED",
        )),
        Some(JobOutput::Benchmark(_) | JobOutput::Mbm(_)) => {
            Err(conflict(ErrorCode::NoTrajectory, "a benchmark job has no trajectory".into(), "NOT_A_PLAN"))
        }
        Some(JobOutput::Plan(result)) => result.trajectory.clone().ok_or_else(|| {
            conflict(
                ErrorCode::NoTrajectory,
                format!("the plan of job `{id}` has no trajectory (a point-mode plan is a tool path only)"),
                "NO_TRAJECTORY",
            )
        }),
    }
}

/// A finished plan job's trajectory as CSV: `time`, then position, velocity and acceleration
/// per joint (`<joint>_pos`, `<joint>_vel`, `<joint>_acc`), one row per sample (s, rad, rad/s, rad/s²).
#[utoipa::path(get, path = "/v1/jobs/{id}/trajectory.csv", tag = "jobs", security(("bearer" = [])),
    params(("id" = String, Path, description = "Job id (UUIDv4)")),
    responses(
        (status = 200, description = "The samples", content_type = "text/csv", body = String),
        crate::api::errors::responses::Export))]
pub async fn trajectory_csv(State(state): State<AppState>, Path(raw): Path<String>) -> Result<Response, ApiError> {
    let trajectory = trajectory_of(&state, &raw)?;
    Ok(([(header::CONTENT_TYPE, "text/csv; charset=utf-8")], to_csv(&trajectory)).into_response())
}

/// A finished plan job's trajectory as a URScript program: `movej` to the first sample, then one
/// `servoj(q, 0, 0, dt, 0.1, 300)` per sample at the trajectory's period (look-ahead 0.1 s,
/// gain 300), then `stopj`. 6-joint arms only.
#[utoipa::path(get, path = "/v1/jobs/{id}/trajectory.urscript", tag = "jobs", security(("bearer" = [])),
    params(("id" = String, Path, description = "Job id (UUIDv4)")),
    responses(
        (status = 200, description = "The program", content_type = "text/plain", body = String),
        crate::api::errors::responses::Export))]
pub async fn trajectory_urscript(State(state): State<AppState>, Path(raw): Path<String>) -> Result<Response, ApiError> {
    let trajectory = trajectory_of(&state, &raw)?;
    let script = to_urscript(&trajectory, "eyrie_trajectory").map_err(|m| missing(m, "NOT_SIX_JOINTS"))?;
    Ok(([(header::CONTENT_TYPE, "text/plain; charset=utf-8")], script).into_response())
}

/// The router of the trajectory exports.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(trajectory_csv)).routes(routes!(trajectory_urscript))
}
