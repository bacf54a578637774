//! `GET /metrics`: the registry of [`crate::api::http::metrics::Metrics`] as Prometheus text
//! (format 0.0.4), with the job, pool and replica gauges read at the request.

use axum::extract::State;
use axum::http::header;
use axum::response::IntoResponse;
use prometheus_client::encoding::prometheus_text::CONTENT_TYPE;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::api::AppState;
use crate::jobs::JobBackend;

/// Prometheus text exposition of the counters.
#[utoipa::path(get, path = "/metrics", tag = "operations",
    responses((status = 200, description = "Prometheus text format 0.0.4", content_type = "text/plain", body = String)))]
pub async fn metrics(State(state): State<AppState>) -> impl IntoResponse {
    // With a shared store the job counts cover every replica; unreachable, they read 0.
    let counts = state.backend.counts().await.unwrap_or_default();
    let replica = match &state.backend {
        JobBackend::Redis(redis) => redis.metrics_figures().await,
        JobBackend::Memory(_) => Vec::new(),
    };
    ([(header::CONTENT_TYPE, CONTENT_TYPE)], state.metrics.render(&state.jobs.pool().stats(), &counts, &replica))
}

/// `GET /metrics`.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(metrics))
}
