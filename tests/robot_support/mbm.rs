//! MotionBenchMaker problems for tests: the files, the scene's primitives in mm, the start and
//! goal, and an independent collision verdict for the UR5 spheres URDF written from the model's
//! definition (sphere–box / sphere–cylinder distances, SRDF pairs), not from Eyrie's code.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use serde_json::Value;

use super::{MBM, UrdfCheck, numbers, yaml};

/// The chain joints of the MBM UR5, in order.
pub const JOINTS: [&str; 6] =
    ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"];

/// The MBM UR5 as a request's URDF arm: the spheres URDF with its SRDF's `manipulator` group.
pub fn spheres_arm() -> eyrie::kinematics::UrdfArm {
    eyrie::kinematics::UrdfArm {
        urdf: read("ur5_spherized.urdf"),
        srdf: Some(read("ur5.srdf")),
        group: Some("manipulator".into()),
        tip_link: None,
        meshes: Default::default(),
        max_acceleration: None,
        max_jerk: None,
        convex_parts: None,
    }
}

/// A file of the MBM folder.
pub fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{MBM}/{path}")).unwrap()
}

/// A box or cylinder of a scene, in mm: world pose, and full sizes (box) or (length, radius).
pub struct Primitive {
    /// World pose (mm).
    pub pose: Isometry3<f64>,
    /// `box` or `cylinder`.
    pub kind: String,
    /// MoveIt's dimensions in mm.
    pub dims: Vec<f64>,
}

fn iso(v: &Value) -> Isometry3<f64> {
    let p = numbers(&v["position"]);
    let o = numbers(&v["orientation"]);
    Isometry3::from_parts(
        Vector3::new(p[0], p[1], p[2]).scale(1000.0).into(),
        UnitQuaternion::new_normalize(nalgebra::Quaternion::new(o[3], o[0], o[1], o[2])),
    )
}

/// The primitives of a scene file (MoveIt: primitive poses relative to the object's pose).
pub fn scene(path: &str) -> Vec<Primitive> {
    scene_of(&read(path))
}

/// The primitives of a scene file's text.
pub fn scene_of(text: &str) -> Vec<Primitive> {
    let doc = yaml(text);
    let mut out = Vec::new();
    for object in doc["world"]["collision_objects"].as_array().unwrap() {
        let base = if object["pose"].is_object() { iso(&object["pose"]) } else { Isometry3::identity() };
        let poses = object["primitive_poses"].as_array().unwrap();
        for (k, prim) in object["primitives"].as_array().unwrap().iter().enumerate() {
            let dims: Vec<f64> = numbers(&prim["dimensions"]).iter().map(|d| d * 1000.0).collect();
            out.push(Primitive { pose: base * iso(&poses[k]), kind: prim["type"].as_str().unwrap().to_owned(), dims });
        }
    }
    out
}

/// Start and goal joint values of a request file, in the order of [`JOINTS`].
pub fn request(path: &str) -> [Vec<f64>; 2] {
    let doc = yaml(&read(path));
    let start = numbers(&doc["start_state"]["joint_state"]["position"])[..6].to_vec();
    let goal_list = doc["goal_constraints"][0]["joint_constraints"].as_array().unwrap();
    let goal = JOINTS
        .iter()
        .map(|name| goal_list.iter().find(|c| c["joint_name"] == *name).unwrap()["position"].as_f64().unwrap())
        .collect();
    [start, goal]
}

/// Distance from a point to a solid box / cylinder (MoveIt conventions), 0 inside (mm).
pub fn point_to_primitive(p: &Point3<f64>, o: &Primitive) -> f64 {
    let l = o.pose.inverse_transform_point(p);
    match o.kind.as_str() {
        "box" => Vector3::new(
            (l.x.abs() - o.dims[0] / 2.0).max(0.0),
            (l.y.abs() - o.dims[1] / 2.0).max(0.0),
            (l.z.abs() - o.dims[2] / 2.0).max(0.0),
        )
        .norm(),
        "cylinder" => {
            let radial = (l.x.hypot(l.y) - o.dims[1]).max(0.0);
            let axial = (l.z.abs() - o.dims[0] / 2.0).max(0.0);
            radial.hypot(axial)
        }
        other => panic!("unexpected primitive {other}"),
    }
}

/// The SRDF's disabled pairs as link indices of `check`.
pub fn disabled_pairs(check: &UrdfCheck, srdf: &str) -> Vec<(usize, usize)> {
    roxmltree::Document::parse(srdf)
        .unwrap()
        .root_element()
        .children()
        .filter(|n| n.has_tag_name("disable_collisions"))
        .filter_map(|n| {
            let (a, b) = (n.attribute("link1")?, n.attribute("link2")?);
            Some((check.links.iter().position(|l| l == a)?, check.links.iter().position(|l| l == b)?))
        })
        .collect()
}

/// The independent verdict's smallest margin (mm, negative in collision): spheres from the
/// test's own FK against the primitives, and (with `self_collision`) every link pair except
/// SRDF-disabled ones, one rigid body, or bodies joined by one joint.
pub fn margin(
    check: &UrdfCheck,
    disabled: &[(usize, usize)],
    scene: &[Primitive],
    q: &[f64],
    self_collision: bool,
) -> f64 {
    margin_of(check, disabled, scene, &JOINTS, q, self_collision)
}

/// [`margin`] for any robot: `q` gives the values of `joints` (rad, or m for prismatic ones).
pub fn margin_of(
    check: &UrdfCheck,
    disabled: &[(usize, usize)],
    scene: &[Primitive],
    joints: &[&str],
    q: &[f64],
    self_collision: bool,
) -> f64 {
    let values: Vec<(&str, f64)> = joints.iter().copied().zip(q.iter().copied()).collect();
    let poses = check.poses(&values);
    let world: Vec<Vec<(Point3<f64>, f64)>> = check
        .spheres
        .iter()
        .zip(&poses)
        .map(|(s, p)| s.iter().map(|(c, r)| (p * Point3::from(*c), *r)).collect())
        .collect();
    let mut min = f64::INFINITY;
    for spheres in &world {
        for (c, r) in spheres {
            for o in scene {
                min = min.min(point_to_primitive(c, o) - r);
            }
        }
    }
    if !self_collision {
        return min;
    }
    // Joints that are not planned do not move: their links are one rigid body.
    let rigid: Vec<usize> =
        (0..check.joints.len()).filter(|&j| !joints.contains(&check.joints[j].0.as_str())).collect();
    for &(a, b) in check.checked_pairs_rigid_once(disabled, &rigid).iter() {
        for (ca, ra) in &world[a] {
            for (cb, rb) in &world[b] {
                min = min.min((ca - cb).norm() - ra - rb);
            }
        }
    }
    min
}
