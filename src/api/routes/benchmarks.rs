//! `POST /v1/benchmarks`: a Table 2 run (as `eyrie bench`) as a job, or MotionBenchMaker
//! problems (as `eyrie mbm`, dispatched to [`super::benchmarks_mbm`]).

use axum::extract::State;
use axum::response::Response;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::benchmarks_mbm::{self, BenchmarkRequest};
use super::jobs::submit_spec;
use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::api::http::json::{ApiJson, from_value};
use crate::benchmark::BenchSpec;
use crate::jobs::{JobAccepted, JobKind, JobSpec, JobView};

/// Enqueues a benchmark; its progress counts finished runs (or problems), its result is a
/// `BenchReport` (or, with `problems`, an `MbmReport`).
#[utoipa::path(post, path = "/v1/benchmarks", tag = "jobs", security(("bearer" = [])),
    request_body = BenchmarkRequest,
    responses(
        (status = 202, description = "Queued; follow `links`", body = JobAccepted,
            headers(("Location" = String, description = "The job's URL"))),
        crate::api::errors::responses::Queued))]
pub async fn submit(
    State(state): State<AppState>,
    ApiJson(body): ApiJson<serde_json::Value>,
) -> Result<Response, ApiError> {
    if benchmarks_mbm::is_mbm(&body) {
        return benchmarks_mbm::submit(&state, from_value(body, "")?).await;
    }
    let mut spec: BenchSpec = from_value(body, "")?;
    // A bench runs at most the server's maximum deadline (from its start), like a plan job.
    spec.deadline_ms = Some(state.config.deadline_ms(spec.deadline_ms.or(Some(state.config.max_deadline_ms)))?);
    spec.validate()?;
    // Refuse at once what would fail in the job: a Table 2 bench runs paper (point) scenarios.
    for (i, name) in spec.scenarios.iter().enumerate() {
        match crate::scenarios::find(name) {
            Some(s) if s.mode == crate::pipeline::Mode::Point => {}
            Some(_) => {
                return Err(ApiError::invalid(
                    format!("scenarios[{i}]"),
                    format!("`{name}` is an arm scenario; a benchmark runs paper scenarios"),
                ));
            }
            None => {
                return Err(ApiError::invalid(format!("scenarios[{i}]"), format!("unknown scenario `{name}`")));
            }
        }
    }
    submit_spec(&state, JobView::queued(JobKind::Benchmark), JobSpec::Benchmark(Box::new(spec))).await
}

/// `POST /v1/benchmarks`.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(submit))
}
