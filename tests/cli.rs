//! The CLI speaks the API's language: the same JSON as the API for the same request, `--arm` in
//! every form the API's `arm` takes, `--seed` the random seed, one error dialect (the API's error
//! object on stderr, non-zero exit), `eyrie plan FILE|-`, current help texts, no colours in logs.

#[path = "api_support/mod.rs"]
mod support;

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// What one run of the binary gave.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

impl Run {
    fn json(&self) -> Value {
        serde_json::from_str(&self.stdout).unwrap_or_else(|e| panic!("stdout is not JSON ({e}): {}", self.stdout))
    }

    /// The stderr of a failure, checked to be exactly one line holding the API's error object.
    fn error(&self) -> Value {
        assert_ne!(self.code, 0, "a failure exits non-zero; stderr: {}", self.stderr);
        assert!(self.stdout.is_empty(), "nothing on stdout on failure: {}", self.stdout);
        let lines: Vec<&str> = self.stderr.lines().collect();
        assert_eq!(lines.len(), 1, "one line on stderr: {}", self.stderr);
        let body: Value = serde_json::from_str(lines[0]).unwrap_or_else(|e| panic!("not JSON ({e}): {}", lines[0]));
        let error = body["error"].clone();
        let object = error.as_object().unwrap_or_else(|| panic!("no error object: {body}"));
        assert!(object.keys().all(|k| ["code", "message", "field", "details"].contains(&k.as_str())), "{body}");
        assert!(error["message"].as_str().is_some_and(|m| !m.is_empty()), "{body}");
        // The code is one of the API's, as its OpenAPI document lists them.
        let code = error["code"].as_str().unwrap_or_default().to_owned();
        assert!(api_codes().contains(&code), "{code} is not an API error code");
        error
    }
}

/// The error codes of the API's OpenAPI document.
fn api_codes() -> Vec<String> {
    let doc: Value = serde_json::from_str(&eyrie::api::openapi::document_text()).expect("the document is JSON");
    doc["components"]["schemas"]["ErrorCode"]["enum"]
        .as_array()
        .expect("ErrorCode lists its values")
        .iter()
        .filter_map(|v| v.as_str().map(str::to_owned))
        .collect()
}

fn eyrie_with_stdin(args: &[&str], stdin: &str) -> Run {
    let mut child = Command::new(env!("CARGO_BIN_EXE_eyrie"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    child.stdin.take().expect("stdin").write_all(stdin.as_bytes()).expect("stdin written");
    let out = child.wait_with_output().expect("the binary runs");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn eyrie(args: &[&str]) -> Run {
    eyrie_with_stdin(args, "")
}

/// A file under the system's temporary folder, removed when dropped.
struct TempFile(PathBuf);

impl TempFile {
    fn new(name: &str, text: &str) -> Self {
        let path = std::env::temp_dir().join(format!("eyrie-cli-{}-{name}", std::process::id()));
        std::fs::write(&path, text).expect("temporary file written");
        Self(path)
    }
    fn path(&self) -> &str {
        self.0.to_str().expect("a UTF-8 path")
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn repo(path: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path).to_string_lossy().into_owned()
}

/// The API's answer (status, body) to `POST uri` with `body`.
fn api(uri: &str, body: &Value) -> (u16, Value) {
    let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build().expect("runtime");
    runtime.block_on(async {
        let (_state, app) = support::app_with(support::config(1, 4));
        let answer = support::post(&app, uri, body).await;
        (answer.status.as_u16(), answer.body)
    })
}

/// The UR5 as a URDF arm object, as an API client sends it.
fn ur5_urdf_arm() -> Value {
    let read = |f: &str| std::fs::read_to_string(repo(&format!("benchmarks/mbm-ur5/{f}"))).expect("fixture");
    json!({ "urdf": read("ur5_spherized.urdf"), "srdf": read("ur5.srdf"), "group": "manipulator" })
}

const URDF_FLAGS: [&str; 5] =
    ["benchmarks/mbm-ur5/ur5_spherized.urdf", "--srdf", "benchmarks/mbm-ur5/ur5.srdf", "--group", "manipulator"];

#[test]
fn fk_prints_the_api_answer_for_every_form_of_arm() {
    let q = [0.3, -1.1, 0.9, -0.4, 1.2, 0.2];
    let joints = q.map(|v| v.to_string()).join(",");
    let ur5e = eyrie::kinematics::builtin("ur5e").expect("a built-in");
    let dh_file = TempFile::new("ur5e.json", &serde_json::to_string(&ur5e).expect("encodes"));
    let cases: Vec<(Vec<&str>, Value)> = vec![
        (vec![], Value::Null),
        (vec!["--arm", "ur5"], json!("ur5")),
        (vec!["--arm", "ur10e"], json!("ur10e")),
        (vec!["--arm", dh_file.path()], serde_json::to_value(&ur5e).expect("encodes")),
        (["--arm"].into_iter().chain(URDF_FLAGS).collect(), ur5_urdf_arm()),
        (
            vec!["--arm", URDF_FLAGS[0], "--tip-link", "tool0"],
            json!({ "urdf": ur5_urdf_arm()["urdf"], "tip_link": "tool0" }),
        ),
    ];
    for (flags, arm) in cases {
        let mut args = vec!["fk", "--joints", &joints];
        args.extend(&flags);
        let run = eyrie(&args);
        assert_eq!(run.code, 0, "{flags:?}: {}", run.stderr);
        let mut request = json!({ "joints": q });
        if !arm.is_null() {
            request["arm"] = arm;
        }
        let (status, body) = api("/v1/kinematics/fk", &request);
        assert_eq!(status, 200, "{body}");
        assert_eq!(run.json(), body, "{flags:?}: the CLI and the API differ");
        assert_eq!(body["frames"].as_array().map(Vec::len), Some(7), "{flags:?}: base + 6 frames");
    }
}

#[test]
fn fk_of_the_ur5_at_zero_is_its_published_home_pose() {
    // UR5 D-H (Universal Robots): a2 = -425, a3 = -392.25, d1 = 89.159, d4 = 109.15,
    // d5 = 94.65, d6 = 82.3 mm: the flange sits at (a2 + a3, -(d4 + d6), d1 - d5).
    let pose = eyrie(&["fk", "--joints", "0,0,0,0,0,0", "--arm", "ur5"]).json()["pose"]["position"].clone();
    let want = [-817.25, -191.45, 89.159 - 94.65];
    for (k, w) in want.iter().enumerate() {
        let got = pose[k].as_f64().expect("a number");
        assert!((got - w).abs() < 1e-6, "position[{k}] = {got}, want {w}");
    }
    // The URDF of the same robot (metres, converted to mm) puts the flange at the same place
    // up to its base frame's 180° turn about z: x and y change sign.
    let mut args = vec!["fk", "--joints", "0,0,0,0,0,0", "--arm"];
    args.extend(URDF_FLAGS);
    let urdf = eyrie(&args).json()["pose"]["position"].clone();
    let (x, y) = (urdf[0].as_f64().expect("x"), urdf[1].as_f64().expect("y"));
    assert!((x.hypot(y) - want[0].hypot(want[1])).abs() < 1.0, "URDF flange at {urdf}");
}

#[test]
fn ik_seed_is_the_random_seed_and_seed_joints_the_api_s_seed() {
    let q = [0.1, -0.5, 1.0, 0.3, 1.2, -0.4];
    let fk = eyrie(&["fk", "--joints", &q.map(|v| v.to_string()).join(",")]).json();
    let pose = fk["pose"].clone();
    let position: Vec<String> = (0..3).map(|i| pose["position"][i].to_string()).collect();
    let quaternion: Vec<String> = (0..4).map(|i| pose["quaternion"][i].to_string()).collect();
    let hint = "0,-0.4,1,0.3,1.2,-0.4";
    let base = ["ik", "--position", &position.join(","), "--quaternion", &quaternion.join(",")];
    let run = eyrie(&[&base[..], &["--seed-joints", hint, "--seed", "7"]].concat());
    assert_eq!(run.code, 0, "{}", run.stderr);
    let cli = run.json();
    let best: Vec<f64> =
        cli["solutions"][0]["joints"].as_array().expect("joints").iter().filter_map(Value::as_f64).collect();
    assert!(best.iter().zip(q).all(|(a, b)| (a - b).abs() < 1e-6), "nearest the hint first: {best:?}");
    let hint_values: Vec<f64> = hint.split(',').map(|v| v.parse().expect("a number")).collect();
    let request =
        json!({ "pose": { "position": pose["position"], "quaternion": pose["quaternion"] }, "seed": hint_values });
    let (status, api_body) = api("/v1/kinematics/ik", &request);
    assert_eq!(status, 200, "{api_body}");
    assert_eq!(cli, api_body, "the CLI and the API differ");
    // Joint angles given to --seed get a pointer to --seed-joints; --rng-seed stays as a hidden
    // alias of --seed.
    let error = eyrie(&[&base[..], &["--seed", hint]].concat()).error();
    assert_eq!(error["code"], "INVALID_REQUEST");
    assert_eq!(error["field"], "seed");
    assert!(error["message"].as_str().unwrap_or_default().contains("--seed-joints"), "{error}");
    assert_eq!(
        eyrie(&[&base[..], &["--rng-seed", "7"]].concat()).json(),
        eyrie(&[&base[..], &["--seed", "7"]].concat()).json()
    );
    let help = eyrie(&["ik", "--help"]).stdout;
    assert!(help.contains("--seed-joints") && !help.contains("rng-seed"), "{help}");
}

#[test]
fn ik_also_takes_a_urdf_arm_and_out_of_reach_is_the_api_s_error_with_a_non_zero_exit() {
    let mut args = vec!["ik", "--position", "100,200,400", "--quaternion", "0,0,0,1", "--arm"];
    args.extend(URDF_FLAGS);
    let run = eyrie(&args);
    let request = json!({ "arm": ur5_urdf_arm(), "pose": { "position": [100.0, 200.0, 400.0], "quaternion": [0.0, 0.0, 0.0, 1.0] } });
    let (status, body) = api("/v1/kinematics/ik", &request);
    if status == 200 {
        assert_eq!(run.code, 0, "{}", run.stderr);
        assert_eq!(run.json(), body);
    } else {
        assert_eq!(run.error(), body["error"]);
    }
    // 5 m away: beyond the UR5's reach (about 0.85 m).
    let far = eyrie(&["ik", "--arm", "ur5", "--position", "5000,0,0", "--quaternion", "0,0,0,1"]);
    let error = far.error();
    assert_eq!(error["code"], "NO_IK_SOLUTION");
    let request =
        json!({ "arm": "ur5", "pose": { "position": [5000.0, 0.0, 0.0], "quaternion": [0.0, 0.0, 0.0, 1.0] } });
    let (status, body) = api("/v1/kinematics/ik", &request);
    assert_eq!(status, 422);
    assert_eq!(error, body["error"], "the same error object as the API");
}

#[test]
fn every_failure_is_the_api_s_error_object_on_stderr() {
    // (arguments, code, field): usage errors from the parser, bad values, bad arms, bad files.
    let cases: &[(&[&str], &str, Option<&str>)] = &[
        (&[], "INVALID_REQUEST", None),
        (&["frobnicate"], "INVALID_REQUEST", None),
        (&["fk"], "INVALID_REQUEST", Some("joints")),
        (&["fk", "--joints", "0,0,0,0,0,0", "--bogus"], "INVALID_REQUEST", Some("bogus")),
        (&["fk", "--joints", "0,zero,0,0,0,0"], "INVALID_REQUEST", Some("joints")),
        (&["fk", "--joints", "1,2"], "INVALID_REQUEST", Some("joints")),
        (&["fk", "--joints", "0,0,0,0,0,0", "--arm", "ur3"], "INVALID_REQUEST", Some("arm")),
        (&["fk", "--joints", "0,0,0,0,0,0", "--arm", "no/such/arm.json"], "INVALID_REQUEST", Some("arm")),
        (&["fk", "--joints", "0,0,0,0,0,0", "--srdf", "x.srdf"], "INVALID_REQUEST", Some("srdf")),
        (&["ik", "--position", "1,2,3", "--quaternion", "0,0,0,2"], "INVALID_REQUEST", Some("pose.quaternion")),
        (
            &["ik", "--position", "1,2,3", "--quaternion", "0,0,0,1", "--method", "magic"],
            "INVALID_REQUEST",
            Some("method"),
        ),
        (&["workspace", "--samples", "0"], "INVALID_REQUEST", Some("samples")),
        (&["workspace", "--arm", "ur5", "--samples", "many"], "INVALID_REQUEST", Some("samples")),
        (&["plan", "no/such/request.json"], "INVALID_REQUEST", Some("request")),
        (&["plan"], "INVALID_REQUEST", Some("request")),
        (&["serve", "--queue", "0"], "INVALID_REQUEST", Some("queue")),
    ];
    for (args, code, field) in cases {
        let error = eyrie(args).error();
        assert_eq!(error["code"], *code, "{args:?}: {error}");
        assert_eq!(error["field"].as_str(), *field, "{args:?}: {error}");
    }
    let error = eyrie_with_stdin(&["plan", "-"], r#"{"scenario": "paper/one", "waypoints": 100}"#).error();
    let (status, body) = api("/v1/plan", &json!({"scenario": "paper/one", "waypoints": 100}));
    assert_eq!(status, 422);
    assert_eq!(error, body["error"], "the same error object as the API");
}

#[test]
fn workspace_judges_a_point_as_the_api_does_for_a_named_arm() {
    let run = eyrie(&["workspace", "--arm", "ur5", "--samples", "2000", "--seed", "3", "--point", "2000,0,0"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let (status, body) = api(
        "/v1/kinematics/workspace",
        &json!({ "arm": eyrie::kinematics::builtin("ur5"), "samples": 2000, "seed": 3, "point": [2000.0, 0.0, 0.0] }),
    );
    assert_eq!(status, 200, "{body}");
    assert_eq!(run.json(), body);
    assert_eq!(body["point"]["within_reach"], false, "2 m is beyond a UR5");
}

#[test]
fn plan_reads_its_request_from_a_positional_file_or_stdin_and_from_r() {
    let request = r#"{"scenario": "paper/one", "seed": 5, "population": 4, "iterations": 2}"#;
    let file = TempFile::new("plan.json", request);
    // A plan takes seconds in a debug build: two runs; `-r` is checked on a refused request.
    let runs = [eyrie_with_stdin(&["plan", "-"], request), eyrie(&["plan", file.path()])];
    let mut paths = Vec::new();
    for run in &runs {
        assert_eq!(run.code, 0, "{}", run.stderr);
        let result = run.json();
        assert_eq!(result["seed"], 5);
        assert!(result["optimizer_path"]["points"].as_array().is_some_and(|p| p.len() >= 3), "{result}");
        paths.push((result["fitness"].clone(), result["optimizer_path"].clone()));
    }
    assert_eq!(paths[0], paths[1], "one request, one seed, one path");
    let refused = r#"{"scenario": "paper/one", "waypoints": 100}"#;
    let by_option = eyrie_with_stdin(&["plan", "-r", "-"], refused).error();
    assert_eq!(by_option, eyrie_with_stdin(&["plan", "-"], refused).error());
    assert_eq!(by_option["field"], "waypoints");
    let error = eyrie(&["plan", file.path(), "-r", file.path()]).error();
    assert_eq!(error["code"], "INVALID_REQUEST");
}

#[test]
fn help_texts_name_urdf_and_the_sample_limit_in_numbers() {
    let top = eyrie(&["--help"]);
    assert_eq!(top.code, 0);
    assert!(top.stdout.contains("URDF") && !top.stdout.contains("D-H kinematics"), "{}", top.stdout);
    let workspace = eyrie(&["workspace", "--help"]).stdout;
    let max = eyrie::limits::MAX_WORKSPACE_SAMPLES.to_string();
    assert_eq!(max, "1000000");
    assert!(workspace.contains("1 to 1000000") && !workspace.contains("MAX_WORKSPACE"), "{workspace}");
    let plan = eyrie(&["plan", "--help"]).stdout;
    assert!(plan.contains("[REQUEST]"), "{plan}");
    let fk = eyrie(&["fk", "--help"]).stdout;
    assert!(fk.contains("ur5e") && fk.contains("--srdf") && fk.contains("--group"), "{fk}");
}

/// Starts `eyrie serve` on a free loopback port with stderr piped (not a terminal), reads its
/// log until the `listening` line, then stops it by its PID; returns the log lines.
fn serve_log(extra: &[&str]) -> Vec<String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_eyrie"))
        .args(["serve", "--bind", "127.0.0.1:0", "--workers", "1"])
        .args(extra)
        .env_remove("RUST_LOG")
        .env_remove("EYRIE_LOG_FORMAT")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("eyrie serve starts");
    let stderr = child.stderr.take().expect("stderr");
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let deadline = Instant::now() + Duration::from_secs(30);
    let mut lines = Vec::new();
    while Instant::now() < deadline {
        match rx.recv_timeout(Duration::from_millis(200)) {
            Ok(line) => {
                let done = line.contains("listening");
                lines.push(line);
                if done {
                    break;
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    let _ = child.kill();
    let _ = child.wait();
    assert!(lines.iter().any(|l| l.contains("listening")), "no listening line: {lines:?}");
    lines
}

#[test]
fn logs_into_a_pipe_have_no_colours_in_text_or_json() {
    for line in serve_log(&[]) {
        assert!(!line.contains('\u{1b}'), "an ANSI escape in a text log line: {line:?}");
    }
    for line in serve_log(&["--log-format", "json"]) {
        assert!(!line.contains('\u{1b}'), "an ANSI escape in a JSON log line: {line:?}");
        let record: Value = serde_json::from_str(&line).unwrap_or_else(|e| panic!("not JSON ({e}): {line}"));
        assert!(record["level"].is_string(), "{record}");
    }
}
