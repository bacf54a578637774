//! The `fk`, `ik` and `workspace` verbs print JSON, and fail with exit code 2 and the API's
//! error object on bad input.

use std::process::Command;

fn eyrie(args: &[&str]) -> (i32, serde_json::Value, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_eyrie")).args(args).output().expect("binary runs");
    let json = serde_json::from_slice(&out.stdout).unwrap_or(serde_json::Value::Null);
    (out.status.code().unwrap_or(-1), json, String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn fk_of_zero_is_the_known_pose() {
    let (code, json, _) = eyrie(&["fk", "--joints", "0,0,0,0,0,0"]);
    assert_eq!(code, 0);
    let p = &json["pose"]["position"];
    assert!((p[1].as_f64().unwrap_or(0.0) + 174.0).abs() < 1e-9 && (p[2].as_f64().unwrap_or(0.0) - 530.0).abs() < 1e-9);
}

#[test]
fn ik_of_the_second_known_pose_finds_its_joints() {
    let (_, fk, _) = eyrie(&["fk", "--joints", "0.1,-0.5,1.0,0.3,1.2,-0.4"]);
    let pos: Vec<String> = (0..3).map(|i| fk["pose"]["position"][i].to_string()).collect();
    let quat: Vec<String> = (0..4).map(|i| fk["pose"]["quaternion"][i].to_string()).collect();
    let (code, ik, _) = eyrie(&[
        "ik",
        "--position",
        &pos.join(","),
        "--quaternion",
        &quat.join(","),
        "--seed-joints",
        "0,-0.4,1,0.3,1.2,-0.4",
    ]);
    assert_eq!(code, 0);
    assert_eq!(ik["method"], "analytic");
    let best: Vec<f64> =
        ik["solutions"][0]["joints"].as_array().expect("joints").iter().filter_map(|v| v.as_f64()).collect();
    let want = [0.1, -0.5, 1.0, 0.3, 1.2, -0.4];
    assert!(best.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-6), "{best:?}");
}

#[test]
fn workspace_judges_the_paper_goal() {
    let (code, json, _) = eyrie(&["workspace", "--samples", "5000", "--point", "350,360,630"]);
    assert_eq!(code, 0);
    assert_eq!(json["point"]["within_reach"], false);
}

#[test]
fn bad_input_exits_2_with_a_message() {
    let (code, _, err) = eyrie(&["fk", "--joints", "1,2"]);
    assert_eq!(code, 2);
    assert!(err.contains(r#""field":"joints""#), "{err}");
    let (code, _, err) = eyrie(&["ik", "--position", "1,2,3", "--quaternion", "0,0,0,2"]);
    assert_eq!(code, 2);
    assert!(err.contains("unit quaternion"), "{err}");
    let (code, _, _) = eyrie(&["workspace", "--samples", "0"]);
    assert_eq!(code, 2);
}
