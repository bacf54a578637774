//! `GET /v1/jobs/{id}/trajectory.csv` and `.urscript` against the job's own JSON trajectory,
//! the arm's `joint_names` in both, the jerk panel of `joints.svg`, the `limits` errors, and
//! `eyrie plan --trajectory-csv FILE`.

use crate::api_support;
use crate::plots_support as support;

use std::time::Duration;

use axum::http::{StatusCode, header};
use eyrie::kinematics::ArmSpec;
use serde_json::{Value, json};

use api_support::{app_with, config, get, post, wait_finished};
use support::polylines;

const NAMES: [&str; 6] = ["base", "shoulder", "elbow", "wrist_1", "wrist_2", "wrist_3"];

/// A jerk-limited arm-mode job on `arm/a3` at the CB3 rate (8 ms), with named joints.
async fn jerk_job(app: &axum::Router) -> Value {
    let mut arm = ArmSpec::paper();
    arm.joint_names = Some(NAMES.iter().map(|s| (*s).to_owned()).collect());
    let request = json!({
        "scenario": "arm/a3", "seed": 1, "arm": arm, "dt": 0.008,
        "limits": {"max_jerk": [40.0, 40.0, 40.0, 60.0, 60.0, 60.0]},
    });
    let answer = post(app, "/v1/jobs", &request).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
    let job = wait_finished(app, answer.body["id"].as_str().expect("id"), Duration::from_secs(120)).await;
    assert_eq!(job["status"], json!("succeeded"), "{job}");
    job
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

#[tokio::test]
async fn csv_and_urscript_reproduce_the_json_trajectory() {
    let (_, app) = app_with(config(1, 4));
    let job = jerk_job(&app).await;
    let id = job["id"].as_str().expect("id");
    let traj = &job["result"]["trajectory"];
    assert_eq!(traj["joint_names"], json!(NAMES));
    assert_eq!(job["result"]["jerk_limit"], json!([40.0, 40.0, 40.0, 60.0, 60.0, 60.0]));
    let points = traj["points"].as_array().expect("points");

    let csv = get(&app, &format!("/v1/jobs/{id}/trajectory.csv")).await;
    assert_eq!(csv.status, StatusCode::OK, "{}", csv.text);
    assert!(csv.headers[header::CONTENT_TYPE].to_str().expect("ascii").starts_with("text/csv"));
    let mut lines = csv.text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header.len(), 1 + 3 * 6);
    assert_eq!((header[0], header[1], header[7], header[18]), ("time", "base_pos", "base_vel", "wrist_3_acc"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().expect("number")).collect()).collect();
    assert_eq!(rows.len(), points.len());
    for (row, p) in rows.iter().zip(points) {
        // Shortest round-trip formatting: the CSV reads back to the JSON's numbers bit for bit.
        let mut want = vec![p["time_from_start"].as_f64().expect("time")];
        for key in ["positions", "velocities", "accelerations"] {
            want.extend(numbers(&p[key]));
        }
        assert_eq!(row, &want);
    }

    let script = get(&app, &format!("/v1/jobs/{id}/trajectory.urscript")).await;
    assert_eq!(script.status, StatusCode::OK, "{}", script.text);
    let servoj: Vec<&str> = script.text.lines().filter(|l| l.trim_start().starts_with("servoj(")).collect();
    assert_eq!(servoj.len(), points.len() - 1);
    for (line, p) in servoj.iter().zip(&points[1..]) {
        let inside = line.trim_start().trim_start_matches("servoj([");
        let (q, rest) = inside.split_once(']').expect("a joint list");
        let q: Vec<f64> = q.split(", ").map(|x| x.parse().expect("number")).collect();
        let want = numbers(&p["positions"]);
        assert!(q.iter().zip(&want).all(|(a, b)| (a - b).abs() <= 5e-10), "{line}");
        assert_eq!(rest, ", 0, 0, 0.008, 0.1, 300)");
    }
    assert!(script.text.starts_with("def eyrie_trajectory():") && script.text.contains("stopj("));

    // The joints figure: position, velocity, acceleration over every sample; jerk between them.
    let svg = get(&app, &format!("/v1/jobs/{id}/plots/joints.svg")).await;
    assert_eq!(svg.status, StatusCode::OK);
    let lines = polylines(&svg.text);
    assert_eq!(lines.iter().filter(|l| l.points.len() == points.len()).count(), 3 * 6);
    assert_eq!(lines.iter().filter(|l| l.points.len() == points.len() - 1).count(), 6);

    let unknown = get(&app, "/v1/jobs/00000000-0000-4000-8000-000000000000/trajectory.csv").await;
    assert_eq!(unknown.status, StatusCode::NOT_FOUND);
}

#[tokio::test]
async fn bad_limits_and_joint_names_are_422_naming_the_field() {
    let (_, app) = app_with(config(1, 4));
    let cases = [
        (json!({"scenario": "arm/a3", "limits": {"max_jerk": [1, 1, -1, 1, 1, 1]}}), "limits.max_jerk[2]"),
        (json!({"scenario": "arm/a3", "limits": {"max_velocity": [1, 1, 1]}}), "limits.max_velocity"),
    ];
    for (request, field) in cases {
        let answer = post(&app, "/v1/plan", &request).await;
        assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{}", answer.text);
        assert_eq!((answer.code(), answer.field()), ("INVALID_REQUEST", field), "{}", answer.text);
    }
    let mut arm = ArmSpec::paper();
    arm.max_jerk = Some(vec![0.0, 1.0, 1.0, 1.0, 1.0, 1.0]);
    let answer = post(&app, "/v1/plan", &json!({"scenario": "arm/a3", "arm": arm})).await;
    assert_eq!((answer.code(), answer.field()), ("INVALID_REQUEST", "arm.max_jerk[0]"), "{}", answer.text);
    arm.max_jerk = None;
    arm.joint_names = Some(vec!["a".into(), "b".into(), "c".into(), "d".into(), "e".into(), "a".into()]);
    let answer = post(&app, "/v1/plan", &json!({"scenario": "arm/a3", "arm": arm})).await;
    assert_eq!((answer.code(), answer.field()), ("INVALID_REQUEST", "arm.joint_names[5]"), "{}", answer.text);
}

#[test]
fn the_cli_writes_the_same_csv() {
    let dir = std::env::temp_dir().join(format!("eyrie-trajectory-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let (request, csv) = (dir.join("request.json"), dir.join("trajectory.csv"));
    let body = json!({"scenario": "arm/a2", "seed": 3, "dt": 0.002, "limits": {"max_jerk": vec![50.0; 6]}});
    std::fs::write(&request, body.to_string()).expect("request written");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_eyrie"))
        .args(["plan", "--request"])
        .arg(&request)
        .arg("--trajectory-csv")
        .arg(&csv)
        .output()
        .expect("eyrie runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let result: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let points = result["trajectory"]["points"].as_array().expect("points");
    let text = std::fs::read_to_string(&csv).expect("csv written");
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), points.len());
    for (k, (row, p)) in rows.iter().zip(points).enumerate() {
        let time: f64 = row.split(',').next().expect("time").parse().expect("number");
        assert_eq!(time, p["time_from_start"].as_f64().expect("time"));
        assert_eq!(time, k as f64 * 0.002, "row {k} off the 2 ms grid");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
