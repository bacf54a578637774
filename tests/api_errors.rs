//! Every error code through the router, in the one error shape, with the status the API
//! documents for it.

mod api_support;

use std::time::Duration;

use axum::http::{Method, StatusCode, header};
use axum::response::IntoResponse;
use eyrie::api::{ApiError, ServiceConfig};
use eyrie::error_code::ErrorCode;
use eyrie::jobs::{ErrorDetail, JobKind};
use eyrie::pipeline::PlanError;
use http_body_util::BodyExt;
use serde_json::{Value, json};

use api_support::{app_with, config, get, long_plan, post, quick_plan, send, send_raw, wait_busy, wait_finished};

fn assert_error(answer: &api_support::Answer, status: StatusCode, code: &str) {
    assert_eq!(answer.status, status, "{}", answer.text);
    assert_eq!(answer.code(), code, "{}", answer.text);
    let error = answer.body["error"].as_object().expect("an `error` object");
    assert!(error["message"].as_str().is_some_and(|m| !m.is_empty()));
    assert!(error.keys().all(|k| ["code", "message", "field", "details"].contains(&k.as_str())));
}

#[tokio::test]
async fn invalid_request_names_the_field_400_for_broken_json_422_for_wrong_fields() {
    let (_, app) = app_with(config(1, 2));
    let broken = send_raw(&app, Method::POST, "/v1/plan", Some("application/json"), b"{\"seed\": ".to_vec()).await;
    assert_error(&broken, StatusCode::BAD_REQUEST, "INVALID_REQUEST");
    let cases = [
        (
            json!({ "scenario": "paper/one", "obstacles": [{ "center": [0, 0, 0], "radius": "big" }] }),
            "obstacles[0].radius",
        ),
        (json!({ "scenario": "paper/one", "colour": "red" }), "colour"),
        (json!({ "scenario": "paper/one", "waypoints": 65 }), "waypoints"),
        (json!({ "scenario": "paper/one", "population": 10000, "iterations": 100000 }), "iterations"),
        (
            json!({ "scenario": "paper/one", "obstacles": [{ "center": [0, 0, 0], "radius": -1.0 }] }),
            "obstacles[0].radius",
        ),
        (json!({ "scenario": "paper/one", "deadline_ms": 10_000_000 }), "deadline_ms"),
        (json!({ "scenario": "paper/nine" }), "scenario"),
        (json!({ "start": { "position": [0, 0, 0] } }), "goal"),
    ];
    for (body, field) in cases {
        let answer = post(&app, "/v1/plan", &body).await;
        assert_error(&answer, StatusCode::UNPROCESSABLE_ENTITY, "INVALID_REQUEST");
        assert!(answer.field().starts_with(field), "{body}: field {} is not {field}", answer.field());
    }
    let answer = post(&app, "/v1/kinematics/fk", &json!({ "joints": [0.0, 0.0, 7.0, 0.0, 0.0, 0.0] })).await;
    assert_error(&answer, StatusCode::UNPROCESSABLE_ENTITY, "INVALID_REQUEST");
    assert_eq!(answer.field(), "joints[2]");
    let answer = get(&app, "/v1/jobs?limit=1000").await;
    assert_error(&answer, StatusCode::UNPROCESSABLE_ENTITY, "INVALID_REQUEST");
    let answer = send(&app, Method::PUT, "/v1/plan", &json!({})).await;
    assert_error(&answer, StatusCode::METHOD_NOT_ALLOWED, "INVALID_REQUEST");
}

#[tokio::test]
async fn overflowing_numbers_are_refused_not_turned_into_infinity() {
    let (_, app) = app_with(config(1, 2));
    let body = br#"{"scenario": "paper/one", "clearance": 1e999}"#.to_vec();
    let answer = send_raw(&app, Method::POST, "/v1/plan", Some("application/json"), body).await;
    assert_eq!(answer.code(), "INVALID_REQUEST", "{}", answer.text);
    assert_eq!(answer.field(), "clearance");
}

#[tokio::test]
async fn start_or_goal_inside_a_sphere_is_refused() {
    let (_, app) = app_with(config(1, 2));
    let sphere = json!([{ "center": [0.0, 0.0, 500.0], "radius": 50.0 }]);
    let start_in = json!({ "start": { "position": [0.0, 10.0, 500.0] }, "goal": { "position": [300.0, 0.0, 500.0] }, "obstacles": sphere });
    let answer = post(&app, "/v1/plan", &start_in).await;
    assert_error(&answer, StatusCode::UNPROCESSABLE_ENTITY, "START_IN_COLLISION");
    assert_eq!((answer.field(), answer.body["error"]["details"]["sphere"].clone()), ("start", json!(0)));
    let goal_in = json!({ "start": { "position": [300.0, 0.0, 500.0] }, "goal": { "position": [0.0, 10.0, 500.0] }, "obstacles": sphere });
    let answer = post(&app, "/v1/jobs", &goal_in).await;
    assert_error(&answer, StatusCode::UNPROCESSABLE_ENTITY, "GOAL_IN_COLLISION");
}

#[tokio::test]
async fn a_search_box_cut_through_by_a_sphere_gives_planning_failed() {
    let (_, app) = app_with(config(1, 2));
    let body = json!({
        "start": { "position": [-1000.0, 0.0, 0.0] }, "goal": { "position": [1000.0, 0.0, 0.0] },
        "obstacles": [{ "center": [0.0, 0.0, 0.0], "radius": 500.0 }],
        "bounds": { "min": [-1100.0, -100.0, -100.0], "max": [1100.0, 100.0, 100.0] },
        "population": 10, "iterations": 10
    });
    let answer = post(&app, "/v1/plan", &body).await;
    assert_error(&answer, StatusCode::UNPROCESSABLE_ENTITY, "PLANNING_FAILED");
}

#[tokio::test]
async fn a_pose_out_of_reach_has_no_ik_solution() {
    let (_, app) = app_with(config(1, 2));
    let body = json!({ "pose": { "position": [3000.0, 0.0, 0.0], "quaternion": [0.0, 0.0, 0.0, 1.0] } });
    let answer = post(&app, "/v1/kinematics/ik", &body).await;
    assert_error(&answer, StatusCode::UNPROCESSABLE_ENTITY, "NO_IK_SOLUTION");
    assert_eq!(answer.field(), "pose");
    let bad = json!({ "pose": { "position": [300.0, 0.0, 0.0], "quaternion": [0.0, 0.0, 0.0, 2.0] } });
    let answer = post(&app, "/v1/kinematics/ik", &bad).await;
    assert_error(&answer, StatusCode::UNPROCESSABLE_ENTITY, "INVALID_REQUEST");
    assert_eq!(answer.field(), "pose.quaternion");
    let answer = post(&app, "/v1/kinematics/workspace", &json!({ "samples": 2_000_000 })).await;
    assert_error(&answer, StatusCode::UNPROCESSABLE_ENTITY, "INVALID_REQUEST");
    assert_eq!(answer.field(), "samples");
    let answer = post(&app, "/v1/benchmarks", &json!({ "runs": 0 })).await;
    assert_error(&answer, StatusCode::UNPROCESSABLE_ENTITY, "INVALID_REQUEST");
    assert_eq!(answer.field(), "runs");
}

#[tokio::test]
async fn a_deadline_that_passes_gives_timed_out() {
    let (_, app) = app_with(config(1, 2));
    let mut body = long_plan();
    body["deadline_ms"] = json!(30);
    let answer = post(&app, "/v1/plan", &body).await;
    assert_error(&answer, StatusCode::GATEWAY_TIMEOUT, "TIMED_OUT");
    assert_eq!(answer.body["error"]["details"]["deadline_ms"], json!(30));
}

#[tokio::test]
async fn a_plan_cancelled_by_the_server_answers_cancelled_and_a_deleted_job_ends_cancelled() {
    let (state, app) = app_with(config(1, 2));
    let waiter = {
        let app = app.clone();
        tokio::spawn(async move { post(&app, "/v1/plan", &long_plan()).await })
    };
    wait_busy(&state, 1, Duration::from_secs(10)).await;
    assert_eq!(state.jobs.pool().cancel_all(), 1);
    let answer = waiter.await.expect("the request task ends");
    assert_error(&answer, StatusCode::CONFLICT, "CANCELLED");

    let id = post(&app, "/v1/jobs", &long_plan()).await.body["id"].as_str().expect("id").to_owned();
    wait_busy(&state, 1, Duration::from_secs(10)).await;
    let delete = send(&app, Method::DELETE, &format!("/v1/jobs/{id}"), &Value::Null).await;
    assert_eq!(delete.status, StatusCode::ACCEPTED);
    let job = wait_finished(&app, &id, Duration::from_secs(10)).await;
    assert_eq!((job["status"].clone(), job["error"]["code"].clone()), (json!("cancelled"), json!("CANCELLED")));
}

#[tokio::test]
async fn a_full_pool_answers_overloaded_with_retry_after() {
    let (state, app) = app_with(config(1, 0));
    let id = post(&app, "/v1/jobs", &long_plan()).await.body["id"].as_str().expect("id").to_owned();
    wait_busy(&state, 1, Duration::from_secs(10)).await;
    for uri in ["/v1/plan", "/v1/jobs"] {
        let answer = post(&app, uri, &quick_plan("paper/one", 0)).await;
        assert_error(&answer, StatusCode::TOO_MANY_REQUESTS, "OVERLOADED");
        assert_eq!(answer.headers.get(header::RETRY_AFTER).and_then(|v| v.to_str().ok()), Some("1"));
    }
    send(&app, Method::DELETE, &format!("/v1/jobs/{id}"), &Value::Null).await;
    wait_finished(&app, &id, Duration::from_secs(10)).await;
    state.begin_shutdown();
    let answer = post(&app, "/v1/plan", &quick_plan("paper/one", 0)).await;
    assert_error(&answer, StatusCode::SERVICE_UNAVAILABLE, "OVERLOADED");
}

#[tokio::test]
async fn the_token_guards_v1_only_and_is_checked_exactly() {
    let (_, app) = app_with(ServiceConfig { api_token: Some("s3cret".to_owned()), ..config(1, 2) });
    let answer = get(&app, "/v1/arms/default").await;
    assert_error(&answer, StatusCode::UNAUTHORIZED, "UNAUTHORIZED");
    assert_eq!(answer.headers.get(header::WWW_AUTHENTICATE).and_then(|v| v.to_str().ok()), Some("Bearer"));
    for token in ["Bearer s3cre", "Bearer s3cret2", "s3cret"] {
        let request = axum::http::Request::get("/v1/arms/default")
            .header(header::AUTHORIZATION, token)
            .body(axum::body::Body::empty())
            .expect("valid request");
        let response = tower::ServiceExt::oneshot(app.clone(), request).await.expect("infallible");
        assert_eq!(response.status(), StatusCode::UNAUTHORIZED, "{token}");
    }
    let request = axum::http::Request::get("/v1/arms/default")
        .header(header::AUTHORIZATION, "Bearer s3cret")
        .body(axum::body::Body::empty())
        .expect("valid request");
    let response = tower::ServiceExt::oneshot(app.clone(), request).await.expect("infallible");
    assert_eq!(response.status(), StatusCode::OK);
    for open in ["/healthz", "/readyz", "/metrics", "/openapi.json"] {
        assert_eq!(get(&app, open).await.status, StatusCode::OK, "{open}");
    }
}

#[tokio::test]
async fn unknown_things_are_not_found() {
    let (_, app) = app_with(config(1, 2));
    for uri in
        ["/v1/jobs/7c3e0f5e-8a4b-4b6e-9d1e-3f2a1b0c9d8e", "/v1/jobs/not-a-uuid", "/v1/scenarios/paper/nine", "/v2/plan"]
    {
        assert_error(&get(&app, uri).await, StatusCode::NOT_FOUND, "NOT_FOUND");
    }
    let answer = send(&app, Method::DELETE, "/v1/jobs/7c3e0f5e-8a4b-4b6e-9d1e-3f2a1b0c9d8e", &Value::Null).await;
    assert_error(&answer, StatusCode::NOT_FOUND, "NOT_FOUND");
    assert_error(
        &get(&app, "/v1/jobs/7c3e0f5e-8a4b-4b6e-9d1e-3f2a1b0c9d8e/events").await,
        StatusCode::NOT_FOUND,
        "NOT_FOUND",
    );
}

#[tokio::test]
async fn a_body_over_the_limit_is_refused_whether_or_not_it_declares_its_length() {
    let (_, app) = app_with(ServiceConfig { max_body_bytes: 64, ..config(1, 2) });
    let big = format!("{{\"scenario\": \"paper/one\", \"seed\": 1{}}}", " ".repeat(200)).into_bytes();
    let answer = send_raw(&app, Method::POST, "/v1/plan", Some("application/json"), big.clone()).await;
    assert_error(&answer, StatusCode::PAYLOAD_TOO_LARGE, "PAYLOAD_TOO_LARGE");
    let stream =
        futures_util::stream::iter(big.chunks(16).map(|c| Ok::<_, std::io::Error>(c.to_vec())).collect::<Vec<_>>());
    let request = axum::http::Request::post("/v1/plan")
        .header(header::CONTENT_TYPE, "application/json")
        .body(axum::body::Body::from_stream(stream))
        .expect("valid request");
    let response = tower::ServiceExt::oneshot(app.clone(), request).await.expect("infallible");
    assert_eq!(response.status(), StatusCode::PAYLOAD_TOO_LARGE);
    let body: Value =
        serde_json::from_slice(&response.into_body().collect().await.expect("reads").to_bytes()).expect("JSON");
    assert_eq!(body["error"]["code"], json!("PAYLOAD_TOO_LARGE"));
}

#[tokio::test]
async fn a_body_that_is_not_json_is_unsupported() {
    let (_, app) = app_with(config(1, 2));
    for ct in [None, Some("text/plain")] {
        let answer = send_raw(&app, Method::POST, "/v1/plan", ct, b"{}".to_vec()).await;
        assert_error(&answer, StatusCode::UNSUPPORTED_MEDIA_TYPE, "UNSUPPORTED_MEDIA_TYPE");
    }
}

#[tokio::test]
async fn a_panicking_job_fails_internal_and_the_server_keeps_serving() {
    let (state, app) = app_with(config(1, 2));
    let view = state.jobs.submit(JobKind::Plan, Box::new(|_| panic!("injected failure for the test"))).expect("room");
    let job = wait_finished(&app, &view.id.to_string(), Duration::from_secs(10)).await;
    assert_eq!((job["status"].clone(), job["error"]["code"].clone()), (json!("failed"), json!("INTERNAL")));
    assert!(!job["error"]["message"].as_str().unwrap_or("").contains("injected"), "the detail stays in the log");
    wait_busy(&state, 0, Duration::from_secs(5)).await;
    let answer = post(&app, "/v1/plan", &quick_plan("paper/one", 0)).await;
    assert_eq!(answer.status, StatusCode::OK, "the replaced worker serves: {}", answer.text);
}

async fn rendered(error: ApiError) -> (StatusCode, Value) {
    let response = error.into_response();
    let status = response.status();
    let bytes = response.into_body().collect().await.expect("reads").to_bytes();
    (status, serde_json::from_slice(&bytes).expect("JSON"))
}

#[tokio::test]
async fn every_domain_error_maps_to_its_documented_status_and_internal_hides_its_detail() {
    let d = || json!({ "reach_mm": 850.0 });
    let cases = [
        (
            PlanError::StartUnreachable { message: "too far".into(), details: d() },
            422,
            "START_UNREACHABLE",
            Some("start"),
        ),
        (PlanError::GoalUnreachable { message: "too far".into(), details: d() }, 422, "GOAL_UNREACHABLE", Some("goal")),
        (
            PlanError::NoIkSolution { endpoint: "goal", message: "none".into(), details: d() },
            422,
            "NO_IK_SOLUTION",
            Some("goal"),
        ),
        (PlanError::PlanningFailed { message: "blocked".into(), details: d() }, 422, "PLANNING_FAILED", None),
        (PlanError::TimedOut { deadline_ms: 5 }, 504, "TIMED_OUT", None),
        (PlanError::Cancelled, 409, "CANCELLED", None),
        (
            PlanError::InSegment { index: 2, field: None, error: Box::new(PlanError::TimedOut { deadline_ms: 5 }) },
            504,
            "TIMED_OUT",
            None,
        ),
        (
            PlanError::InSegment {
                index: 1,
                field: Some("segments[1].goal".into()),
                error: Box::new(PlanError::SelfCollision {
                    endpoint: "goal",
                    link: "link_2".into(),
                    other: "link_5".into(),
                    depth: 1.0,
                }),
            },
            422,
            "GOAL_IN_COLLISION",
            Some("segments[1].goal"),
        ),
        (PlanError::Internal("secret detail".into()), 500, "INTERNAL", None),
    ];
    for (error, status, code, field) in cases {
        let (got, body) = rendered(ApiError::from(&error)).await;
        assert_eq!((got.as_u16(), body["error"]["code"].as_str()), (status, Some(code)), "{error}");
        assert_eq!(body["error"]["field"].as_str(), field);
    }
    let (_, body) = rendered(ApiError::from(PlanError::Internal("secret detail".into()))).await;
    assert!(!body.to_string().contains("secret"));
    let overloaded = ApiError::new(ErrorDetail::new(ErrorCode::Overloaded, "full"));
    assert_eq!(rendered(overloaded).await.0, StatusCode::TOO_MANY_REQUESTS);
}
