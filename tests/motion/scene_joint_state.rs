//! Joints off the planning chain held at the scene's `robot_state.joint_state`, as MoveIt holds
//! them: a two-joint arm (tip `hand`) with a prismatic finger after the hand and a turning head
//! on the base, neither planned. The test's own geometry says where the finger and the head are
//! for each held value (the finger's cube reaches `x = 0.51 + s` m along the arm at the start;
//! the head's box turns about the base's z), and so whether the start touches a box placed
//! beside each; the plan must agree. A value outside a joint's limits is refused naming the
//! joint; planned, unknown and fixed joints of the state are skipped.

use eyrie::optimize::RunControl;
use eyrie::pipeline::{Endpoint, PlanError, PlanRequest, execute};
use serde_json::{Value, json};

const URDF: &str = r#"<robot name="held">
  <link name="base"><collision><origin xyz="0 0 0.02"/><geometry><box size="0.1 0.1 0.04"/></geometry></collision></link>
  <link name="arm"><collision><origin xyz="0.2 0 0"/><geometry><box size="0.3 0.05 0.05"/></geometry></collision></link>
  <link name="hand"><collision><origin xyz="0.05 0 0"/><geometry><box size="0.08 0.04 0.04"/></geometry></collision></link>
  <link name="finger"><collision><geometry><box size="0.02 0.02 0.02"/></geometry></collision></link>
  <link name="head"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.04 0.04 0.04"/></geometry></collision></link>
  <link name="camera"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="hand"/><origin xyz="0.4 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="finger_joint" type="prismatic"><parent link="hand"/><child link="finger"/><origin xyz="0.1 0 0"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.1" velocity="0.1" effort="1"/></joint>
  <joint name="head_pan" type="revolute"><parent link="base"/><child link="head"/><origin xyz="0 0 0.5"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <joint name="camera_mount" type="fixed"><parent link="head"/><child link="camera"/></joint>
</robot>"#;

/// The box beside the finger: centre (m) and half edge (m).
const BY_FINGER: ([f64; 3], f64) = ([0.6, 0.0, 0.1], 0.01);
/// The box where the head's box is at `head_pan = π/2`.
const BY_HEAD: ([f64; 3], f64) = ([0.0, 0.15, 0.5], 0.01);

fn cube(id: &str, (centre, half): ([f64; 3], f64)) -> Value {
    json!({"id": id, "primitives": [{"type": "box", "dimensions": [2.0 * half, 2.0 * half, 2.0 * half]}],
        "primitive_poses": [{"position": centre, "orientation": [0, 0, 0, 1]}]})
}

fn request(state: &[(&str, f64)]) -> PlanRequest {
    let (names, positions): (Vec<&str>, Vec<f64>) = state.iter().copied().unzip();
    PlanRequest {
        arm: Some(eyrie::kinematics::ArmInput::Urdf(eyrie::kinematics::UrdfArm {
            urdf: URDF.to_owned(),
            srdf: None,
            group: None,
            tip_link: Some("hand".into()),
            meshes: Default::default(),
            max_acceleration: None,
            max_jerk: None,
            convex_parts: None,
        })),
        start: Some(Endpoint { joints: Some(vec![0.0, 0.0]), ..Endpoint::default() }),
        goal: Some(Endpoint { joints: Some(vec![-1.0, 0.5]), ..Endpoint::default() }),
        planning_scene: Some(json!({
            "robot_state": {"joint_state": {"name": names, "position": positions}},
            "world": {"collision_objects": [cube("by_finger", BY_FINGER), cube("by_head", BY_HEAD)]}})),
        seed: 2,
        mode: Some(eyrie::pipeline::Mode::Arm),
        ..PlanRequest::default()
    }
}

/// Overlap (m, positive when the boxes overlap) of two axis-aligned cubes.
fn overlap(a: ([f64; 3], f64), b: ([f64; 3], f64)) -> f64 {
    (0..3).map(|k| a.1 + b.1 - (a.0[k] - b.0[k]).abs()).fold(f64::INFINITY, f64::min)
}

/// The finger's cube at the start (arm along x): hand at 0.4 m, finger origin 0.1 m further,
/// slid by `s` m along x, 0.1 m up.
fn finger_at(s: f64) -> ([f64; 3], f64) {
    ([0.4 + 0.1 + s, 0.0, 0.1], 0.01)
}

/// The head's cube turned by `pan` rad about z, 0.5 m up, 0.15 m out (half edge 0.02 m).
fn head_at(pan: f64) -> ([f64; 3], f64) {
    ([0.15 * pan.cos(), 0.15 * pan.sin(), 0.5], 0.02)
}

#[test]
fn the_held_finger_and_head_are_where_the_joint_state_puts_them() {
    for (finger, pan) in
        [(0.0, 0.0), (0.05, 0.0), (0.09, 0.0), (0.1, 0.0), (0.0, 1.0), (0.0, std::f64::consts::FRAC_PI_2)]
    {
        let touches = overlap(finger_at(finger), BY_FINGER) > 0.0 || overlap(head_at(pan), BY_HEAD) > 0.0;
        let answer = execute(&request(&[("finger_joint", finger), ("head_pan", pan)]), &mut RunControl::none());
        match (&answer, touches) {
            (Ok(result), false) => assert!(result.trajectory.is_some()),
            (Err(PlanError::StartInCollision { .. }) | Err(PlanError::EndpointContact { .. }), true) => {}
            (Err(e), true) => {
                let text = format!("{e:?}");
                assert!(text.contains("start") && text.contains("by_"), "finger {finger}, pan {pan}: {text}");
            }
            _ => panic!("finger {finger} m, head {pan} rad: touches {touches}, got {answer:?}"),
        }
    }
    // Without a joint state the finger and the head are at 0: clear.
    assert!(execute(&request(&[]), &mut RunControl::none()).is_ok());
}

#[test]
fn a_held_value_outside_its_limits_is_refused_naming_the_joint() {
    for (state, field, words) in [
        (vec![("j1", 0.0), ("head_pan", 2.5)], "planning_scene.robot_state.joint_state.position[1]", "\"head_pan\""),
        (vec![("finger_joint", -0.01)], "planning_scene.robot_state.joint_state.position[0]", "\"finger_joint\""),
    ] {
        let answer = execute(&request(&state), &mut RunControl::none());
        match &answer {
            Err(PlanError::InvalidRequest { field: f, message }) => {
                assert_eq!(f, field, "{message}");
                assert!(message.contains(words), "{message}");
            }
            other => panic!("{state:?}: expected a refusal, got {other:?}"),
        }
    }
}

#[test]
fn planned_unknown_and_fixed_joints_of_the_state_are_skipped() {
    // The planned joints start at the request's `start`; a scene written for a fuller model of
    // the robot may name joints the URDF does not have or fixes.
    let state = [("j1", 2.0), ("j2", -2.0), ("neck", 9.0), ("camera_mount", 9.0)];
    let result = execute(&request(&state), &mut RunControl::none()).expect("plans");
    let first = &result.trajectory.as_ref().expect("a trajectory").points.first().expect("a sample").positions.to_vec();
    assert!(first.iter().all(|v| v.abs() < 1e-12), "{first:?}");
}
