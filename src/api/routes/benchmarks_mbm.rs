//! `POST /v1/benchmarks` with `problems`: a MotionBenchMaker run as a job. The body is told from
//! a Table 2 bench by its `problems` field; the run plans each valid problem in arm mode on the
//! job's worker thread (one planning thread) within the job's deadline.

use axum::response::Response;
use serde::Serialize;
use utoipa::ToSchema;

use super::jobs::submit_spec;
use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::benchmark::BenchSpec;
use crate::jobs::{JobKind, JobSpec, JobView};
use crate::mbm::MbmSpec;

/// The body of `POST /v1/benchmarks`: a Table 2 bench, or a MotionBenchMaker run (told apart
/// by `problems`).
#[derive(Debug, Serialize, ToSchema)]
#[serde(untagged)]
pub enum BenchmarkRequest {
    /// A Table 2 bench (as `eyrie bench`); its result is a `BenchReport`.
    Table2(Box<BenchSpec>),
    /// MotionBenchMaker problems (as `eyrie mbm`); its result is an `MbmReport`.
    Problems(Box<MbmSpec>),
}

/// True when the body asks for a MotionBenchMaker run.
pub fn is_mbm(body: &serde_json::Value) -> bool {
    body.get("problems").is_some()
}

/// Validates the run (arm, problems, deadlines) and queues it.
pub async fn submit(state: &AppState, mut spec: MbmSpec) -> Result<Response, ApiError> {
    // Like every job: at most the server's maximum deadline, counted from its start.
    spec.deadline_ms = Some(state.config.deadline_ms(spec.deadline_ms.or(Some(state.config.max_deadline_ms)))?);
    if let Some(arm) = state.arms.resolve(Some(spec.arm.clone())).await? {
        spec.arm = arm;
    }
    // Builds the arm: off the async runtime.
    let spec = state
        .off_runtime(move || {
            spec.validate()?;
            Ok::<_, crate::pipeline::PlanError>(spec)
        })
        .await??;
    submit_spec(state, JobView::queued(JobKind::Mbm), JobSpec::Mbm(Box::new(spec))).await
}
