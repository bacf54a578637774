//! `GET /v1/jobs/{id}/scene`: the one JSON document a job's page draws ([`crate::view::Scene`]),
//! built on the worker pool from the spec the job was submitted with and what it produced.

use axum::Json;
use axum::extract::{Path, State};
use serde_json::json;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::jobs::job_id;
use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::error_code::ErrorCode;
use crate::jobs::ErrorDetail;
use crate::view::{Scene, SceneError, scene_of};

impl From<SceneError> for ApiError {
    fn from(e: SceneError) -> Self {
        let reason = match e {
            SceneError::NotAPlan => "NOT_A_PLAN",
        };
        ApiError::new(ErrorDetail {
            details: Some(json!({ "reason": reason })),
            ..ErrorDetail::new(ErrorCode::NotFound, e.to_string())
        })
    }
}

/// A plan job's scene: obstacles, the robot's bodies once, link poses per frame (at most 400,
/// evenly subsampled), tool path (at most 2000 points), joint profiles against their limits,
/// convergence, the minimum clearance and where it occurs; for a failed job the error with the
/// endpoint and the colliding pair. Any status: a queued or running job shows its start.
#[utoipa::path(get, path = "/v1/jobs/{id}/scene", tag = "jobs", security(("bearer" = [])),
    params(("id" = String, Path, description = "Job id (UUIDv4)")),
    responses(
        (status = 200, description = "The scene", body = Scene),
        crate::api::errors::responses::PooledRead))]
pub async fn scene(State(state): State<AppState>, Path(raw): Path<String>) -> Result<Json<Scene>, ApiError> {
    let id = job_id(&raw)?;
    let unknown = || ApiError::not_found(format!("no job with id `{id}` (unknown, or evicted after its TTL)"));
    let job = state.backend.get(id).await?.ok_or_else(unknown)?;
    let spec = state.backend.spec(id).await?.ok_or_else(unknown)?;
    let built = state.on_pool(move || scene_of(&job, &spec)).await?;
    Ok(Json(built?))
}

/// The router of the scene endpoint.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(scene))
}
