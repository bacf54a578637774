//! `POST /v1/plan` (one plan, answered within a deadline) and `POST /v1/plan/batch`.
//!
//! The planning runs on the worker pool, never on the async runtime. The request's deadline
//! counts from arrival, queueing included. A client that disconnects drops the handler's
//! future, and with it a guard that raises the plan's cancellation flag.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use axum::Json;
use axum::extract::State;
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::api::http::json::{ApiJson, PresizedJson, from_value};
use crate::api::http::metrics::Metrics;
use crate::api::http::peer::CancelOnDrop;
use crate::jobs::ErrorDetail;
use crate::limits::{MAX_BATCH, MAX_BATCH_TRAJECTORY_POINTS};
use crate::optimize::RunControl;
use crate::pipeline::execute::execute_spec;
use crate::pipeline::size::{is_too_many_samples, min_answer_samples};
use crate::pipeline::{PlanError, PlanRequest, PlanResult, PlanSpec, apply_trajectory_form};

/// How long past its deadline a plan's answer is awaited before the handler gives up with
/// `TIMED_OUT`; the work is cancelled then (queued: never started; running: stopped at its next
/// iteration).
pub const DEADLINE_GRACE: Duration = Duration::from_millis(5);

/// Counts a plan whose client hung up: dropped before the answer came (queued or running).
struct HangUpWatch {
    metrics: Arc<Metrics>,
    started: Arc<AtomicBool>,
    answered: bool,
}

impl Drop for HangUpWatch {
    fn drop(&mut self) {
        if !self.answered {
            self.metrics.count_hung_up(self.started.load(Ordering::Relaxed));
        }
    }
}

/// Runs `execute_spec` on the calling worker thread and records its duration.
pub fn timed_execute(
    metrics: &Metrics,
    spec: &PlanSpec,
    control: &mut RunControl<'_>,
) -> Result<PlanResult, PlanError> {
    let started = Instant::now();
    let outcome = execute_spec(spec, control);
    metrics.observe_plan_seconds(started.elapsed().as_secs_f64());
    outcome
}

/// Plans `spec` (validated once, by the handler) on the pool within `deadline_ms` from now.
/// The outer error is the service's (overloaded, worker panicked, deadline passed); the inner
/// one the planner's.
pub async fn plan_on_pool(state: &AppState, mut spec: PlanSpec, deadline_ms: u64) -> Result<PlanResult, ApiError> {
    let deadline = Instant::now() + Duration::from_millis(deadline_ms);
    let cancel = Arc::new(AtomicBool::new(false));
    let _cancel_on_drop = CancelOnDrop(cancel.clone());
    let started = Arc::new(AtomicBool::new(false));
    let mut watch = HangUpWatch { metrics: state.metrics.clone(), started: started.clone(), answered: false };
    let (metrics, flag) = (state.metrics.clone(), cancel.clone());
    let answer = state.jobs.run_sync(cancel, move || {
        started.store(true, Ordering::Relaxed);
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Err(PlanError::TimedOut { deadline_ms });
        }
        spec.set_deadline_ms(u64::try_from(left.as_millis()).unwrap_or(u64::MAX).max(1));
        let mut control = RunControl::new(Some(&flag), None);
        timed_execute(&metrics, &spec, &mut control).map_err(|e| e.with_deadline_ms(deadline_ms))
    });
    let answer = answer.inspect_err(|_| watch.answered = true)?;
    let outcome = tokio::select! {
        outcome = tokio::time::timeout_at((deadline + DEADLINE_GRACE).into(), answer) => outcome,
        // The client closed its side while the plan waited: give up, freeing the queue slot.
        () = crate::api::http::peer::closed_while_queued(&watch.started) => return Err(ApiError::client_gone()),
    };
    watch.answered = true;
    match outcome {
        Ok(Ok(outcome)) => outcome.map_err(ApiError::from),
        Ok(Err(_)) => Err(ApiError::internal("a plan's worker panicked")),
        Err(_) => Err(ApiError::timed_out(deadline_ms)),
    }
}

/// Plans one request synchronously.
#[utoipa::path(post, path = "/v1/plan", tag = "plan", security(("bearer" = [])),
    request_body(content = PlanRequest, description = "A plan request; see the schema for defaults and limits"),
    responses(
        (status = 200, description = "The plan", body = PlanResult),
        crate::api::errors::responses::Plan))]
pub async fn plan(
    State(state): State<AppState>,
    ApiJson(mut request): ApiJson<PlanRequest>,
) -> Result<PresizedJson<PlanResult>, ApiError> {
    request.arm = state.arms.resolve(request.arm.take()).await?;
    let deadline_ms = state.config.deadline_ms(request.deadline_ms)?;
    let form = request.trajectory;
    // Validate before queueing (once: the worker plans the spec): a request that can never
    // succeed is never told to retry.
    // Off the async runtime and outside the pool: building a URDF arm can take seconds.
    let spec = state
        .off_runtime(move || PlanSpec::new(request))
        .await?
        .inspect_err(|e| count_size_refusal(&state, "/v1/plan", e))?;
    let mut result = plan_on_pool(&state, spec, deadline_ms).await?;
    apply_trajectory_form(&mut result, form);
    let size = answer_size_hint(&result);
    Ok(PresizedJson(result, size))
}

/// About the size of `result` as JSON (bytes): ≈ 480 per trajectory sample (time and three
/// joint vectors) and 64 per tool-path point, plus 32 KiB for the rest.
fn answer_size_hint(result: &PlanResult) -> usize {
    let samples = result.trajectory.as_ref().map_or(0, |t| t.points.len());
    let tool = result.tool_path.as_ref().map_or(0, Vec::len);
    (32 << 10) + 480 * samples + 64 * tool
}

/// Many plan requests at once.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"requests": [{"scenario": "paper/one", "seed": 1}, {"scenario": "paper/two", "seed": 2}]}))]
pub struct BatchRequest {
    /// The plan requests, 1 to 32 (`MAX_BATCH`). Each is checked on its own, so one malformed
    /// item fails no other.
    #[schema(value_type = Vec<PlanRequest>, min_items = 1, max_items = 32)]
    pub requests: Vec<serde_json::Value>,
}

/// One item's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct BatchItem {
    /// The HTTP status this item would have had alone.
    pub status: u16,
    /// The plan, when `status` is 200.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub result: Option<PlanResult>,
    /// The error otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<ErrorDetail>,
}

impl From<Result<PlanResult, ApiError>> for BatchItem {
    fn from(outcome: Result<PlanResult, ApiError>) -> Self {
        match outcome {
            Ok(result) => Self { status: StatusCode::OK.as_u16(), result: Some(result), error: None },
            Err(e) => Self { status: e.status.as_u16(), result: None, error: Some(e.detail) },
        }
    }
}

/// The outcome of every item, in request order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct BatchResponse {
    /// One entry per request.
    pub results: Vec<BatchItem>,
}

/// Counts `e` in `/metrics` when it refuses an answer for its size.
fn count_size_refusal(state: &AppState, route: &str, e: &PlanError) {
    if is_too_many_samples(e) {
        state.metrics.count_answer_too_large(route);
    }
}

/// One batch item parsed and validated: the request, its deadline and the fewest trajectory
/// samples its answer has.
struct Prepared {
    spec: PlanSpec,
    deadline_ms: u64,
    min_samples: f64,
}

async fn prepare_item(state: &AppState, index: usize, value: serde_json::Value) -> Result<Prepared, ApiError> {
    let mut request: PlanRequest = from_value(value, &format!("requests[{index}]"))?;
    request.arm = state.arms.resolve(request.arm.take()).await?;
    let deadline_ms = state.config.deadline_ms(request.deadline_ms).map_err(|mut e| {
        e.detail.field = Some(format!("requests[{index}].deadline_ms"));
        e
    })?;
    let spec = state.off_runtime(move || PlanSpec::new(request)).await?.map_err(|e| {
        count_size_refusal(state, "/v1/plan/batch", &e);
        prefixed(ApiError::from(e), index)
    })?;
    let min_samples = min_answer_samples(spec.request(), spec.resolved());
    Ok(Prepared { spec, deadline_ms, min_samples })
}

/// Refuses a batch whose items' answers together need more than
/// [`MAX_BATCH_TRAJECTORY_POINTS`] trajectory samples (each item's fewest, known before
/// planning), naming the `dt` of the item that needs the most.
fn check_batch_samples(items: &[Result<Prepared, ApiError>]) -> Result<(), ApiError> {
    let sizes = items.iter().enumerate().filter_map(|(i, p)| p.as_ref().ok().map(|p| (i, p.min_samples)));
    let total: f64 = sizes.clone().map(|(_, n)| n).sum();
    if total <= MAX_BATCH_TRAJECTORY_POINTS as f64 {
        return Ok(());
    }
    let (largest, samples) = sizes.max_by(|a, b| a.1.total_cmp(&b.1)).unwrap_or((0, 0.0));
    Err(ApiError::invalid(
        format!("requests[{largest}].dt"),
        format!(
            "the batch's trajectories need at least {total:.0} samples in all ({samples:.0} for item {largest}); at \
             most {MAX_BATCH_TRAJECTORY_POINTS} are allowed in one batch (raise `dt` or the scalings, or split the \
             batch)"
        ),
    ))
}

/// Trajectory samples in a plan's answer (its tool path has one point per sample).
fn answer_samples(result: &PlanResult) -> usize {
    result.trajectory.as_ref().map_or(0, |t| t.points.len())
}

/// Keeps the answer within [`MAX_BATCH_TRAJECTORY_POINTS`] trajectory samples after planning
/// (a pose endpoint's motion is only known then): the largest results are replaced by an
/// `INVALID_REQUEST` naming their `dt` until the rest fits.
fn bound_batch_answer(results: &mut [Result<PlanResult, ApiError>]) -> usize {
    let mut refused = 0;
    loop {
        let sizes = results.iter().map(|r| r.as_ref().map_or(0, answer_samples));
        let total: usize = sizes.clone().sum();
        if total <= MAX_BATCH_TRAJECTORY_POINTS {
            return refused;
        }
        let Some((largest, samples)) = sizes.enumerate().max_by_key(|&(_, n)| n) else { return refused };
        results[largest] = Err(ApiError::invalid(
            format!("requests[{largest}].dt"),
            format!(
                "this item's answer holds {samples} samples and the batch's {total} in all; at most \
                 {MAX_BATCH_TRAJECTORY_POINTS} trajectory samples are allowed in one batch (raise `dt` or split the \
                 batch)"
            ),
        ));
        refused += 1;
    }
}

/// `e` with its field under `requests[index]`.
fn prefixed(mut e: ApiError, index: usize) -> ApiError {
    if let Some(field) = e.detail.field.take() {
        e.detail.field = Some(format!("requests[{index}].{field}"));
    }
    e
}

/// Plans up to 32 requests concurrently on the pool; each item gets its own result or error.
#[utoipa::path(post, path = "/v1/plan/batch", tag = "plan", security(("bearer" = [])),
    request_body = BatchRequest,
    responses(
        (status = 200, description = "One outcome per item (an item that could not be queued has status 429)", body = BatchResponse),
        crate::api::errors::responses::Body))]
pub async fn batch(
    State(state): State<AppState>,
    ApiJson(batch): ApiJson<BatchRequest>,
) -> Result<Json<BatchResponse>, ApiError> {
    let n = batch.requests.len();
    if n == 0 || n > MAX_BATCH {
        return Err(ApiError::invalid("requests", format!("must hold 1 to {MAX_BATCH} plan requests, got {n}")));
    }
    let prepared = futures_util::future::join_all(
        batch.requests.into_iter().enumerate().map(|(i, value)| prepare_item(&state, i, value)),
    )
    .await;
    if let Err(e) = check_batch_samples(&prepared) {
        state.metrics.count_answer_too_large("/v1/plan/batch");
        return Err(e);
    }
    let items = prepared.into_iter().enumerate().map(|(i, item)| {
        let state = &state;
        async move {
            let item = item?;
            let form = item.spec.request().trajectory;
            let mut result = plan_on_pool(state, item.spec, item.deadline_ms).await.map_err(|e| prefixed(e, i))?;
            apply_trajectory_form(&mut result, form);
            Ok(result)
        }
    });
    let mut results = futures_util::future::join_all(items).await;
    for _ in 0..bound_batch_answer(&mut results) {
        state.metrics.count_answer_too_large("/v1/plan/batch");
    }
    Ok(Json(BatchResponse { results: results.into_iter().map(BatchItem::from).collect() }))
}

/// `POST /v1/plan`, `POST /v1/plan/batch`.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(plan)).routes(routes!(batch))
}
