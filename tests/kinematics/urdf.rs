//! URDF arms: the MotionBenchMaker UR5 loads from its spheres URDF and its mesh URDF; FK equals
//! an independent product of the URDF's transforms; start and goal validity of every problem
//! matches an independent sphere checker; bad robots are refused with a reason.

use crate::robot_support;

use std::collections::BTreeMap;

use eyrie::kinematics::robot::from_urdf::{UrdfInput, build};
use eyrie::kinematics::robot::model::{PlacedShape, frame_pose, signed_distance};
use eyrie::kinematics::{Frame, RobotModel};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;
use robot_support::mbm::{JOINTS, Primitive, disabled_pairs, point_to_primitive, read, request, scene};
use robot_support::{MBM, UrdfCheck};

fn spheres_robot() -> RobotModel {
    let (urdf, srdf) = (read("ur5_spherized.urdf"), read("ur5.srdf"));
    build(&UrdfInput { urdf: &urdf, srdf: Some(&srdf), group: Some("manipulator"), ..UrdfInput::default() }).unwrap()
}

/// The independent verdict: spheres from the test's own FK, every pair except SRDF-disabled,
/// one rigid body, or bodies joined by one joint; spheres against the scene's primitives.
fn independent_free(check: &UrdfCheck, disabled: &[(usize, usize)], scene: &[Primitive], q: &[f64]) -> bool {
    let values: Vec<(&str, f64)> = JOINTS.iter().copied().zip(q.iter().copied()).collect();
    let poses = check.poses(&values);
    let world: Vec<Vec<(Point3<f64>, f64)>> = check
        .spheres
        .iter()
        .zip(&poses)
        .map(|(s, p)| s.iter().map(|(c, r)| (p * Point3::from(*c), *r)).collect())
        .collect();
    for spheres in &world {
        for (c, r) in spheres {
            if scene.iter().any(|o| point_to_primitive(c, o) < *r) {
                return false;
            }
        }
    }
    for (a, b) in check.checked_pairs(disabled) {
        for (ca, ra) in &world[a] {
            for (cb, rb) in &world[b] {
                if (ca - cb).norm() < ra + rb {
                    return false;
                }
            }
        }
    }
    true
}

fn parry_obstacle(o: &Primitive) -> (SharedShape, Isometry3<f64>) {
    match o.kind.as_str() {
        "box" => (SharedShape::cuboid(o.dims[0] / 2.0, o.dims[1] / 2.0, o.dims[2] / 2.0), o.pose),
        _ => {
            let turn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
            (SharedShape::cylinder(o.dims[0] / 2.0, o.dims[1]), o.pose * turn)
        }
    }
}

/// Eyrie's verdict: the robot model's self-collision and its placed shapes against the scene.
fn eyrie_free(robot: &RobotModel, scene: &[(SharedShape, Isometry3<f64>)], q: &[f64]) -> bool {
    if robot.self_distance(q).is_some_and(|c| c.distance < 0.0) {
        return false;
    }
    let placed = robot.shapes_at(q);
    scene.iter().all(|(shape, pose)| {
        let o = PlacedShape { link: 0, pose: frame_pose(&Frame::from_isometry(pose)), shape };
        placed.iter().all(|p| signed_distance(p, &o) >= 0.0)
    })
}

#[test]
fn fk_equals_an_independent_product_of_the_urdf_transforms() {
    let robot = spheres_robot();
    assert_eq!(robot.joint_names(), JOINTS.map(str::to_owned));
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let ee = check.link("ee_link");
    let mut state = 0x9e3779b97f4a7c15u64;
    for _ in 0..200 {
        let q: Vec<f64> = (0..6)
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 4.0 * std::f64::consts::PI
            })
            .collect();
        let values: Vec<(&str, f64)> = JOINTS.iter().copied().zip(q.iter().copied()).collect();
        let want = check.poses(&values)[ee];
        let got = robot.chain.flange(&q).isometry();
        assert!((got.translation.vector - want.translation.vector).norm() < 1e-6, "{q:?}");
        assert!(got.rotation.angle_to(&want.rotation) < 1e-9, "{q:?}");
        // Every link frame of the collision model comes from the same chain.
        let frames = robot.link_frames(&q);
        let all = check.poses(&values);
        for (l, f) in robot.links.iter().zip(&frames) {
            let w = all[check.link(&l.name)];
            assert!((f.origin - w.translation.vector).norm() < 1e-6, "{} {q:?}", l.name);
        }
    }
}

#[test]
fn mbm_start_and_goal_validity_matches_an_independent_checker() {
    let robot = spheres_robot();
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let srdf = disabled_pairs(&check, &read("ur5.srdf"));
    let (mut states, mut valid, mut problems_valid) = (0, 0, 0);
    for family in ["table_pick_ur5", "bookshelf_small_ur5"] {
        for k in 1..=100 {
            let obstacles = scene(&format!("{family}/scene{k:04}.yaml"));
            let shapes: Vec<_> = obstacles.iter().map(parry_obstacle).collect();
            let mut both = true;
            for q in request(&format!("{family}/request{k:04}.yaml")) {
                let (want, got) = (independent_free(&check, &srdf, &obstacles, &q), eyrie_free(&robot, &shapes, &q));
                assert_eq!(got, want, "{family} problem {k}: {q:?}");
                states += 1;
                valid += usize::from(got);
                both &= got;
            }
            problems_valid += usize::from(both);
        }
    }
    assert_eq!(states, 400);
    // Most MotionBenchMaker problems are valid under the sphere model.
    assert!(problems_valid >= 150, "{problems_valid} of 200 problems valid ({valid} of 400 states)");
    eprintln!("{problems_valid} of 200 problems valid ({valid} of 400 states)");
}

#[test]
fn the_mesh_urdf_loads_with_its_stl_files_and_has_the_same_kinematics() {
    let urdf = read("ur5.urdf");
    let srdf = read("ur5.srdf");
    let doc = roxmltree::Document::parse(&urdf).unwrap();
    let mut meshes = BTreeMap::new();
    for m in doc.descendants().filter(|n| n.has_tag_name("mesh")) {
        let name = m.attribute("filename").unwrap();
        let is_collision = m.ancestors().any(|a| a.has_tag_name("collision"));
        if is_collision {
            let path = name.trim_start_matches("package://");
            meshes.insert(name.to_owned(), std::fs::read(format!("{MBM}/{path}")).unwrap());
        }
    }
    let input =
        UrdfInput { urdf: &urdf, srdf: Some(&srdf), group: Some("manipulator"), meshes, ..UrdfInput::default() };
    let robot = build(&input).unwrap();
    let spheres = spheres_robot();
    let q = [0.3, -1.2, 1.1, -0.4, 0.9, 2.0];
    assert!((robot.chain.flange(&q).origin - spheres.chain.flange(&q).origin).norm() < 1e-9);
    assert!(robot.links.iter().filter(|l| !l.shapes.is_empty()).count() >= 10);
    // The SRDF's "home" state is a pose the real arm takes: free of self-collision.
    let home = [0.0, -1.57, 0.0, -1.57, 0.0, 0.0];
    let c = robot.self_distance(&home).unwrap();
    assert!(c.distance >= 0.0, "{c:?}");
    // Folded onto itself (elbow fully bent), the forearm hits the base or shoulder region.
    let folded = [0.0, 0.0, 3.1, 0.0, 0.0, 0.0];
    assert!(spheres.self_distance(&folded).unwrap().distance < 0.0);

    // A referenced mesh that is not given is an error naming the link and the file.
    let mut missing = input.clone();
    missing.meshes.remove("package://meshes/ur5/collision/forearm.stl");
    let e = build(&missing).unwrap_err().to_string();
    assert!(e.contains("forearm_link") && e.contains("forearm.stl"), "{e}");
}

#[test]
fn bad_robots_are_refused_with_a_reason() {
    let urdf = read("ur5_spherized.urdf");
    let srdf = read("ur5.srdf");
    let base = UrdfInput { urdf: &urdf, srdf: Some(&srdf), ..UrdfInput::default() };
    let cases: Vec<(UrdfInput<'_>, &str)> = vec![
        (UrdfInput { group: Some("arm"), ..base.clone() }, "no group \"arm\""),
        (UrdfInput { tip_link: Some("nowhere"), ..base.clone() }, "\"nowhere\" does not exist"),
        (UrdfInput { srdf: None, ..base.clone() }, "several branches"),
    ];
    for (input, want) in cases {
        let e = build(&input).unwrap_err().to_string();
        assert!(e.contains(want), "{e} should contain {want}");
    }
    let prismatic =
        urdf.replacen("name=\"elbow_joint\" type=\"revolute\"", "name=\"elbow_joint\" type=\"prismatic\"", 1);
    assert_ne!(prismatic, urdf);
    let e = build(&UrdfInput { urdf: &prismatic, tip_link: Some("ee_link"), ..UrdfInput::default() }).unwrap_err();
    assert!(e.to_string().contains("elbow_joint") && e.to_string().contains("prismatic"), "{e}");
    let mut long = String::from("<robot name=\"long\"><link name=\"l0\"/>");
    for i in 1..=25 {
        long += &format!(
            "<link name=\"l{i}\"/><joint name=\"j{i}\" type=\"continuous\"><parent link=\"l{}\"/><child link=\"l{i}\"/><axis xyz=\"0 0 1\"/></joint>",
            i - 1
        );
    }
    long += "</robot>";
    let e = build(&UrdfInput { urdf: &long, ..UrdfInput::default() }).unwrap_err();
    assert!(e.to_string().contains("25 moving joints"), "{e}");
    let huge = "x".repeat(2 << 20);
    assert!(build(&UrdfInput { urdf: &huge, ..UrdfInput::default() }).unwrap_err().to_string().contains("bytes"));
}
