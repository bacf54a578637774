//! Runtime hardening of issue 15, over the real accept loop on loopback: `/metrics` is valid
//! Prometheus text with route templates (early refusals included) and the new counters; a
//! batch's answer size is bounded before planning; errors of the HTTP layer (400, 414, 431) have
//! the JSON error shape; a client that hangs up in the queue frees its slot at once; a
//! half-closed request is answered; a queued job's event stream sends keep-alive comments from
//! its start. Bounded: a few sockets, every wait under 10 s.

mod api_support;

use std::collections::{BTreeMap, BTreeSet};
use std::time::{Duration, Instant};

use axum::http::{Method, StatusCode};
use eyrie::api::http::server::{self, ConnectionLimits, Server};
use eyrie::api::{AppState, ServiceConfig};
use eyrie::limits::MAX_HEADER_BYTES;
use futures_util::StreamExt;
use serde_json::{Value, json};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

use api_support::{app_with, config, get, long_plan, post, quick_plan, send_raw, wait_busy};

async fn start(config: ServiceConfig) -> (String, std::net::SocketAddr, AppState, Server) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.expect("a free loopback port");
    let addr = listener.local_addr().expect("bound");
    let state = AppState::new(config);
    let server = server::spawn(listener, eyrie::app(state.clone()), ConnectionLimits::default(), state.metrics.clone());
    (format!("http://{addr}"), addr, state, server)
}

/// Reads until the peer closes (at most 5 s); the bytes read.
async fn read_to_close(stream: &mut TcpStream) -> String {
    let mut out = Vec::new();
    let _ = tokio::time::timeout(Duration::from_secs(5), stream.read_to_end(&mut out)).await;
    String::from_utf8_lossy(&out).into_owned()
}

/// Status and JSON body of one raw HTTP/1.1 answer.
fn parse_answer(text: &str) -> (u16, Value) {
    let (head, body) = text.split_once("\r\n\r\n").unwrap_or((text, ""));
    let status = head.get(9..12).and_then(|s| s.parse().ok()).unwrap_or(0);
    assert!(head.to_ascii_lowercase().contains("content-type: application/json"), "not JSON: {head}");
    (status, serde_json::from_str(body).unwrap_or(Value::Null))
}

// ---------------------------------------------------------------------------------------------
// A Prometheus text-format (0.0.4) checker written from the format's definition.

/// One sample: metric name, labels, value.
type Sample = (String, BTreeMap<String, String>, f64);
/// A histogram series: family name and labels other than `le`.
type SeriesKey = (String, Vec<(String, String)>);

fn is_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_' || c == ':')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == ':')
}

fn parse_labels(s: &str) -> Result<BTreeMap<String, String>, String> {
    let mut labels = BTreeMap::new();
    let mut rest = s;
    while !rest.is_empty() {
        let (name, after) = rest.split_once("=\"").ok_or(format!("no `=\"` in {s}"))?;
        if !is_name(name) || name.starts_with("__") {
            return Err(format!("bad label name `{name}`"));
        }
        let mut value = String::new();
        let mut chars = after.char_indices();
        let end = loop {
            match chars.next() {
                Some((i, '"')) => break i,
                Some((_, '\\')) => match chars.next() {
                    Some((_, 'n')) => value.push('\n'),
                    Some((_, c @ ('\\' | '"'))) => value.push(c),
                    other => return Err(format!("bad escape {other:?} in {s}")),
                },
                Some((_, '\n')) | None => return Err(format!("unterminated label value in {s}")),
                Some((_, c)) => value.push(c),
            }
        };
        if labels.insert(name.to_owned(), value).is_some() {
            return Err(format!("label `{name}` twice in {s}"));
        }
        rest = &after[end + 1..];
        rest = rest.strip_prefix(',').unwrap_or(rest);
    }
    Ok(labels)
}

fn parse_value(s: &str) -> Result<f64, String> {
    match s {
        "+Inf" => Ok(f64::INFINITY),
        "-Inf" => Ok(f64::NEG_INFINITY),
        "NaN" => Ok(f64::NAN),
        _ => s.parse().map_err(|_| format!("bad value `{s}`")),
    }
}

/// Checks the exposition: comment syntax, one TYPE per family before its samples, sample
/// syntax, sample names belonging to their family's type, histogram buckets cumulative and
/// ending in `+Inf` = `_count`. Returns the samples.
fn check_exposition(text: &str) -> Result<Vec<Sample>, String> {
    let mut types: BTreeMap<String, String> = BTreeMap::new();
    let mut samples = Vec::new();
    for line in text.lines().filter(|l| !l.is_empty()) {
        if let Some(comment) = line.strip_prefix("# ") {
            let mut parts = comment.splitn(3, ' ');
            match (parts.next(), parts.next(), parts.next()) {
                (Some("HELP"), Some(name), _) if is_name(name) => {}
                (Some("TYPE"), Some(name), Some(kind)) if is_name(name) => {
                    if !["counter", "gauge", "histogram", "summary", "untyped"].contains(&kind) {
                        return Err(format!("bad type in `{line}`"));
                    }
                    if types.insert(name.to_owned(), kind.to_owned()).is_some() {
                        return Err(format!("TYPE twice for {name}"));
                    }
                }
                (Some("HELP" | "TYPE"), _, _) => return Err(format!("bad comment `{line}`")),
                _ => {}
            }
            continue;
        }
        let (series, value) = line.rsplit_once(' ').ok_or(format!("no value in `{line}`"))?;
        let (name, labels) = match series.split_once('{') {
            Some((name, rest)) => (name, parse_labels(rest.strip_suffix('}').ok_or(format!("no `}}` in `{line}`"))?)?),
            None => (series, BTreeMap::new()),
        };
        if !is_name(name) {
            return Err(format!("bad metric name in `{line}`"));
        }
        let family = types.iter().find(|(family, kind)| {
            let suffixes: &[&str] = match kind.as_str() {
                "histogram" => &["_bucket", "_sum", "_count"],
                _ => &[""],
            };
            suffixes.iter().any(|s| name == format!("{family}{s}"))
        });
        let Some((_, kind)) = family else { return Err(format!("`{name}` has no TYPE before it")) };
        if kind == "histogram" && name.ends_with("_bucket") && !labels.contains_key("le") {
            return Err(format!("bucket without `le`: `{line}`"));
        }
        samples.push((name.to_owned(), labels, parse_value(value)?));
    }
    // Histograms: per series (labels without `le`), buckets non-decreasing in `le`, +Inf = count.
    let mut buckets: BTreeMap<SeriesKey, Vec<(f64, f64)>> = BTreeMap::new();
    for (name, labels, value) in &samples {
        if let Some(family) = name.strip_suffix("_bucket") {
            let le = parse_value(&labels["le"])?;
            let key: Vec<_> = labels.iter().filter(|(k, _)| *k != "le").map(|(k, v)| (k.clone(), v.clone())).collect();
            buckets.entry((family.to_owned(), key)).or_default().push((le, *value));
        }
    }
    for ((family, key), mut series) in buckets {
        series.sort_by(|a, b| a.0.total_cmp(&b.0));
        if series.windows(2).any(|w| w[1].1 < w[0].1) || series.last().map(|b| b.0) != Some(f64::INFINITY) {
            return Err(format!("{family}{key:?}: buckets not cumulative or no +Inf"));
        }
        let count = samples.iter().find(|(n, l, _)| {
            *n == format!("{family}_count") && l.iter().map(|(k, v)| (k.clone(), v.clone())).collect::<Vec<_>>() == key
        });
        if count.map(|c| c.2) != series.last().map(|b| b.1) {
            return Err(format!("{family}{key:?}: +Inf bucket differs from _count"));
        }
    }
    Ok(samples)
}

fn value_of(samples: &[Sample], name: &str, labels: &[(&str, &str)]) -> Option<f64> {
    samples
        .iter()
        .find(|(n, l, _)| {
            n == name
                && l.len() == labels.len()
                && labels.iter().all(|(k, v)| l.get(*k).map(String::as_str) == Some(*v))
        })
        .map(|s| s.2)
}

#[test]
fn the_checker_refuses_broken_expositions() {
    assert!(check_exposition("# TYPE a counter\na_total 1\n").is_err(), "a counter's sample must be its name");
    assert!(check_exposition("b 1\n").is_err(), "no TYPE");
    assert!(check_exposition("# TYPE c gauge\nc{x=\"1} 2\n").is_err(), "unterminated label");
    let histogram = "# TYPE h histogram\nh_bucket{le=\"1\"} 3\nh_bucket{le=\"+Inf\"} 2\nh_sum 1\nh_count 2\n";
    assert!(check_exposition(histogram).is_err(), "buckets must be cumulative");
    assert!(check_exposition("# TYPE g gauge\ng{a=\"x\\\"y\"} 1\n").is_ok());
}

#[tokio::test]
async fn metrics_are_valid_prometheus_text_labelled_by_route_template_early_refusals_included() {
    let (_, app) = app_with(ServiceConfig { max_body_bytes: 512, ..config(1, 2) });
    let job = "6f1c1c4e-5b1a-4b36-9f0e-3c1f2a6d7e8f";
    assert_eq!(get(&app, &format!("/v1/jobs/{job}")).await.status, StatusCode::NOT_FOUND);
    assert_eq!(get(&app, "/v1/no/such/route").await.status, StatusCode::NOT_FOUND);
    // Over the body limit: refused by a layer before routing, still labelled by its route.
    let big = send_raw(&app, Method::POST, "/v1/plan", Some("application/json"), vec![b' '; 4096]).await;
    assert_eq!(big.status, StatusCode::PAYLOAD_TOO_LARGE);
    // The answer would be too large: 1 rad-scale joint moves at 3e-4 rad/s sampled every 1 ms.
    let huge = json!({ "scenario": "arm/a0", "dt": 0.001, "velocity_scaling": 1e-4 });
    let refused = post(&app, "/v1/plan", &huge).await;
    assert_eq!((refused.status, refused.field()), (StatusCode::UNPROCESSABLE_ENTITY, "dt"), "{}", refused.text);
    let answer = get(&app, "/metrics").await;
    assert_eq!(answer.status, StatusCode::OK);
    let content_type = answer.headers["content-type"].to_str().expect("ASCII");
    assert!(content_type.starts_with("text/plain; version=0.0.4"), "{content_type}");
    let samples = check_exposition(&answer.text).unwrap_or_else(|e| panic!("{e}\n{}", answer.text));
    assert!(
        !answer.text.contains(job) && !answer.text.contains("/v1/no/such"),
        "a raw path is a label:\n{}",
        answer.text
    );
    let requests = "eyrie_http_requests_total";
    let cases = [
        ("GET", "/v1/jobs/{id}", "404"),
        ("GET", "unmatched", "404"),
        ("POST", "/v1/plan", "413"),
        ("POST", "/v1/plan", "422"),
    ];
    for (method, route, status) in cases {
        let labels = [("method", method), ("route", route), ("status", status)];
        assert_eq!(value_of(&samples, requests, &labels), Some(1.0), "{labels:?} in\n{}", answer.text);
    }
    let latency = "eyrie_http_request_duration_seconds_count";
    assert_eq!(value_of(&samples, latency, &[("route", "/v1/plan")]), Some(2.0));
    assert_eq!(value_of(&samples, latency, &[("route", "/v1/jobs/{id}")]), Some(1.0));
    let size = "eyrie_answers_refused_for_size_total";
    assert_eq!(value_of(&samples, size, &[("route", "/v1/plan")]), Some(1.0), "{}", answer.text);
    assert_eq!(value_of(&samples, "eyrie_connections_refused_total", &[]), Some(0.0));
    assert_eq!(value_of(&samples, "eyrie_queue_abandoned_total", &[]), Some(0.0));
    assert_eq!(value_of(&samples, "eyrie_workers", &[]), Some(1.0));
    let families: BTreeSet<&str> = samples.iter().map(|s| s.0.as_str()).collect();
    assert!(families.contains("eyrie_plan_duration_seconds_bucket") && families.contains("eyrie_jobs"));
}

/// Joint configurations of `arm/a0`, read from the scenario file.
fn a0_joints() -> (Vec<f64>, Vec<f64>) {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/arm.json")).expect("reads");
    let file: Value = serde_json::from_str(&text).expect("JSON");
    let a0 = file["scenarios"].as_array().expect("scenarios").iter().find(|s| s["name"] == "a0").expect("a0");
    let joints =
        |key: &str| a0[key].as_array().expect("joints").iter().map(|v| v.as_f64().expect("a number")).collect();
    (joints("start_joints"), joints("goal_joints"))
}

#[tokio::test]
async fn a_batch_whose_answers_together_are_too_large_is_refused_before_planning_naming_the_field() {
    let (state, app) = app_with(config(1, 64));
    // The paper's arm: 3 rad/s and 10 rad/s² per joint. At 2.5 % speed the joint that moves
    // farthest needs d / v + v / a s (trapezoid), sampled every 1 ms: about 73,000 samples,
    // under the 100,000 of one plan, but three such items exceed the 200,000 of one batch.
    let (start, goal) = a0_joints();
    let (v, a, dt) = (3.0 * 0.025, 10.0, 0.001);
    let distance = start.iter().zip(&goal).map(|(s, g)| (g - s).abs()).fold(0.0, f64::max);
    let samples = ((distance / v + v / a) / dt).floor() + 1.0;
    assert!(samples > 70_000.0 && samples < 100_000.0, "{samples}");
    let item = json!({ "scenario": "arm/a0", "dt": dt, "velocity_scaling": 0.025 });
    let started = Instant::now();
    let answer = post(&app, "/v1/plan/batch", &json!({ "requests": [item, item, item] })).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert_eq!(answer.code(), "INVALID_REQUEST");
    assert!(["requests[0].dt", "requests[1].dt", "requests[2].dt"].contains(&answer.field()), "{}", answer.text);
    let message = answer.body["error"]["message"].as_str().unwrap_or("");
    assert!(message.contains(&format!("{:.0}", 3.0 * samples)), "{message}");
    assert!(started.elapsed() < Duration::from_secs(2), "planned before refusing: {:?}", started.elapsed());
    assert_eq!(state.jobs.pool().stats().busy, 0);
    assert_eq!(state.metrics.requests_with("/v1/plan/batch", 422), 1);
    // Two of them fit the batch's budget (each still planned on its own).
    let fits =
        post(&app, "/v1/plan/batch", &json!({ "requests": [quick_plan("arm/a0", 1), quick_plan("paper/one", 2)] }))
            .await;
    assert_eq!(fits.status, StatusCode::OK, "{}", fits.text);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn errors_of_the_http_layer_have_the_json_error_shape() {
    let (base, addr, _state, _server) = start(config(1, 2)).await;
    // 400: not an HTTP request line.
    let mut stream = TcpStream::connect(addr).await.expect("connects");
    stream.write_all(b"HELLO THERE\r\n\r\n").await.expect("writes");
    let (status, body) = parse_answer(&read_to_close(&mut stream).await);
    assert_eq!((status, body["error"]["code"].as_str()), (400, Some("INVALID_REQUEST")), "{body}");
    assert!(body["error"]["message"].as_str().is_some_and(|m| m.contains("not valid HTTP")), "{body}");
    // 431: a request head as large as hyper's buffer, never ended (all of it is read: no reset).
    let mut stream = TcpStream::connect(addr).await.expect("connects");
    let mut head = b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: ".to_vec();
    head.resize(MAX_HEADER_BYTES, b'a');
    stream.write_all(&head).await.expect("writes");
    let (status, body) = parse_answer(&read_to_close(&mut stream).await);
    assert_eq!(
        (status, body["error"]["code"].as_str(), body["error"]["field"].as_str()),
        (431, Some("INVALID_REQUEST"), Some("headers")),
        "{body}"
    );
    // 414: a request target over the limit.
    let long = format!("{base}/healthz?{}", "q".repeat(eyrie::api::errors::http::MAX_URI_BYTES + 1));
    let answer = reqwest::get(&long).await.expect("sent");
    assert_eq!(answer.status(), 414);
    let body: Value = answer.json().await.expect("JSON");
    assert_eq!(
        (body["error"]["code"].as_str(), body["error"]["field"].as_str()),
        (Some("INVALID_REQUEST"), Some("uri")),
        "{body}"
    );
    // A normal request on the same server is untouched.
    assert_eq!(reqwest::get(format!("{base}/healthz")).await.expect("sent").status(), 200);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_hangs_up_in_the_queue_frees_its_slot_at_once() {
    let (base, _addr, state, _server) = start(config(1, 1)).await;
    let client = reqwest::Client::new();
    let job: Value = client
        .post(format!("{base}/v1/jobs"))
        .json(&long_plan())
        .send()
        .await
        .expect("sent")
        .json()
        .await
        .expect("JSON");
    let id = job["id"].as_str().expect("an id").to_owned();
    wait_busy(&state, 1, Duration::from_secs(5)).await;
    // Queued behind the job, then the client gives up.
    let impatient = reqwest::Client::builder().timeout(Duration::from_millis(300)).build().expect("client");
    let outcome = impatient.post(format!("{base}/v1/plan")).json(&quick_plan("paper/one", 1)).send().await;
    assert!(outcome.is_err_and(|e| e.is_timeout()), "answered while the only worker was busy");
    let end = Instant::now() + Duration::from_secs(5);
    while state.jobs.pool().stats().queued > 0 {
        assert!(Instant::now() < end, "the hung-up request still holds its queue slot");
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    // The freed slot takes the next request (queued, not 429).
    let outcome = impatient.post(format!("{base}/v1/plan")).json(&quick_plan("paper/one", 2)).send().await;
    assert!(outcome.is_err_and(|e| e.is_timeout()), "the next request was refused instead of queued");
    let end = Instant::now() + Duration::from_secs(5);
    while state.metrics.hung_up(false) < 2 {
        assert!(Instant::now() < end, "hung-up requests not counted: {}", state.metrics.hung_up(false));
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    assert!(state.jobs.pool().stats().abandoned >= 1);
    assert_eq!(state.metrics.requests_with("/v1/plan", 429), 0);
    client.delete(format!("{base}/v1/jobs/{id}")).send().await.expect("sent");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_half_closed_plan_request_still_gets_its_answer() {
    let (_base, addr, _state, _server) = start(config(1, 2)).await;
    let body = serde_json::to_vec(&quick_plan("paper/one", 3)).expect("encodes");
    let mut stream = TcpStream::connect(addr).await.expect("connects");
    let head = format!(
        "POST /v1/plan HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes()).await.expect("writes");
    stream.write_all(&body).await.expect("writes");
    stream.shutdown().await.expect("half-closes");
    let (status, answer) = parse_answer(&read_to_close(&mut stream).await);
    assert_eq!(status, 200, "{answer}");
    assert!(answer["fitness"].as_f64().is_some_and(f64::is_finite), "{answer}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_queued_jobs_event_stream_sends_keep_alive_comments_from_its_start() {
    let interval = Duration::from_millis(200);
    let (base, _addr, state, _server) = start(ServiceConfig { sse_keep_alive: interval, ..config(1, 2) }).await;
    let client = reqwest::Client::new();
    let submit = |body: Value| {
        let (client, base) = (client.clone(), base.clone());
        async move {
            let job: Value = client
                .post(format!("{base}/v1/jobs"))
                .json(&body)
                .send()
                .await
                .expect("sent")
                .json()
                .await
                .expect("JSON");
            job["id"].as_str().expect("an id").to_owned()
        }
    };
    let running = submit(long_plan()).await;
    wait_busy(&state, 1, Duration::from_secs(5)).await;
    let queued = submit(long_plan()).await;
    let response = client.get(format!("{base}/v1/jobs/{queued}/events")).send().await.expect("sent");
    assert_eq!(response.status(), 200);
    let started = Instant::now();
    let mut stream = response.bytes_stream();
    let mut text = String::new();
    let mut first_comment = None;
    while started.elapsed() < Duration::from_millis(1100) {
        let Ok(Some(chunk)) = tokio::time::timeout(Duration::from_millis(1100), stream.next()).await else { break };
        text.push_str(&String::from_utf8_lossy(&chunk.expect("reads")));
        if first_comment.is_none() && text.lines().any(|l| l.starts_with(':')) {
            first_comment = Some(started.elapsed());
        }
    }
    let comments = text.lines().filter(|l| l.starts_with(':')).count();
    assert!(comments >= 3, "{comments} keep-alive comments in 1.1 s at a 200 ms interval:\n{text}");
    assert!(first_comment.is_some_and(|t| t < Duration::from_millis(600)), "first comment at {first_comment:?}");
    assert_eq!(state.jobs.pool().stats().queued, 1, "the job was not queued all along");
    for id in [queued, running] {
        client.delete(format!("{base}/v1/jobs/{id}")).send().await.expect("sent");
    }
}

#[tokio::test]
async fn fk_answers_while_every_worker_is_busy_and_the_queue_is_full_and_round_trips_through_ik() {
    let (state, app) = app_with(config(1, 0));
    let id = post(&app, "/v1/jobs", &long_plan()).await.body["id"].as_str().expect("id").to_owned();
    wait_busy(&state, 1, Duration::from_secs(10)).await;
    let joints = [0.1, -0.5, 1.0, 0.3, 1.2, -0.4];
    let fk = post(&app, "/v1/kinematics/fk", &json!({ "joints": joints })).await;
    assert_eq!(fk.status, StatusCode::OK, "{}", fk.text);
    // The pose it gives is one closed-form IK (also off the pool) maps back to the joints.
    let pose = json!({ "position": fk.body["pose"]["position"], "quaternion": fk.body["pose"]["quaternion"] });
    let ik = post(&app, "/v1/kinematics/ik", &json!({ "pose": pose, "seed": joints })).await;
    assert_eq!(ik.status, StatusCode::OK, "{}", ik.text);
    let nearest: Vec<f64> = ik.body["solutions"][0]["joints"]
        .as_array()
        .map(|q| q.iter().filter_map(Value::as_f64).collect())
        .unwrap_or_default();
    assert_eq!(nearest.len(), 6, "{}", ik.text);
    assert!(nearest.iter().zip(joints).all(|(a, b)| (a - b).abs() < 1e-6), "{nearest:?} vs {joints:?}");
    let _ = api_support::send(&app, Method::DELETE, &format!("/v1/jobs/{id}"), &Value::Null).await;
}
