//! The third hardening pass: no request may take the service down and nothing grows without
//! bound. One test per finding: deep XML, idle HTTP/2, metric labels, long obstacle ids, the
//! registry on the async runtime, validation under a full pool, jerk in the sample bound,
//! collision cancellation, LIN sample periods, CSV-unsafe joint names, slow bodies, velocity
//! limits, arm names, collision link names, exports of failed and point-mode jobs, and the
//! reported clearance as a lower bound. Loopback only; every wait is bounded.

use crate::api_support;

use std::time::{Duration, Instant};

use axum::http::{Method, StatusCode};
use base64::Engine;
use eyrie::api::http::server::{self, ConnectionLimits, Server};
use eyrie::api::{AppState, ServiceConfig};
use serde_json::{Value, json};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

use api_support::{app_with, config, get, long_plan, post, quick_plan, send, send_raw, wait_busy, wait_finished};

/// A two-link URDF: a base and one revolute joint carrying a 5 cm ball 0.3 m out, with the
/// joint's name and velocity limit given.
fn urdf_with(joint: &str, velocity: &str) -> String {
    format!(
        r#"<robot name="r"><link name="base"/><link name="arm"><collision><origin xyz="0.3 0 0"/>
        <geometry><sphere radius="0.05"/></geometry></collision></link>
        <joint name="{joint}" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" velocity="{velocity}" effort="1"/></joint></robot>"#
    )
}

fn small_urdf() -> String {
    urdf_with("j1", "1.0")
}

/// `depth` elements nested inside `<robot>` (the text is about 7 bytes per level).
fn nested(depth: usize) -> String {
    format!("<robot name=\"deep\">{}{}</robot>", "<a>".repeat(depth), "</a>".repeat(depth))
}

async fn start(limits: ConnectionLimits, config: ServiceConfig) -> (std::net::SocketAddr, AppState, Server) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.expect("a free loopback port");
    let addr = listener.local_addr().expect("bound");
    let state = AppState::new(config);
    let server = server::spawn(listener, eyrie::app(state.clone()), limits, state.metrics.clone());
    (addr, state, server)
}

#[tokio::test]
async fn deeply_nested_xml_is_refused_on_every_route_that_takes_an_arm_and_in_the_srdf() {
    let (_, app) = app_with(config(1, 4));
    let deep = json!({ "urdf": nested(10_000) });
    let routes: [(Method, &str, Value); 6] = [
        (Method::PUT, "/v1/arms/deep", deep.clone()),
        (Method::POST, "/v1/plan", json!({ "arm": deep, "start": {"joints": [0.0]}, "goal": {"joints": [0.5]} })),
        (Method::POST, "/v1/jobs", json!({ "arm": deep, "start": {"joints": [0.0]}, "goal": {"joints": [0.5]} })),
        (Method::POST, "/v1/collision", json!({ "arm": deep, "configurations": [[0.0]] })),
        (Method::POST, "/v1/kinematics/fk", json!({ "arm": deep, "joints": [0.0] })),
        (
            Method::POST,
            "/v1/kinematics/ik",
            json!({ "arm": deep, "pose": {"position": [300.0, 0.0, 0.0], "quaternion": [0.0, 0.0, 0.0, 1.0]} }),
        ),
    ];
    for (method, uri, body) in routes {
        let answer = send(&app, method, uri, &body).await;
        assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{uri}: {}", answer.text);
        assert_eq!((answer.code(), answer.field()), ("INVALID_REQUEST", "arm.urdf"), "{uri}");
        assert!(answer.body["error"]["message"].as_str().unwrap_or("").contains("256"), "{uri}: {}", answer.text);
    }
    let srdf = json!({ "urdf": small_urdf(), "srdf": nested(10_000) });
    let answer = send(&app, Method::PUT, "/v1/arms/deep-srdf", &srdf).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert_eq!(answer.field(), "arm.srdf", "{}", answer.text);
    // The service is still up, and a document within the bound is judged on its content.
    assert_eq!(get(&app, "/healthz").await.status, StatusCode::OK);
    let shallow = send(&app, Method::PUT, "/v1/arms/shallow", &json!({ "urdf": nested(200) })).await;
    assert_eq!(shallow.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", shallow.text);
    assert!(!shallow.text.contains("256"), "{}", shallow.text);
}

/// Writes one HTTP/2 frame.
async fn frame(stream: &mut TcpStream, kind: u8, flags: u8, payload: &[u8]) {
    let n = payload.len();
    let mut bytes = vec![(n >> 16) as u8, (n >> 8) as u8, n as u8, kind, flags, 0, 0, 0, 0];
    bytes.extend_from_slice(payload);
    stream.write_all(&bytes).await.expect("writes a frame");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_idle_h2c_connection_that_answers_pings_is_closed_after_the_idle_timeout() {
    let limits = ConnectionLimits { header_timeout: Duration::from_millis(400), ..ConnectionLimits::default() };
    let (addr, _state, _server) = start(limits, config(1, 2)).await;
    let mut stream = TcpStream::connect(addr).await.expect("connects");
    stream.write_all(b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n").await.expect("preface");
    frame(&mut stream, 4, 0, &[]).await;
    let started = Instant::now();
    let mut buf = Vec::new();
    let (mut pings, mut goaway) = (0, false);
    let closed = tokio::time::timeout(Duration::from_secs(8), async {
        let mut chunk = [0u8; 4096];
        loop {
            // Answer every complete frame the server sent: SETTINGS with an ACK, PING with its ACK.
            while buf.len() >= 9 {
                let n = (usize::from(buf[0]) << 16) | (usize::from(buf[1]) << 8) | usize::from(buf[2]);
                if buf.len() < 9 + n {
                    break;
                }
                let (kind, flags) = (buf[3], buf[4]);
                let payload: Vec<u8> = buf[9..9 + n].to_vec();
                buf.drain(..9 + n);
                match (kind, flags & 1) {
                    (4, 0) => frame(&mut stream, 4, 1, &[]).await,
                    (6, 0) => {
                        pings += 1;
                        frame(&mut stream, 6, 1, &payload).await;
                    }
                    (7, _) => goaway = true,
                    _ => {}
                }
            }
            match stream.read(&mut chunk).await {
                Ok(0) | Err(_) => return,
                Ok(n) => buf.extend_from_slice(&chunk[..n]),
            }
        }
    })
    .await;
    assert!(closed.is_ok(), "still open after 8 s (answered {pings} pings)");
    let took = started.elapsed();
    assert!(took >= Duration::from_millis(350), "closed too early: {took:?}");
    assert!(goaway, "closed without a GOAWAY");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_event_stream_outlives_the_idle_timeout() {
    let limits = ConnectionLimits { header_timeout: Duration::from_millis(300), ..ConnectionLimits::default() };
    let cfg = ServiceConfig { sse_keep_alive: Duration::from_millis(100), ..config(1, 2) };
    let (addr, state, _server) = start(limits, cfg).await;
    let app = eyrie::app(state.clone());
    let job = post(&app, "/v1/jobs", &long_plan()).await;
    let id = job.body["id"].as_str().expect("id").to_owned();
    let mut stream = TcpStream::connect(addr).await.expect("connects");
    let request = format!("GET /v1/jobs/{id}/events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    stream.write_all(request.as_bytes()).await.expect("writes");
    let opened = Instant::now();
    let end = opened + Duration::from_millis(1500);
    let mut received = 0usize;
    let mut tail: Vec<u8> = Vec::new();
    let mut chunk = [0u8; 4096];
    while Instant::now() < end {
        match tokio::time::timeout(Duration::from_millis(500), stream.read(&mut chunk)).await {
            Ok(Ok(0) | Err(_)) => {
                // Only the job's end may end the stream, and it outlived the idle timeout.
                let text = String::from_utf8_lossy(&tail);
                let finished =
                    ["event: succeeded", "event: failed", "event: cancelled"].iter().any(|e| text.contains(e));
                assert!(finished, "the stream was closed after {received} bytes, before the job ended");
                assert!(opened.elapsed() > Duration::from_millis(300), "the job ended before the idle timeout");
                break;
            }
            Ok(Ok(n)) => {
                received += n;
                tail.extend_from_slice(&chunk[..n]);
                let keep = tail.len().saturating_sub(65_536);
                tail.drain(..keep);
            }
            Err(_) => {}
        }
    }
    assert!(received > 0);
    send(&app, Method::DELETE, &format!("/v1/jobs/{id}"), &Value::Null).await;
}

#[tokio::test]
async fn invented_methods_share_one_metrics_label() {
    let (_, app) = app_with(config(1, 4));
    for k in 0..300 {
        let method = Method::from_bytes(format!("INVENTED{k}").as_bytes()).expect("a token");
        send_raw(&app, method, "/healthz", None, Vec::new()).await;
    }
    let metrics = get(&app, "/metrics").await.text;
    assert!(!metrics.contains("INVENTED"), "an invented method became a label");
    assert!(metrics.contains("method=\"other\""), "{metrics}");
    let lines = metrics.lines().filter(|l| l.starts_with("eyrie_http_requests_total")).count();
    assert!(lines < 20, "{lines} request series");
}

#[tokio::test]
async fn a_long_obstacle_id_is_refused_before_any_configuration_is_checked() {
    let (_, app) = app_with(config(1, 4));
    let id = "x".repeat(100_000);
    let body = json!({
        "obstacles": [{ "id": id, "center": [2000.0, 0.0, 0.0], "radius": 10.0 }],
        "configurations": vec![vec![0.0; 6]; 10],
    });
    let answer = post(&app, "/v1/collision", &body).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", &answer.text[..answer.text.len().min(400)]);
    assert_eq!(answer.field(), "obstacles[0].id");
    assert!(answer.text.contains("128"), "{}", &answer.text[..answer.text.len().min(400)]);
    assert!(answer.text.len() < 4096, "the answer echoes the id: {} bytes", answer.text.len());
    let scene = json!({ "world": { "collision_objects": [{ "id": "y".repeat(5000),
        "primitives": [{"type": 1, "dimensions": [0.1, 0.1, 0.1]}], "primitive_poses": [{"position": {"x": 2.0}}] }] } });
    let answer =
        post(&app, "/v1/collision", &json!({ "planning_scene": scene, "configurations": [vec![0.0; 6]] })).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", &answer.text[..answer.text.len().min(400)]);
    assert_eq!(answer.field(), "planning_scene.world.collision_objects[0].id");
    // Within the bound, the verdict carries the id: a box around the tool point is the closest.
    let fk = post(&app, "/v1/kinematics/fk", &json!({ "joints": vec![0.0; 6] })).await;
    let ok = json!({ "obstacles": [{ "id": "t".repeat(128), "shape": "box", "size": [60.0, 60.0, 60.0],
        "pose": {"position": fk.body["pose"]["position"]} }], "configurations": [vec![0.0; 6]] });
    let answer = post(&app, "/v1/collision", &ok).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    assert_eq!(answer.body["results"][0]["closest"]["obstacle_id"].as_str().map(str::len), Some(128));
    // A URDF link name is repeated in every verdict too: bounded at registration.
    let long_link = small_urdf().replace("name=\"arm\"", &format!("name=\"{}\"", "l".repeat(5000)));
    let long_link = long_link.replace("child link=\"arm\"", &format!("child link=\"{}\"", "l".repeat(5000)));
    let answer = send(&app, Method::PUT, "/v1/arms/long", &json!({ "urdf": long_link })).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", &answer.text[..answer.text.len().min(300)]);
    assert!(answer.text.contains("128"), "{}", &answer.text[..answer.text.len().min(300)]);
}

/// A binary STL of a UV sphere of radius 0.2 m, `stacks × slices × 2` triangles.
fn sphere_stl(stacks: usize, slices: usize) -> Vec<u8> {
    let r = 0.2f32;
    let at = |i: usize, j: usize| {
        let (theta, phi) =
            (std::f32::consts::PI * i as f32 / stacks as f32, std::f32::consts::TAU * j as f32 / slices as f32);
        [r * theta.sin() * phi.cos(), r * theta.sin() * phi.sin(), r * theta.cos()]
    };
    let mut tris = Vec::new();
    for i in 0..stacks {
        for j in 0..slices {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            tris.push([a, b, c]);
            tris.push([a, c, d]);
        }
    }
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&u32::try_from(tris.len()).expect("fits").to_le_bytes());
    for t in tris {
        out.extend_from_slice(&[0u8; 12]);
        for v in t {
            for x in v {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        out.extend_from_slice(&[0u8; 2]);
    }
    out
}

/// A one-joint URDF arm whose link carries two large sphere meshes: seconds to build.
fn heavy_arm() -> Value {
    let urdf = r#"<robot name="heavy"><link name="base"/><link name="arm">
        <collision><origin xyz="0.5 0 0"/><geometry><mesh filename="a.stl"/></geometry></collision>
        <collision><origin xyz="0.9 0 0"/><geometry><mesh filename="b.stl"/></geometry></collision></link>
        <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
        <limit lower="-3" upper="3" velocity="1" effort="1"/></joint></robot>"#;
    let mesh = base64::engine::general_purpose::STANDARD.encode(sphere_stl(200, 250));
    json!({ "urdf": urdf, "meshes": { "a.stl": mesh, "b.stl": mesh } })
}

/// The longest `/healthz` answer (ms) while `work` runs, probing every 10 ms.
async fn healthz_while(client: &reqwest::Client, base: &str, work: impl Future<Output = ()>) -> f64 {
    let worst = std::cell::Cell::new(0.0f64);
    let probes = async {
        loop {
            let t = Instant::now();
            let ok = client.get(format!("{base}/healthz")).send().await.is_ok_and(|r| r.status().is_success());
            assert!(ok, "/healthz failed");
            worst.set(worst.get().max(t.elapsed().as_secs_f64() * 1e3));
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
    };
    tokio::select! {
        () = work => {}
        () = probes => {}
    }
    worst.get()
}

#[tokio::test]
async fn reading_the_registry_and_naming_a_heavy_arm_never_blocks_the_runtime() {
    // One runtime thread: any build on it would freeze `/healthz` for the whole build.
    let cfg = ServiceConfig { max_body_bytes: 32 << 20, ..config(1, 4) };
    let (base, state) = api_support::spawn_server(cfg).await;
    let client = reqwest::Client::new();
    let registered = Instant::now();
    let answer = client.put(format!("{base}/v1/arms/heavy")).json(&heavy_arm()).send().await.expect("sends");
    assert_eq!(answer.status(), reqwest::StatusCode::CREATED, "{}", answer.text().await.unwrap_or_default());
    let build_ms = registered.elapsed().as_secs_f64() * 1e3;
    let reads = async {
        for _ in 0..3 {
            let list = client.get(format!("{base}/v1/arms")).send().await.expect("lists");
            assert_eq!(list.status(), reqwest::StatusCode::OK);
            let one = client.get(format!("{base}/v1/arms/heavy")).send().await.expect("reads");
            assert_eq!(one.status(), reqwest::StatusCode::OK);
            let job = json!({ "arm": "heavy", "start": {"joints": [0.0]}, "goal": {"joints": [0.5]}, "refine": false });
            let submitted = client.post(format!("{base}/v1/jobs")).json(&job).send().await.expect("submits");
            assert_eq!(submitted.status(), reqwest::StatusCode::ACCEPTED);
            let id = submitted.json::<Value>().await.expect("json")["id"].as_str().expect("id").to_owned();
            let _ = client.delete(format!("{base}/v1/jobs/{id}")).send().await;
        }
    };
    let started = Instant::now();
    let worst = healthz_while(&client, &base, reads).await;
    let reads_ms = started.elapsed().as_secs_f64() * 1e3;
    assert!(build_ms > 600.0, "the arm built in {build_ms:.0} ms: not heavy enough to tell");
    assert!(reads_ms < build_ms, "three rounds of reads took {reads_ms:.0} ms, the build {build_ms:.0} ms: rebuilt");
    assert!(worst < build_ms / 3.0, "/healthz took up to {worst:.0} ms (the build takes {build_ms:.0} ms)");
    state.begin_shutdown();
}

#[tokio::test]
async fn invalid_requests_get_422_even_when_the_pool_is_full() {
    let (state, app) = app_with(ServiceConfig { max_deadline_ms: 60_000, ..config(1, 1) });
    let mut ids = Vec::new();
    for _ in 0..2 {
        let job = post(&app, "/v1/jobs", &long_plan()).await;
        assert_eq!(job.status, StatusCode::ACCEPTED, "{}", job.text);
        ids.push(job.body["id"].as_str().expect("id").to_owned());
    }
    wait_busy(&state, 1, Duration::from_secs(10)).await;
    let full = post(&app, "/v1/jobs", &long_plan()).await;
    assert_eq!(full.status, StatusCode::TOO_MANY_REQUESTS, "the pool is not full: {}", full.text);
    let bad_urdf = json!({ "urdf": "<robot" });
    let cases: [(Method, &str, Value, &str); 6] = [
        (Method::POST, "/v1/collision", json!({ "configurations": [[0.0, 0.0]] }), "configurations[0]"),
        (Method::POST, "/v1/collision", json!({ "arm": bad_urdf, "configurations": [[0.0]] }), "arm.urdf"),
        (Method::PUT, "/v1/arms/cell", bad_urdf.clone(), "arm.urdf"),
        (
            Method::POST,
            "/v1/plan",
            json!({ "arm": bad_urdf, "start": {"joints": [0.0]}, "goal": {"joints": [0.5]} }),
            "arm.urdf",
        ),
        (Method::POST, "/v1/kinematics/fk", json!({ "arm": bad_urdf, "joints": [0.0] }), "arm.urdf"),
        (Method::POST, "/v1/kinematics/workspace", json!({ "samples": 0 }), "samples"),
    ];
    for (method, uri, body, field) in cases {
        let answer = send(&app, method, uri, &body).await;
        assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{uri}: {}", answer.text);
        assert_eq!(answer.field(), field, "{uri}: {}", answer.text);
    }
    for id in ids {
        send(&app, Method::DELETE, &format!("/v1/jobs/{id}"), &Value::Null).await;
    }
}

/// An arm-mode request between joint vectors with per-joint jerk limits `jerk` (rad/s³).
fn jerky_request(jerk: f64, dt: f64) -> Value {
    json!({ "mode": "arm", "obstacles": [], "start": {"joints": vec![0.0; 6]}, "goal": {"joints": [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]},
        "dt": dt, "limits": { "max_jerk": vec![jerk; 6] } })
}

#[tokio::test]
async fn jerk_limits_count_in_the_sample_bound_before_any_planning() {
    let (_, app) = app_with(config(1, 8));
    // (32 · 1 rad / 1e-4 rad/s³)^(1/3) ≈ 68.4 s: 68,400 samples of 1 ms each, 273,600 for four.
    let batch = json!({ "requests": vec![jerky_request(1e-4, 0.001); 4] });
    let started = Instant::now();
    let answer = post(&app, "/v1/plan/batch", &batch).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", &answer.text[..answer.text.len().min(600)]);
    assert!(answer.field().ends_with(".dt"), "{}", answer.text);
    assert!(answer.text.contains("200000"), "{}", answer.text);
    // One item alone: (32 / 1e-6)^(1/3) ≈ 317 s, over the 100,000 samples of one answer.
    let answer = post(&app, "/v1/plan", &jerky_request(1e-6, 0.001)).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", &answer.text[..answer.text.len().min(600)]);
    assert_eq!(answer.field(), "dt", "{}", answer.text);
    assert!(started.elapsed() < Duration::from_secs(5), "planned before refusing: {:?}", started.elapsed());
}

#[tokio::test]
async fn a_collision_check_given_up_at_its_deadline_frees_its_worker() {
    let (state, app) = app_with(ServiceConfig { default_deadline_ms: 30, ..config(1, 4) });
    // 1,000 boxes and 10,000 configurations: far more than the 30 ms deadline if nobody stops it.
    let obstacles: Vec<Value> = (0..1000)
        .map(|k| {
            let (x, y) = (f64::from(k % 40) * 60.0 - 1200.0, f64::from(k / 40) * 60.0 - 750.0);
            json!({ "shape": "box", "size": [20.0, 20.0, 20.0], "pose": {"position": [x, y, 1500.0]} })
        })
        .collect();
    let configurations: Vec<Vec<f64>> =
        (0..10_000).map(|k| vec![f64::from(k) * 1e-4, -0.5, 0.8, 0.0, 0.6, 0.0]).collect();
    let started = Instant::now();
    let answer =
        post(&app, "/v1/collision", &json!({ "obstacles": obstacles, "configurations": configurations })).await;
    assert_eq!(answer.status, StatusCode::GATEWAY_TIMEOUT, "{}", &answer.text[..answer.text.len().min(300)]);
    assert_eq!(answer.code(), "TIMED_OUT");
    // The worker stops within one configuration of the flag.
    wait_busy(&state, 0, Duration::from_secs(2)).await;
    assert!(started.elapsed() < Duration::from_secs(10));
}

#[tokio::test]
async fn a_lin_motion_says_when_its_sample_period_grew_and_absurd_tool_speeds_are_refused() {
    let (_, app) = app_with(config(1, 4));
    let start = [0.3, -1.2, 1.4, -0.6, 1.1, 0.4];
    let fk = post(&app, "/v1/kinematics/fk", &json!({ "joints": start })).await;
    let p = fk.body["pose"]["position"]
        .as_array()
        .expect("position")
        .iter()
        .map(|v| v.as_f64().expect("mm"))
        .collect::<Vec<_>>();
    let lin = |extra: Value| {
        let mut body = json!({ "mode": "arm", "motion": "lin", "obstacles": [], "start": {"joints": start},
            "goal": {"position": [p[0] + 20.0, p[1], p[2]]}, "dt": 0.001 });
        body.as_object_mut().expect("object").extend(extra.as_object().expect("object").clone());
        body
    };
    let answer = post(&app, "/v1/plan", &lin(json!({ "max_tool_speed": 1e-300 }))).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", &answer.text[..answer.text.len().min(600)]);
    assert_eq!(answer.field(), "max_tool_speed");
    assert!(answer.text.contains("between 1 and 10000"), "{}", answer.text);
    // Slow enough to need over 100,000 samples of 1 ms: the period grows, and the answer says so.
    // About 100,000 samples to time and verify: allow the server's longest deadline.
    let answer = post(&app, "/v1/plan", &lin(json!({ "velocity_scaling": 1e-4, "deadline_ms": 120_000 }))).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", &answer.text[..answer.text.len().min(600)]);
    let used = answer.body["trajectory"]["points"][1]["time_from_start"].as_f64().expect("a second sample");
    assert!(used > 0.001, "the period stayed {used}");
    let warning = answer.body["warnings"].as_array().expect("warnings").iter().find(|w| w["code"] == "DT_INCREASED");
    let warning = warning.unwrap_or_else(|| panic!("no DT_INCREASED warning: {}", answer.body["warnings"]));
    assert_eq!(warning["details"]["dt"], json!(0.001));
    assert!((warning["details"]["dt_used"].as_f64().expect("dt_used") - used).abs() < 1e-9);
}

#[tokio::test]
async fn joint_names_that_would_break_a_csv_column_are_refused_at_registration() {
    let (_, app) = app_with(config(1, 4));
    for name in ["=HYPERLINK(&quot;x&quot;)", "a,b", "a&#10;b", "+1", "@cmd", "-j"] {
        let answer = send(&app, Method::PUT, "/v1/arms/csv", &json!({ "urdf": urdf_with(name, "1.0") })).await;
        assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{name}: {}", answer.text);
        assert_eq!(answer.field(), "arm.urdf", "{name}");
    }
    let mut dh = get(&app, "/v1/arms/default").await.body;
    dh["joint_names"] = json!(["j1", "j2", "j3", "j4", "j5", "a,b"]);
    let answer = send(&app, Method::PUT, "/v1/arms/csv", &dh).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert_eq!(answer.field(), "arm.joint_names[5]", "{}", answer.text);
    let fine = send(&app, Method::PUT, "/v1/arms/csv", &json!({ "urdf": urdf_with("wrist_3-joint", "1.0") })).await;
    assert_eq!(fine.status, StatusCode::CREATED, "{}", fine.text);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_body_that_stops_arriving_is_answered_408_after_the_body_timeout() {
    let limits = ConnectionLimits { body_timeout: Duration::from_millis(400), ..ConnectionLimits::default() };
    let (addr, _state, _server) = start(limits, config(1, 2)).await;
    let mut stream = TcpStream::connect(addr).await.expect("connects");
    let head = "POST /v1/kinematics/fk HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: 1000\r\n\r\n{\"joints\":";
    stream.write_all(head.as_bytes()).await.expect("writes");
    let started = Instant::now();
    let mut out = Vec::new();
    let mut chunk = [0u8; 4096];
    let read = tokio::time::timeout(Duration::from_secs(5), async {
        while !String::from_utf8_lossy(&out).contains("\r\n\r\n{") {
            match stream.read(&mut chunk).await {
                Ok(0) | Err(_) => return,
                Ok(n) => out.extend_from_slice(&chunk[..n]),
            }
        }
    })
    .await;
    assert!(read.is_ok(), "no answer within 5 s");
    let text = String::from_utf8_lossy(&out);
    assert!(text.starts_with("HTTP/1.1 408"), "{text}");
    assert!(text.contains("\"field\":\"body\""), "{text}");
    assert!(started.elapsed() >= Duration::from_millis(350), "{:?}", started.elapsed());
}

#[tokio::test]
async fn urdf_velocity_limits_are_checked_at_registration() {
    let (_, app) = app_with(config(1, 4));
    for velocity in ["1e-20", "-1", "nan"] {
        let answer = send(&app, Method::PUT, "/v1/arms/slow", &json!({ "urdf": urdf_with("j1", velocity) })).await;
        assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{velocity}: {}", answer.text);
        assert!(answer.text.contains("velocity"), "{velocity}: {}", answer.text);
    }
    // 0 is urdfdom's default, which MoveIt reads as no bound: Eyrie's default speed applies.
    for velocity in ["0", "0.25"] {
        let answer = send(&app, Method::PUT, "/v1/arms/slow", &json!({ "urdf": urdf_with("j1", velocity) })).await;
        assert!(answer.status.is_success(), "{velocity}: {}", answer.text);
    }
    let arm = get(&app, "/v1/arms/slow").await;
    assert_eq!(arm.status, StatusCode::OK);
}

#[tokio::test]
async fn arm_names_are_lower_case_without_dots() {
    let (_, app) = app_with(config(1, 4));
    let arm = json!({ "urdf": small_urdf() });
    for name in ["...", ".a", "a.b", "UR5", "Cell", "_x", "-x"] {
        let answer = send(&app, Method::PUT, &format!("/v1/arms/{name}"), &arm).await;
        assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{name}: {}", answer.text);
        assert_eq!(answer.field(), "name", "{name}");
    }
    let answer = send(&app, Method::PUT, "/v1/arms/cell_1-b", &arm).await;
    assert_eq!(answer.status, StatusCode::CREATED, "{}", answer.text);
}

#[tokio::test]
async fn a_urdf_arms_tool_point_in_an_obstacle_names_its_link() {
    let (_, app) = app_with(config(1, 4));
    let arm = json!({ "urdf": small_urdf() });
    let fk = post(&app, "/v1/kinematics/fk", &json!({ "arm": arm, "joints": [0.0] })).await;
    assert_eq!(fk.status, StatusCode::OK, "{}", fk.text);
    let tool = fk.body["pose"]["position"].clone();
    let request = json!({ "arm": arm, "mode": "arm", "start": {"joints": [0.0]}, "goal": {"joints": [1.0]},
        "obstacles": [{ "center": tool, "radius": 20.0 }] });
    let answer = post(&app, "/v1/plan", &request).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert_eq!(answer.code(), "START_IN_COLLISION", "{}", answer.text);
    let details = &answer.body["error"]["details"];
    assert_eq!(details["link_name"], json!("arm"), "{}", answer.text);
    assert!(details["link"].is_u64(), "{}", answer.text);
}

#[tokio::test]
async fn exports_of_a_failed_or_point_mode_job_answer_409_with_their_own_code() {
    let (state, app) = app_with(config(1, 4));
    let mut point = quick_plan("paper/one", 5);
    point["refine"] = json!(false);
    let job = post(&app, "/v1/jobs", &point).await;
    let id = job.body["id"].as_str().expect("id").to_owned();
    let done = wait_finished(&app, &id, Duration::from_secs(30)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let answer = get(&app, &format!("/v1/jobs/{id}/trajectory.csv")).await;
    assert_eq!(answer.status, StatusCode::CONFLICT, "{}", answer.text);
    assert_eq!(answer.code(), "NO_TRAJECTORY", "{}", answer.text);
    // A job that ends without a result: cancelled while it runs.
    let job = post(&app, "/v1/jobs", &long_plan()).await;
    let id = job.body["id"].as_str().expect("id").to_owned();
    wait_busy(&state, 1, Duration::from_secs(10)).await;
    send(&app, Method::DELETE, &format!("/v1/jobs/{id}"), &Value::Null).await;
    let done = wait_finished(&app, &id, Duration::from_secs(30)).await;
    assert_eq!(done["status"], "cancelled", "{done}");
    for export in ["trajectory.csv", "trajectory.urscript"] {
        let answer = get(&app, &format!("/v1/jobs/{id}/{export}")).await;
        assert_eq!(answer.status, StatusCode::CONFLICT, "{export}: {}", answer.text);
        assert_eq!(answer.code(), "JOB_FAILED", "{export}");
        assert!(answer.text.contains("cancelled"), "{}", answer.text);
    }
    let doc = get(&app, "/openapi.json").await.body;
    let responses = &doc["paths"]["/v1/jobs/{id}/trajectory.csv"]["get"]["responses"];
    assert!(
        responses["409"]["description"]
            .as_str()
            .is_some_and(|d| d.contains("JOB_FAILED") && d.contains("NO_TRAJECTORY"))
    );
}

#[tokio::test]
async fn the_reported_clearance_is_a_lower_bound_of_a_dense_independent_check() {
    let (_, app) = app_with(ServiceConfig { max_body_bytes: 16 << 20, ..config(2, 8) });
    // The arm given explicitly, so that the check below measures the very same bodies.
    let arm = get(&app, "/v1/arms/default").await.body;
    for scenario in ["arm/a3", "arm/a6"] {
        let plan =
            post(&app, "/v1/plan", &json!({ "scenario": scenario, "arm": arm, "seed": 3, "deadline_ms": 120_000 }))
                .await;
        assert_eq!(plan.status, StatusCode::OK, "{scenario}: {}", &plan.text[..plan.text.len().min(600)]);
        let reported = plan.body["path"]["min_clearance"].as_f64().expect("a clearance");
        let joints: Vec<Vec<f64>> = serde_json::from_value(plan.body["path"]["joints"].clone()).expect("joints");
        let obstacles = plan.body["obstacles"].clone();
        // Independent: every edge sampled densely, measured by `/v1/collision` (10,000 per request).
        let per_edge = (40_000 / joints.len().max(2)).max(50);
        let mut samples = Vec::new();
        for w in joints.windows(2) {
            for k in 0..=per_edge {
                let t = k as f64 / per_edge as f64;
                samples.push(w[0].iter().zip(&w[1]).map(|(a, b)| a + t * (b - a)).collect::<Vec<_>>());
            }
        }
        let mut dense = f64::INFINITY;
        for chunk in samples.chunks(10_000) {
            let body = json!({ "arm": arm, "obstacles": obstacles, "configurations": chunk });
            let answer = post(&app, "/v1/collision", &body).await;
            assert_eq!(answer.status, StatusCode::OK, "{}", &answer.text[..answer.text.len().min(600)]);
            for r in answer.body["results"].as_array().expect("results") {
                dense = dense.min(r["distance_mm"].as_f64().unwrap_or(f64::INFINITY));
            }
        }
        assert!(reported <= dense + 1e-9, "{scenario}: reported {reported} mm above the dense minimum {dense} mm");
        assert!(reported >= dense - 1.0, "{scenario}: reported {reported} mm far below the dense minimum {dense} mm");
    }
}
