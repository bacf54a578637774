//! `GET /v1/jobs/{id}/plots/{figure}`: SVG for finished jobs, the request's arm's limits in
//! `joints.svg`, clear `404`s for figures a job does not have.

use crate::api_support;
use crate::plots_support as support;

use std::time::Duration;

use axum::http::{StatusCode, header};
use eyrie::kinematics::ArmSpec;
use serde_json::{Value, json};

use api_support::{Answer, app_with, config, get, post, wait_finished};
use support::{polylines, texts};

/// Submits `request` to `path`, waits for the job to succeed; returns its view.
async fn finished_job(app: &axum::Router, path: &str, request: &Value) -> Value {
    let answer = post(app, path, request).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
    let job = wait_finished(app, answer.body["id"].as_str().expect("id"), Duration::from_secs(60)).await;
    assert_eq!(job["status"], json!("succeeded"), "{job}");
    job
}

/// `GET` one figure of `job`.
async fn figure(app: &axum::Router, job: &Value, name: &str) -> Answer {
    get(app, &format!("/v1/jobs/{}/plots/{name}", job["id"].as_str().expect("id"))).await
}

/// Asserts `answer` is a `200` SVG document and returns its text.
fn svg(answer: &Answer) -> &str {
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    assert_eq!(answer.headers[header::CONTENT_TYPE], "image/svg+xml");
    assert!(roxmltree::Document::parse(&answer.text).is_ok(), "not XML");
    &answer.text
}

#[tokio::test]
async fn joints_draw_the_paper_arm_s_shared_limits_or_a_custom_arm_s_own() {
    let (_, app) = app_with(config(1, 4));
    let paper = finished_job(&app, "/v1/jobs", &json!({ "scenario": "arm/a3", "seed": 1 })).await;
    assert!(paper.get("arm").is_none(), "no arm kept for the paper arm: {}", paper["arm"]);
    let samples = paper["result"]["trajectory"]["points"].as_array().expect("arm mode has a trajectory").len();
    let answer = figure(&app, &paper, "joints.svg").await;
    let joints = svg(&answer);
    assert_eq!(polylines(joints).iter().filter(|l| l.points.len() == samples).count(), 3 * 6);
    assert!(texts(joints).iter().any(|t| t == "limits (dashed)"));

    let mut arm = ArmSpec::paper();
    arm.max_velocity = (0..6).map(|j| 3.5 + 0.5 * j as f64).collect();
    let request = json!({ "scenario": "arm/a3", "seed": 1, "arm": arm });
    let custom = finished_job(&app, "/v1/jobs", &request).await;
    assert_eq!(custom["arm"]["max_velocity"], json!([3.5, 4.0, 4.5, 5.0, 5.5, 6.0]));
    let answer = figure(&app, &custom, "joints.svg").await;
    assert!(texts(svg(&answer)).iter().any(|t| t == "limits (dashed, joint colour)"));
    for name in ["convergence.svg", "path.svg"] {
        svg(&figure(&app, &custom, name).await);
    }
}

#[tokio::test]
async fn a_plan_without_trajectory_has_no_joints_and_a_benchmark_only_convergence() {
    let (_, app) = app_with(config(1, 4));
    let request = json!({ "scenario": "paper/four", "population": 10, "iterations": 20, "seed": 3 });
    let plan = finished_job(&app, "/v1/jobs", &request).await;
    let answer = figure(&app, &plan, "convergence.svg").await;
    assert!(polylines(svg(&answer)).iter().any(|l| l.points.len() == 20), "one point per iteration");
    if plan["result"]["trajectory"].is_null() {
        let answer = figure(&app, &plan, "joints.svg").await;
        assert_eq!((answer.status, answer.code()), (StatusCode::NOT_FOUND, "NOT_FOUND"), "{}", answer.text);
        assert_eq!(answer.body["error"]["details"]["reason"], json!("NO_TRAJECTORY"));
    }
    let spec = json!({ "scenarios": ["paper/one"], "algorithms": ["igeo", "de"], "runs": 2, "population": 10, "iterations": 10 });
    let bench = finished_job(&app, "/v1/benchmarks", &spec).await;
    svg(&figure(&app, &bench, "convergence.svg").await);
    let answer = figure(&app, &bench, "path.svg").await;
    assert_eq!(answer.status, StatusCode::NOT_FOUND);
    assert_eq!(answer.body["error"]["details"]["reason"], json!("NOT_A_PLAN"));
}
