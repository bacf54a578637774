//! `POST /v1/benchmarks` with `problems`: a MotionBenchMaker run as a job returns the same
//! table and rows as the library run (`eyrie mbm`), and bad runs are refused naming the field.

use crate::api_support;

use std::path::Path;
use std::time::Duration;

use api_support::{app_with, config, post, wait_finished};
use axum::http::StatusCode;
use eyrie::kinematics::ArmInput;
use eyrie::mbm::{MbmReport, MbmRow, MbmSettings, load_family, run_problems, urdf_arm_from_files};
use serde_json::{Value, json};

const MBM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/benchmarks/mbm-ur5");

fn spheres_arm() -> ArmInput {
    let at = |f: &str| Path::new(MBM).join(f);
    ArmInput::Urdf(urdf_arm_from_files(&at("ur5_spherized.urdf"), Some(&at("ur5.srdf")), Some("manipulator")).unwrap())
}

/// Rows without the timing (the only thing allowed to differ between two runs).
fn untimed(rows: &[MbmRow]) -> Vec<MbmRow> {
    rows.iter().cloned().map(|r| MbmRow { ms: None, ..r }).collect()
}

#[tokio::test]
async fn a_job_returns_the_table_and_rows_of_the_library_run() {
    let arm = spheres_arm();
    let robot = arm.robot().unwrap();
    let problems = load_family(&Path::new(MBM).join("table_pick_ur5"), &robot.joint_names(), None, Some(3)).unwrap();
    let settings = MbmSettings { seed: 4, problem_deadline_ms: 10_000, deadline_ms: None };
    let want = run_problems(&arm, &robot, &problems, &settings, None, &|_| {}, &mut |_, _| {}).unwrap();

    let (_, app) = app_with(config(1, 4));
    let body = json!({ "arm": arm, "problems": problems, "seed": 4 });
    let answer = post(&app, "/v1/benchmarks", &body).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
    let id = answer.body["id"].as_str().unwrap().to_owned();
    let job = wait_finished(&app, &id, Duration::from_secs(120)).await;
    assert_eq!((job["kind"].as_str(), job["status"].as_str()), (Some("mbm"), Some("succeeded")), "{job}");
    assert_eq!(job["progress"]["iteration"], json!(3));
    let got: MbmReport = serde_json::from_value(job["result"].clone()).unwrap();
    assert_eq!(got.seed, 4);
    assert_eq!(untimed(&got.rows), untimed(&want.rows));
    let families: Vec<&str> = got.table.iter().map(|s| s.family.as_str()).collect();
    assert_eq!(families, ["table_pick_ur5", "overall"]);
    assert_eq!((got.table[1].problems, got.table[1].valid), (want.table[1].problems, want.table[1].valid));
}

#[tokio::test]
async fn bad_runs_are_refused_naming_the_field() {
    let (_, app) = app_with(config(1, 4));
    let problem = |start: Value, scene: Value| json!({ "planning_scene": scene, "start": start, "goal": [0.0, -1.0, 1.0, 0.0, 0.5, 0.0] });
    let empty = json!({ "world": { "collision_objects": [] } });
    let q = json!([0.0, -1.0, 1.0, 0.0, 0.5, 0.0]);
    let cone = json!({ "world": { "collision_objects": [{ "id": "c",
        "primitives": [{ "type": "cone", "dimensions": [0.1, 0.1] }], "primitive_poses": [{}] }] } });
    let many: Vec<Value> = (0..1001).map(|_| problem(q.clone(), empty.clone())).collect();
    let cases = [
        (json!({ "arm": "ur5", "problems": [] }), "problems"),
        (json!({ "arm": "ur5", "problems": many }), "problems"),
        (json!({ "arm": "nobody", "problems": [problem(q.clone(), empty.clone())] }), "arm"),
        (json!({ "arm": "ur5", "problems": [problem(json!([0.0, 1.0]), empty.clone())] }), "problems[0].start"),
        (
            json!({ "arm": "ur5", "problems": [problem(q.clone(), empty.clone()), problem(q.clone(), cone)] }),
            "problems[1].planning_scene.world.collision_objects[0].primitives[0].type",
        ),
        (json!({ "arm": "ur5", "problems": [problem(q.clone(), empty.clone())], "deadline_ms": 0 }), "deadline_ms"),
        (
            json!({ "arm": "ur5", "problems": [problem(q.clone(), empty.clone())], "problem_deadline_ms": 0 }),
            "problem_deadline_ms",
        ),
        (json!({ "arm": "ur5", "problems": [{ "start": q, "goal": q }] }), "problems[0]"),
    ];
    for (body, field) in cases {
        let answer = post(&app, "/v1/benchmarks", &body).await;
        assert_eq!(answer.status, StatusCode::UNPROCESSABLE_ENTITY, "{field}: {}", answer.text);
        assert_eq!(answer.code(), "INVALID_REQUEST");
        assert!(answer.field().starts_with(field), "{field}: {}", answer.text);
    }
    // A Table 2 bench is still a Table 2 bench.
    let answer = post(&app, "/v1/benchmarks", &json!({ "scenarios": ["paper/one"], "runs": 1 })).await;
    assert_eq!(answer.status, StatusCode::ACCEPTED, "{}", answer.text);
}
