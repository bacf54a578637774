//! Issue 15's remaining findings: a benchmark job honours the server's maximum deadline and its
//! own `deadline_ms`, and a workspace sweep whose answer was given up stops.

use crate::api_support;

use std::time::Duration;

use axum::http::StatusCode;
use eyrie::api::ServiceConfig;
use serde_json::json;

use api_support::{app_with, config, post, wait_busy, wait_finished};

/// A bench of 100 runs × 50 × 200 on the hardest scenario: seconds of work.
fn heavy_bench() -> serde_json::Value {
    json!({ "scenarios": ["paper/four"], "algorithms": ["igeo"], "runs": 100, "population": 50, "iterations": 200 })
}

#[tokio::test]
async fn a_benchmark_without_a_deadline_stops_at_the_servers_maximum() {
    let (_, app) = app_with(ServiceConfig { max_deadline_ms: 50, ..config(1, 4) });
    let answer = post(&app, "/v1/benchmarks", &heavy_bench()).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
    let job = wait_finished(&app, answer.body["id"].as_str().expect("id"), Duration::from_secs(30)).await;
    assert_eq!((job["status"].as_str(), job["error"]["code"].as_str()), (Some("failed"), Some("TIMED_OUT")), "{job}");
    assert_eq!(job["error"]["details"]["deadline_ms"], json!(50), "{job}");
}

#[tokio::test]
async fn a_benchmark_honours_its_own_deadline_and_refuses_one_above_the_maximum() {
    let (_, app) = app_with(ServiceConfig { max_deadline_ms: 60_000, ..config(1, 4) });
    let mut spec = heavy_bench();
    spec["deadline_ms"] = json!(20);
    let answer = post(&app, "/v1/benchmarks", &spec).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
    let job = wait_finished(&app, answer.body["id"].as_str().expect("id"), Duration::from_secs(30)).await;
    assert_eq!(job["error"]["code"], "TIMED_OUT", "{job}");
    assert_eq!(job["error"]["details"]["deadline_ms"], json!(20), "{job}");

    for (ms, why) in [(60_001, "above the maximum"), (0, "zero")] {
        spec["deadline_ms"] = json!(ms);
        let answer = post(&app, "/v1/benchmarks", &spec).await;
        assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{why}: {}", answer.text);
        assert_eq!((answer.code(), answer.field()), ("INVALID_REQUEST", "deadline_ms"), "{why}");
    }
}

#[tokio::test]
async fn a_benchmark_job_holds_one_worker_and_frees_it_when_it_ends() {
    let (state, app) = app_with(ServiceConfig { max_deadline_ms: 60_000, ..config(1, 4) });
    let mut spec = heavy_bench();
    spec["deadline_ms"] = json!(200);
    let answer = post(&app, "/v1/benchmarks", &spec).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
    let job = wait_finished(&app, answer.body["id"].as_str().expect("id"), Duration::from_secs(30)).await;
    assert_eq!(job["error"]["code"], "TIMED_OUT", "{job}");
    // Its runs ended with the job: the worker is free again.
    wait_busy(&state, 0, Duration::from_secs(5)).await;
}

#[tokio::test]
async fn a_reflection_is_reported_as_such_not_as_an_orthonormality_error() {
    let (_, app) = app_with(config(1, 2));
    let reflection = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
    let body = json!({ "pose": { "position": [300.0, 100.0, 400.0], "rotation": reflection } });
    let answer = post(&app, "/v1/kinematics/ik", &body).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert_eq!(answer.field(), "pose.rotation");
    let message = answer.body["error"]["message"].as_str().unwrap_or_default();
    assert!(message.contains("reflection") && message.contains("det R = -1"), "{message}");
}

#[tokio::test]
async fn min_clearance_is_null_without_obstacles_and_a_number_with_them() {
    let (_, app) = app_with(config(1, 4));
    let free = json!({ "start": { "position": [300.0, 0.0, 400.0] }, "goal": { "position": [0.0, 300.0, 400.0] },
        "population": 10, "iterations": 10 });
    let answer = post(&app, "/v1/plan", &free).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    assert_eq!(answer.body["path"]["min_clearance"], serde_json::Value::Null, "{}", answer.text);
    let arm = json!({ "arm": "ur5", "mode": "arm", "iterations": 10, "population": 10,
        "start": {"joints": [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]}, "goal": {"joints": [1.2, -1.0, 0.8, -1.3, -1.57, 0.0]} });
    let mut alone = arm.clone();
    alone["self_collision"] = json!(false);
    let answer = post(&app, "/v1/plan", &alone).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    assert_eq!(answer.body["path"]["min_clearance"], serde_json::Value::Null, "{}", answer.text);
    assert_eq!(answer.body["trajectory"]["min_clearance"], serde_json::Value::Null, "{}", answer.text);
    // With self-collision checked (the default) the distance between link pairs is the clearance:
    // a positive number, at most the arm's reach.
    let answer = post(&app, "/v1/plan", &arm).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    let clearance = answer.body["path"]["min_clearance"].as_f64();
    assert!(clearance.is_some_and(|c| c > 0.0 && c < 2000.0), "{}", answer.text);
    let paper = post(&app, "/v1/plan", &api_support::quick_plan("paper/one", 1)).await;
    assert_eq!(paper.status, StatusCode::OK, "{}", paper.text);
    assert!(paper.body["path"]["min_clearance"].as_f64().is_some_and(|c| c < 1e300), "{}", paper.text);
}

#[tokio::test]
async fn an_unusable_request_id_is_replaced_by_a_fresh_uuid_and_a_usable_one_is_kept() {
    use axum::body::Body;
    use axum::http::Request;
    use tower::ServiceExt;
    let (_, app) = app_with(config(1, 2));
    let echoed = |id: String| {
        let app = app.clone();
        async move {
            let request = Request::get("/healthz").header("x-request-id", id).body(Body::empty()).expect("valid");
            let response = app.oneshot(request).await.expect("infallible");
            response.headers().get("x-request-id").map(|v| v.to_str().expect("ascii").to_owned())
        }
    };
    assert_eq!(echoed("client-42.a:b".into()).await.as_deref(), Some("client-42.a:b"));
    for bad in ["x".repeat(100_000), "has space".into(), "quote\"<tag>".into()] {
        let id = echoed(bad.clone()).await.expect("an id is always sent");
        assert!(uuid::Uuid::parse_str(&id).is_ok(), "{} chars → {id}", bad.len());
    }
}

#[tokio::test]
async fn a_huge_input_is_not_echoed_back_in_full() {
    let (_, app) = app_with(config(1, 2));
    let name = "n".repeat(200_000);
    let digits = format!("1{}", "0".repeat(400));
    let cases = [
        ("/v1/plan", format!(r#"{{"scenario": "{name}"}}"#)),
        ("/v1/benchmarks", format!(r#"{{"scenarios": ["{name}"]}}"#)),
        ("/v1/plan", format!(r#"{{"scenario": "paper/one", "population": {digits}}}"#)),
    ];
    for (uri, body) in cases {
        let answer =
            api_support::send_raw(&app, axum::http::Method::POST, uri, Some("application/json"), body.into_bytes())
                .await;
        assert_eq!(answer.status, axum::http::StatusCode::UNPROCESSABLE_ENTITY, "{uri}");
        assert!(!answer.code().is_empty(), "{uri}: {}", &answer.text[..answer.text.len().min(300)]);
        assert!(answer.text.len() < 2_500, "{uri}: {} bytes echoed", answer.text.len());
    }
}
