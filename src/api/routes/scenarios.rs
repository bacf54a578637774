//! `GET /v1/scenarios` and `GET /v1/scenarios/{name}`: the built-in presets.

use axum::Json;
use axum::extract::Path;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::scenarios::{self, Scenario};

/// Every built-in scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ScenarioList {
    /// `paper/...` first, then `arm/...`.
    pub scenarios: Vec<Scenario>,
}

/// Lists the built-in scenarios.
#[utoipa::path(get, path = "/v1/scenarios", tag = "scenarios", security(("bearer" = [])), responses(
        (status = 200, description = "Every preset", body = ScenarioList),
        crate::api::errors::responses::Read))]
pub async fn list() -> Json<ScenarioList> {
    Json(ScenarioList { scenarios: scenarios::all().to_vec() })
}

/// One scenario by name, e.g. `paper/four` (the slash may be sent as is or as `%2F`).
#[utoipa::path(get, path = "/v1/scenarios/{*name}", tag = "scenarios", security(("bearer" = [])),
    params(("name" = String, Path, description = "Scenario name, e.g. `paper/four` or `arm/a3`", example = "paper/four")),
    responses(
        (status = 200, description = "The scenario", body = Scenario),
        crate::api::errors::responses::ReadOne))]
pub async fn get_one(Path(name): Path<String>) -> Result<Json<Scenario>, ApiError> {
    scenarios::find(&name).cloned().map(Json).ok_or_else(|| ApiError::not_found(format!("no scenario named `{name}`")))
}

/// `GET /v1/scenarios`, `GET /v1/scenarios/{name}`.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(list)).routes(routes!(get_one))
}
