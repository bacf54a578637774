//! Arm mode through narrow passages (`tests/fixtures/narrow_passages.json`: the built-in ur5
//! reaching into a shelf compartment and into a cage through a window), checked independently
//! of Eyrie's collision code: the D-H product written out here from the arm's definition, link
//! capsules along each joint's `d` and `a` offsets, and parry's capsule–cuboid distance, densely
//! along every returned edge and between every pair of trajectory samples.

use crate::dh_support;

use eyrie::kinematics::{ArmInput, ArmSpec, ToolTransform, builtin};
use eyrie::optimize::RunControl;
use eyrie::pipeline::{PlanError, PlanRequest, PlanResult, execute};
use nalgebra::{Matrix4, Vector3};
use parry3d_f64::math::{Pose, Rot3, Vector};
use parry3d_f64::query::distance;
use parry3d_f64::shape::{Capsule, Cuboid};
use serde_json::{Value, json};
use std::sync::atomic::AtomicBool;

const FIXTURE: &str = include_str!("../fixtures/narrow_passages.json");
/// Largest joint step (rad, per joint) between two dense checks.
const DENSE_STEP: f64 = 0.002;

fn fixture() -> Value {
    serde_json::from_str(FIXTURE).expect("fixture JSON")
}

/// The fixture's arm: the built-in ur5 with one capsule radius and a tool stick.
fn arm(doc: &Value) -> ArmSpec {
    let spec = &doc["arm"];
    let mut arm = builtin(spec["builtin"].as_str().expect("builtin")).expect("built-in arm");
    arm.link_radius = spec["link_radius"].as_f64().expect("radius");
    arm.link_radii = None;
    let p: Vec<f64> = spec["tool_position"].as_array().expect("tool").iter().map(|v| v.as_f64().unwrap()).collect();
    arm.tool = Some(ToolTransform { position: [p[0], p[1], p[2]], quaternion: [0.0, 0.0, 0.0, 1.0] });
    arm
}

fn request(doc: &Value, problem: &Value, seed: u64) -> PlanRequest {
    let mut r: PlanRequest = serde_json::from_value(json!({
        "mode": "arm",
        "start": { "joints": problem["start"] },
        "goal": { "joints": problem["goal"] },
        "obstacles": problem["obstacles"],
        "seed": seed,
    }))
    .expect("request");
    r.arm = Some(ArmInput::Dh(arm(doc)));
    r
}

/// Link polyline (mm) of `arm` at `q`: per joint the point after the `d` offset and the frame
/// origin, then the tool point (standard D-H, `T_i = Rz(θ) Tz(d) Tx(a) Rx(α)`).
fn skeleton(arm: &ArmSpec, q: &[f64]) -> Vec<Vector3<f64>> {
    let mut t = Matrix4::<f64>::identity();
    let mut pts = vec![Vector3::zeros()];
    for (row, &qi) in arm.dh.iter().zip(q) {
        let z = t.fixed_view::<3, 1>(0, 2).into_owned();
        let o = t.fixed_view::<3, 1>(0, 3).into_owned();
        pts.push(o + z * row.d);
        t *= dh_support::dh_transform(row, qi);
        pts.push(t.fixed_view::<3, 1>(0, 3).into_owned());
    }
    let tool = arm.tool.expect("tool").position;
    let r = t.fixed_view::<3, 3>(0, 0).into_owned();
    let o = t.fixed_view::<3, 1>(0, 3).into_owned();
    pts.push(o + r * Vector3::new(tool[0], tool[1], tool[2]));
    pts
}

/// The fixture's boxes as parry cuboids with their poses.
fn boxes(problem: &Value) -> Vec<(Cuboid, Pose)> {
    let f = |v: &Value| -> Vec<f64> { v.as_array().expect("array").iter().map(|x| x.as_f64().unwrap()).collect() };
    problem["obstacles"]
        .as_array()
        .expect("obstacles")
        .iter()
        .map(|o| {
            assert_eq!(o["shape"], "box");
            let (s, p, q) = (f(&o["size"]), f(&o["pose"]["position"]), f(&o["pose"]["quaternion"]));
            let pose =
                Pose::from_parts(Vector::new(p[0], p[1], p[2]), Rot3::from_xyzw(q[0], q[1], q[2], q[3]).normalize());
            (Cuboid::new(Vector::new(s[0] / 2.0, s[1] / 2.0, s[2] / 2.0)), pose)
        })
        .collect()
}

/// Smallest distance (mm) from any link capsule at `q` to any box; 0 when touching or inside.
fn clearance(arm: &ArmSpec, scene: &[(Cuboid, Pose)], q: &[f64]) -> f64 {
    let pts = skeleton(arm, q);
    let mut min = f64::INFINITY;
    for w in pts.windows(2) {
        let capsule =
            Capsule::new(Vector::new(w[0].x, w[0].y, w[0].z), Vector::new(w[1].x, w[1].y, w[1].z), arm.link_radius);
        for (cuboid, pose) in scene {
            let d = distance(&Pose::IDENTITY, &capsule, pose, cuboid).expect("supported pair").distance;
            min = min.min(d);
        }
    }
    min
}

/// Smallest clearance (mm) over the joint polyline `path`, sampled every [`DENSE_STEP`].
fn dense_clearance(arm: &ArmSpec, scene: &[(Cuboid, Pose)], path: &[Vec<f64>]) -> f64 {
    let mut min = f64::INFINITY;
    for w in path.windows(2) {
        let longest = w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let n = ((longest / DENSE_STEP).ceil() as usize).max(1);
        for i in 0..=n {
            let t = i as f64 / n as f64;
            let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + t * (b - a)).collect();
            min = min.min(clearance(arm, scene, &q));
        }
    }
    min
}

fn joints_of(result: &PlanResult) -> Vec<Vec<f64>> {
    result.path.joints.clone().expect("arm mode returns joints")
}

#[test]
fn shelf_and_cage_are_solved_collision_free_through_the_narrow_passage() {
    let doc = fixture();
    let arm = arm(&doc);
    for problem in doc["problems"].as_array().expect("problems") {
        let name = problem["name"].as_str().expect("name");
        let scene = boxes(problem);
        let start: Vec<f64> = serde_json::from_value(problem["start"].clone()).expect("start");
        let goal: Vec<f64> = serde_json::from_value(problem["goal"].clone()).expect("goal");
        assert!(clearance(&arm, &scene, &start) > 0.0 && clearance(&arm, &scene, &goal) > 0.0, "{name}: endpoints");
        // The straight joint motion is blocked: the problem needs the planner.
        assert_eq!(dense_clearance(&arm, &scene, &[start.clone(), goal.clone()]), 0.0, "{name}: direct is free");
        let result =
            execute(&request(&doc, problem, 0), &mut RunControl::none()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let joints = joints_of(&result);
        assert_eq!(joints[0], start, "{name}");
        assert_eq!(joints.last(), Some(&goal), "{name}");
        for q in &joints {
            for (j, (x, lim)) in q.iter().zip(&arm.joint_limits).enumerate() {
                assert!(*x >= lim.min && *x <= lim.max, "{name}: joint {j} at {x} outside its limits");
            }
        }
        let worst = dense_clearance(&arm, &scene, &joints);
        assert!(worst > 0.0, "{name}: a link capsule touches a box along the returned path ({worst} mm)");
        let traj = result.trajectory.as_ref().unwrap_or_else(|| panic!("{name}: no trajectory"));
        let samples: Vec<Vec<f64>> = traj.points.iter().map(|p| p.positions.to_vec()).collect();
        let worst = dense_clearance(&arm, &scene, &samples);
        assert!(worst > 0.0, "{name}: the trajectory touches a box ({worst} mm)");
        // The figures the result reports agree with the path.
        let details = result.details.as_ref().expect("details");
        assert!(details["planner"].as_str().unwrap().starts_with("rrt_connect"), "{name}: {details}");
        let length: f64 =
            joints.windows(2).map(|w| (0..6).map(|j| (w[1][j] - w[0][j]).powi(2)).sum::<f64>().sqrt()).sum();
        assert!((details["path_length_rad"].as_f64().unwrap() - length).abs() < 1e-9, "{name}");
        assert!(details["rrt_connect"]["stats"]["edges_checked"].as_u64().unwrap() > 0, "{name}");
        let rrt_length = details["rrt_connect"]["length_rad"].as_f64().unwrap();
        assert!(length <= rrt_length + 1e-9, "{name}: shortening lengthened the path");
    }
}

#[test]
fn the_same_seed_gives_bit_identical_joints() {
    let doc = fixture();
    for problem in doc["problems"].as_array().expect("problems").iter().step_by(2) {
        let run = |seed| joints_of(&execute(&request(&doc, problem, seed), &mut RunControl::none()).expect("solved"));
        let bits = |p: Vec<Vec<f64>>| -> Vec<u64> { p.iter().flatten().map(|x| x.to_bits()).collect() };
        assert_eq!(bits(run(5)), bits(run(5)), "{}", problem["name"]);
    }
}

#[test]
fn a_deadline_gives_timed_out_and_a_raised_flag_cancelled() {
    let doc = fixture();
    let cage = &doc["problems"][2];
    let mut r = request(&doc, cage, 0);
    r.deadline_ms = Some(1);
    match execute(&r, &mut RunControl::none()) {
        Err(PlanError::TimedOut { deadline_ms }) => assert_eq!(deadline_ms, 1),
        other => panic!("expected TIMED_OUT, got {other:?}"),
    }
    let flag = AtomicBool::new(true);
    let outcome = execute(&request(&doc, cage, 0), &mut RunControl::new(Some(&flag), None));
    assert!(matches!(outcome, Err(PlanError::Cancelled)), "{outcome:?}");
}
