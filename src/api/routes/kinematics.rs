//! `POST /v1/kinematics/fk`, `/ik` and `/workspace`: the arm model of section II, eqs. (1)-(2).

use axum::Json;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use axum::extract::State;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::api::http::json::ApiJson;
use crate::kinematics::ik::numeric::NumericOptions;
use crate::kinematics::robot::arm_input::planning_arm;
use crate::kinematics::robot::cache as robot_cache;
use crate::kinematics::robot::frame::Frame;
use crate::kinematics::workspace::DEFAULT_WORKSPACE_SAMPLES;
use crate::kinematics::{
    ArmInput, ArmSpec, IkMethod, IkResult, KinematicsError, WorkspaceReport, joint_frames, sweep_until, tool_pose,
};
use crate::limits::{MAX_COORDINATE_MM, MAX_WORKSPACE_SAMPLES};
use crate::math::{Iso3, Mat3, Real, UnitQuat, Vec3};
use crate::pipeline::PlanError;

fn invalid(e: KinematicsError) -> ApiError {
    ApiError::from(PlanError::from(e))
}

/// A forward-kinematics request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"joints": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}))]
pub struct FkRequest {
    /// The arm (D-H, URDF, or a built-in or registered name); the paper's Table 1 arm when absent.
    #[serde(default)]
    pub arm: Option<ArmInput>,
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
        crate::api::errors::responses::Pooled))]
pub async fn fk(
    State(state): State<AppState>,
    ApiJson(request): ApiJson<FkRequest>,
) -> Result<Json<FkResponse>, ApiError> {
    let arm = state.arms.resolve(request.arm).await?;
    if let Some(ArmInput::Urdf(urdf)) = &arm {
        // Built (or taken from the cache) off the runtime, outside the pool: FK itself is cheap.
        let urdf = urdf.clone();
        state.off_runtime(move || robot_cache::build_cached(&urdf)).await?.map_err(invalid)?;
    }
    fk_answer(arm.as_ref(), &request.joints).map(Json)
}

/// The answer of `POST /v1/kinematics/fk` for an arm whose registered names are resolved
/// (`eyrie fk` prints the same).
pub fn fk_answer(arm: Option<&ArmInput>, joints: &[Real]) -> Result<FkResponse, ApiError> {
    let arm = match arm {
        Some(ArmInput::Urdf(urdf)) => {
            let robot = robot_cache::build_cached(urdf).map_err(invalid)?;
            robot.validate_joints("joints", joints).map_err(invalid)?;
            let (frames, flange) = robot.chain.frames(joints);
            let frames = frames.iter().map(FramePose::from).collect();
            return Ok(FkResponse { pose: Pose::of(&flange.isometry()), frames });
        }
        other => planning_arm(other).map_err(invalid)?,
    };
    arm.validate_joints("joints", joints).map_err(invalid)?;
    let pose = Pose::of(&tool_pose(&arm, joints));
    let frames = joint_frames(&arm, joints).iter().map(FramePose::from).collect();
    Ok(FkResponse { pose, frames })
}

/// A target pose: position and one of rotation or quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PoseInput {
    /// Tool position (mm), each coordinate within ±100 m.
    pub position: [Real; 3],
    /// Rotation matrix, 3 rows of 3 (orthonormal within 1e-6, determinant +1).
    #[serde(default)]
    pub rotation: Option<[[Real; 3]; 3]>,
    /// Unit quaternion `[x, y, z, w]` (|q| = 1 within 1e-6).
    #[serde(default)]
    pub quaternion: Option<[Real; 4]>,
}

impl PoseInput {
    /// The pose as an isometry, checking every number.
    pub fn isometry(&self) -> Result<Iso3, ApiError> {
        for (k, &p) in self.position.iter().enumerate() {
            if !p.is_finite() || p.abs() > MAX_COORDINATE_MM {
                return Err(ApiError::invalid(
                    format!("pose.position[{k}]"),
                    format!("must be finite within ±{MAX_COORDINATE_MM} mm"),
                ));
            }
        }
        let rotation = match (&self.rotation, &self.quaternion) {
            (Some(_), Some(_)) => return Err(ApiError::invalid("pose", "give `rotation` or `quaternion`, not both")),
            (None, None) => return Err(ApiError::invalid("pose", "needs `rotation` or `quaternion`")),
            (None, Some([x, y, z, w])) => {
                let norm = (x * x + y * y + z * z + w * w).sqrt();
                if !norm.is_finite() || (norm - 1.0).abs() > 1e-6 {
                    return Err(ApiError::invalid(
                        "pose.quaternion",
                        format!("must be a unit quaternion, |q| = {norm}"),
                    ));
                }
                UnitQuat::new_normalize(nalgebra::Quaternion::new(*w, *x, *y, *z))
            }
            (Some(rows), None) => {
                let m = Mat3::from_fn(|r, c| rows[r][c]);
                let off = (m.transpose() * m - Mat3::identity()).abs().max();
                let det = m.determinant();
                if !off.is_finite() || off > 1e-6 {
                    return Err(ApiError::invalid(
                        "pose.rotation",
                        format!("must be a rotation matrix, |RᵀR − I| = {off:.2e}"),
                    ));
                }
                if det <= 0.0 {
                    return Err(ApiError::invalid(
                        "pose.rotation",
                        format!("must be a rotation matrix, this is a reflection (det R = {det:.6})"),
                    ));
                }
                UnitQuat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m))
            }
        };
        Ok(Iso3::from_parts(Vec3::from(self.position).into(), rotation))
    }
}

/// An inverse-kinematics request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"pose": {"position": [0.0, -174.0, 530.0], "quaternion": [std::f64::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f64::consts::FRAC_1_SQRT_2]}}))]
pub struct IkRequest {
    /// The arm (D-H, URDF, or a built-in or registered name); the paper's Table 1 arm when
    /// absent. A URDF arm is solved numerically for its flange (the tip link).
    #[serde(default)]
    pub arm: Option<ArmInput>,
    /// The tool pose to reach.
    pub pose: PoseInput,
    /// Joint angles (rad) that order the solutions (nearest first) and start the numeric search.
    #[serde(default)]
    pub seed: Option<Vec<Real>>,
    /// `auto` (default), `analytic` or `numeric`.
    #[serde(default)]
    pub method: IkMethod,
    /// `nearest` (default): per branch, the `±2π` variant nearest the seed; `all`: every
    /// variant inside the joint limits, nearest the seed first (at most 512).
    #[serde(default)]
    pub variants: crate::kinematics::ik::IkVariants,
}

fn method_is_closed_form(method: IkMethod) -> bool {
    method != IkMethod::Numeric
}

/// Inverse kinematics: a tool pose → every joint solution within the limits.
#[utoipa::path(post, path = "/v1/kinematics/ik", tag = "kinematics", security(("bearer" = [])),
    request_body = IkRequest,
    responses(
        (status = 200, description = "The solutions, nearest the seed first", body = IkResult),
        crate::api::errors::responses::PooledIk))]
pub async fn ik(
    State(state): State<AppState>,
    ApiJson(request): ApiJson<IkRequest>,
) -> Result<Json<IkResult>, ApiError> {
    let target = request.pose.isometry()?;
    let arm = state.arms.resolve(request.arm).await?;
    if let Some(ArmInput::Urdf(urdf)) = &arm {
        // A bad arm is refused before the pool; the numeric search then runs on the cached model.
        let urdf = urdf.clone();
        state.off_runtime(move || robot_cache::build_cached(&urdf)).await?.map_err(invalid)?;
    }
    // The closed form takes microseconds (at most 512 variants): it answers at once instead of
    // queueing behind long plans; only URDF robots and the numeric search go to the pool.
    let closed_form = match &arm {
        Some(ArmInput::Urdf(_)) => false,
        other => {
            let dh = planning_arm(other.as_ref()).map_err(invalid)?;
            method_is_closed_form(request.method) && crate::kinematics::ik::analytic::AnalyticIk::new(&dh).is_ok()
        }
    };
    let ask = IkAsk { seed: request.seed, method: request.method, variants: request.variants };
    let solve = move || ik_answer(arm.as_ref(), &target, &ask, &NumericOptions::default());
    let answer = if closed_form { solve() } else { state.on_pool(solve).await? };
    answer.map(Json)
}

/// What an IK request asks besides the arm and the pose.
#[derive(Debug, Clone, PartialEq)]
pub struct IkAsk {
    /// Joint angles (rad) that order the solutions and start the numeric search.
    pub seed: Option<Vec<Real>>,
    /// The solver.
    pub method: IkMethod,
    /// Nearest variant per branch, or every variant.
    pub variants: crate::kinematics::ik::IkVariants,
}

/// The answer of `POST /v1/kinematics/ik` for an arm whose registered names are resolved, with
/// the numeric solver's options (the API uses the defaults); `eyrie ik` prints the same. A pose
/// without a solution is `NO_IK_SOLUTION`.
pub fn ik_answer(
    arm: Option<&ArmInput>,
    target: &Iso3,
    ask: &IkAsk,
    numeric: &NumericOptions,
) -> Result<IkResult, ApiError> {
    let seed = ask.seed.as_deref();
    let result = match arm {
        Some(ArmInput::Urdf(urdf)) => robot_cache::build_cached(urdf)
            .and_then(|robot| crate::kinematics::ik::robot::solve_robot(&robot, target, seed, ask.method))
            .map_err(invalid)?,
        other => {
            let arm = planning_arm(other).map_err(invalid)?;
            let mut result =
                crate::kinematics::ik::solve_with(&arm, target, seed, ask.method, numeric).map_err(invalid)?;
            if ask.variants == crate::kinematics::ik::IkVariants::All {
                crate::kinematics::ik::expand_variants(&mut result, &arm, seed);
            }
            result
        }
    };
    if let (true, Some(why)) = (result.solutions.is_empty(), &result.unreachable) {
        return Err(ApiError::from(PlanError::NoIkSolution {
            endpoint: "pose",
            message: why.message.clone(),
            details: serde_json::json!({ "reason": why.code, "numbers": why.details }),
        }));
    }
    Ok(result)
}

/// A workspace sweep request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"samples": 30000, "seed": 0, "point": [350.0, 360.0, 630.0]}))]
pub struct WorkspaceRequest {
    /// The arm; the paper's Table 1 arm when absent.
    #[serde(default)]
    pub arm: Option<ArmSpec>,
    /// Configurations to sample, 1 to 1,000,000 (default 30,000, the paper's).
    #[serde(default)]
    #[schema(minimum = 1, maximum = 1_000_000)]
    pub samples: Option<usize>,
    /// RNG seed (default 0).
    #[serde(default)]
    pub seed: u64,
    /// A point (mm) to judge against the reach.
    #[serde(default)]
    pub point: Option<[Real; 3]>,
}

/// Monte Carlo workspace sweep (the paper's section II figure): reach and bounding box.
#[utoipa::path(post, path = "/v1/kinematics/workspace", tag = "kinematics", security(("bearer" = [])),
    request_body = WorkspaceRequest,
    responses(
        (status = 200, description = "The sweep", body = WorkspaceReport),
        crate::api::errors::responses::Pooled))]
pub async fn workspace(
    State(state): State<AppState>,
    ApiJson(request): ApiJson<WorkspaceRequest>,
) -> Result<Json<WorkspaceReport>, ApiError> {
    let arm = workspace_arm(&request)?;
    let (samples, seed, point) = (request.samples.unwrap_or(DEFAULT_WORKSPACE_SAMPLES), request.seed, request.point);
    // Checked before the pool, so a full pool never hides a bad request.
    if !(1..=MAX_WORKSPACE_SAMPLES).contains(&samples) {
        return Err(ApiError::invalid(
            "samples",
            format!("must be between 1 and {MAX_WORKSPACE_SAMPLES}, got {samples}"),
        ));
    }
    let report = state.on_pool_with(move |cancel| sweep_until(&arm, samples, seed, point, cancel)).await?;
    // `None` means the flag was raised: the deadline passed (or the client left) first.
    let deadline_ms = state.config.default_deadline_ms.min(state.config.max_deadline_ms);
    report.map_err(invalid)?.map(Json).ok_or_else(|| ApiError::timed_out(deadline_ms))
}

/// The arm of a workspace request (the paper's when absent), validated with the request's
/// point; `eyrie workspace` checks the same.
pub fn workspace_arm(request: &WorkspaceRequest) -> Result<ArmSpec, ApiError> {
    let arm = request.arm.clone().unwrap_or_default();
    arm.validate("arm").map_err(invalid)?;
    if let Some(p) = request.point
        && let Some(k) = (0..3).find(|&k| !p[k].is_finite() || p[k].abs() > MAX_COORDINATE_MM)
    {
        return Err(ApiError::invalid(format!("point[{k}]"), format!("must be finite within ±{MAX_COORDINATE_MM} mm")));
    }
    Ok(arm)
}

/// `POST /v1/kinematics/{fk,ik,workspace}`.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(fk)).routes(routes!(ik)).routes(routes!(workspace))
}
