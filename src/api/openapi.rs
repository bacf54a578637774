//! The OpenAPI document, derived with utoipa, served at `/openapi.json` and committed at
//! `openapi/openapi.json` (regenerate with `EYRIE_WRITE_OPENAPI=1 cargo test --test api openapi::`
//! or `eyrie serve --print-openapi > openapi/openapi.json`).

use std::sync::OnceLock;

use axum::http::header;
use axum::response::IntoResponse;
use serde_json::{Value, json};
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
use utoipa::{Modify, OpenApi};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::AppState;
use super::http::state;
use super::routes::{collision, jobs};
use crate::limits;

struct BearerToken;

impl Modify for BearerToken {
    fn modify(&self, openapi: &mut utoipa::openapi::OpenApi) {
        let scheme = HttpBuilder::new()
            .scheme(HttpAuthScheme::Bearer)
            .description(Some("Required on every `/v1` route when the server runs with `EYRIE_API_TOKEN`."))
            .build();
        openapi
            .components
            .get_or_insert_with(Default::default)
            .add_security_scheme("bearer", SecurityScheme::Http(scheme));
    }
}

/// The document's frame: info, shared schemas, security and tags; the paths come from the
/// routers ([`super::routes::resources`] and this file's own).
#[derive(OpenApi)]
#[openapi(
    info(title = "Eyrie", description = "Motion planning for 6-axis arms over HTTP. All lengths mm, angles rad, times s."),
    components(schemas(crate::error_code::ErrorCode, crate::error_code::ErrorDetail, super::ErrorBody, crate::jobs::JobView)),
    modifiers(&BearerToken),
    tags(
        (name = "plan", description = "Synchronous planning"),
        (name = "jobs", description = "Planning as jobs: progress, events, cancel"),
        (name = "kinematics", description = "Forward and inverse kinematics, workspace"),
        (name = "scenarios", description = "Built-in presets"),
        (name = "arms", description = "Built-in and registered arms: D-H or URDF"),
        (name = "viewer", description = "The browser viewer: static pages and their scripts, no token"),
        (name = "operations", description = "Health, readiness, metrics, this document")),
)]
pub struct ApiDoc;

/// Every limit a request meets, as `(name, value, what it bounds)`.
pub fn limit_table() -> Vec<(&'static str, Value, &'static str)> {
    vec![
        (
            "max_body_bytes",
            json!(state::DEFAULT_MAX_BODY_BYTES),
            "request body (bytes), default; `EYRIE_MAX_BODY_BYTES`",
        ),
        ("max_deadline_ms", json!(state::DEFAULT_MAX_DEADLINE_MS), "`deadline_ms`, default; `EYRIE_MAX_DEADLINE_MS`"),
        ("default_deadline_ms", json!(state::DEFAULT_DEADLINE_MS), "deadline of `POST /v1/plan` without one"),
        ("max_waypoints", json!(limits::MAX_WAYPOINTS), "`waypoints`"),
        ("max_population", json!(limits::MAX_POPULATION), "`population`"),
        ("max_iterations", json!(limits::MAX_ITERATIONS), "`iterations`"),
        ("max_evaluations", json!(limits::MAX_EVALUATIONS), "population × iterations of one plan"),
        ("max_obstacles", json!(limits::MAX_OBSTACLES), "`obstacles` items"),
        ("max_coordinate_mm", json!(limits::MAX_COORDINATE_MM), "magnitude of any coordinate or radius (mm)"),
        ("min_dt", json!(limits::MIN_DT), "`dt` (s)"),
        ("max_dt", json!(limits::MAX_DT), "`dt` (s)"),
        ("max_trajectory_points", json!(limits::MAX_TRAJECTORY_POINTS), "trajectory samples"),
        ("max_batch", json!(limits::MAX_BATCH), "`requests` of `POST /v1/plan/batch`"),
        ("max_workspace_samples", json!(limits::MAX_WORKSPACE_SAMPLES), "`samples` of a workspace sweep"),
        ("max_bench_runs", json!(limits::MAX_BENCH_RUNS), "`runs` of a benchmark"),
        ("max_mbm_problems", json!(limits::MAX_MBM_PROBLEMS), "`problems` of a MotionBenchMaker benchmark"),
        ("max_joints", json!(crate::kinematics::robot::arm::MAX_JOINTS), "rows of an arm's `dh`"),
        ("max_page", json!(jobs::MAX_PAGE), "`limit` of `GET /v1/jobs`"),
    ]
}

fn set(doc: &mut Value, pointer: &str, key: &str, value: Value) {
    if let Some(Value::Object(map)) = doc.pointer_mut(pointer) {
        map.insert(key.to_owned(), value);
    }
}

/// Writes the limits into the schemas (so clients and fuzzers see them) and into the info.
fn add_limits(doc: &mut Value) {
    let plan = "/components/schemas/PlanRequest/properties";
    let rows = [
        ("waypoints", "minimum", json!(1)),
        ("waypoints", "maximum", json!(limits::MAX_WAYPOINTS)),
        ("population", "minimum", json!(crate::pipeline::validate::MIN_POPULATION)),
        ("population", "maximum", json!(limits::MAX_POPULATION)),
        ("iterations", "minimum", json!(1)),
        ("iterations", "maximum", json!(limits::MAX_ITERATIONS)),
        ("obstacles", "maxItems", json!(limits::MAX_OBSTACLES)),
        ("deadline_ms", "minimum", json!(1)),
        ("deadline_ms", "maximum", json!(state::DEFAULT_MAX_DEADLINE_MS)),
        ("dt", "minimum", json!(limits::MIN_DT)),
        ("dt", "maximum", json!(limits::MAX_DT)),
        ("velocity_scaling", "exclusiveMinimum", json!(0)),
        ("velocity_scaling", "maximum", json!(1)),
        ("acceleration_scaling", "exclusiveMinimum", json!(0)),
        ("acceleration_scaling", "maximum", json!(1)),
        ("clearance", "minimum", json!(0)),
        ("clearance", "maximum", json!(limits::MAX_COORDINATE_MM)),
        ("segments", "minItems", json!(1)),
        ("segments", "maxItems", json!(crate::pipeline::segment::MAX_SEGMENTS)),
    ];
    for (field, key, value) in rows {
        set(doc, &format!("{plan}/{field}"), key, value);
    }
    let radius = "/components/schemas/Segment/properties/blend_radius";
    set(doc, radius, "minimum", json!(0));
    set(doc, radius, "maximum", json!(crate::pipeline::segment::MAX_BLEND_RADIUS));
    // Batch items are checked one by one: a malformed item gets its own 422 entry, so any
    // JSON value is accepted in the array.
    let any_item = json!({ "anyOf": [
        { "$ref": "#/components/schemas/PlanRequest" },
        { "description": "Anything else is answered by a 422 entry of its own in `results`." }
    ] });
    set(doc, "/components/schemas/BatchRequest/properties/requests", "items", any_item);
    // Seeds are u64: the whole range is accepted, beyond int64's.
    for schema in ["PlanRequest", "BenchSpec", "WorkspaceRequest", "MbmSpec"] {
        let seed = format!("/components/schemas/{schema}/properties/seed");
        set(doc, &seed, "format", json!("uint64"));
        set(doc, &seed, "maximum", json!(u64::MAX));
    }
    // `details` is any JSON value, `null` included (serde_json::Value).
    set(
        doc,
        "/components/schemas/Warning/properties",
        "details",
        json!({ "description": "The numbers, machine-readable (any JSON value)." }),
    );
    set(
        doc,
        "/components/schemas/CollisionRequest/properties/configurations",
        "maxItems",
        json!(collision::MAX_CONFIGURATIONS),
    );
    set(doc, "/components/schemas/CollisionRequest/properties/configurations", "minItems", json!(1));
    set(doc, "/components/schemas/CollisionRequest/properties/obstacles", "maxItems", json!(limits::MAX_OBSTACLES));
    set(doc, "/components/schemas/MbmSpec/properties/problems", "minItems", json!(1));
    set(doc, "/components/schemas/MbmSpec/properties/problems", "maxItems", json!(limits::MAX_MBM_PROBLEMS));
    set(doc, "/components/schemas/Sphere/properties/radius", "exclusiveMinimum", json!(0));
    set(doc, "/components/schemas/Sphere/properties/radius", "maximum", json!(limits::MAX_COORDINATE_MM));
    let mut text = String::from("\n\n## Limits\n\n| limit | value | bounds |\n| --- | --- | --- |\n");
    let mut table = serde_json::Map::new();
    for (name, value, what) in limit_table() {
        text.push_str(&format!("| `{name}` | {value} | {what} |\n"));
        table.insert(name.to_owned(), value);
    }
    if let Some(Value::String(description)) = doc.pointer_mut("/info/description") {
        description.push_str(&text);
    }
    set(doc, "/info", "x-limits", Value::Object(table));
}

/// axum writes a catch-all segment `{*name}`; OpenAPI writes `{name}`.
fn catch_all_names(doc: &mut Value) {
    if let Some(Value::Object(paths)) = doc.get_mut("paths") {
        let renamed: serde_json::Map<String, Value> =
            std::mem::take(paths).into_iter().map(|(k, v)| (k.replace("{*", "{"), v)).collect();
        *paths = renamed;
    }
}

/// The document as JSON, limits included.
pub fn document() -> &'static Value {
    static DOC: OnceLock<Value> = OnceLock::new();
    DOC.get_or_init(|| {
        let (_, api) = OpenApiRouter::with_openapi(ApiDoc::openapi())
            .merge(super::routes::resources())
            .merge(router())
            .split_for_parts();
        let mut doc = serde_json::to_value(api).unwrap_or(Value::Null);
        catch_all_names(&mut doc);
        add_limits(&mut doc);
        super::openapi_exact::make_exact(&mut doc);
        doc
    })
}

/// The document as pretty JSON with a final newline, as committed at `openapi/openapi.json`.
pub fn document_text() -> String {
    let mut text = serde_json::to_string_pretty(document()).unwrap_or_default();
    text.push('\n');
    text
}

/// This document.
#[utoipa::path(get, path = "/openapi.json", tag = "operations",
    responses((status = 200, description = "The OpenAPI document", content_type = "application/json", body = Object)))]
pub async fn openapi_json() -> impl IntoResponse {
    ([(header::CONTENT_TYPE, "application/json")], document_text())
}

/// `GET /openapi.json`.
pub fn router() -> OpenApiRouter<AppState> {
    OpenApiRouter::new().routes(routes!(openapi_json))
}
