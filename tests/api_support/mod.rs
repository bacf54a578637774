//! Helpers shared by the `api_*` integration tests: a state with small pools, and one-shot
//! requests through the router (no socket).

#![allow(dead_code)]

use std::time::{Duration, Instant};

use axum::Router;
use axum::body::Body;
use axum::http::{HeaderMap, Method, Request, StatusCode, header};
use eyrie::api::{AppState, ServiceConfig};
use http_body_util::BodyExt;
use serde_json::{Value, json};
use tower::ServiceExt;

/// A configuration with `workers` workers and a queue of `queue`.
pub fn config(workers: usize, queue: usize) -> ServiceConfig {
    ServiceConfig { workers, queue, ..ServiceConfig::default() }
}

/// The state and the app for `config`.
pub fn app_with(config: ServiceConfig) -> (AppState, Router) {
    let state = AppState::new(config);
    let app = eyrie::app(state.clone());
    (state, app)
}

/// An answer: status, headers and the body as JSON (`Value::Null` when not JSON).
pub struct Answer {
    pub status: StatusCode,
    pub headers: HeaderMap,
    pub body: Value,
    pub text: String,
}

impl Answer {
    /// The error code of an error body.
    pub fn code(&self) -> &str {
        self.body["error"]["code"].as_str().unwrap_or("")
    }
    /// The field of an error body.
    pub fn field(&self) -> &str {
        self.body["error"]["field"].as_str().unwrap_or("")
    }
}

/// Sends one request with optional raw body and content type.
pub async fn send_raw(app: &Router, method: Method, uri: &str, content_type: Option<&str>, body: Vec<u8>) -> Answer {
    let mut builder = Request::builder().method(method).uri(uri);
    if let Some(ct) = content_type {
        builder = builder.header(header::CONTENT_TYPE, ct);
    }
    let request = builder.body(Body::from(body)).expect("valid request");
    let response = app.clone().oneshot(request).await.expect("the router is infallible");
    let status = response.status();
    let headers = response.headers().clone();
    let bytes = response.into_body().collect().await.expect("body reads").to_bytes();
    let text = String::from_utf8_lossy(&bytes).into_owned();
    let body = serde_json::from_slice(&bytes).unwrap_or(Value::Null);
    Answer { status, headers, body, text }
}

/// Sends JSON (`POST`/`DELETE`/`GET` with a body when `body` is not null).
pub async fn send(app: &Router, method: Method, uri: &str, body: &Value) -> Answer {
    if body.is_null() {
        send_raw(app, method, uri, None, Vec::new()).await
    } else {
        send_raw(app, method, uri, Some("application/json"), serde_json::to_vec(body).expect("encodes")).await
    }
}

/// `GET uri`.
pub async fn get(app: &Router, uri: &str) -> Answer {
    send(app, Method::GET, uri, &Value::Null).await
}

/// `POST uri` with a JSON body.
pub async fn post(app: &Router, uri: &str, body: &Value) -> Answer {
    send(app, Method::POST, uri, body).await
}

/// A quick plan request on a paper scenario (small budget).
pub fn quick_plan(scenario: &str, seed: u64) -> Value {
    json!({ "scenario": scenario, "population": 10, "iterations": 20, "seed": seed })
}

/// A plan request that takes long enough (seconds) to be cancelled or to fill a pool.
pub fn long_plan() -> Value {
    json!({ "scenario": "paper/four", "population": 200, "iterations": 20000 })
}

/// Polls `GET /v1/jobs/{id}` until the job is finished; panics after `timeout`.
pub async fn wait_finished(app: &Router, id: &str, timeout: Duration) -> Value {
    let end = Instant::now() + timeout;
    loop {
        let answer = get(app, &format!("/v1/jobs/{id}")).await;
        assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
        let status = answer.body["status"].as_str().unwrap_or("").to_owned();
        if ["succeeded", "failed", "cancelled"].contains(&status.as_str()) {
            return answer.body;
        }
        assert!(Instant::now() < end, "job {id} still {status} after {timeout:?}");
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
}

/// Waits until `busy` workers are running, panics after `timeout`.
pub async fn wait_busy(state: &AppState, busy: usize, timeout: Duration) {
    let end = Instant::now() + timeout;
    while state.jobs.pool().stats().busy != busy {
        assert!(Instant::now() < end, "pool never reached {busy} busy workers");
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
}

/// Serves `config` on a free loopback port; returns the base URL and the state.
pub async fn spawn_server(config: ServiceConfig) -> (String, AppState) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.expect("a free loopback port");
    let addr = listener.local_addr().expect("bound");
    let state = AppState::new(config);
    let app = eyrie::app(state.clone());
    let signal = state.shutdown_signal();
    tokio::spawn(async move {
        let _ = axum::serve(listener, app).with_graceful_shutdown(signal).await;
    });
    (format!("http://{addr}"), state)
}
