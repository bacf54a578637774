//! The committed `openapi/openapi.json` is what the code generates, and it documents every
//! route, error code and limit. Regenerate with `EYRIE_WRITE_OPENAPI=1 cargo test --test api_openapi`.

use std::path::PathBuf;

use eyrie::api::openapi::{document, document_text, limit_table};
use eyrie::error_code::ErrorCode;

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
    assert_eq!(codes.len(), 15);
    assert!(codes.iter().any(|c| c == ErrorCode::PayloadTooLarge.as_str()));
    for (name, value, _) in limit_table() {
        assert_eq!(doc["info"]["x-limits"][name], value, "{name}");
    }
    let plan = &doc["components"]["schemas"]["PlanRequest"]["properties"];
    assert_eq!(plan["waypoints"]["maximum"], serde_json::json!(eyrie::limits::MAX_WAYPOINTS));
    assert_eq!(plan["obstacles"]["maxItems"], serde_json::json!(eyrie::limits::MAX_OBSTACLES));
    assert!(doc["components"]["securitySchemes"]["bearer"].is_object());
}
