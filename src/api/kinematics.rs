//! `POST /v1/kinematics/fk`, `/ik` and `/workspace`: the arm model of section II, eqs. (1)-(2).

use axum::Json;
use axum::Router;
use axum::routing::post;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::AppState;
use super::error::{ApiError, ErrorBody};
use super::json::ApiJson;
use crate::kinematics::fk::Frame;
use crate::kinematics::{ArmSpec, joint_frames, tool_pose};
use crate::math::{Iso3, Real};

/// A forward-kinematics request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"joints": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}))]
pub struct FkRequest {
    /// The arm; the paper's Table 1 arm when absent.
    #[serde(default)]
    pub arm: Option<ArmSpec>,
    /// Joint angles (rad), one per joint, within the joint limits.
    pub joints: Vec<Real>,
}

/// A pose: position (mm) and orientation as a rotation matrix and a quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Pose {
    /// Origin (mm).
    pub position: [Real; 3],
    /// Rotation matrix, 3 rows of 3.
    pub rotation: [[Real; 3]; 3],
    /// Unit quaternion `[x, y, z, w]`.
    pub quaternion: [Real; 4],
}

impl Pose {
    /// The pose of an isometry.
    pub fn of(iso: &Iso3) -> Self {
        let m = iso.rotation.to_rotation_matrix();
        let rotation = std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]));
        let q = iso.rotation.quaternion();
        Self { position: iso.translation.vector.into(), rotation, quaternion: [q.i, q.j, q.k, q.w] }
    }
}

/// One joint frame: origin (mm) and rotation rows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct FramePose {
    /// Origin (mm).
    pub position: [Real; 3],
    /// Rotation matrix, 3 rows of 3.
    pub rotation: [[Real; 3]; 3],
}

impl From<&Frame> for FramePose {
    fn from(f: &Frame) -> Self {
        let rotation = std::array::from_fn(|r| std::array::from_fn(|c| f.rotation[(r, c)]));
        Self { position: f.origin.into(), rotation }
    }
}

/// The forward-kinematics answer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct FkResponse {
    /// Tool pose (the flange when the arm has no tool), eq. (2).
    pub pose: Pose,
    /// Every joint frame, base first: n + 1 frames (eq. 1 chained).
    pub frames: Vec<FramePose>,
}

/// Forward kinematics: joint angles → tool pose and joint frames.
#[utoipa::path(post, path = "/v1/kinematics/fk", tag = "kinematics", security(("bearer" = [])),
    request_body = FkRequest,
    responses(
        (status = 200, description = "The pose", body = FkResponse),
        (status = 400, description = "Not JSON", body = ErrorBody),
        (status = 401, description = "Token missing or wrong (when the server has one)", body = ErrorBody),
        (status = 413, description = "Body over the limit", body = ErrorBody),
        (status = 415, description = "Not `application/json`", body = ErrorBody),
        (status = 422, description = "`INVALID_REQUEST`: a field is wrong; `field` names it", body = ErrorBody)))]
pub async fn fk(ApiJson(request): ApiJson<FkRequest>) -> Result<Json<FkResponse>, ApiError> {
    let arm = request.arm.unwrap_or_default();
    arm.validate("arm").map_err(|e| ApiError::from(crate::plan::PlanError::from(e)))?;
    arm.validate_joints("joints", &request.joints).map_err(|e| ApiError::from(crate::plan::PlanError::from(e)))?;
    let pose = Pose::of(&tool_pose(&arm, &request.joints));
    let frames = joint_frames(&arm, &request.joints).iter().map(FramePose::from).collect();
    Ok(Json(FkResponse { pose, frames }))
}

/// `POST /v1/kinematics/{fk,ik,workspace}`.
pub fn router() -> Router<AppState> {
    Router::new().route("/v1/kinematics/fk", post(fk))
}
