//! D-H arms as robot models: the general chain reproduces D-H FK, the capsules sit on the link
//! polyline, and self-collision flags no pose the real arm takes but does flag a folded arm.

use eyrie::kinematics::robot::fk::flange_frame;
use eyrie::kinematics::{ArmSpec, RobotModel, builtin, link_polyline};
use parry3d_f64::math::Vector;

fn scenarios() -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/arm.json")).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["scenarios"].as_array().unwrap().clone()
}

fn joints(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn no_arm_scenario_endpoint_is_flagged_as_self_collision() {
    let arm = ArmSpec::paper();
    for s in scenarios() {
        let mut arm = arm.clone();
        arm.link_radius = s["link_radius"].as_f64().unwrap_or(30.0);
        let robot = RobotModel::from_dh(&arm);
        for key in ["start_joints", "goal_joints"] {
            let q = joints(&s[key]);
            let c = robot.self_distance(&q).expect("pairs are checked");
            assert!(c.distance > 0.0, "{} {key}: {c:?}", s["name"]);
        }
    }
}

#[test]
fn built_in_ur_arms_take_their_home_poses_and_flag_a_folded_arm() {
    use std::f64::consts::FRAC_PI_2;
    for name in ["ur5", "ur5e", "ur10e"] {
        let arm = builtin(name).unwrap();
        arm.validate("arm").unwrap();
        let robot = RobotModel::from_dh(&arm);
        assert_eq!(robot.joint_names()[0], "shoulder_pan_joint");
        for q in [
            [0.0; 6],
            [0.0, -FRAC_PI_2, 0.0, -FRAC_PI_2, 0.0, 0.0],
            [0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.0],
        ] {
            let c = robot.self_distance(&q).unwrap();
            assert!(c.distance > 0.0, "{name} {q:?}: {c:?}");
        }
        // Elbow folded fully back (π): the wrist lies on the upper arm (|a3| < |a2|).
        let folded = [0.0, -FRAC_PI_2, std::f64::consts::PI, 0.0, 0.0, 0.0];
        let c = robot.self_distance(&folded).unwrap();
        assert!(c.distance < 0.0, "{name} folded: {c:?}");
    }
}

#[test]
fn capsules_lie_on_the_link_polyline_at_any_configuration() {
    let arm = builtin("ur5").unwrap();
    let robot = RobotModel::from_dh(&arm);
    let q = [0.4, -1.1, 0.8, 2.0, -0.5, 1.3];
    let pts = link_polyline(&arm, &q);
    let placed = robot.shapes_at(&q);
    // Each capsule's surface is one radius from its axis, and both polyline ends of some
    // segment are on its axis: the polyline points are inside (distance -r) some capsule.
    for p in &pts[..pts.len() - 1] {
        let inside = placed.iter().any(|s| {
            let d = s.shape.as_ref().distance_to_point(&s.pose, Vector::new(p.x, p.y, p.z), true);
            d.abs() < 1e-9 || s.shape.as_ref().contains_point(&s.pose, Vector::new(p.x, p.y, p.z))
        });
        assert!(inside, "{p:?}");
    }
    let f = flange_frame(&arm, &q);
    assert!((robot.chain.flange(&q).origin - f.origin).norm() < 1e-9);
}
