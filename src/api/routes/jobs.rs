//! `/v1/jobs`: submit a plan as a job, read it, follow it (Server-Sent Events), cancel it, list.

use std::convert::Infallible;
use std::sync::Arc;

use axum::Json;
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use futures_util::{Stream, StreamExt};
use serde::{Deserialize, Serialize};
use utoipa::{IntoParams, ToSchema};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;
use uuid::Uuid;

use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::api::http::json::ApiJson;
use crate::error_code::ErrorCode;
use crate::jobs::{
    BackendError, ErrorDetail, JobAccepted, JobId, JobKind, JobOutput, JobPage, JobSpec, JobStatus, JobView, ListQuery,
};
use crate::pipeline::{PlanRequest, PlanSpec, TrajectoryForm, apply_trajectory_form};

/// Default page size of `GET /v1/jobs`.
pub const DEFAULT_PAGE: usize = 20;
/// Largest page size of `GET /v1/jobs`.
pub const MAX_PAGE: usize = 100;

/// The `202 Accepted` answer with a `Location` header, for a job `view` just queued.
pub fn accepted(view: &JobView) -> Response {
    let body = JobAccepted { id: view.id, status: view.status, links: view.links.clone() };
    let mut response = (StatusCode::ACCEPTED, Json(body)).into_response();
    if let Ok(location) = HeaderValue::from_str(&view.links.self_) {
        response.headers_mut().insert(header::LOCATION, location);
    }
    response
}

/// Parses a job id from the path; anything but a UUID is an unknown job.
pub fn job_id(raw: &str) -> Result<JobId, ApiError> {
    Uuid::parse_str(raw).map_err(|_| ApiError::not_found(format!("no job with id `{raw}`")))
}

fn unknown(id: JobId) -> ApiError {
    ApiError::not_found(format!("no job with id `{id}` (unknown, or evicted after its TTL)"))
}

impl From<BackendError> for ApiError {
    fn from(e: BackendError) -> Self {
        match e {
            BackendError::Enqueue(e) => e.into(),
            BackendError::Unavailable(detail) => {
                tracing::warn!(detail, "job store unavailable");
                ApiError::with_status(
                    StatusCode::SERVICE_UNAVAILABLE,
                    ErrorDetail::new(ErrorCode::Overloaded, "the job store is unreachable; retry later"),
                )
            }
            BackendError::Internal(detail) => ApiError::internal(&detail),
        }
    }
}

/// Queues `spec` as a job (`view` prepared by the caller, e.g. with its `arm`) and answers
/// `202`; a replica that is shutting down answers `503`.
pub async fn submit_spec(state: &AppState, view: JobView, spec: JobSpec) -> Result<Response, ApiError> {
    if state.shutting_down() {
        return Err(crate::jobs::SubmitError::ShuttingDown.into());
    }
    let view = state.backend.submit(view, spec, &state.executor).await?;
    Ok(accepted(&view))
}

/// Enqueues a plan request as a job.
#[utoipa::path(post, path = "/v1/jobs", tag = "jobs", security(("bearer" = [])),
    request_body = PlanRequest,
    responses(
        (status = 202, description = "Queued; follow `links`", body = JobAccepted,
            headers(("Location" = String, description = "The job's URL"))),
        crate::api::errors::responses::QueuedPlan))]
pub async fn submit(
    State(state): State<AppState>,
    ApiJson(mut request): ApiJson<PlanRequest>,
) -> Result<Response, ApiError> {
    // A job runs at most the server's maximum deadline (counted from when it starts), so no
    // request can hold a worker without bound.
    request.deadline_ms = Some(state.config.deadline_ms(request.deadline_ms.or(Some(state.config.max_deadline_ms)))?);
    request.arm = state.arms.resolve(request.arm.take()).await?;
    let view = JobView {
        arm: request.arm.as_ref().and_then(crate::kinematics::ArmInput::dh),
        ..JobView::queued(JobKind::Plan)
    };
    // Off the async runtime and outside the pool: building a URDF arm can take seconds.
    let spec = state.off_runtime(move || PlanSpec::new(request)).await??;
    submit_spec(&state, view, JobSpec::Plan(Box::new(spec))).await
}

/// Paging and filter of `GET /v1/jobs`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct ListParams {
    /// Jobs to skip (default 0).
    #[serde(default)]
    pub offset: usize,
    /// Page size, 1 to 100 (default 20).
    #[param(minimum = 1, maximum = 100)]
    pub limit: Option<usize>,
    /// Only jobs in this status.
    pub status: Option<JobStatus>,
}

/// Lists jobs, newest first, without their results.
#[utoipa::path(get, path = "/v1/jobs", tag = "jobs", security(("bearer" = [])), params(ListParams),
    responses(
        (status = 200, description = "One page", body = JobPage),
        crate::api::errors::responses::Query))]
pub async fn list(
    State(state): State<AppState>,
    params: Result<Query<ListParams>, QueryRejection>,
) -> Result<Json<JobPage>, ApiError> {
    let Query(params) = params.map_err(|e| ApiError::invalid("query", e.body_text()))?;
    let limit = params.limit.unwrap_or(DEFAULT_PAGE);
    if !(1..=MAX_PAGE).contains(&limit) {
        return Err(ApiError::invalid("limit", format!("must be between 1 and {MAX_PAGE}, got {limit}")));
    }
    Ok(Json(state.backend.list(&ListQuery { offset: params.offset, limit, status: params.status }).await?))
}

/// One job: status, progress, then result or error.
#[utoipa::path(get, path = "/v1/jobs/{id}", tag = "jobs", security(("bearer" = [])),
    params(("id" = String, Path, description = "Job id (UUIDv4)")),
    responses(
        (status = 200, description = "The job", body = JobView),
        crate::api::errors::responses::ReadOne))]
pub async fn get_job(State(state): State<AppState>, Path(raw): Path<String>) -> Result<Json<JobView>, ApiError> {
    let id = job_id(&raw)?;
    let mut view = state.backend.get(id).await?.ok_or_else(|| unknown(id))?;
    shape_result(&mut view, trajectory_form(&state, id).await?);
    Ok(Json(view))
}

/// The `trajectory` form a plan job's request asked for (a job stores every sample, for its
/// exports, and answers in that form); `samples` for other jobs.
async fn trajectory_form(state: &AppState, id: JobId) -> Result<TrajectoryForm, ApiError> {
    Ok(match state.backend.spec(id).await?.as_deref() {
        Some(JobSpec::Plan(spec)) => spec.request().trajectory,
        _ => TrajectoryForm::Samples,
    })
}

/// `view`'s plan result in `form`.
fn shape_result(view: &mut JobView, form: TrajectoryForm) {
    if let Some(JobOutput::Plan(result)) = view.result.as_mut() {
        apply_trajectory_form(result, form);
    }
}

/// Cancels a job: a queued one at once, a running one within one optimiser iteration.
#[utoipa::path(delete, path = "/v1/jobs/{id}", tag = "jobs", security(("bearer" = [])),
    params(("id" = String, Path, description = "Job id (UUIDv4)")),
    responses(
        (status = 200, description = "Already finished; unchanged", body = JobView),
        (status = 202, description = "Cancellation requested (`cancelled`, or `running` until the next iteration)", body = JobView),
        crate::api::errors::responses::ReadOne))]
pub async fn cancel(State(state): State<AppState>, Path(raw): Path<String>) -> Result<Response, ApiError> {
    let id = job_id(&raw)?;
    let before = state.backend.get(id).await?.ok_or_else(|| unknown(id))?;
    if before.status.is_finished() {
        return Ok((StatusCode::OK, Json(before)).into_response());
    }
    let view = state.backend.cancel(id).await?.ok_or_else(|| unknown(id))?;
    Ok((StatusCode::ACCEPTED, Json(view)).into_response())
}

/// One Server-Sent Event as a client parses it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
pub struct JobEvent {
    /// `progress`, `succeeded`, `failed` or `cancelled`.
    pub event: String,
    /// The job (`JobView`) as JSON; without `result` in `progress` events.
    pub data: String,
}

fn event_of(view: &JobView, form: TrajectoryForm) -> Event {
    let (name, body) = if view.status.is_finished() {
        let mut whole = view.clone();
        shape_result(&mut whole, form);
        (view.status.as_str(), whole)
    } else {
        ("progress", view.summary())
    };
    // A JobView always encodes (no maps with non-string keys); fall back to a bare event.
    Event::default().event(name).json_data(&body).unwrap_or_else(|_| Event::default().event(name))
}

/// The job's updates as events, ending after the final state or at shutdown.
fn job_events(updates: crate::jobs::JobUpdates, form: TrajectoryForm) -> impl Stream<Item = Result<Event, Infallible>> {
    updates.map(move |view: Arc<JobView>| Ok(event_of(&view, form)))
}

/// Server-Sent Events: `progress` events (the job without its result) as it runs, then one
/// `succeeded`, `failed` or `cancelled` event with the whole job, then the stream ends.
#[utoipa::path(get, path = "/v1/jobs/{id}/events", tag = "jobs", security(("bearer" = [])),
    params(("id" = String, Path, description = "Job id (UUIDv4)")),
    responses(
        (status = 200, description = "`text/event-stream`: `progress` events, then `succeeded`, `failed` or `cancelled`; \
            each event's `data` is a `JobView` as JSON", content_type = "text/event-stream", body = JobEvent),
        crate::api::errors::responses::ReadOne))]
pub async fn events(State(state): State<AppState>, Path(raw): Path<String>) -> Result<Response, ApiError> {
    let id = job_id(&raw)?;
    let updates = state.backend.updates(id).await?.ok_or_else(|| unknown(id))?;
    // Streams end with the job's final event, shutdown included: the drain finishes or cancels
    // every job, and the server waits for the answers in flight.
    let stream = job_events(updates, trajectory_form(&state, id).await?);
    let keep_alive = KeepAlive::new().interval(state.config.sse_keep_alive);
    Ok(Sse::new(stream).keep_alive(keep_alive).into_response())
}

/// `/v1/jobs` and `/v1/jobs/{id}[/events]`.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(list, submit)).routes(routes!(get_job, cancel)).routes(routes!(events))
}
