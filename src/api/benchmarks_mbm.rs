//! `POST /v1/benchmarks` with `problems`: a MotionBenchMaker run as a job. The body is told from
//! a Table 2 bench by its `problems` field; the run plans each valid problem in arm mode on the
//! job's worker thread (one planning thread) within the job's deadline.

use axum::response::Response;
use serde::Serialize;
use utoipa::ToSchema;

use super::AppState;
use super::error::ApiError;
use super::jobs::submit_spec;
use crate::benchmark::BenchSpec;
use crate::jobs::{ErrorDetail, JobContext, JobKind, JobOutput, JobSpec, JobView};
use crate::mbm::{MbmProgress, MbmSpec, run_problems};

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
    if let Some(arm) = state.arms.resolve(Some(spec.arm.clone())) {
        spec.arm = arm;
    }
    // Builds the arm: off the async runtime.
    let spec = state
        .off_runtime(move || {
            spec.validate()?;
            Ok::<_, crate::plan::PlanError>(spec)
        })
        .await??;
    submit_spec(state, JobView::queued(JobKind::Mbm), JobSpec::Mbm(Box::new(spec))).await
}

/// The job's work: every problem in turn, progress after each; the report is the result.
pub fn run(spec: &MbmSpec, ctx: &JobContext) -> Result<JobOutput, ErrorDetail> {
    let robot = spec.validate().map_err(|e| ErrorDetail::from(&e))?;
    let progress = |p: MbmProgress| ctx.record(p.completed, p.total, f64::NAN, 0);
    run_problems(
        &spec.arm,
        &robot,
        &spec.problems,
        &spec.settings(),
        Some(ctx.cancel_flag()),
        &progress,
        &mut |_, _| {},
    )
    .map(|report| JobOutput::Mbm(Box::new(report)))
    .map_err(|e| ErrorDetail::from(&e))
}
