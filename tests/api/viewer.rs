//! The viewer's routes: `GET /v1/jobs/{id}/scene` against independent geometry (FK of the
//! trajectory's joints, the closest points on the spheres' surfaces, the job's own samples), a
//! failed job's pair, point mode, bounds; the static pages with their policy, and the token.

use crate::api_support;

use std::time::Duration;

use axum::http::{StatusCode, header};
use eyrie::kinematics::{ArmSpec, tool_pose};
use serde_json::{Value, json};

use api_support::{app_with, config, get, post, wait_finished};

/// Submits `request` as a job and waits for it to finish; returns its view.
async fn job(app: &axum::Router, path: &str, request: &Value) -> Value {
    let answer = post(app, path, request).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
    wait_finished(app, answer.body["id"].as_str().expect("id"), Duration::from_secs(120)).await
}

/// The scene of `job`, `200` asserted.
async fn scene(app: &axum::Router, job: &Value) -> Value {
    let answer = get(app, &format!("/v1/jobs/{}/scene", job["id"].as_str().expect("id"))).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    answer.body
}

fn v3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("a point");
    [0, 1, 2].map(|k| a[k].as_f64().expect("a number"))
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

fn joints(v: &Value) -> Vec<f64> {
    v.as_array().expect("joints").iter().map(|x| x.as_f64().expect("a number")).collect()
}

/// The scenario's obstacles, as the request gives them.
fn scenario(name: &str) -> Value {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/arm.json")).expect("arm.json");
    let all: Value = serde_json::from_str(&text).expect("JSON");
    all["scenarios"].as_array().expect("scenarios").iter().find(|s| s["name"] == name).expect("scenario").clone()
}

/// Asserts a closest-approach mark's `other_point` lies on sphere `s` and the two points are
/// `distance + clearance` apart (outside the sphere).
fn on_sphere(mark: &Value, s: &Value) {
    let (point, other) = (v3(&mark["point"]), v3(&mark["other_point"]));
    let radius = s["radius"].as_f64().expect("radius");
    assert!((dist(other, v3(&s["center"])) - radius).abs() < 1e-6, "{mark} is not on {s}");
    let gap = mark["distance"].as_f64().expect("distance") + mark["clearance"].as_f64().expect("clearance");
    if gap > 0.0 {
        assert!((dist(point, other) - gap).abs() < 1e-6, "points {} apart, gap {gap}: {mark}", dist(point, other));
    }
}

#[tokio::test]
async fn an_arm_job_s_scene_matches_fk_the_samples_and_the_sphere_surfaces() {
    let (_, app) = app_with(config(1, 4));
    // Without self-collision the closest approach is to an obstacle (the D-H capsule model).
    let request = json!({ "scenario": "arm/a3", "seed": 1, "self_collision": false });
    let done = job(&app, "/v1/jobs", &request).await;
    assert_eq!(done["status"], json!("succeeded"), "{done}");
    let s = scene(&app, &done).await;
    let trajectory = &done["result"]["trajectory"]["points"];
    let samples = trajectory.as_array().expect("samples").len();
    assert_eq!(s["trajectory_samples"], json!(samples));
    let frames = s["frames"].as_array().expect("frames");
    assert!(frames.len() == samples.min(eyrie::view::MAX_SCENE_FRAMES) && frames.len() >= 2, "{}", frames.len());
    assert_eq!((&frames[0]["sample"], &frames[frames.len() - 1]["sample"]), (&json!(0), &json!(samples - 1)));
    // Every frame's joints are the job's own sample, and its tool is FK of them.
    let arm = ArmSpec::paper();
    for f in frames {
        let i = f["sample"].as_u64().expect("sample") as usize;
        assert_eq!(f["joints"], trajectory[i]["positions"]);
        let tool = tool_pose(&arm, &joints(&f["joints"])).translation.vector;
        assert!(dist(v3(&f["tool"]), [tool.x, tool.y, tool.z]) < 1e-6, "frame {i}");
        assert_eq!(f["links"].as_array().map(Vec::len), Some(s["robot"]["links"].as_array().expect("links").len()));
    }
    // The D-H arm's bodies are its link capsules, of the scenario's link radius.
    let bodies: Vec<&Value> = s["robot"]["links"]
        .as_array()
        .expect("links")
        .iter()
        .flat_map(|l| l["bodies"].as_array().expect("bodies"))
        .collect();
    assert!(bodies.len() >= 6);
    assert!(bodies.iter().all(|b| b["shape"]["kind"] == json!("capsule") && b["shape"]["radius"] == json!(30.0)));
    // The obstacles as the scenario gives them, named as errors name them.
    let given = scenario("a3")["obstacles"].clone();
    let obstacles = s["obstacles"].as_array().expect("obstacles");
    assert_eq!(obstacles.len(), given.as_array().expect("given").len());
    for (k, o) in obstacles.iter().enumerate() {
        assert_eq!((&o["index"], &o["name"]), (&json!(k), &json!(format!("obstacles[{k}]"))));
        assert_eq!((&o["obstacle"]["center"], &o["obstacle"]["radius"]), (&given[k]["center"], &given[k]["radius"]));
    }
    // The closest approach lies on a sphere's surface, no closer than the trajectory's bound.
    let mark = &s["clearance"];
    assert_eq!(mark["kind"], json!("obstacle"), "{mark}");
    let hit: usize = mark["pair"][1]
        .as_str()
        .and_then(|n| n.strip_prefix("obstacles[")?.strip_suffix(']')?.parse().ok())
        .expect("pair");
    on_sphere(mark, &given[hit]);
    let bound = done["result"]["trajectory"]["min_clearance"].as_f64().expect("min_clearance");
    assert!(mark["distance"].as_f64().expect("distance") >= bound - 1e-6, "{mark} below {bound}");
    assert_eq!(mark["plan_min_clearance"], json!(bound));
    let k = mark["frame"].as_u64().expect("frame") as usize;
    assert_eq!(mark["time"], frames[k]["time"]);
    // Joint series: the frames' samples, the paper arm's limits, the peaks over every sample.
    let series = &s["joints"];
    assert_eq!(series["max_velocity"], json!(arm.max_velocity));
    for j in 0..6 {
        let peak = (0..samples).map(|i| trajectory[i]["velocities"][j].as_f64().expect("v").abs()).fold(0.0, f64::max);
        assert_eq!(series["peaks"]["velocity"][j], json!(peak));
        assert_eq!(series["velocity"][0][j], trajectory[0]["velocities"][j]);
    }
    assert_eq!(s["convergence"], done["result"]["convergence"]);
}

#[tokio::test]
async fn a_failed_job_s_scene_shows_the_goal_with_the_pair_of_its_error() {
    let (_, app) = app_with(config(1, 4));
    let a0 = scenario("a0");
    let fk = post(&app, "/v1/kinematics/fk", &json!({ "joints": a0["goal_joints"] })).await;
    let elbow = fk.body["frames"][2]["position"].clone();
    let blocker = json!({ "id": "blocker", "center": elbow, "radius": 40.0 });
    let mut obstacles = a0["obstacles"].as_array().expect("obstacles").clone();
    obstacles.push(blocker.clone());
    let request = json!({ "mode": "arm", "start": { "joints": a0["start_joints"] },
        "goal": { "joints": a0["goal_joints"] }, "obstacles": obstacles, "seed": 7 });
    let failed = job(&app, "/v1/jobs", &request).await;
    assert_eq!(
        (&failed["status"], &failed["error"]["code"]),
        (&json!("failed"), &json!("GOAL_IN_COLLISION")),
        "{failed}"
    );
    let s = scene(&app, &failed).await;
    let failure = &s["failure"];
    assert_eq!(failure["pair"], failed["error"]["details"]["pair"]);
    assert_eq!(failure["pair"][1], json!("blocker"));
    assert_eq!((&failure["endpoint"], &failure["error"]), (&json!("goal"), &failed["error"]));
    assert_eq!(failure["frame"]["joints"], a0["goal_joints"]);
    let contact = &failure["contact"];
    assert_eq!(contact["pair"], failure["pair"]);
    assert!(contact["distance"].as_f64().expect("distance") < 0.0, "{contact}");
    on_sphere(contact, &blocker);
    assert!(s["frames"].as_array().expect("frames").is_empty() && s.get("joints").is_none());
}

#[tokio::test]
async fn a_point_job_s_scene_has_its_path_and_a_benchmark_has_none() {
    let (_, app) = app_with(config(1, 4));
    let done = job(
        &app,
        "/v1/jobs",
        &json!({ "scenario": "paper/four", "population": 10, "iterations": 20, "seed": 3, "refine": false }),
    )
    .await;
    let s = scene(&app, &done).await;
    assert_eq!((&s["mode"], s.get("robot")), (&json!("point"), None));
    assert_eq!(s["path"], done["result"]["path"]["points"]);
    let mark = &s["clearance"];
    assert_eq!(mark["pair"][0], json!("path"));
    let hit: usize = mark["pair"][1]
        .as_str()
        .and_then(|n| n.strip_prefix("obstacles[")?.strip_suffix(']')?.parse().ok())
        .expect("pair");
    on_sphere(mark, &s["obstacles"][hit]["obstacle"]);
    // The point lies on the path: on one of its segments.
    let path: Vec<[f64; 3]> = s["path"].as_array().expect("path").iter().map(v3).collect();
    let p = v3(&mark["point"]);
    assert!(path.windows(2).any(|w| (dist(w[0], p) + dist(p, w[1]) - dist(w[0], w[1])).abs() < 1e-6), "{mark}");

    let bench =
        json!({ "scenarios": ["paper/one"], "algorithms": ["igeo"], "runs": 1, "population": 10, "iterations": 10 });
    let done = job(&app, "/v1/benchmarks", &bench).await;
    let answer = get(&app, &format!("/v1/jobs/{}/scene", done["id"].as_str().expect("id"))).await;
    assert_eq!((answer.status, answer.code()), (StatusCode::NOT_FOUND, "NOT_FOUND"), "{}", answer.text);
    assert_eq!(answer.body["error"]["details"]["reason"], json!("NOT_A_PLAN"));
    let unknown = get(&app, "/v1/jobs/00000000-0000-4000-8000-000000000000/scene").await;
    assert_eq!(unknown.status, StatusCode::NOT_FOUND);
}

#[tokio::test]
async fn the_pages_are_static_under_a_policy_and_the_data_needs_the_token() {
    let token = "s3cret-viewer";
    let (_, app) = app_with(eyrie::api::ServiceConfig { api_token: Some(token.to_owned()), ..config(1, 4) });
    let id = "00000000-0000-4000-8000-000000000000";
    for (path, kind) in [
        ("/".to_owned(), "text/html"),
        (format!("/v1/jobs/{id}/view"), "text/html"),
        ("/viewer/app.js".to_owned(), "text/javascript"),
        ("/viewer/three.min.js".to_owned(), "text/javascript"),
        ("/viewer/style.css".to_owned(), "text/css"),
    ] {
        let answer = get(&app, &path).await;
        assert_eq!(answer.status, StatusCode::OK, "{path}: {}", answer.text);
        assert!(answer.headers[header::CONTENT_TYPE].to_str().is_ok_and(|t| t.starts_with(kind)), "{path}");
        let policy = answer.headers[header::CONTENT_SECURITY_POLICY].to_str().expect("ASCII");
        assert!(policy.contains("script-src 'self'") && !policy.contains("unsafe"), "{path}: {policy}");
    }
    // The pages load their scripts from files only: no inline script, no handler attribute.
    for page in ["/", &format!("/v1/jobs/{id}/view")] {
        let html = get(&app, page).await.text;
        let scripts: Vec<&str> = html.split("<script").skip(1).collect();
        assert!(
            !scripts.is_empty() && scripts.iter().all(|s| s.contains("src=\"/viewer/") && s.contains("></script>"))
        );
        assert!(!html.contains(" onclick=") && !html.contains(" onload="), "{page}");
    }
    for path in ["/viewer/nope.js", "/viewer/index.html", "/v1/jobs/not-a-uuid/view"] {
        assert_eq!(get(&app, path).await.status, StatusCode::NOT_FOUND, "{path}");
    }
    for path in [format!("/v1/jobs/{id}/scene"), "/v1/jobs".to_owned(), format!("/v1/jobs/{id}/viewx")] {
        let answer = get(&app, &path).await;
        assert_eq!((answer.status, answer.code()), (StatusCode::UNAUTHORIZED, "UNAUTHORIZED"), "{path}");
    }
    assert!(eyrie::api::routes::viewer::asset_bytes() <= eyrie::api::routes::viewer::ASSET_BUDGET_BYTES);
}
