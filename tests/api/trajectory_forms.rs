//! The answer's `trajectory` forms: `samples` (default) is plain `serde_json` of `Vec<f64>`
//! rows byte for byte; `waypoints` holds the full trajectory's own samples at its instants;
//! `none` leaves the trajectory out; an unknown form is a 422 naming the field.

use crate::api_support;

use std::time::Duration;

use axum::http::StatusCode;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use api_support::{Answer, app_with, config, get, post, wait_finished};

/// A trajectory sample as the ROS message has it, each vector its own `Vec<f64>`: the
/// reference the answer's bytes are compared with.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReferencePoint {
    time_from_start: f64,
    positions: Vec<f64>,
    velocities: Vec<f64>,
    accelerations: Vec<f64>,
}

/// The trajectory of the answer, field for field in the documented order.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReferenceTrajectory {
    joint_names: Vec<String>,
    points: Vec<ReferencePoint>,
    duration: f64,
    min_clearance: Option<f64>,
}

/// Arm-mode plans of two scenarios with obstacles (a detour with inner waypoints).
fn arm_plans() -> Vec<Value> {
    ["arm/a1", "arm/a3"].iter().map(|s| json!({ "scenario": s, "mode": "arm", "seed": 3 })).collect()
}

async fn plan(app: &axum::Router, request: &Value, form: Option<&str>) -> Answer {
    let mut request = request.clone();
    if let Some(form) = form {
        request["trajectory"] = json!(form);
    }
    let answer = post(app, "/v1/plan", &request).await;
    assert_eq!(answer.status, StatusCode::OK, "{}", answer.text);
    answer
}

fn points(answer: &Value) -> &Vec<Value> {
    answer["trajectory"]["points"].as_array().expect("trajectory points")
}

#[tokio::test]
async fn the_default_answer_is_plain_serde_json_of_vec_rows() {
    let (_, app) = app_with(config(1, 4));
    for request in arm_plans() {
        let answer = plan(&app, &request, None).await;
        let reference: ReferenceTrajectory =
            serde_json::from_value(answer.body["trajectory"].clone()).expect("a trajectory of vectors");
        assert!(reference.points.len() > 10, "{} samples", reference.points.len());
        let written = serde_json::to_string(&reference).expect("json");
        let expected = format!("\"trajectory\":{written}");
        assert!(answer.text.contains(&expected), "the answer's trajectory differs from the reference's bytes");
        assert_eq!(answer.body["tool_path"].as_array().map(Vec::len), Some(reference.points.len()));
    }
}

#[tokio::test]
async fn waypoints_are_the_full_trajectorys_samples_at_the_same_instants() {
    let (_, app) = app_with(config(1, 4));
    for request in arm_plans() {
        let full = plan(&app, &request, None).await.body;
        let compact = plan(&app, &request, Some("waypoints")).await.body;
        let (all, kept) = (points(&full), points(&compact));
        let joints = full["path"]["joints"].as_array().expect("joint waypoints");
        assert!(kept.len() >= 2 && kept.len() <= joints.len(), "{} kept of {} waypoints", kept.len(), joints.len());
        assert_eq!(kept.first(), all.first());
        assert_eq!(kept.last(), all.last());
        let tool = |a: &Value| a["tool_path"].as_array().cloned().expect("tool path");
        let (all_tool, kept_tool) = (tool(&full), tool(&compact));
        assert_eq!(kept_tool.len(), kept.len());
        let mut previous = None;
        for (p, tool_point) in kept.iter().zip(&kept_tool) {
            let at =
                all.iter().position(|q| q["time_from_start"] == p["time_from_start"]).expect("an instant of the full");
            assert_eq!(p, &all[at], "sample at {}", p["time_from_start"]);
            assert_eq!(tool_point, &all_tool[at]);
            assert!(previous.is_none_or(|k| at > k), "in time order");
            previous = Some(at);
        }
        for field in ["path", "optimizer_path", "convergence", "seed", "warnings"] {
            assert_eq!(compact[field], full[field], "{field}");
        }
        for field in ["joint_names", "duration", "min_clearance"] {
            assert_eq!(compact["trajectory"][field], full["trajectory"][field], "{field}");
        }
    }
}

#[tokio::test]
async fn none_leaves_the_trajectory_out_and_keeps_the_path() {
    let (_, app) = app_with(config(1, 4));
    let request = &arm_plans()[0];
    let full = plan(&app, request, None).await.body;
    let bare = plan(&app, request, Some("none")).await.body;
    assert_eq!(bare["trajectory"], Value::Null);
    assert!(bare.get("tool_path").is_none(), "{bare}");
    for field in ["path", "optimizer_path", "convergence", "evaluations", "warnings"] {
        assert_eq!(bare[field], full[field], "{field}");
    }
}

#[tokio::test]
async fn an_unknown_form_is_a_422_naming_the_field() {
    let (_, app) = app_with(config(1, 4));
    let mut request = arm_plans()[0].clone();
    request["trajectory"] = json!("every_other");
    let answer = post(&app, "/v1/plan", &request).await;
    assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
    assert_eq!(answer.field(), "trajectory", "{}", answer.text);
    let batch = post(&app, "/v1/plan/batch", &json!({ "requests": [request] })).await;
    assert_eq!(batch.body["results"][0]["status"], json!(422), "{}", batch.text);
    assert_eq!(batch.body["results"][0]["error"]["field"], json!("requests[0].trajectory"));
}

#[tokio::test]
async fn a_job_answers_in_its_form_and_exports_every_sample() {
    let (_, app) = app_with(config(1, 4));
    let request = &arm_plans()[0];
    let full = plan(&app, request, None).await.body;
    let mut compact = request.clone();
    compact["trajectory"] = json!("waypoints");
    let job = post(&app, "/v1/jobs", &compact).await;
    let id = job.body["id"].as_str().expect("id").to_owned();
    let done = wait_finished(&app, &id, Duration::from_secs(60)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let fetched = get(&app, &format!("/v1/jobs/{id}")).await.body;
    let kept = points(&fetched["result"]);
    assert!(kept.len() < points(&full).len());
    assert_eq!(kept.last(), points(&full).last());
    let csv = get(&app, &format!("/v1/jobs/{id}/trajectory.csv")).await;
    assert_eq!(csv.status, StatusCode::OK, "{}", csv.text);
    assert_eq!(csv.text.lines().count(), 1 + points(&full).len(), "a header and every sample");
}
