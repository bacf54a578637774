//! The MotionBenchMaker UR5 with its STL meshes (`ur5.urdf`, one convex hull per link): every
//! valid problem of every fifth one of the two public families is solved, and every returned
//! trajectory is collision-free against the hulls under the test's own check: the URDF's
//! FK read by the test (`robot_support::UrdfCheck`), each link's STL read by the crate's loader
//! and hulled by parry, parry's hull distance to the scene's boxes and cylinders and between
//! the checked link pairs (SRDF-disabled and adjacent ones left out), at every trajectory
//! sample and at joint steps of at most [`DENSE_STEP_RAD`] between them.

use crate::robot_support;

use std::path::Path;

use eyrie::kinematics::ArmInput;
use eyrie::mbm::{MbmProblem, MbmSettings, load_family, run_problems, urdf_arm_from_files};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::{ConvexPolyhedron, Cuboid, Cylinder, Shape};
use robot_support::dense::{Proof, joint_rates};
use robot_support::mbm::{JOINTS, Primitive, disabled_pairs, read, scene};
use robot_support::{MBM, UrdfCheck};

const FAMILIES: [&str; 2] = ["table_pick_ur5", "bookshelf_small_ur5"];
/// Every how many problems of each family the test plans.
const EVERY: usize = 5;
/// Largest joint step (rad) between two checked configurations: about 1 mm at the UR5's reach.
const DENSE_STEP_RAD: f64 = 1e-3;

fn pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(Vector::new(t.x, t.y, t.z), Rotation::from_xyzw(q.i, q.j, q.k, q.w))
}

/// The hulls: per link of `check`, its STL's convex hull (mm, link frame), if it has a mesh.
fn hulls(check: &UrdfCheck) -> Vec<Option<ConvexPolyhedron>> {
    let text = read("ur5.urdf");
    let doc = roxmltree::Document::parse(&text).unwrap();
    let mut out: Vec<Option<ConvexPolyhedron>> = (0..check.links.len()).map(|_| None).collect();
    for link in doc.root_element().children().filter(|n| n.has_tag_name("link")) {
        let Some(collision) = link.children().find(|n| n.has_tag_name("collision")) else { continue };
        let Some(mesh) = collision.descendants().find(|n| n.has_tag_name("mesh")) else { continue };
        let scale: Vec<f64> = mesh
            .attribute("scale")
            .map_or(vec![1.0; 3], |t| t.split_whitespace().map(|x| x.parse().unwrap()).collect());
        let at = robot_support::origin(collision);
        let file = mesh.attribute("filename").unwrap().trim_start_matches("package://");
        let stl = eyrie::kinematics::robot::stl::parse(&std::fs::read(Path::new(MBM).join(file)).unwrap()).unwrap();
        // STL in metres, the check in mm, in the link frame.
        let points: Vec<Vector> = stl
            .vertices
            .iter()
            .map(|v| {
                let p =
                    at * nalgebra::Point3::new(v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]).map(|x| x * 1000.0);
                Vector::new(p.x, p.y, p.z)
            })
            .collect();
        out[check.link(link.attribute("name").unwrap())] = ConvexPolyhedron::from_convex_hull(&points);
    }
    out
}

/// A primitive as a parry shape and its pose (MoveIt's cylinder is along z, parry's along y).
fn solid(p: &Primitive) -> (Box<dyn Shape>, Pose) {
    match p.kind.as_str() {
        "box" => (Box::new(Cuboid::new(Vector::new(p.dims[0] / 2.0, p.dims[1] / 2.0, p.dims[2] / 2.0))), pose(&p.pose)),
        "cylinder" => {
            let upright = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
            (Box::new(Cylinder::new(p.dims[0] / 2.0, p.dims[1])), pose(&(p.pose * upright)))
        }
        other => panic!("unexpected primitive {other}"),
    }
}

/// The smallest hull distance (mm, 0 when touching or overlapping) at `q` (rad).
fn hull_margin(
    check: &UrdfCheck,
    hulls: &[Option<ConvexPolyhedron>],
    pairs: &[(usize, usize)],
    solids: &[(Box<dyn Shape>, Pose)],
    q: &[f64],
) -> f64 {
    let values: Vec<(&str, f64)> = JOINTS.iter().copied().zip(q.iter().copied()).collect();
    let poses: Vec<Pose> = check.poses(&values).iter().map(pose).collect();
    let mut min = f64::INFINITY;
    for (l, hull) in hulls.iter().enumerate() {
        let Some(hull) = hull else { continue };
        for (shape, at) in solids {
            min = min.min(query::distance(&poses[l], hull, at, shape.as_ref()).unwrap().distance);
        }
    }
    for &(a, b) in pairs {
        if let (Some(ha), Some(hb)) = (&hulls[a], &hulls[b]) {
            min = min.min(query::distance(&poses[a], ha, &poses[b], hb).unwrap().distance);
        }
    }
    min
}

#[test]
fn the_mesh_ur5_solves_every_valid_problem_free_of_its_hulls() {
    let dir = Path::new(MBM);
    let arm = ArmInput::Urdf(
        urdf_arm_from_files(&dir.join("ur5.urdf"), Some(&dir.join("ur5.srdf")), Some("manipulator")).unwrap(),
    );
    let robot = arm.robot().unwrap();
    let all: Vec<MbmProblem> = FAMILIES
        .iter()
        .flat_map(|f| load_family(&dir.join(f), &robot.joint_names(), Some("manipulator"), None).unwrap())
        .filter(|p| p.index.is_some_and(|k| k % EVERY == 1))
        .collect();
    assert_eq!(all.len(), 200 / EVERY);
    let settings = MbmSettings { seed: 0, problem_deadline_ms: 10_000, deadline_ms: None };
    let mut results = Vec::new();
    let report = run_problems(&arm, &robot, &all, &settings, None, &|_| {}, &mut |p, r| {
        results.push((p.clone(), r.clone()));
    })
    .unwrap();
    eprintln!("ur5.urdf (hulls), every {EVERY}th problem:\n{}", report.to_markdown());
    let overall = report.table.last().unwrap();
    assert!(overall.valid >= all.len() * 3 / 4, "{} valid", overall.valid);
    assert_eq!(overall.solved, overall.valid, "every valid problem is solved");

    let check = UrdfCheck::new(&read("ur5.urdf"));
    let hulls = hulls(&check);
    assert!(hulls.iter().flatten().count() >= 7, "base, shoulder, upper arm, forearm, three wrists, the gripper");
    // Joints that are not planned do not move: their links are one rigid body.
    let rigid: Vec<usize> =
        (0..check.joints.len()).filter(|&j| !JOINTS.contains(&check.joints[j].0.as_str())).collect();
    let pairs = check.checked_pairs_rigid(&disabled_pairs(&check, &read("ur5.srdf")), &rigid);
    // Per link, its hull's farthest point from the link frame (mm): the reach of the dense proof.
    let extents: Vec<f64> = hulls
        .iter()
        .map(|h| h.as_ref().map_or(0.0, |h| h.points().iter().map(|p| p.length()).fold(0.0, f64::max)))
        .collect();
    let rates = joint_rates(&check, &JOINTS, &[0.0; 6], &extents);
    let (mut checked, mut measured) = (0, 0);
    for (p, outcome) in &results {
        let Ok(result) = outcome else { continue };
        let (family, k) = (p.family_name(), p.index.unwrap());
        let solids: Vec<_> = scene(&format!("{family}/scene{k:04}.yaml")).iter().map(solid).collect();
        let points = result.trajectory.as_ref().expect("a solved problem has a trajectory").points.to_points();
        let mut proof = Proof::new(rates.clone());
        for (s, w) in points.windows(2).enumerate() {
            let (a, b) = (&w[0].positions, &w[1].positions);
            let largest = a.iter().zip(b).map(|(x, y)| (y - x).abs()).fold(0.0, f64::max);
            let steps = ((largest / DENSE_STEP_RAD).ceil() as usize).max(1);
            for t in (0..=steps).map(|i| i as f64 / steps as f64) {
                let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
                // Measured, or proven above 0 by the last measurement (`robot_support::dense`).
                let measure = |q: &[f64]| hull_margin(&check, &hulls, &pairs, &solids, q);
                if let Some(m) = proof.margin_unless_above(&q, f64::MIN_POSITIVE, measure) {
                    assert!(
                        m > 0.0,
                        "{family} {k}: a hull touches at {m} mm between samples {s} and {} (t = {t})",
                        s + 1
                    );
                }
                checked += 1;
            }
        }
        measured += proof.measured;
    }
    eprintln!("{checked} configurations checked against the hulls, {measured} of them measured");
}
