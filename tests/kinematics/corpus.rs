//! Robots as they come: every URDF and SRDF of PyPI `example-robot-data` (installed into
//! `.venv` with Pinocchio, `pin`, by `.ci/run`). Per URDF, the chain from the root link to the
//! leaf with the most movable joints registers with its meshes (as `PUT /v1/arms/{name}`
//! builds it), plans exactly the reference's joints, and its FK equals Pinocchio's at 50
//! random configurations to 1e-6 mm and 1e-9 in rotation; only a file truly absent from the
//! package may refuse it, and then the refusal names the file. Every serial group of the
//! SRDFs (one chain of at least three movable joints) registers by name with exactly the
//! group's movable joints, root first. The reference is tests/corpus_reference.py, which reads
//! no Eyrie code. Run with `--nocapture` for the table of `docs/robots.md`.
//!
//! Skips with a message when no Python with `pin` and `example-robot-data` is found; under
//! `CI=true` that is a failure.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use base64::Engine;
use eyrie::kinematics::{RobotModel, UrdfArm};
use serde_json::Value;

fn python() -> Option<PathBuf> {
    let venv = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/python");
    let candidates = std::env::var_os("EYRIE_PYTHON").map(PathBuf::from).into_iter().chain([venv]);
    for p in candidates {
        let ok = Command::new(&p)
            .args(["-c", "import pinocchio, numpy, glob, sys, os; assert glob.glob(os.path.join(sys.prefix, 'lib', '*', 'site-packages', 'cmeel.prefix', 'share', 'example-robot-data'))"])
            .stderr(Stdio::null())
            .status();
        if ok.is_ok_and(|s| s.success()) {
            return Some(p);
        }
    }
    assert!(std::env::var("CI").as_deref() != Ok("true"), "CI=true but no Python has pin and example-robot-data");
    None
}

fn reference(python: &Path) -> Value {
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/corpus_reference.py");
    let out = Command::new(python).arg(script).output().expect("start python");
    assert!(out.status.success(), "corpus_reference.py failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("reference json")
}

fn text(root: &Path, rel: &str) -> String {
    std::fs::read_to_string(root.join(rel)).expect("read")
}

/// The URDF arm of `entry` with every mesh file that exists, base64, under its URDF name.
fn arm(root: &Path, urdf: &str, meshes: &serde_json::Map<String, Value>) -> UrdfArm {
    let mut files = BTreeMap::new();
    for (name, path) in meshes {
        if let Some(p) = path.as_str() {
            let bytes = std::fs::read(p).expect("mesh");
            files.insert(name.clone(), base64::engine::general_purpose::STANDARD.encode(bytes));
        }
    }
    UrdfArm {
        urdf: text(root, urdf),
        srdf: None,
        group: None,
        tip_link: None,
        meshes: files,
        max_acceleration: None,
        max_jerk: None,
        convex_parts: None,
    }
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array().expect("array").iter().map(|s| s.as_str().expect("string").to_owned()).collect()
}

/// Largest position (mm) and rotation-matrix entry differences of FK against the poses.
fn fk_error(model: &RobotModel, configs: &[Value], poses: &[Value]) -> (f64, f64) {
    let (mut dp, mut dr) = (0.0_f64, 0.0_f64);
    for (q, pose) in configs.iter().zip(poses) {
        let q: Vec<f64> = q.as_array().expect("q").iter().map(|x| x.as_f64().expect("number")).collect();
        let m: Vec<f64> = pose.as_array().expect("pose").iter().map(|x| x.as_f64().expect("number")).collect();
        let f = model.chain.flange(&q);
        for r in 0..3 {
            dp = dp.max((f.origin[r] - 1000.0 * m[4 * r + 3]).abs());
            for c in 0..3 {
                dr = dr.max((f.rotation[(r, c)] - m[4 * r + c]).abs());
            }
        }
    }
    (dp, dr)
}

#[test]
fn every_corpus_chain_registers_with_pinocchio_fk_and_every_serial_group_by_name() {
    let Some(python) = python() else {
        eprintln!("skipped: no Python with pin and example-robot-data (install them into .venv, see .ci/run)");
        return;
    };
    let reference = reference(&python);
    let root = PathBuf::from(reference["root"].as_str().expect("root"));
    let mut table = Vec::new();
    let mut failures = Vec::new();
    for c in reference["chains"].as_array().expect("chains") {
        let urdf = c["urdf"].as_str().expect("urdf");
        let meshes = c["meshes"].as_object().expect("meshes");
        let mut input = arm(&root, urdf, meshes);
        input.tip_link = c["tip"].as_str().map(str::to_owned);
        let built = input.build();
        let absent: Vec<&String> = meshes.iter().filter(|(_, p)| p.is_null()).map(|(n, _)| n).collect();
        if let Some(skip) = c["skip"].as_str() {
            // No link, or no movable joint: nothing to plan; Eyrie must say so, not build.
            let e = built.expect_err(urdf).to_string();
            table.push(format!("| `{urdf}` | — | refused: {skip} |"));
            assert!(
                e.contains("no <link>")
                    || e.contains("no revolute or prismatic joint")
                    || e.contains("several branches"),
                "{urdf}: {e}"
            );
            continue;
        }
        if !absent.is_empty() {
            let e = built.expect_err(urdf).to_string();
            assert!(absent.iter().any(|f| e.contains(f.as_str())), "{urdf}: the refusal names no absent file: {e}");
            table.push(format!("| `{urdf}` | — | refused: {} is not in the package |", absent[0]));
            continue;
        }
        let model = match built {
            Ok(m) => m,
            Err(e) => {
                failures.push(format!("{urdf}: {e}"));
                continue;
            }
        };
        let joints = strings(&c["joints"]);
        if model.joint_names() != joints {
            failures.push(format!("{urdf}: joints {:?}, want {joints:?}", model.joint_names()));
            continue;
        }
        let (dp, dr) =
            fk_error(&model, c["configs"].as_array().expect("configs"), c["poses"].as_array().expect("poses"));
        if !(dp <= 1e-6 && dr <= 1e-9) {
            failures.push(format!("{urdf}: FK off Pinocchio's by {dp:e} mm, {dr:e} in rotation"));
            continue;
        }
        let bodies: usize = model.links.iter().map(|l| l.shapes.len()).sum();
        let prismatic = model.chain.prismatic.iter().filter(|p| **p).count();
        let mimic = model.chain.joints.len() - model.dof();
        table.push(format!(
            "| `{urdf}` | {} | to `{}`: {} prismatic, {} mimic; {} collision bodies; FK within {dp:.1e} mm, {dr:.1e} |",
            model.dof(),
            c["tip"].as_str().unwrap_or(""),
            prismatic,
            mimic,
            bodies
        ));
    }
    let mut groups = 0;
    for g in reference["groups"].as_array().expect("groups") {
        if g["serial"] != Value::Bool(true) {
            continue;
        }
        groups += 1;
        let name = g["group"].as_str().expect("group");
        let urdf = g["urdf"].as_str().expect("urdf");
        let srdf = g["srdf_file"].as_str().expect("srdf");
        let entry = reference["chains"].as_array().expect("chains").iter().find(|c| c["urdf"] == g["urdf"]);
        let meshes = entry.and_then(|c| c["meshes"].as_object()).cloned().unwrap_or_default();
        let mut input = arm(&root, urdf, &meshes);
        input.srdf = Some(text(&root, srdf));
        input.group = Some(name.to_owned());
        match input.build() {
            Ok(m) if m.joint_names() == strings(&g["joints"]) => {
                table.push(format!(
                    "| `{srdf}` group `{name}` | {} | to `{}` |",
                    m.dof(),
                    g["tip"].as_str().unwrap_or("")
                ));
            }
            Ok(m) => {
                failures.push(format!("{srdf} group {name}: joints {:?}, want {:?}", m.joint_names(), g["joints"]))
            }
            Err(e) => failures.push(format!("{srdf} group {name}: {e}")),
        }
    }
    println!("| robot description | DOF | chain |\n| --- | --- | --- |");
    for row in &table {
        println!("{row}");
    }
    println!(
        "{} URDF chains, {groups} serial SRDF groups; Pinocchio {}",
        reference["chains"].as_array().map_or(0, Vec::len),
        reference["pin"]
    );
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
}
