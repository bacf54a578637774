//! Pick and place with MoveIt's scene as MoveIt uses it: the MotionBenchMaker UR5 (spheres
//! URDF, SRDF group `manipulator`) carries a box attached to its gripper
//! (`robot_state.attached_collision_objects`, touching its fingers through `touch_links`) out of
//! a shelf cell. The test checks with its own model that the box clears the shelf along the
//! whole returned trajectory: the box's pose from the test's own URDF FK
//! (`robot_support::UrdfCheck`), box-against-board by the separating-axis test, at every sample
//! and densely between samples. With a box that overlaps the inner knuckles, the grasp pose is
//! refused naming the pair, and accepted once the allowed-collision matrix lets them touch.

use crate::robot_support;

use eyrie::optimize::RunControl;
use eyrie::pipeline::{Endpoint, PlanError, PlanRequest, execute};
use nalgebra::{Isometry3, Matrix3, Translation3, Vector3};
use robot_support::UrdfCheck;
use robot_support::mbm::{JOINTS, read, spheres_arm};
use serde_json::{Value, json};

/// Gripper inside the shelf cell, pointing along +y (rad).
const START: [f64; 6] = [0.0, -1.0, 1.6, -0.6, 1.57, 0.0];
/// Turned away, out of the shelf (rad).
const GOAL: [f64; 6] = [1.2, -1.3, 1.3, -0.5, 1.57, 0.0];
/// The link the box hangs on.
const GRIPPER: &str = "robotiq_85_base_link";
/// Half sizes of the box (m) in the gripper frame.
const HALF: [f64; 3] = [0.025, 0.02, 0.03];
/// Shelf boards as `(min, max)` corners (m), world frame.
const BOARDS: [([f64; 3], [f64; 3]); 3] = [
    ([-0.5, 0.78, 0.965], [0.3, 1.05, 0.985]),
    ([-0.5, 0.78, 1.105], [0.3, 1.05, 1.125]),
    ([-0.5, 0.90, 0.985], [0.3, 0.92, 1.105]),
];
/// Largest joint step (rad) of the dense check between samples.
const DENSE_STEP_RAD: f64 = 2e-3;
/// Links the held box may touch.
const FINGERS: [&str; 4] = [
    "robotiq_85_left_inner_knuckle_link",
    "robotiq_85_right_inner_knuckle_link",
    "robotiq_85_left_finger_tip_link",
    "robotiq_85_right_finger_tip_link",
];

fn board(k: usize) -> Value {
    let (lo, hi) = BOARDS[k];
    let size: Vec<f64> = (0..3).map(|i| hi[i] - lo[i]).collect();
    let centre: Vec<f64> = (0..3).map(|i| 0.5 * (hi[i] + lo[i])).collect();
    json!({"id": format!("board{k}"), "primitives": [{"type": "box", "dimensions": size}],
        "primitive_poses": [{"position": centre, "orientation": [0, 0, 0, 1]}]})
}

/// The scene: the shelf, and the box (centre `depth` m along the gripper's z) on the gripper.
fn scene(depth: f64, touch_links: &[&str], allowed: &[&str]) -> Value {
    let mut scene = json!({
        "world": {"collision_objects": [board(0), board(1), board(2)]},
        "robot_state": {"attached_collision_objects": [{"link_name": GRIPPER, "touch_links": touch_links,
            "object": {"id": "part", "header": {"frame_id": GRIPPER},
                "primitives": [{"type": "box", "dimensions": HALF.map(|h| 2.0 * h)}],
                "primitive_poses": [{"position": [0.0, 0.0, depth], "orientation": [0, 0, 0, 1]}]}}]}});
    if !allowed.is_empty() {
        let mut names = vec!["part"];
        names.extend(allowed);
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
        seed: 3,
        mode: Some(eyrie::pipeline::Mode::Arm),
        ..PlanRequest::default()
    }
}

/// The box's world pose at `q` (mm), from the test's own FK.
fn box_pose(check: &UrdfCheck, q: &[f64], depth: f64) -> Isometry3<f64> {
    let values: Vec<(&str, f64)> = JOINTS.iter().copied().zip(q.iter().copied()).collect();
    let gripper = check.poses(&values)[check.link(GRIPPER)];
    gripper * Translation3::new(0.0, 0.0, depth * 1000.0)
}

/// True when the box (pose `at`, mm) and the axis-aligned board `(lo, hi)` (m) are apart:
/// the separating-axis test over the 3 + 3 face normals and their 9 cross products.
fn separated(at: &Isometry3<f64>, lo: [f64; 3], hi: [f64; 3]) -> bool {
    let r: Matrix3<f64> = at.rotation.to_rotation_matrix().into_inner();
    let a_half = Vector3::from(HALF) * 1000.0;
    let b_half = Vector3::new(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) * 500.0;
    let b_centre = Vector3::new(hi[0] + lo[0], hi[1] + lo[1], hi[2] + lo[2]) * 500.0;
    let d = b_centre - at.translation.vector;
    let a_axes = [r.column(0).into_owned(), r.column(1).into_owned(), r.column(2).into_owned()];
    let b_axes = [Vector3::x(), Vector3::y(), Vector3::z()];
    let mut axes: Vec<Vector3<f64>> = a_axes.iter().chain(&b_axes).copied().collect();
    for a in &a_axes {
        for b in &b_axes {
            let c = a.cross(b);
            if c.norm() > 1e-9 {
                axes.push(c.normalize());
            }
        }
    }
    axes.iter().any(|axis| {
        let ra: f64 = (0..3).map(|k| a_half[k] * a_axes[k].dot(axis).abs()).sum();
        let rb: f64 = (0..3).map(|k| b_half[k] * b_axes[k].dot(axis).abs()).sum();
        d.dot(axis).abs() > ra + rb
    })
}

fn box_clear(check: &UrdfCheck, q: &[f64], depth: f64) -> bool {
    let at = box_pose(check, q, depth);
    BOARDS.iter().all(|&(lo, hi)| separated(&at, lo, hi))
}

#[test]
fn the_separating_axis_check_sees_the_box_inside_the_cell_and_a_box_through_a_board() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    assert!(box_clear(&check, &START, 0.14), "the box starts clear inside the cell");
    // Lowered by 5 cm the box would cut the bottom board.
    let at = box_pose(&check, &START, 0.14) * Translation3::new(0.0, 0.0, 0.0);
    let lowered =
        Isometry3::from_parts(Translation3::from(at.translation.vector - Vector3::new(0.0, 0.0, 50.0)), at.rotation);
    assert!(!separated(&lowered, BOARDS[0].0, BOARDS[0].1));
    // The box starts inside the cell: every board is within 5 cm of it.
    let centre = at.translation.vector / 1000.0;
    assert!(
        centre.y > BOARDS[0].0[1]
            && centre.y < BOARDS[2].0[1]
            && centre.z > BOARDS[0].1[2]
            && centre.z < BOARDS[1].0[2]
    );
}

#[test]
fn a_carried_box_leaves_the_shelf_clear_of_every_board() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let result = execute(&request(scene(0.14, &FINGERS, &[])), &mut RunControl::none()).expect("plans");
    assert!(
        result.warnings.iter().all(|w| !w.message.contains("attached_collision_objects")),
        "the attached object is read, not ignored: {:?}",
        result.warnings
    );
    let points = &result.trajectory.as_ref().expect("a trajectory").points.to_points();
    assert!(points.len() > 2);
    let first = &points[0].positions;
    assert!(first.iter().zip(START).all(|(a, b)| (a - b).abs() < 1e-9));
    let mut checked = 0;
    for w in points.windows(2) {
        let (a, b) = (&w[0].positions, &w[1].positions);
        let span = a.iter().zip(b).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max);
        let n = ((span / DENSE_STEP_RAD).ceil() as usize).max(1);
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
            assert!(box_clear(&check, &q, 0.14), "the box cuts a board at {q:?}");
            checked += 1;
        }
    }
    assert!(checked > points.len());
    let last = &points.last().unwrap().positions;
    assert!(last.iter().zip(GOAL).all(|(a, b)| (a - b).abs() < 1e-6));
}

#[test]
fn a_grasp_that_touches_is_refused_naming_the_pair_unless_the_matrix_allows_it() {
    // 2 cm deeper into the gripper, the box overlaps the inner knuckles.
    let refused = execute(&request(scene(0.12, &[], &[])), &mut RunControl::none()).expect_err("touches");
    match &refused {
        PlanError::SelfCollision { endpoint, link, other, depth } => {
            assert_eq!(*endpoint, "start");
            let pair = [link.as_str(), other.as_str()];
            assert!(pair.contains(&"part"), "{refused:?}");
            assert!(pair.iter().any(|l| FINGERS.contains(l)), "{refused:?}");
            assert!(*depth > 0.0);
        }
        other => panic!("expected the grasp to be refused as a self-collision, got {other:?}"),
    }
    let allowed = execute(&request(scene(0.12, &[], &FINGERS)), &mut RunControl::none());
    assert!(allowed.is_ok(), "with the matrix the grasp plans: {allowed:?}");
}
