//! `eyrie plan --plots DIR`: the binary writes the figures the API serves, as well-formed SVG,
//! with `joints.svg` exactly when the plan has a trajectory and the request's arm's limits.

use crate::plots_support as support;

use std::path::PathBuf;
use std::process::Command;

use eyrie::kinematics::ArmSpec;
use serde_json::{Value, json};
use support::{polylines, texts};

/// A fresh folder for one test, under the system's temporary folder, removed when dropped.
struct Scratch {
    root: PathBuf,
    figures: PathBuf,
}

impl Scratch {
    fn new(name: &str) -> Self {
        let root = std::env::temp_dir().join(format!("eyrie-plots-cli-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).expect("scratch folder");
        let figures = root.join("figures");
        Self { root, figures }
    }
}

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    /// The figures folder.
    fn deref(&self) -> &std::path::Path {
        &self.figures
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.root);
    }
}

/// Runs `eyrie plan --request FILE --plots DIR/figures` on `request`; returns the folder of
/// figures (removed when dropped) and the printed plan result.
fn plan_with_plots(name: &str, request: &Value) -> (Scratch, Value) {
    let dir = Scratch::new(name);
    let file = dir.root.join("request.json");
    std::fs::write(&file, request.to_string()).expect("request written");
    let figures = dir.figures.clone();
    let out = Command::new(env!("CARGO_BIN_EXE_eyrie"))
        .arg("plan")
        .arg("--request")
        .arg(&file)
        .arg("--plots")
        .arg(&figures)
        .output()
        .expect("eyrie runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "eyrie plan failed: {stderr}");
    let result: Value = serde_json::from_slice(&out.stdout).expect("the plan result is JSON");
    (dir, result)
}

/// The SVG text of `dir/name`, checked to parse as XML with an `<svg>` root.
fn svg(dir: &std::path::Path, name: &str) -> String {
    let text = std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{name} is not XML: {e}"));
    assert_eq!(doc.root_element().tag_name().name(), "svg", "{name}");
    text
}

/// Names of the files in `dir`, sorted.
fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("figures folder")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn a_point_plan_writes_its_convergence_with_one_point_per_iteration_and_its_path() {
    let request = json!({ "scenario": "paper/four", "population": 10, "iterations": 20, "seed": 3 });
    let (dir, result) = plan_with_plots("point", &request);
    let mut expected = vec!["convergence.svg".to_owned(), "path.svg".to_owned()];
    if !result["trajectory"].is_null() {
        expected.insert(1, "joints.svg".to_owned());
    }
    assert_eq!(listing(&dir), expected);
    let convergence = polylines(&svg(&dir, "convergence.svg"));
    assert!(convergence.iter().any(|l| l.points.len() == 20), "no 20-point series (20 iterations)");
    let path = texts(&svg(&dir, "path.svg"));
    assert!(path.iter().any(|t| t.contains("(mm)")), "no axis in mm: {path:?}");
}

#[test]
fn an_arm_plan_also_writes_its_joints_with_every_sample_of_the_trajectory() {
    let (dir, result) = plan_with_plots("arm", &json!({ "scenario": "arm/a3", "seed": 1 }));
    assert_eq!(listing(&dir), ["convergence.svg", "joints.svg", "path.svg"]);
    let samples = result["trajectory"]["points"].as_array().expect("arm mode has a trajectory").len();
    assert!(samples <= eyrie::plots::joints::MAX_POINTS, "{samples} samples would be thinned");
    let joints = svg(&dir, "joints.svg");
    let full = polylines(&joints).iter().filter(|l| l.points.len() == samples).count();
    assert_eq!(full, 3 * 6, "a line per joint in each of the three panels");
    // The paper arm's limits are the same for every joint: drawn once per panel, in grey.
    assert!(texts(&joints).iter().any(|t| t == "limits (dashed)"));
}

#[test]
fn a_custom_arm_s_own_limits_are_drawn() {
    // The paper arm with faster joints, each its own limit (3.5, 4, ... rad/s): the figure must
    // draw per-joint limits, which the paper arm (3 rad/s for all) never has.
    let mut arm = ArmSpec::paper();
    arm.max_velocity = (0..6).map(|j| 3.5 + 0.5 * j as f64).collect();
    let request = json!({ "scenario": "arm/a3", "seed": 1, "arm": arm });
    let (dir, result) = plan_with_plots("custom-arm", &request);
    assert!(!result["trajectory"].is_null(), "warnings: {}", result["warnings"]);
    let legend = texts(&svg(&dir, "joints.svg"));
    assert!(legend.iter().any(|t| t == "limits (dashed, joint colour)"), "{legend:?}");
}
