//! One file per resource, each `router() -> OpenApiRouter<AppState>`, merged once here.

pub mod arms;
pub mod benchmarks;
pub mod benchmarks_mbm;
pub mod collision;
pub mod exports;
pub mod health;
pub mod jobs;
pub mod kinematics;
pub mod metrics;
pub mod plan;
pub mod plots;
pub mod scenarios;
pub mod scene;
pub mod viewer;

use utoipa_axum::router::OpenApiRouter;

use crate::api::AppState;

/// The resource routers, merged (the OpenAPI document's own route is added by
/// [`crate::api::routes`]).
pub fn resources() -> OpenApiRouter<AppState> {
    OpenApiRouter::new()
        .merge(plan::router())
        .merge(jobs::router())
        .merge(benchmarks::router())
        .merge(plots::router())
        .merge(exports::router())
        .merge(scene::router())
        .merge(viewer::router())
        .merge(kinematics::router())
        .merge(collision::router())
        .merge(arms::router())
        .merge(scenarios::router())
        .merge(health::router())
        .merge(metrics::router())
}
