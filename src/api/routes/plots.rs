//! `GET /v1/jobs/{id}/plots/{figure}`: a finished job's figures as SVG (`image/svg+xml`):
//! `convergence.svg` for plan and benchmark jobs, `path.svg` and `joints.svg` for plan jobs.

use axum::extract::{Path, Query, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use serde_json::json;
use utoipa::IntoParams;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::jobs::job_id;
use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::benchmark::BenchReport;
use crate::error_code::ErrorCode;
use crate::jobs::{ErrorDetail, JobOutput, JobStatus};
use crate::kinematics::ArmSpec;
use crate::pipeline::PlanResult;
use crate::plots;

/// The figures a job can have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Figure {
    Convergence,
    Path,
    Joints,
}

impl Figure {
    /// The figure named by the last path segment, e.g. `path.svg`.
    fn parse(file: &str) -> Option<Self> {
        match file {
            "convergence.svg" => Some(Figure::Convergence),
            "path.svg" => Some(Figure::Path),
            "joints.svg" => Some(Figure::Joints),
            _ => None,
        }
    }
}

/// Query of the plots endpoint.
#[derive(Debug, Clone, Default, Deserialize, IntoParams)]
#[into_params(parameter_in = Query)]
pub struct PlotParams {
    /// Benchmark jobs only: the scenario whose convergence to draw (default: the first).
    pub scenario: Option<String>,
}

/// `404 NOT_FOUND` for a figure the job does not have, with the reason in `details`.
fn missing(message: String, reason: &str) -> ApiError {
    ApiError::new(ErrorDetail {
        details: Some(json!({ "reason": reason })),
        ..ErrorDetail::new(ErrorCode::NotFound, message)
    })
}

/// The SVG of `figure` for a plan result planned with `arm` (the paper's when `None`).
fn plan_figure(result: &PlanResult, arm: Option<&ArmSpec>, figure: Figure) -> Result<String, ApiError> {
    let drawn = match figure {
        Figure::Convergence => plots::plan_convergence_svg(result),
        Figure::Path => plots::path_svg(result, &result.obstacles),
        Figure::Joints => {
            let Some(trajectory) = &result.trajectory else {
                let why: Vec<&str> = result.warnings.iter().map(|w| w.message.as_str()).collect();
                let why = if why.is_empty() { String::new() } else { format!(": {}", why.join("; ")) };
                return Err(missing(format!("this plan has no trajectory, so no joints figure{why}"), "NO_TRAJECTORY"));
            };
            let mut bounds = plots::figure_bounds(arm, trajectory.joint_names.len());
            bounds.jerk.clone_from(&result.jerk_limit);
            plots::joints_svg(trajectory, &bounds)
        }
    };
    drawn.map_err(|e| ApiError::internal(&format!("plot: {e}")))
}

/// The convergence SVG of one scenario of a bench (`scenario`, or the first); benchmark jobs
/// have no other figure.
fn bench_figure(report: &BenchReport, figure: Figure, scenario: Option<&str>) -> Result<String, ApiError> {
    if figure != Figure::Convergence {
        return Err(missing("a benchmark job has only convergence.svg".to_owned(), "NOT_A_PLAN"));
    }
    let grouped = plots::bench_curves(report);
    let chosen = match scenario {
        Some(name) => grouped.iter().find(|(s, _)| s == name),
        None => grouped.first(),
    };
    let Some((name, curves)) = chosen else {
        let known: Vec<&str> = grouped.iter().map(|(s, _)| s.as_str()).collect();
        let message =
            format!("this benchmark has no scenario `{}`; it ran {}", scenario.unwrap_or(""), known.join(", "));
        return Err(missing(message, "UNKNOWN_SCENARIO"));
    };
    plots::convergence_svg(&plots::bench_title(name), curves).map_err(|e| ApiError::internal(&format!("plot: {e}")))
}

/// A finished job's figure as SVG.
#[utoipa::path(get, path = "/v1/jobs/{id}/plots/{figure}", tag = "jobs", security(("bearer" = [])),
    params(
        ("id" = String, Path, description = "Job id (UUIDv4)"),
        ("figure" = String, Path, description = "`convergence.svg` (plan and benchmark jobs), `path.svg` or `joints.svg` (plan jobs)"),
        PlotParams),
    responses(
        (status = 200, description = "The figure", content_type = "image/svg+xml", body = String),
        crate::api::errors::responses::ReadOne))]
pub async fn figure(
    State(state): State<AppState>,
    Path((raw, file)): Path<(String, String)>,
    Query(params): Query<PlotParams>,
) -> Result<Response, ApiError> {
    let id = job_id(&raw)?;
    let Some(figure) = Figure::parse(&file) else {
        return Err(ApiError::not_found(format!("no figure `{file}`: choose convergence.svg, path.svg or joints.svg")));
    };
    let job = state.backend.get(id).await?.ok_or_else(|| ApiError::not_found(format!("no job with id `{id}`")))?;
    let Some(output) = &job.result else {
        let status = job.status;
        let message = if status == JobStatus::Succeeded {
            format!("job `{id}` has no result")
        } else {
            format!("job `{id}` is {}; its figures exist once it has succeeded", status.as_str())
        };
        return Err(missing(message, "NOT_FINISHED"));
    };
    let svg = match output {
        JobOutput::Plan(result) => plan_figure(result, job.arm.as_ref(), figure)?,
        JobOutput::Benchmark(report) => bench_figure(report, figure, params.scenario.as_deref())?,
        JobOutput::Mbm(_) => return Err(missing("a MotionBenchMaker job has no figures".to_owned(), "NOT_A_PLAN")),
    };
    Ok(([(header::CONTENT_TYPE, "image/svg+xml")], svg).into_response())
}

/// The router of the plots endpoint.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(figure))
}
