//! Every MotionBenchMaker scene (`../shared/benchmarks/mbm-ur5/*/scene*.yaml`), converted from
//! YAML to JSON and sent whole as `planning_scene`, plans as the same obstacles sent natively in
//! mm. The native obstacles are converted here, independently (nalgebra quaternions, MoveIt's
//! rule that primitive poses are relative to the object's pose, metres × 1000): Eyrie's
//! conversion must equal them to 1e-9 mm, both must be judged alike (plan or the same error),
//! and the converted obstacles sent natively must plan bit for bit as the scene.

use std::path::PathBuf;

use eyrie::geometry::{Obstacle, Pose, ShapeKind};
use eyrie::optimize::RunControl;
use eyrie::pipeline::validate::validate;
use eyrie::pipeline::{Endpoint, PlanRequest, execute};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde_json::Value;

fn scenes() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/benchmarks/mbm-ur5");
    let mut out = Vec::new();
    for family in ["table_pick_ur5", "bookshelf_small_ur5"] {
        let Ok(dir) = std::fs::read_dir(root.join(family)) else { continue };
        let mut files: Vec<PathBuf> = dir
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("scene")))
            .collect();
        files.sort();
        out.extend(files);
    }
    out
}

fn vec3(v: &Value) -> Vector3<f64> {
    let a = v.as_array().unwrap();
    Vector3::new(a[0].as_f64().unwrap(), a[1].as_f64().unwrap(), a[2].as_f64().unwrap())
}

fn quat(v: &Value) -> UnitQuaternion<f64> {
    let a: Vec<f64> = v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    UnitQuaternion::new_normalize(Quaternion::new(a[3], a[0], a[1], a[2]))
}

fn pose_of(v: Option<&Value>) -> (Vector3<f64>, UnitQuaternion<f64>) {
    match v {
        None => (Vector3::zeros(), UnitQuaternion::identity()),
        Some(p) => (vec3(&p["position"]), quat(&p["orientation"])),
    }
}

/// The scene's collision objects as native obstacles (mm), written from MoveIt's definitions.
fn native(scene: &Value) -> Vec<Obstacle> {
    let mut out = Vec::new();
    for object in scene["world"]["collision_objects"].as_array().unwrap() {
        let (po, qo) = pose_of(object.get("pose"));
        let prims = object["primitives"].as_array().unwrap();
        for (k, prim) in prims.iter().enumerate() {
            let (pp, qp) = pose_of(Some(&object["primitive_poses"][k]));
            let position = (po + qo * pp) * 1000.0;
            let q = qo * qp;
            let pose = Some(Pose { position: [position.x, position.y, position.z], quaternion: [q.i, q.j, q.k, q.w] });
            let d: Vec<f64> =
                prim["dimensions"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap() * 1000.0).collect();
            let id = Some(if prims.len() == 1 {
                object["id"].as_str().unwrap().to_owned()
            } else {
                format!("{}/primitives[{k}]", object["id"].as_str().unwrap())
            });
            out.push(match prim["type"].as_str().unwrap() {
                "box" => Obstacle {
                    id,
                    shape: Some(ShapeKind::Box),
                    size: Some([d[0], d[1], d[2]]),
                    pose,
                    ..Obstacle::default()
                },
                "cylinder" => Obstacle {
                    id,
                    shape: Some(ShapeKind::Cylinder),
                    length: Some(d[0]),
                    radius: Some(d[1]),
                    pose,
                    ..Obstacle::default()
                },
                other => panic!("unexpected primitive {other}"),
            });
        }
    }
    out
}

fn at(p: [f64; 3]) -> Option<Endpoint> {
    Some(Endpoint { position: Some(p), ..Endpoint::default() })
}

fn request(seed: u64) -> PlanRequest {
    PlanRequest {
        start: at([900.0, -700.0, 950.0]),
        goal: at([900.0, 700.0, 950.0]),
        population: 12,
        iterations: 12,
        refine: false,
        seed,
        ..PlanRequest::default()
    }
}

#[test]
fn every_mbm_scene_plans_as_its_obstacles_sent_natively() {
    let files = scenes();
    if files.is_empty() {
        eprintln!("../shared/benchmarks/mbm-ur5 is not here; nothing to compare");
        return;
    }
    assert_eq!(files.len(), 200, "both families, 100 scenes each");
    let (mut planned, mut refused) = (0, 0);
    for (i, file) in files.iter().enumerate() {
        let text = std::fs::read_to_string(file).unwrap();
        let scene: Value = yaml_serde::from_str(&text).unwrap();
        let obstacles = native(&scene);
        assert!(!obstacles.is_empty(), "{file:?}");
        let from_scene = PlanRequest { planning_scene: Some(scene), ..request(i as u64) };
        let from_native = PlanRequest { obstacles: Some(obstacles.clone()), ..request(i as u64) };
        // Judged alike: both valid, or refused with the same code (an endpoint inside an object).
        let (va, vb) = (validate(&from_scene), validate(&from_native));
        match (&va, &vb) {
            (Ok(x), Ok(y)) => {
                assert_eq!(x.solids.specs().len(), obstacles.len(), "{file:?}");
                for (x, y) in x.solids.specs().iter().zip(&y.solids.specs().to_vec()) {
                    assert_eq!(
                        (&x.id, x.shape, x.size, x.radius, x.length),
                        (&y.id, y.shape, y.size, y.radius, y.length)
                    );
                    let (px, py) = (x.pose.unwrap(), y.pose.unwrap());
                    for k in 0..3 {
                        assert!((px.position[k] - py.position[k]).abs() < 1e-9, "{file:?}: {px:?} vs {py:?}");
                    }
                    let dq: f64 = (0..4).map(|k| (px.quaternion[k] - py.quaternion[k]).abs()).sum();
                    let dq_neg: f64 = (0..4).map(|k| (px.quaternion[k] + py.quaternion[k]).abs()).sum();
                    assert!(dq.min(dq_neg) < 1e-12, "{file:?}: {px:?} vs {py:?}");
                }
            }
            (Err(x), Err(y)) => assert_eq!(x.code(), y.code(), "{file:?}"),
            _ => panic!("{file:?}: scene {va:?}, native {vb:?}"),
        }
        // The obstacles as converted, sent natively in mm, plan bit for bit as the scene does.
        // (The independent values above differ from them in the last bits, and one bit may send
        // the optimiser down another branch, so they are compared as geometry, not as plans.)
        let a = execute(&from_scene, &mut RunControl::none());
        let converted: Vec<Obstacle> = match &va {
            Ok(v) => v.solids.specs().to_vec(),
            Err(_) => obstacles.clone(),
        };
        let echoed = PlanRequest { obstacles: Some(converted), ..request(i as u64) };
        let c = execute(&echoed, &mut RunControl::none());
        match (a, c) {
            (Ok(a), Ok(c)) => {
                planned += 1;
                assert!(a.warnings.iter().any(|w| w.code == "PLANNING_SCENE_FIELDS_IGNORED"));
                assert_eq!(a.fitness.to_bits(), c.fitness.to_bits(), "{file:?}");
                assert_eq!(a.path, c.path, "{file:?}");
                assert_eq!(a.optimizer_path, c.optimizer_path, "{file:?}");
                assert_eq!(a.shapes, c.shapes, "{file:?}");
            }
            (Err(a), Err(c)) => {
                refused += 1;
                assert_eq!(a.code(), c.code(), "{file:?}");
                if va.is_ok() {
                    assert_eq!(a, c, "{file:?}");
                }
            }
            (a, c) => panic!("{file:?}: scene gave {a:?}, native gave {c:?}"),
        }
    }
    eprintln!("{planned} planned alike, {refused} refused alike");
    assert!(planned > 0);
}
