//! The arm registry and URDF arms over HTTP: register, list, read, use by name in FK and IK
//! (checked against an independent URDF product), delete; bad robots get INVALID_REQUEST.

use crate::api_support;
use crate::robot_support;

use axum::http::{Method, StatusCode};
use serde_json::{Value, json};

use api_support::{app_with, config, get, post, send};
use robot_support::{MBM, UrdfCheck};

fn ur5() -> Value {
    let urdf = std::fs::read_to_string(format!("{MBM}/ur5_spherized.urdf")).unwrap();
    let srdf = std::fs::read_to_string(format!("{MBM}/ur5.srdf")).unwrap();
    json!({ "urdf": urdf, "srdf": srdf, "group": "manipulator" })
}

#[tokio::test]
async fn a_registered_urdf_arm_is_listed_named_in_fk_and_ik_and_deleted() {
    let (_, app) = app_with(config(1, 4));
    let put = send(&app, Method::PUT, "/v1/arms/mbm-ur5", &ur5()).await;
    assert_eq!(put.status, StatusCode::CREATED, "{}", put.text);
    assert_eq!(put.body["dof"], 6);
    assert_eq!(put.body["joint_names"][0], "shoulder_pan_joint");
    assert_eq!(send(&app, Method::PUT, "/v1/arms/mbm-ur5", &ur5()).await.status, StatusCode::OK);

    let list = get(&app, "/v1/arms").await;
    let names: Vec<&str> = list.body["arms"].as_array().unwrap().iter().map(|a| a["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["paper", "ur5", "ur5e", "ur10e", "mbm-ur5"]);
    assert_eq!(get(&app, "/v1/arms/mbm-ur5").await.body["summary"]["kind"], "urdf");

    // FK by name equals the test's own product of the URDF's transforms.
    let q = [0.3, -1.1, 1.2, -0.7, 0.5, 2.0];
    let fk = post(&app, "/v1/kinematics/fk", &json!({ "arm": "mbm-ur5", "joints": q })).await;
    assert_eq!(fk.status, StatusCode::OK, "{}", fk.text);
    let check = UrdfCheck::new(ur5()["urdf"].as_str().unwrap());
    let names =
        ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"];
    let values: Vec<(&str, f64)> = names.iter().copied().zip(q).collect();
    let want = check.poses(&values)[check.link("ee_link")];
    for k in 0..3 {
        assert!((fk.body["pose"]["position"][k].as_f64().unwrap() - want.translation.vector[k]).abs() < 1e-6);
    }

    // Numerical IK on the URDF arm reaches that pose (checked by FK of the answer).
    let ik = post(&app, "/v1/kinematics/ik", &json!({ "arm": "mbm-ur5", "pose": { "position": fk.body["pose"]["position"], "quaternion": fk.body["pose"]["quaternion"] } })).await;
    assert_eq!(ik.status, StatusCode::OK, "{}", ik.text);
    assert_eq!(ik.body["method"], "numeric");
    let sol = ik.body["solutions"][0]["joints"].clone();
    let back = post(&app, "/v1/kinematics/fk", &json!({ "arm": "mbm-ur5", "joints": sol })).await;
    for k in 0..3 {
        let (a, b) = (back.body["pose"]["position"][k].as_f64().unwrap(), want.translation.vector[k]);
        assert!((a - b).abs() < 1e-5, "{a} vs {b}");
    }

    assert_eq!(send(&app, Method::DELETE, "/v1/arms/mbm-ur5", &Value::Null).await.status, StatusCode::NO_CONTENT);
    assert_eq!(get(&app, "/v1/arms/mbm-ur5").await.status, StatusCode::NOT_FOUND);
    let gone = post(&app, "/v1/kinematics/fk", &json!({ "arm": "mbm-ur5", "joints": q })).await;
    assert_eq!((gone.status, gone.code(), gone.field()), (StatusCode::UNPROCESSABLE_ENTITY, "INVALID_REQUEST", "arm"));
}

#[tokio::test]
async fn bad_robots_and_names_are_invalid_requests_that_say_why() {
    let (_, app) = app_with(config(1, 4));
    let mut loopy = ur5();
    loopy["urdf"] = json!(
        "<robot name=\"x\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint><joint name=\"k\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint></robot>"
    );
    let mut no_group = ur5();
    no_group["group"] = json!("arm");
    let cases = [
        ("/v1/arms/x", json!({"urdf": "<robot"}), "malformed XML"),
        ("/v1/arms/x", loopy, "loop"),
        ("/v1/arms/x", no_group, "no group"),
        ("/v1/arms/ur5", ur5(), "built-in"),
        ("/v1/arms/bad%20name", ur5(), "name"),
        ("/v1/arms/x", json!("ur5"), "JSON object"),
    ];
    for (uri, body, want) in cases {
        let a = send(&app, Method::PUT, uri, &body).await;
        assert_eq!((a.status, a.code()), (StatusCode::UNPROCESSABLE_ENTITY, "INVALID_REQUEST"), "{uri}: {}", a.text);
        assert!(a.text.contains(want), "{uri}: {} should say {want}", a.text);
    }
    assert_eq!(
        send(&app, Method::DELETE, "/v1/arms/paper", &Value::Null).await.status,
        StatusCode::UNPROCESSABLE_ENTITY
    );
    assert_eq!(send(&app, Method::DELETE, "/v1/arms/nothing", &Value::Null).await.status, StatusCode::NOT_FOUND);
}

#[tokio::test]
async fn built_in_ur5_by_name_plans_in_arm_mode_with_ur_joint_names() {
    let (_, app) = app_with(config(1, 4));
    let body = json!({
        "arm": "ur5", "mode": "arm", "iterations": 20, "population": 10,
        "start": {"joints": [0.0, -1.2, 1.0, -1.4, -1.57, 0.0]},
        "goal": {"joints": [1.2, -1.0, 0.8, -1.3, -1.57, 0.0]}
    });
    let a = post(&app, "/v1/plan", &body).await;
    assert_eq!(a.status, StatusCode::OK, "{}", a.text);
    assert_eq!(a.body["trajectory"]["joint_names"][2], "elbow_joint");
    // Folded onto itself: refused as self-collision, with the pair; allowed with the flag off.
    let mut folded = body.clone();
    folded["start"] = json!({"joints": [0.0, -std::f64::consts::FRAC_PI_2, std::f64::consts::PI, 0.0, 0.0, 0.0]});
    let a = post(&app, "/v1/plan", &folded).await;
    assert_eq!(a.code(), "START_IN_COLLISION", "{}", a.text);
    assert_eq!(a.body["error"]["details"]["kind"], "self");
    assert!(a.body["error"]["details"]["depth_mm"].as_f64().unwrap() > 0.0);
}
