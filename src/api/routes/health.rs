//! `GET /healthz` (the process answers) and `GET /readyz` (it takes work).

use axum::Json;
use axum::extract::State;
use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::api::AppState;

/// The answer of `/healthz`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"status": "ok", "version": "0.1.0"}))]
pub struct Health {
    /// Always `ok`.
    pub status: String,
    /// The crate version.
    pub version: String,
}

/// The answer of `/readyz`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[schema(example = json!({"status": "ready", "workers": 2, "busy_workers": 0, "queue_depth": 0, "queue_capacity": 64}))]
pub struct Readiness {
    /// `ready`, `shutting_down` or `store_unavailable` (both with status 503).
    pub status: String,
    /// Worker threads.
    pub workers: usize,
    /// Workers running a task.
    pub busy_workers: usize,
    /// Tasks waiting for a worker.
    pub queue_depth: usize,
    /// Most tasks that may wait.
    pub queue_capacity: usize,
}

/// Liveness: the process answers.
#[utoipa::path(get, path = "/healthz", tag = "operations",
    responses((status = 200, description = "The process is alive", body = Health)))]
pub async fn healthz() -> Json<Health> {
    Json(Health { status: "ok".to_owned(), version: env!("CARGO_PKG_VERSION").to_owned() })
}

/// Readiness: 200 while the service takes work, 503 once it is shutting down or while its
/// shared job store does not answer.
#[utoipa::path(get, path = "/readyz", tag = "operations", responses(
    (status = 200, description = "Taking work", body = Readiness),
    (status = 503, description = "Shutting down, or the shared job store is unreachable", body = Readiness)))]
pub async fn readyz(State(state): State<AppState>) -> (StatusCode, Json<Readiness>) {
    let pool = state.jobs.pool().stats();
    let label = if state.shutting_down() {
        "shutting_down"
    } else if !state.backend.store_ready().await {
        "store_unavailable"
    } else {
        "ready"
    };
    let status = if label == "ready" { StatusCode::OK } else { StatusCode::SERVICE_UNAVAILABLE };
    let body = Readiness {
        status: label.to_owned(),
        workers: pool.workers,
        busy_workers: pool.busy,
        queue_depth: pool.queued,
        queue_capacity: pool.queue_capacity,
    };
    (status, Json(body))
}

/// `GET /healthz`, `GET /readyz`.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(healthz)).routes(routes!(readyz))
}
