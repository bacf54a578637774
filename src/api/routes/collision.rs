//! `POST /v1/collision`: an arm among obstacles and/or a MoveIt planning scene, checked at up
//! to 10,000 joint configurations: free or not, the smallest distance, the closest pair.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use axum::Json;
use axum::extract::State;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::api::AppState;
use crate::api::errors::api_error::ApiError;
use crate::api::http::json::ApiJson;
use crate::collision::model::{CollisionModel, Contact};
use crate::geometry::Obstacle;
use crate::kinematics::resolved::RobotForm;
use crate::kinematics::{ArmInput, Robot};
use crate::limits::MAX_COORDINATE_MM;
use crate::math::Real;
use crate::pipeline::PlanError;
use crate::pipeline::obstacles::{World, resolve_for};

/// Most configurations one request may check.
pub const MAX_CONFIGURATIONS: usize = 10_000;

/// What to check: an arm, its obstacles, and joint configurations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"obstacles": [{"id": "table", "shape": "box", "size": [800.0, 800.0, 40.0],
    "pose": {"position": [0.0, 0.0, -30.0]}}], "configurations": [[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]]}))]
pub struct CollisionRequest {
    /// The arm: a D-H arm, a URDF arm (its link geometry; self-collision of its checked link
    /// pairs included), or the name of a built-in or registered arm; the paper's Table 1 arm
    /// when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<ArmInput>,
    /// Obstacles, as in a plan request.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacles: Option<Vec<Obstacle>>,
    /// A MoveIt `PlanningScene` as JSON; its collision objects follow `obstacles`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Object>)]
    pub planning_scene: Option<serde_json::Value>,
    /// Distance to keep from every obstacle (mm), default 0.
    #[serde(default)]
    pub clearance: Real,
    /// Joint configurations (rad), 1 to 10,000.
    pub configurations: Vec<Vec<Real>>,
}

/// The closest pair of one configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ClosestPair {
    /// The link (its index among the arm's links, as in errors; `link_name` names it).
    pub link: usize,
    /// The obstacle's index (request `obstacles`, then the planning scene's objects), for a
    /// link–obstacle pair.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle: Option<usize>,
    /// The obstacle's `id`, when it has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacle_id: Option<String>,
    /// The other link capsule, for a link–link pair.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub other_link: Option<usize>,
    /// The link's name: the URDF's, or `link_k` / `tool` for a D-H arm.
    pub link_name: String,
    /// The other link's name, for a link–link pair.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub other_link_name: Option<String>,
}

/// The verdict for one configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct CollisionVerdict {
    /// True when every link keeps more than the clearance from every obstacle.
    pub collision_free: bool,
    /// Smallest signed distance, less the clearance (mm, negative: the depth); `null` with
    /// nothing to hit.
    pub distance_mm: Option<Real>,
    /// The pair at that distance; `null` with nothing to hit.
    pub closest: Option<ClosestPair>,
}

/// One verdict per configuration, in order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct CollisionResponse {
    /// The verdicts.
    pub results: Vec<CollisionVerdict>,
    /// Fields of `planning_scene` that were accepted but not used.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub ignored: Vec<String>,
}

fn verdict(world: &World, model: &CollisionModel, contact: Option<Contact>) -> CollisionVerdict {
    let Some(c) = contact else { return CollisionVerdict { collision_free: true, distance_mm: None, closest: None } };
    let pair = match c {
        Contact::Sphere { link, sphere: index, .. } | Contact::Obstacle { link, obstacle: index, .. } => ClosestPair {
            link,
            obstacle: Some(index),
            obstacle_id: world.solids.id(index).map(str::to_owned),
            other_link: None,
            link_name: model.link_name(link),
            other_link_name: None,
        },
        Contact::SelfCollision { link, other, .. } => ClosestPair {
            link,
            obstacle: None,
            obstacle_id: None,
            other_link: Some(other),
            link_name: model.link_name(link),
            other_link_name: Some(model.link_name(other)),
        },
    };
    CollisionVerdict { collision_free: c.distance() > 0.0, distance_mm: Some(c.distance()), closest: Some(pair) }
}

/// A collision request after validation: the world, the arm's collision model and the
/// configurations, ready to be checked.
pub struct Prepared {
    world: World,
    model: CollisionModel,
    configurations: Vec<Vec<Real>>,
}

/// Validates `request` and builds what the check needs (a URDF arm's model included): every
/// refusal happens here, before any configuration is checked.
pub fn prepare(request: CollisionRequest) -> Result<Prepared, PlanError> {
    let robot = Robot::resolve(request.arm.as_ref())?;
    let n = request.configurations.len();
    if !(1..=MAX_CONFIGURATIONS).contains(&n) {
        return Err(PlanError::invalid(
            "configurations",
            format!("must hold 1 to {MAX_CONFIGURATIONS} configurations, got {n}"),
        ));
    }
    for (i, q) in request.configurations.iter().enumerate() {
        robot.validate_joints(&format!("configurations[{i}]"), q)?;
    }
    if !request.clearance.is_finite() || !(0.0..=MAX_COORDINATE_MM).contains(&request.clearance) {
        return Err(PlanError::invalid("clearance", format!("must be between 0 and {MAX_COORDINATE_MM} mm")));
    }
    let mut world =
        resolve_for(request.obstacles.as_deref().unwrap_or_default(), request.planning_scene.as_ref(), Some(&robot))?;
    let robot = crate::pipeline::scene_arm::apply_scene(robot, &world.robot, &mut world.ignored)?;
    let model = match robot.form() {
        RobotForm::Urdf(m) => CollisionModel::from_robot(m, &world.spheres, request.clearance, true),
        // As arm-mode planning checks a D-H arm: its tool geometry and self pairs too.
        RobotForm::Dh(arm) => CollisionModel::for_arm(arm, &world.spheres, request.clearance, true),
    }
    .with_solids(world.solids.clone());
    Ok(Prepared { world, model, configurations: request.configurations })
}

/// Checks every configuration of `prepared` in order; `None` once `cancel` is raised (looked
/// at before each configuration), so a request given up stops within one configuration.
pub fn run(prepared: &Prepared, cancel: &AtomicBool) -> Option<CollisionResponse> {
    let Prepared { world, model, configurations } = prepared;
    let mut results = Vec::with_capacity(configurations.len());
    for q in configurations {
        if cancel.load(Ordering::Relaxed) {
            return None;
        }
        results.push(verdict(world, model, model.closest_contact(q)));
    }
    Some(CollisionResponse { results, ignored: world.ignored.clone() })
}

/// Checks every configuration of `request` (the work of the endpoint, in one call).
pub fn check(request: &CollisionRequest) -> Result<CollisionResponse, PlanError> {
    let prepared = prepare(request.clone())?;
    Ok(run(&prepared, &AtomicBool::new(false)).expect("an unraised flag never stops the check"))
}

/// Checks joint configurations of an arm against obstacles and/or a MoveIt planning scene.
#[utoipa::path(post, path = "/v1/collision", tag = "kinematics", security(("bearer" = [])),
    request_body = CollisionRequest,
    responses(
        (status = 200, description = "One verdict per configuration", body = CollisionResponse),
        crate::api::errors::responses::Pooled))]
pub async fn collision(
    State(state): State<AppState>,
    ApiJson(mut request): ApiJson<CollisionRequest>,
) -> Result<Json<CollisionResponse>, ApiError> {
    request.arm = state.arms.resolve(request.arm.take()).await?;
    // Validated off the runtime and outside the pool: a bad request is a 422 even when the
    // pool is full. Checked on the pool, stopping when the answer is given up.
    let prepared = Arc::new(state.off_runtime(move || prepare(request)).await??);
    let answer = state.on_pool_with(move |cancel| run(&prepared, cancel)).await?;
    let deadline_ms = state.config.default_deadline_ms.min(state.config.max_deadline_ms);
    answer.map(Json).ok_or_else(|| ApiError::timed_out(deadline_ms))
}

/// `POST /v1/collision`.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(collision))
}
