//! What a hostile client could do, and what the service answers now (issue 15): tiny limits are
//! refused, huge trajectories are refused before planning, invalid requests are refused before
//! queueing even with the pool full, deadlines hold in the queue, the closed-form IK never waits
//! behind plans, benchmarks with an impossible scenario are refused at once, and the bearer
//! scheme ignores case while two `Authorization` headers are refused.

use crate::api_support;

use std::time::{Duration, Instant};

use axum::body::Body;
use axum::http::{Request, StatusCode, header};
use eyrie::api::ServiceConfig;
use eyrie::kinematics::ArmSpec;
use serde_json::{Value, json};
use tower::ServiceExt;

use api_support::{app_with, config, long_plan, post, quick_plan, wait_busy};

fn arm_with(field: &str, value: f64) -> Value {
    let mut arm = serde_json::to_value(ArmSpec::default()).expect("the arm encodes");
    arm[field] = json!(vec![value; 6]);
    arm
}

#[tokio::test]
async fn tiny_joint_limits_and_scalings_are_refused_naming_the_field_never_a_panic() {
    let (_, app) = app_with(config(1, 4));
    let cases = [
        (json!({ "scenario": "arm/a0", "arm": arm_with("max_velocity", 1e-21) }), "arm.max_velocity[0]"),
        (json!({ "scenario": "arm/a0", "arm": arm_with("max_acceleration", 1e-51) }), "arm.max_acceleration[0]"),
        (
            json!({ "scenario": "arm/a0", "velocity_scaling": 1e-300, "acceleration_scaling": 1e-300 }),
            "velocity_scaling",
        ),
        (json!({ "scenario": "paper/one", "acceleration_scaling": 1e-300 }), "acceleration_scaling"),
    ];
    for (body, field) in cases {
        let answer = post(&app, "/v1/plan", &body).await;
        assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{body}: {}", answer.text);
        assert_eq!((answer.code(), answer.field()), ("INVALID_REQUEST", field), "{body}");
    }
}

#[tokio::test]
async fn a_batch_that_would_build_a_huge_answer_is_refused_per_item_before_planning() {
    let (state, app) = app_with(config(1, 64));
    // The probe's request: arm-mode items at 1 ms with a 1e-9 velocity scaling (below the
    // smallest scaled limit), and items at 1e-4, whose joint distance alone needs far more
    // samples than the cap.
    let items: Vec<Value> = (0..32)
        .map(|i| json!({ "scenario": "arm/a0", "dt": 0.001, "velocity_scaling": if i % 2 == 0 { 1e-9 } else { 1e-4 } }))
        .collect();
    let started = Instant::now();
    let answer = post(&app, "/v1/plan/batch", &json!({ "requests": items })).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    let results = answer.body["results"].as_array().expect("results");
    assert_eq!(results.len(), 32);
    for (i, r) in results.iter().enumerate() {
        assert_eq!(r["status"], json!(422), "{r}");
        assert_eq!(r["error"]["code"], json!("INVALID_REQUEST"));
        let field = if i % 2 == 0 { "velocity_scaling" } else { "dt" };
        assert_eq!(r["error"]["field"], json!(format!("requests[{i}].{field}")), "{r}");
    }
    assert!(answer.text.len() < 64 * 1024, "the refusal itself is small: {} bytes", answer.text.len());
    // Refused before planning: nothing was queued, so no worker ever got busy.
    assert_eq!(state.jobs.pool().stats().busy, 0);
    assert!(started.elapsed() < Duration::from_secs(30));
}

#[tokio::test]
async fn invalid_requests_get_422_not_429_with_the_pool_full() {
    let (state, app) = app_with(config(1, 0));
    let id = post(&app, "/v1/jobs", &long_plan()).await.body["id"].as_str().expect("id").to_owned();
    wait_busy(&state, 1, Duration::from_secs(10)).await;
    let cases = [
        (json!({ "scenario": "paper/one", "population": 1 }), "population"),
        (json!({ "scenario": "paper/nine" }), "scenario"),
    ];
    for (body, field) in cases {
        let answer = post(&app, "/v1/plan", &body).await;
        assert_eq!((answer.status, answer.field()), (StatusCode::UNPROCESSABLE_ENTITY, field), "{}", answer.text);
        let answer = post(&app, "/v1/plan/batch", &json!({ "requests": [body] })).await;
        assert_eq!(answer.body["results"][0]["status"], json!(422), "{}", answer.text);
        assert_eq!(answer.body["results"][0]["error"]["field"], json!(format!("requests[0].{field}")));
    }
    let _ = api_support::send(&app, axum::http::Method::DELETE, &format!("/v1/jobs/{id}"), &Value::Null).await;
}

#[tokio::test]
async fn closed_form_ik_answers_while_every_worker_is_busy_and_the_queue_is_full() {
    let (state, app) = app_with(config(1, 0));
    let id = post(&app, "/v1/jobs", &long_plan()).await.body["id"].as_str().expect("id").to_owned();
    wait_busy(&state, 1, Duration::from_secs(10)).await;
    let body = json!({ "pose": { "position": [0.0, -174.0, 530.0],
        "quaternion": [std::f64::consts::FRAC_1_SQRT_2, 0.0, 0.0, std::f64::consts::FRAC_1_SQRT_2] } });
    let answer = post(&app, "/v1/kinematics/ik", &body).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    assert_eq!(answer.body["method"], json!("analytic"));
    // The numeric search still needs a worker: the full pool says so.
    let mut numeric = body.clone();
    numeric["method"] = json!("numeric");
    assert_eq!(post(&app, "/v1/kinematics/ik", &numeric).await.status, StatusCode::TOO_MANY_REQUESTS);
    let _ = api_support::send(&app, axum::http::Method::DELETE, &format!("/v1/jobs/{id}"), &Value::Null).await;
}

#[tokio::test]
async fn a_queued_plan_answers_timed_out_at_its_deadline_not_a_second_later() {
    let (state, app) = app_with(config(1, 4));
    let id = post(&app, "/v1/jobs", &long_plan()).await.body["id"].as_str().expect("id").to_owned();
    wait_busy(&state, 1, Duration::from_secs(10)).await;
    let mut body = quick_plan("paper/one", 0);
    body["deadline_ms"] = json!(100);
    let started = Instant::now();
    let answer = post(&app, "/v1/plan", &body).await;
    let took = started.elapsed();
    assert_eq!((answer.status, answer.code()), (StatusCode::GATEWAY_TIMEOUT, "TIMED_OUT"), "{}", answer.text);
    // The old handler waited a whole second of grace past the deadline.
    assert!(took < Duration::from_millis(600), "answered after {took:?}");
    let _ = api_support::send(&app, axum::http::Method::DELETE, &format!("/v1/jobs/{id}"), &Value::Null).await;
}

#[tokio::test]
async fn a_benchmark_with_an_unknown_or_arm_scenario_is_refused_at_once() {
    let (_, app) = app_with(config(1, 4));
    for (name, field) in [("paper/nine", "scenarios[0]"), ("arm/a0", "scenarios[0]")] {
        let answer = post(&app, "/v1/benchmarks", &json!({ "scenarios": [name], "runs": 1 })).await;
        assert_eq!((answer.status, answer.field()), (StatusCode::UNPROCESSABLE_ENTITY, field), "{}", answer.text);
    }
}

async fn status_with(app: &axum::Router, tokens: &[&str]) -> StatusCode {
    let mut request = Request::get("/v1/arms/default");
    for t in tokens {
        request = request.header(header::AUTHORIZATION, *t);
    }
    let request = request.body(Body::empty()).expect("valid request");
    app.clone().oneshot(request).await.expect("infallible").status()
}

#[tokio::test]
async fn the_bearer_scheme_ignores_case_and_two_authorization_headers_are_refused() {
    let (_, app) = app_with(ServiceConfig { api_token: Some("s3cret".to_owned()), ..config(1, 2) });
    assert_eq!(status_with(&app, &["bearer s3cret"]).await, StatusCode::OK);
    assert_eq!(status_with(&app, &["BEARER s3cret"]).await, StatusCode::OK);
    assert_eq!(status_with(&app, &["Bearer s3cret", "Bearer wrong"]).await, StatusCode::UNAUTHORIZED);
    assert_eq!(status_with(&app, &["Bearer wrong", "Bearer s3cret"]).await, StatusCode::UNAUTHORIZED);
}

async fn post_encoded(app: &axum::Router, encoding: &str, body: Vec<u8>) -> api_support::Answer {
    let request = Request::post("/v1/kinematics/fk")
        .header(header::CONTENT_TYPE, "application/json")
        .header(header::CONTENT_ENCODING, encoding)
        .body(Body::from(body))
        .expect("valid request");
    let response = app.clone().oneshot(request).await.expect("infallible");
    let status = response.status();
    let headers = response.headers().clone();
    let bytes = http_body_util::BodyExt::collect(response.into_body()).await.expect("reads").to_bytes();
    let text = String::from_utf8_lossy(&bytes).into_owned();
    let body = serde_json::from_slice(&bytes).unwrap_or(Value::Null);
    api_support::Answer { status, headers, body, text }
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    use std::io::Write;
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    e.write_all(bytes).expect("compresses");
    e.finish().expect("compresses")
}

fn zlib(bytes: &[u8]) -> Vec<u8> {
    use std::io::Write;
    let mut e = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    e.write_all(bytes).expect("compresses");
    e.finish().expect("compresses")
}

#[tokio::test]
async fn gzip_and_deflate_bodies_are_inflated_within_the_limit_and_other_encodings_are_415() {
    let (_, app) = app_with(config(1, 2));
    let fk = br#"{"joints": [0, 0, 0, 0, 0, 0]}"#;
    let plain = post(&app, "/v1/kinematics/fk", &serde_json::from_slice(fk).expect("JSON")).await;
    assert_eq!(plain.status, StatusCode::OK);
    for (encoding, body) in [("gzip", gzip(fk)), ("deflate", zlib(fk))] {
        let answer = post_encoded(&app, encoding, body).await;
        assert_eq!(answer.status, StatusCode::OK, "{encoding}: {}", answer.text);
        assert_eq!(answer.body, plain.body, "{encoding} gives the same answer as plain JSON");
    }
    let answer = post_encoded(&app, "br", fk.to_vec()).await;
    assert_eq!((answer.status, answer.code()), (StatusCode::UNSUPPORTED_MEDIA_TYPE, "UNSUPPORTED_MEDIA_TYPE"));
    // 4 MiB of spaces inflate from a few KiB: the limit (1 MiB) bounds the inflated size.
    let bomb = format!("{{\"joints\": [0, 0, 0, 0, 0, 0]{}}}", " ".repeat(4 << 20));
    let packed = gzip(bomb.as_bytes());
    assert!(packed.len() < 64 * 1024);
    let answer = post_encoded(&app, "gzip", packed).await;
    assert_eq!((answer.status, answer.code()), (StatusCode::PAYLOAD_TOO_LARGE, "PAYLOAD_TOO_LARGE"), "{}", answer.text);
}

#[tokio::test]
async fn not_json_is_400_and_json_of_the_wrong_shape_is_422_at_the_top_and_in_a_batch() {
    let (_, app) = app_with(config(1, 2));
    for body in [&b"hello"[..], b"\xef\xbb\xbf{}", b"{\"seed\": 1, \"start\": {\"position\": [1, 2"] {
        let answer =
            api_support::send_raw(&app, axum::http::Method::POST, "/v1/plan", Some("application/json"), body.to_vec())
                .await;
        assert_eq!(
            (answer.status, answer.code()),
            (StatusCode::BAD_REQUEST, "INVALID_REQUEST"),
            "{body:?}: {}",
            answer.text
        );
        assert_ne!(answer.field(), "?");
    }
    let wrong = json!({ "start": { "position": [1, 2, 3, 4] }, "goal": { "position": [1, 2, 3] } });
    let top = post(&app, "/v1/plan", &wrong).await;
    assert_eq!(top.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", top.text);
    let batch = post(&app, "/v1/plan/batch", &json!({ "requests": [wrong] })).await;
    assert_eq!(batch.body["results"][0]["status"], json!(422), "{}", batch.text);
}

#[tokio::test]
async fn a_non_unit_goal_quaternion_is_refused_in_both_modes_as_ik_refuses_it() {
    let (_, app) = app_with(config(1, 2));
    for mode in ["point", "arm"] {
        let body = json!({ "mode": mode, "start": { "position": [300.0, -100.0, 400.0] },
            "goal": { "position": [300.0, 100.0, 400.0], "quaternion": [0.0, 0.0, 0.0, 2.0] } });
        let answer = post(&app, "/v1/plan", &body).await;
        assert_eq!(
            (answer.status, answer.field()),
            (StatusCode::UNPROCESSABLE_ENTITY, "goal.quaternion"),
            "{mode}: {}",
            answer.text
        );
    }
}
