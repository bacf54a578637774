//! The committed `openapi/openapi.json` is what the code generates, and it documents every
//! route, error code and limit; the router and the document have the same routes, and the
//! schemas state the lengths, bounds and alternatives the validators enforce.
//! Regenerate with `EYRIE_WRITE_OPENAPI=1 cargo test --test api_openapi`.

mod api_support;

use std::path::PathBuf;

use axum::http::{Method, StatusCode};
use eyrie::api::openapi::{document, document_text, limit_table};
use eyrie::error_code::ErrorCode;
use serde_json::{Value, json};

use api_support::{app_with, config, send_raw};

fn committed_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("openapi").join("openapi.json")
}

#[test]
fn the_committed_document_is_the_generated_one() {
    let generated = document_text();
    let path = committed_path();
    if std::env::var_os("EYRIE_WRITE_OPENAPI").is_some() {
        std::fs::create_dir_all(path.parent().expect("has a parent")).expect("openapi/ can be made");
        std::fs::write(&path, &generated).expect("openapi/openapi.json can be written");
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "openapi/openapi.json is stale; regenerate it with `EYRIE_WRITE_OPENAPI=1 cargo test --test api_openapi`"
    );
}

#[test]
fn every_route_error_code_and_limit_is_documented() {
    let doc = document();
    let routes = [
        ("/v1/plan", "post"),
        ("/v1/plan/batch", "post"),
        ("/v1/jobs", "post"),
        ("/v1/jobs", "get"),
        ("/v1/jobs/{id}", "get"),
        ("/v1/jobs/{id}", "delete"),
        ("/v1/jobs/{id}/events", "get"),
        ("/v1/kinematics/fk", "post"),
        ("/v1/kinematics/ik", "post"),
        ("/v1/kinematics/workspace", "post"),
        ("/v1/benchmarks", "post"),
        ("/v1/arms/default", "get"),
        ("/v1/scenarios", "get"),
        ("/v1/scenarios/{name}", "get"),
        ("/healthz", "get"),
        ("/readyz", "get"),
        ("/metrics", "get"),
        ("/openapi.json", "get"),
    ];
    for (path, method) in routes {
        assert!(doc["paths"][path][method].is_object(), "{method} {path} is missing");
        if path.starts_with("/v1/") {
            assert!(doc["paths"][path][method]["responses"]["401"].is_object(), "{method} {path} lacks its 401");
        }
    }
    let codes = doc["components"]["schemas"]["ErrorCode"]["enum"].as_array().expect("ErrorCode enum");
    assert_eq!(codes.len(), 17);
    assert!(codes.iter().any(|c| c == ErrorCode::PayloadTooLarge.as_str()));
    for (name, value, _) in limit_table() {
        assert_eq!(doc["info"]["x-limits"][name], value, "{name}");
    }
    let plan = &doc["components"]["schemas"]["PlanRequest"]["properties"];
    assert_eq!(plan["waypoints"]["maximum"], serde_json::json!(eyrie::limits::MAX_WAYPOINTS));
    assert_eq!(plan["obstacles"]["maxItems"], serde_json::json!(eyrie::limits::MAX_OBSTACLES));
    assert!(doc["components"]["securitySchemes"]["bearer"].is_object());
}

/// Every operation of the document, as `(path, method)`.
fn operations(doc: &Value) -> Vec<(String, String)> {
    let mut ops = Vec::new();
    for (path, item) in doc["paths"].as_object().expect("paths") {
        for method in item.as_object().expect("path item").keys() {
            if ["get", "put", "post", "delete", "patch"].contains(&method.as_str()) {
                ops.push((path.clone(), method.clone()));
            }
        }
    }
    ops
}

#[tokio::test]
async fn every_documented_operation_is_routed() {
    let (_, app) = app_with(config(1, 4));
    let ops = operations(document());
    assert!(ops.len() >= 26, "{} operations", ops.len());
    for (path, method) in ops {
        let uri = path
            .replace("{id}", "00000000-0000-4000-8000-000000000000")
            .replace("{figure}", "path.svg")
            .replace("{name}", if path.starts_with("/v1/scenarios") { "paper/one" } else { "no-such-arm" });
        let method: Method = method.to_uppercase().parse().expect("an HTTP method");
        // An unknown field: every body is refused before any work starts.
        let answer = send_raw(&app, method.clone(), &uri, Some("application/json"), br#"{"probe": 1}"#.to_vec()).await;
        let fell_through = answer.body["error"]["message"].as_str().is_some_and(|m| m.starts_with("no route for"));
        assert!(!fell_through, "{method} {uri} is documented but not routed: {}", answer.text);
        assert_ne!(answer.status, StatusCode::METHOD_NOT_ALLOWED, "{method} {uri} is documented but not routed");
    }
}

/// The router is built from `routes!` lists only, so a route outside them would be missing from
/// the document: no resource file may add one with axum's own `route`/`nest`, and every
/// `#[utoipa::path]` handler must be in a list (the document has one operation per handler).
#[test]
fn every_routed_handler_is_documented() {
    let mut dirs = vec![PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src").join("api")];
    let mut files = Vec::new();
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).expect("src/api") {
            let path = entry.expect("an entry").path();
            if path.is_dir() { dirs.push(path) } else { files.push(path) }
        }
    }
    let mut handlers = 0;
    for path in files {
        let text = std::fs::read_to_string(&path).expect("readable").replace("OpenApiRouter::new()", "");
        for bypass in [".route(\"", ".route_service(", ".nest(", ".nest_service(", "Router::new()"] {
            assert!(!text.contains(bypass), "{} adds a route outside the document with `{bypass}`", path.display());
        }
        handlers += text.matches("#[utoipa::path(").count();
    }
    assert_eq!(operations(document()).len(), handlers, "a `#[utoipa::path]` handler is missing from `routes!`");
}

#[test]
fn the_schemas_state_lengths_bounds_and_alternatives() {
    let doc = document();
    let s = &doc["components"]["schemas"];
    let fixed = |v: &Value, n: usize| v["minItems"] == json!(n) && v["maxItems"] == json!(n);
    assert!(fixed(&s["Endpoint"]["properties"]["position"], 3));
    assert!(fixed(&s["Endpoint"]["properties"]["quaternion"], 4));
    assert!(fixed(&s["PoseInput"]["properties"]["rotation"], 3));
    assert!(fixed(&s["PoseInput"]["properties"]["rotation"]["items"], 3));
    assert!(fixed(&s["ShapePose"]["properties"]["quaternion"], 4));
    assert_eq!(s["Endpoint"]["properties"]["position"]["items"]["maximum"], json!(eyrie::limits::MAX_COORDINATE_MM));
    let joints = &s["FkRequest"]["properties"]["joints"];
    assert_eq!(
        (&joints["minItems"], &joints["maxItems"]),
        (&json!(1), &json!(eyrie::kinematics::robot::arm::MAX_JOINTS))
    );
    assert_eq!(s["BenchSpec"]["properties"]["waypoints"]["minimum"], json!(1));
    assert_eq!(s["BenchSpec"]["properties"]["runs"]["maximum"], json!(eyrie::limits::MAX_BENCH_RUNS));
    assert_eq!(s["PlanRequest"]["properties"]["seed"]["maximum"], json!(u64::MAX));
    // Alternatives: an obstacle is one of six shapes, an endpoint a position or joints, a plan
    // a scenario or start + goal.
    assert_eq!(s["Obstacle"]["oneOf"].as_array().map(Vec::len), Some(6));
    assert_eq!(s["Endpoint"]["oneOf"].as_array().map(Vec::len), Some(2));
    assert_eq!(s["PlanRequest"]["anyOf"][1]["required"], json!(["start", "goal"]));
    assert_eq!(s["ArmInput"]["oneOf"].as_array().map(Vec::len), Some(3));
    let scenarios = s["PlanRequest"]["properties"]["scenario"]["enum"].as_array().expect("scenario names");
    assert!(scenarios.contains(&json!("paper/four")));
    let offset = doc["paths"]["/v1/jobs"]["get"]["parameters"]
        .as_array()
        .and_then(|p| p.iter().find(|p| p["name"] == "offset"))
        .expect("offset");
    assert_eq!(offset["schema"]["maximum"], json!(u64::MAX));
}

#[test]
fn error_responses_have_one_wording_per_status() {
    let doc = document();
    let mut wording: std::collections::BTreeMap<String, Vec<String>> = Default::default();
    for (path, method) in operations(doc) {
        for (status, response) in doc["paths"][&path][&method]["responses"].as_object().expect("responses") {
            if status.starts_with('4') || status.starts_with('5') {
                let text = response["description"].as_str().unwrap_or("").to_owned();
                if response["content"]["application/json"]["schema"]["$ref"] == json!("#/components/schemas/ErrorBody")
                {
                    // Each code has one wording under a status: every description of a status is
                    // made of the same `CODE: wording` parts.
                    wording.entry(status.clone()).or_default().extend(text.split("; ").map(str::to_owned));
                }
            }
        }
    }
    for (status, parts) in wording {
        let mut by_code: std::collections::BTreeMap<&str, &str> = Default::default();
        for part in &parts {
            let code = part.split(':').next().unwrap_or("");
            let previous = by_code.insert(code, part);
            assert!(previous.is_none_or(|p| p == part), "{status}: two wordings for {code}");
        }
    }
    let plan = &doc["paths"]["/v1/plan"]["post"]["responses"];
    assert!(plan["429"]["headers"]["Retry-After"].is_object());
    for code in ["PLANNING_FAILED", "START_IN_COLLISION", "INVALID_REQUEST"] {
        assert!(plan["422"]["description"].as_str().is_some_and(|d| d.contains(code)), "{code}");
    }
}
