//! An allowed-collision-matrix entry between robot links and a world object: the MotionBenchMaker
//! UR5 (spheres URDF) starts with its gripper's finger tips inside a box of the scene. Without
//! the entry the start is refused; with the box allowed to touch the gripper's links it plans,
//! and the test checks with its own model (the URDF's spheres placed by its own FK, sphere
//! against box by clamping) that every other link of the robot stays clear of the box at every
//! sample of the trajectory and densely between samples.

use crate::robot_support;

use eyrie::optimize::RunControl;
use eyrie::pipeline::{Endpoint, PlanRequest, execute};
use nalgebra::Vector3;
use robot_support::UrdfCheck;
use robot_support::mbm::{JOINTS, read, spheres_arm};
use serde_json::{Value, json};

/// Gripper pointing along +y, out in front of the robot (rad).
const START: [f64; 6] = [0.0, -1.0, 1.6, -0.6, 1.57, 0.0];
/// Turned away (rad).
const GOAL: [f64; 6] = [1.2, -1.3, 1.3, -0.5, 1.57, 0.0];
/// Half edge of the box (mm).
const HALF_MM: f64 = 20.0;
/// Largest joint step (rad) of the dense check between samples.
const DENSE_STEP_RAD: f64 = 2e-3;
/// The gripper's links start with this.
const GRIPPER: &str = "robotiq_85_";

fn values(q: &[f64]) -> Vec<(&'static str, f64)> {
    JOINTS.iter().copied().zip(q.iter().copied()).collect()
}

/// World centres (mm) and radii of the spheres of `link` at `q`.
fn spheres(check: &UrdfCheck, q: &[f64], link: usize) -> Vec<(Vector3<f64>, f64)> {
    let pose = check.poses(&values(q))[link];
    check.spheres[link].iter().map(|(c, r)| ((pose * nalgebra::Point3::from(*c)).coords, *r)).collect()
}

/// The box's centre (mm): on the left finger tip at the start.
fn box_centre(check: &UrdfCheck) -> Vector3<f64> {
    let tip = check.link("robotiq_85_left_finger_tip_link");
    let all: Vec<Vector3<f64>> = spheres(check, &START, tip).into_iter().map(|s| s.0).collect();
    all.iter().sum::<Vector3<f64>>() / all.len() as f64
}

/// Signed distance (mm) from a sphere to the axis-aligned box around `centre`: the centre's
/// distance to its nearest point of the box, less the radius (negative inside).
fn sphere_to_box(c: &Vector3<f64>, r: f64, centre: &Vector3<f64>) -> f64 {
    let d = c - centre;
    let outside = Vector3::new(d.x.abs() - HALF_MM, d.y.abs() - HALF_MM, d.z.abs() - HALF_MM);
    let gap = outside.map(|x| x.max(0.0)).norm();
    let inside = outside.max().min(0.0);
    gap + inside - r
}

/// The smallest sphere-to-box distance (mm) over the links `pick` selects at `q`.
fn nearest(check: &UrdfCheck, q: &[f64], centre: &Vector3<f64>, pick: impl Fn(&str) -> bool) -> f64 {
    (0..check.links.len())
        .filter(|&l| pick(&check.links[l]))
        .flat_map(|l| spheres(check, q, l))
        .map(|(c, r)| sphere_to_box(&c, r, centre))
        .fold(f64::INFINITY, f64::min)
}

fn scene(centre: &Vector3<f64>, allowed: &[String]) -> Value {
    let mut scene = json!({"world": {"collision_objects": [{"id": "box",
        "primitives": [{"type": "box", "dimensions": [0.04, 0.04, 0.04]}],
        "primitive_poses": [{"position": (centre / 1000.0).as_slice(), "orientation": [0, 0, 0, 1]}]}]}});
    if !allowed.is_empty() {
        let mut names = vec!["box".to_owned()];
        names.extend(allowed.iter().cloned());
        let n = names.len();
        let rows: Vec<Vec<bool>> = (0..n).map(|i| (0..n).map(|j| (i == 0) != (j == 0)).collect()).collect();
        scene["allowed_collision_matrix"] = json!({"entry_names": names, "entry_values": rows});
    }
    scene
}

fn request(scene: Value) -> PlanRequest {
    PlanRequest {
        arm: Some(eyrie::kinematics::ArmInput::Urdf(spheres_arm())),
        start: Some(Endpoint { joints: Some(START.to_vec()), ..Endpoint::default() }),
        goal: Some(Endpoint { joints: Some(GOAL.to_vec()), ..Endpoint::default() }),
        planning_scene: Some(scene),
        seed: 5,
        mode: Some(eyrie::pipeline::Mode::Arm),
        ..PlanRequest::default()
    }
}

#[test]
fn a_box_the_matrix_lets_the_gripper_touch_is_planned_through_and_every_other_link_avoids_it() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let centre = box_centre(&check);
    let gripper = |l: &str| l.starts_with(GRIPPER);
    // The setting, by the test's own model: the finger tip overlaps the box, the rest is clear.
    assert!(nearest(&check, &START, &centre, gripper) < -5.0);
    assert!(nearest(&check, &START, &centre, |l| !gripper(l)) > 5.0);

    let refused = execute(&request(scene(&centre, &[])), &mut RunControl::none()).expect_err("the tips touch");
    let text = format!("{refused:?}");
    assert!(text.contains("box") && text.contains(GRIPPER), "refused naming the box and a gripper link: {text}");

    let allowed: Vec<String> = check.links.iter().filter(|l| gripper(l)).cloned().collect();
    let result = execute(&request(scene(&centre, &allowed)), &mut RunControl::none()).expect("the entry allows it");
    assert!(
        result.warnings.iter().all(|w| !w.message.contains("allowed_collision_matrix")),
        "the link-object entries are read, not ignored: {:?}",
        result.warnings
    );
    // The box is still in the answer's shapes (the figure's), though it is checked as a link.
    assert!(result.shapes.iter().any(|s| s.id.as_deref() == Some("box")), "{:?}", result.shapes);
    let points: Vec<Vec<f64>> =
        result.trajectory.as_ref().expect("a trajectory").points.to_points().into_iter().map(|p| p.positions).collect();
    assert!(points.len() > 2);
    let closest = closest_along(&check, &points, &centre, &|l| !gripper(l));
    assert!(closest > 0.0, "link spheres outside the gripper cut the box ({closest} mm)");
    let last = points.last().unwrap();
    assert!(last.iter().zip(GOAL).all(|(a, b)| (a - b).abs() < 1e-6));
}

#[test]
fn allowing_only_the_finger_tips_still_refuses_a_box_the_rest_of_the_gripper_touches() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let centre = box_centre(&check);
    let tips = |l: &str| l.ends_with("finger_tip_link");
    let others = nearest(&check, &START, &centre, |l| !tips(l));
    let allowed: Vec<String> = check.links.iter().filter(|l| tips(l)).cloned().collect();
    let answer = execute(&request(scene(&centre, &allowed)), &mut RunControl::none());
    // By the test's own model: refused exactly when another link overlaps the box.
    assert_eq!(answer.is_err(), others <= 0.0, "other links at {others} mm: {answer:?}");
}

/// The scene with no matrix pairs, only `default_entry_names` (each `true`: allowed to touch
/// everything).
fn scene_always(centre: &Vector3<f64>, always: &[String]) -> Value {
    let mut scene = scene(centre, &[]);
    scene["allowed_collision_matrix"] = json!({"entry_names": [], "entry_values": [],
        "default_entry_names": always, "default_entry_values": vec![true; always.len()]});
    scene
}

/// Densely along `points`: the smallest distance (mm) from the links `pick` selects to the box.
fn closest_along(check: &UrdfCheck, points: &[Vec<f64>], centre: &Vector3<f64>, pick: &dyn Fn(&str) -> bool) -> f64 {
    let mut closest = f64::INFINITY;
    for w in points.windows(2) {
        let span = w[0].iter().zip(&w[1]).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max);
        let n = ((span / DENSE_STEP_RAD).ceil() as usize).max(1);
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(x, y)| x + t * (y - x)).collect();
            closest = closest.min(nearest(check, &q, centre, pick));
        }
    }
    closest
}

#[test]
fn links_the_matrix_lets_touch_everything_are_not_checked_against_world_objects() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let centre = box_centre(&check);
    let gripper = |l: &str| l.starts_with(GRIPPER);
    let always: Vec<String> = check.links.iter().filter(|l| gripper(l)).cloned().collect();
    let result = execute(&request(scene_always(&centre, &always)), &mut RunControl::none())
        .expect("the gripper may touch everything");
    let points: Vec<Vec<f64>> =
        result.trajectory.as_ref().expect("a trajectory").points.to_points().into_iter().map(|p| p.positions).collect();
    // Every other link still avoids the box, by the test's own model.
    let others = closest_along(&check, &points, &centre, &|l| !gripper(l));
    assert!(others > 0.0, "links outside the gripper cut the box ({others} mm)");
}

#[test]
fn the_benchmark_runner_judges_validity_with_the_scenes_matrix() {
    use eyrie::mbm::{MbmProblem, MbmSettings, run_problems};
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let centre = box_centre(&check);
    let arm = eyrie::kinematics::ArmInput::Urdf(spheres_arm());
    let robot = arm.robot().unwrap();
    let gripper: Vec<String> = check.links.iter().filter(|l| l.starts_with(GRIPPER)).cloned().collect();
    let problem = |planning_scene: Value| MbmProblem {
        family: Some("acm".into()),
        index: None,
        planning_scene,
        start: START.to_vec(),
        goal: GOAL.to_vec(),
    };
    let problems =
        [problem(scene(&centre, &[])), problem(scene(&centre, &gripper)), problem(scene_always(&centre, &gripper))];
    let settings = MbmSettings { seed: 5, problem_deadline_ms: 10_000, deadline_ms: None };
    let report = run_problems(&arm, &robot, &problems, &settings, None, &|_| {}, &mut |_, _| {}).unwrap();
    let valid: Vec<bool> = report.rows.iter().map(|r| r.valid).collect();
    // The finger tip inside the box: invalid without the matrix, valid with either form of it.
    assert_eq!(valid, [false, true, true], "{:?}", report.rows);
    assert!(report.rows[1..].iter().all(|r| r.solved), "{:?}", report.rows);
}
