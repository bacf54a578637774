//! `/v1/arms`: the paper's arm (`GET /v1/arms/default`), the built-in models, and arms
//! registered at run time (`PUT`, `GET`, `DELETE /v1/arms/{name}`), so that a cell controller
//! sends its robot once and names it afterwards.

use std::sync::Arc;

use axum::Json;
use axum::extract::rejection::QueryRejection;
use axum::extract::{FromRequest, Path, Query, Request, State};
use axum::http::{HeaderMap, StatusCode, header};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::api::AppState;
use crate::api::arm_store::MAX_ARMS;
pub use crate::api::arm_summary::ArmSummary;
use crate::api::errors::api_error::ApiError;
use crate::api::http::json::ApiJson;
use crate::kinematics::robot::archive::{self, ArchiveFormat};
use crate::kinematics::robot::builtin::{BUILTIN_ARMS, builtin};
use crate::kinematics::robot::cache as robot_cache;
use crate::kinematics::robot::package::PackageChoice;
use crate::kinematics::{ArmInput, ArmSpec, KinematicsError, RobotModel};
use crate::pipeline::PlanError;

/// The default arm: the paper's Table 1, read as standard D-H, with its limits.
#[utoipa::path(get, path = "/v1/arms/default", tag = "kinematics", security(("bearer" = [])), responses(
        (status = 200, description = "The default arm", body = ArmSpec),
        crate::api::errors::responses::Read))]
pub async fn default_arm() -> Json<ArmSpec> {
    Json(ArmSpec::paper())
}

/// A robot description folder as an archive (`.tar.gz`, `.tar` or `.zip`), sent as it is.
#[derive(ToSchema)]
#[schema(value_type = String, format = Binary)]
pub struct RobotArchive(pub Vec<u8>);

/// An arm and its description.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct ArmView {
    /// The summary.
    pub summary: ArmSummary,
    /// The arm as stored (a D-H arm or a URDF robot).
    pub arm: ArmInput,
}

/// Every known arm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ArmList {
    /// Built-in arms first, then registered ones by name.
    pub arms: Vec<ArmSummary>,
    /// Most arms that may be registered.
    pub max_registered: usize,
}

fn summary(name: &str, source: &str, arm: &ArmInput, robot: &RobotModel) -> ArmSummary {
    ArmSummary {
        name: name.to_owned(),
        source: source.to_owned(),
        kind: if matches!(arm, ArmInput::Urdf(_)) { "urdf" } else { "dh" }.to_owned(),
        dof: robot.dof(),
        joint_names: match arm {
            ArmInput::Urdf(_) => robot.joint_names(),
            _ => arm.dh().map(|a| a.joint_names()).unwrap_or_default(),
        },
        collision_links: robot.links.iter().filter(|l| !l.shapes.is_empty()).map(|l| l.name.clone()).collect(),
        self_collision_pairs: robot.self_pairs.len(),
    }
}

fn invalid(e: KinematicsError) -> ApiError {
    ApiError::from(PlanError::from(e))
}

async fn view(state: &AppState, name: &str) -> Result<ArmView, ApiError> {
    if let Some(dh) = builtin(name) {
        let arm = ArmInput::Dh(dh);
        let robot = arm.robot().map_err(invalid)?;
        return Ok(ArmView { summary: summary(name, "builtin", &arm, &robot), arm });
    }
    // A registered arm's summary was made at registration: no read builds the arm again.
    let (arm, summary) =
        state.arms.view(name).await?.ok_or_else(|| ApiError::not_found(format!("no arm called `{name}`")))?;
    Ok(ArmView { summary, arm })
}

/// Lists the built-in and the registered arms.
#[utoipa::path(get, path = "/v1/arms", tag = "arms", security(("bearer" = [])), responses(
        (status = 200, description = "Every arm", body = ArmList),
        crate::api::errors::responses::Read))]
pub async fn list(State(state): State<AppState>) -> Result<Json<ArmList>, ApiError> {
    let mut arms = Vec::new();
    for name in BUILTIN_ARMS {
        arms.push(view(&state, name).await?.summary);
    }
    arms.extend(state.arms.summaries().await?);
    Ok(Json(ArmList { arms, max_registered: MAX_ARMS }))
}

/// One arm by name: built in (`paper`, `ur5`, `ur5e`, `ur10e`) or registered.
#[utoipa::path(get, path = "/v1/arms/{name}", tag = "arms", security(("bearer" = [])),
    params(("name" = String, Path, description = "Arm name", example = "ur5")),
    responses(
        (status = 200, description = "The arm", body = ArmView),
        crate::api::errors::responses::ReadOne))]
pub async fn get_one(State(state): State<AppState>, Path(name): Path<String>) -> Result<Json<ArmView>, ApiError> {
    view(&state, &name).await.map(Json)
}

/// Registers (or replaces) an arm: a D-H arm or a URDF robot as JSON, checked as a request's
/// `arm` is; or a robot description folder as a `.tar.gz` or `.zip` body (the URDF at the top
/// or named by `urdf`, an optional SRDF, the meshes under their relative paths, `package://pkg/`
/// resolved inside the archive), unpacked in memory within the bounds of
/// [`crate::kinematics::robot::archive`].
#[utoipa::path(put, path = "/v1/arms/{name}", tag = "arms", security(("bearer" = [])),
    params(
        ("name" = String, Path, description = "1 to 64 of a-z 0-9 _ - (lower case, a letter or digit first; not a built-in name)", example = "cell-1"),
        ("urdf" = Option<String>, Query, description = "Archive only: path of the URDF in the archive (default: the only .urdf nearest the top)"),
        ("srdf" = Option<String>, Query, description = "Archive only: path of the SRDF (default: the only .srdf, if any; `none` for none)"),
        ("group" = Option<String>, Query, description = "Archive only: the SRDF group of the planning chain"),
        ("tip_link" = Option<String>, Query, description = "Archive only: without a group, the chain's last link"),
        ("convex_parts" = Option<usize>, Query, description = "Archive only: each mesh as at most this many convex pieces (1, the hull, to 16)"),
    ),
    request_body(description = "JSON (`application/json`): a D-H arm or a URDF robot. Archive \
        (`application/gzip`, `application/x-tar+gzip`, `application/x-tar`, `application/zip`): the robot's \
        description folder, at most the server's `--max-robot-upload-bytes` (64 MiB by default); it may unpack to \
        at most 256 MiB and 100 times its size (plus 1 MiB), in at most 4,096 entries of at most 64 MiB each, \
        without links, `..` or absolute paths.",
        content(
            (ArmInput = "application/json"),
            (RobotArchive = "application/gzip"),
            (RobotArchive = "application/x-tar+gzip"),
            (RobotArchive = "application/x-tar"),
            (RobotArchive = "application/zip"),
        )),
    responses(
        (status = 200, description = "Replaced", body = ArmSummary),
        (status = 201, description = "Registered", body = ArmSummary),
        crate::api::errors::responses::Register))]
pub async fn put(
    State(state): State<AppState>,
    Path(name): Path<String>,
    query: Result<Query<PackageChoice>, QueryRejection>,
    request: Request,
) -> Result<(StatusCode, Json<ArmSummary>), ApiError> {
    crate::api::arm_store::check_name(&name)?;
    let Query(choice) = query.map_err(|e| ApiError::invalid("query", e.body_text()))?;
    let arm = match archive_format(request.headers()) {
        Some(format) => {
            let bytes = crate::api::http::json::body_bytes(request, &state).await?;
            state.off_runtime(move || archive_arm(&bytes, format, &choice)).await?.map_err(invalid)?
        }
        None => {
            if choice != PackageChoice::default() {
                return Err(ApiError::invalid(
                    "query",
                    "the query parameters urdf, srdf, group, tip_link and convex_parts go with an archive body",
                ));
            }
            let ApiJson(arm) = ApiJson::<ArmInput>::from_request(request, &state).await?;
            arm
        }
    };
    if let ArmInput::Name(other) = &arm {
        return Err(ApiError::invalid("arm", format!("register a D-H arm or a URDF robot, not a name (\"{other}\")")));
    }
    let checked = arm.clone();
    // Built once, here, off the async runtime and outside the worker pool (a bad arm is a 422
    // even when the pool is full); a URDF arm's model stays pinned while it is registered.
    let (robot, pin) = state
        .off_runtime(move || match &checked {
            ArmInput::Urdf(urdf) => robot_cache::pin(urdf).map(|pin| (Arc::clone(pin.model()), Some(pin))),
            other => other.robot().map(|robot| (Arc::new(robot), None)),
        })
        .await?
        .map_err(invalid)?;
    let summary = summary(&name, "registered", &arm, &robot);
    let replaced = state.arms.put(&name, arm, summary.clone(), pin).await?;
    Ok((if replaced { StatusCode::OK } else { StatusCode::CREATED }, Json(summary)))
}

/// The archive format of the body's `Content-Type`, `None` for any other type.
pub fn archive_format(headers: &HeaderMap) -> Option<ArchiveFormat> {
    let value = headers.get(header::CONTENT_TYPE)?.to_str().ok()?;
    let essence = value.split(';').next().unwrap_or("").trim().to_ascii_lowercase();
    ArchiveFormat::from_media_type(&essence)
}

/// The URDF arm an archive body describes (its fields named `archive[...]`).
fn archive_arm(bytes: &[u8], format: ArchiveFormat, choice: &PackageChoice) -> Result<ArmInput, KinematicsError> {
    let files = archive::unpack(bytes, format, "archive")?;
    files.urdf_arm(choice, "archive").map(ArmInput::Urdf)
}

/// Removes a registered arm.
#[utoipa::path(delete, path = "/v1/arms/{name}", tag = "arms", security(("bearer" = [])),
    params(("name" = String, Path, description = "Arm name", example = "cell-1")),
    responses(
        (status = 204, description = "Removed"),
        crate::api::errors::responses::Remove))]
pub async fn delete(State(state): State<AppState>, Path(name): Path<String>) -> Result<StatusCode, ApiError> {
    if builtin(&name).is_some() {
        return Err(ApiError::invalid("name", format!("\"{name}\" is a built-in arm and cannot be removed")));
    }
    if state.arms.delete(&name).await? {
        Ok(StatusCode::NO_CONTENT)
    } else {
        Err(ApiError::not_found(format!("no registered arm called `{name}`")))
    }
}

/// `GET /v1/arms/default`, `GET /v1/arms`, `GET|PUT|DELETE /v1/arms/{name}`.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(default_arm)).routes(routes!(list)).routes(routes!(get_one, put, delete))
}
