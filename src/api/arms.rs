//! `GET /v1/arms/default`: the paper's Table 1 arm.

use axum::Json;
use axum::Router;
use axum::routing::get;

use super::AppState;
use super::error::ErrorBody;
use crate::kinematics::ArmSpec;

/// The default arm: the paper's Table 1, read as standard D-H, with its limits.
#[utoipa::path(get, path = "/v1/arms/default", tag = "kinematics", security(("bearer" = [])), responses(
    (status = 200, description = "The default arm", body = ArmSpec),
    (status = 401, description = "Token missing or wrong (when the server has one)", body = ErrorBody)))]
pub async fn default_arm() -> Json<ArmSpec> {
    Json(ArmSpec::paper())
}

/// `GET /v1/arms/default`.
pub fn router() -> Router<AppState> {
    Router::new().route("/v1/arms/default", get(default_arm))
}
