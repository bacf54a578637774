//! Every endpoint's happy path through the router (`oneshot`, no socket), checked against
//! independent values: the scenario files, the paper's FK values, the limits.

use crate::api_support;

use std::time::Duration;

use axum::http::{Method, StatusCode, header};
use eyrie::scenarios;
use serde_json::{Value, json};

use api_support::{app_with, config, get, post, quick_plan, send, wait_finished};

fn close(a: &Value, b: f64, tol: f64) -> bool {
    a.as_f64().is_some_and(|a| (a - b).abs() <= tol)
}

#[tokio::test]
async fn plan_returns_a_collision_free_path_from_the_scenarios_start_to_its_goal() {
    let (_, app) = app_with(config(1, 4));
    let scenario = scenarios::find("paper/two").expect("preset exists");
    let answer = post(&app, "/v1/plan", &quick_plan("paper/two", 3)).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    let path = &answer.body["path"];
    let points = path["points"].as_array().expect("points");
    let start = scenario.start.position.expect("paper start is a position");
    let goal = scenario.goal.position.expect("paper goal is a position");
    for k in 0..3 {
        assert!(close(&points[0][k], start[k], 1e-9));
        assert!(close(&points[points.len() - 1][k], goal[k], 1e-9));
    }
    let shortest = scenario.shortest_length.expect("paper scenarios know their shortest length");
    assert!(path["length"].as_f64().is_some_and(|l| l >= shortest - 1e-6), "{} < {shortest}", path["length"]);
    assert_eq!(path["collision_free"], json!(true));
    assert_eq!(answer.body["seed"], json!(3));
    assert_eq!(answer.body["convergence"].as_array().map(Vec::len), Some(20));
    assert!(answer.headers.contains_key("x-request-id"));
}

#[tokio::test]
async fn same_request_same_seed_gives_the_same_plan() {
    let (_, app) = app_with(config(2, 4));
    let a = post(&app, "/v1/plan", &quick_plan("paper/three", 11)).await;
    let b = post(&app, "/v1/plan", &quick_plan("paper/three", 11)).await;
    assert_eq!(a.body["path"], b.body["path"]);
    assert_eq!(a.body["convergence"], b.body["convergence"]);
}

#[tokio::test]
async fn batch_answers_each_item_alone() {
    let (_, app) = app_with(config(2, 8));
    let body =
        json!({ "requests": [quick_plan("paper/one", 1), { "waypoints": "three" }, quick_plan("paper/four", 2)] });
    let answer = post(&app, "/v1/plan/batch", &body).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    let results = answer.body["results"].as_array().expect("results");
    assert_eq!(results.len(), 3);
    assert_eq!(results[0]["status"], json!(200));
    assert_eq!(results[1]["status"], json!(422));
    assert_eq!(results[1]["error"]["field"], json!("requests[1].waypoints"));
    assert_eq!(results[2]["status"], json!(200));
    assert_eq!(results[2]["result"]["path"]["collision_free"], json!(true));
}

#[tokio::test]
async fn a_job_runs_to_success_and_is_listed_and_deleting_it_afterwards_changes_nothing() {
    let (_, app) = app_with(config(1, 4));
    let answer = post(&app, "/v1/jobs", &quick_plan("paper/one", 5)).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
    let id = answer.body["id"].as_str().expect("id").to_owned();
    assert_eq!(uuid::Uuid::parse_str(&id).map(|u| u.get_version_num()), Ok(4));
    assert_eq!(
        answer.headers.get(header::LOCATION).and_then(|v| v.to_str().ok()),
        Some(format!("/v1/jobs/{id}").as_str())
    );
    assert_eq!(answer.body["links"]["events"], json!(format!("/v1/jobs/{id}/events")));
    let job = wait_finished(&app, &id, Duration::from_secs(30)).await;
    assert_eq!(job["status"], json!("succeeded"), "{job}");
    assert_eq!(job["progress"]["iteration"], json!(20));
    assert_eq!(job["progress"]["iterations"], json!(20));
    assert_eq!(job["result"]["path"]["collision_free"], json!(true));
    let list = get(&app, "/v1/jobs?limit=5&status=succeeded").await;
    assert_eq!(list.status, StatusCode::OK);
    assert_eq!(list.body["total"], json!(1));
    assert_eq!(list.body["items"][0]["id"], json!(id));
    assert!(list.body["items"][0].get("result").is_none(), "listings leave results out");
    let none = get(&app, "/v1/jobs?status=running").await;
    assert_eq!(none.body["total"], json!(0));
    let delete = send(&app, Method::DELETE, &format!("/v1/jobs/{id}"), &Value::Null).await;
    assert_eq!(delete.status, StatusCode::OK);
    assert_eq!(delete.body["status"], json!("succeeded"));
}

#[tokio::test]
async fn fk_matches_the_papers_known_values() {
    let (_, app) = app_with(config(1, 1));
    let answer = post(&app, "/v1/kinematics/fk", &json!({ "joints": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0] })).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    let pose = &answer.body["pose"];
    for (k, want) in [0.0, -174.0, 530.0].into_iter().enumerate() {
        assert!(close(&pose["position"][k], want, 1e-9), "{pose}");
    }
    let rows = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]];
    for (r, row) in rows.iter().enumerate() {
        for (c, &want) in row.iter().enumerate() {
            assert!(close(&pose["rotation"][r][c], want, 1e-12), "{pose}");
        }
    }
    assert_eq!(answer.body["frames"].as_array().map(Vec::len), Some(7));
    let answer = post(&app, "/v1/kinematics/fk", &json!({ "joints": [0.1, -0.5, 1.0, 0.3, 1.2, -0.4] })).await;
    for (k, want) in [63.833, -124.892, 457.902].into_iter().enumerate() {
        assert!(close(&answer.body["pose"]["position"][k], want, 1e-3), "{}", answer.text);
    }
}

#[tokio::test]
async fn arms_and_scenarios_serve_the_built_in_data() {
    let (_, app) = app_with(config(1, 1));
    let arm = get(&app, "/v1/arms/default").await;
    assert_eq!(arm.status, StatusCode::OK);
    assert_eq!(arm.body["dh"].as_array().map(Vec::len), Some(6));
    assert_eq!(arm.body["dh"][1]["a"], json!(264.0));
    let list = get(&app, "/v1/scenarios").await;
    assert_eq!(list.body["scenarios"].as_array().map(Vec::len), Some(scenarios::all().len()));
    for uri in ["/v1/scenarios/paper/four", "/v1/scenarios/paper%2Ffour"] {
        let one = get(&app, uri).await;
        assert_eq!(one.status, StatusCode::OK, "{uri}: {}", one.text);
        assert_eq!(one.body["obstacles"].as_array().map(Vec::len), Some(4));
    }
}

#[tokio::test]
async fn health_readiness_metrics_and_the_document_answer() {
    let (state, app) = app_with(config(3, 7));
    let health = get(&app, "/healthz").await;
    assert_eq!((health.status, health.body["status"].clone()), (StatusCode::OK, json!("ok")));
    let ready = get(&app, "/readyz").await;
    assert_eq!(ready.status, StatusCode::OK);
    assert_eq!((ready.body["workers"].clone(), ready.body["queue_capacity"].clone()), (json!(3), json!(7)));
    post(&app, "/v1/plan", &quick_plan("paper/one", 1)).await;
    api_support::wait_busy(&state, 0, Duration::from_secs(5)).await;
    let metrics = get(&app, "/metrics").await;
    assert_eq!(metrics.status, StatusCode::OK);
    for line in [
        "eyrie_http_requests_total{method=\"POST\",route=\"/v1/plan\",status=\"200\"} 1",
        "eyrie_http_requests_total{method=\"GET\",route=\"/readyz\",status=\"200\"} 1",
        "eyrie_plan_duration_seconds_count 1",
        "eyrie_jobs{state=\"queued\"} 0",
        "eyrie_queue_depth 0",
        "eyrie_workers_busy 0",
        "eyrie_workers 3",
    ] {
        assert!(metrics.text.lines().any(|l| l == line), "missing `{line}` in\n{}", metrics.text);
    }
    let doc = get(&app, "/openapi.json").await;
    assert_eq!(doc.status, StatusCode::OK);
    assert!(doc.body["paths"]["/v1/plan"]["post"].is_object());
    state.begin_shutdown();
    let ready = get(&app, "/readyz").await;
    assert_eq!((ready.status, ready.body["status"].clone()), (StatusCode::SERVICE_UNAVAILABLE, json!("shutting_down")));
}

#[tokio::test]
async fn ik_recovers_the_joints_fk_was_given_and_workspace_reports_the_reach() {
    let (_, app) = app_with(config(1, 2));
    let q = [0.1, -0.5, 1.0, 0.3, 1.2, -0.4];
    let fk = post(&app, "/v1/kinematics/fk", &json!({ "joints": q })).await;
    let pose = json!({ "position": fk.body["pose"]["position"], "quaternion": fk.body["pose"]["quaternion"] });
    let ik = post(&app, "/v1/kinematics/ik", &json!({ "pose": pose, "seed": q })).await;
    assert_eq!(ik.status, StatusCode::OK, "{}", ik.text);
    assert_eq!(ik.body["method"], json!("analytic"));
    let best = &ik.body["solutions"][0]["joints"];
    assert!(q.iter().enumerate().all(|(k, &v)| close(&best[k], v, 1e-6)), "{best}");
    let with_rotation =
        json!({ "pose": { "position": fk.body["pose"]["position"], "rotation": fk.body["pose"]["rotation"] } });
    assert_eq!(post(&app, "/v1/kinematics/ik", &with_rotation).await.status, StatusCode::OK);
    let ws = post(&app, "/v1/kinematics/workspace", &json!({ "samples": 2000, "seed": 1 })).await;
    assert_eq!(ws.status, StatusCode::OK, "{}", ws.text);
    assert_eq!(ws.body["samples"], json!(2000));
    let sampled = ws.body["max_reach_shoulder_mm"].as_f64().expect("a reach");
    let analytic = ws.body["analytic_reach_shoulder_mm"].as_f64().expect("a reach");
    assert!(sampled > 0.0 && sampled <= analytic + 1e-6, "{sampled} vs {analytic}");
}

#[tokio::test]
async fn a_benchmark_job_reports_its_table_rows() {
    let (_, app) = app_with(config(1, 2));
    let spec = json!({ "scenarios": ["paper/one"], "algorithms": ["igeo", "de"], "runs": 2, "population": 10, "iterations": 10 });
    let answer = post(&app, "/v1/benchmarks", &spec).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
    let job = wait_finished(&app, answer.body["id"].as_str().expect("id"), Duration::from_secs(60)).await;
    assert_eq!((job["status"].clone(), job["kind"].clone()), (json!("succeeded"), json!("benchmark")), "{job}");
    let rows = job["result"]["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 2);
    assert!(rows.iter().all(|r| r["runs"] == json!(2) && r["scenario"] == json!("paper/one")));
    assert_eq!((job["progress"]["iteration"].clone(), job["progress"]["iterations"].clone()), (json!(4), json!(4)));
}

#[tokio::test]
async fn a_job_without_a_deadline_stops_at_the_servers_maximum() {
    let (_state, app) = app_with(eyrie::api::ServiceConfig { max_deadline_ms: 50, ..config(1, 4) });
    // 200 × 20,000 evaluations take seconds; the 50 ms maximum must end the job first.
    let answer = post(&app, "/v1/jobs", &api_support::long_plan()).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
    let id = answer.body["id"].as_str().unwrap_or_default().to_owned();
    let job = wait_finished(&app, &id, Duration::from_secs(30)).await;
    assert_eq!(job["status"], "failed", "{job}");
    assert_eq!(job["error"]["code"], "TIMED_OUT", "{job}");
}
