//! A URDF arm (the MotionBenchMaker UR5 spheres URDF with its SRDF) in every motion a D-H arm
//! has: a LIN move, a sequence of PTP and LIN segments, and point mode's follow step. Each is
//! checked with the test's own URDF FK (`robot_support::UrdfCheck`, written from the URDF
//! specification): the tool stays on the line, each segment ends at its goal, the followed
//! path ends at the goal point, and no sample is in self-collision or hits the obstacles.

use crate::robot_support;

use eyrie::geometry::{Obstacle, Sphere};
use eyrie::kinematics::ArmInput;
use eyrie::optimize::RunControl;
use eyrie::pipeline::{Bounds, Endpoint, Mode, Motion, PlanError, PlanRequest, Segment, execute};
use nalgebra::{Isometry3, Point3, Vector3};
use robot_support::UrdfCheck;
use robot_support::mbm::{JOINTS, disabled_pairs, margin, read, spheres_arm};

/// A configuration of the MBM UR5 clear of itself, the tool in front of the base, pointing down.
const START: [f64; 6] = [0.3, -1.9, 1.9, -1.6, -1.57, 0.2];

/// The tool (`ee_link`, the SRDF chain's tip) pose (mm) at `q` by the test's own FK.
fn tool(check: &UrdfCheck, q: &[f64]) -> Isometry3<f64> {
    let values: Vec<(&str, f64)> = JOINTS.iter().copied().zip(q.iter().copied()).collect();
    check.poses(&values)[check.link("ee_link")]
}

fn joints(q: &[f64]) -> Endpoint {
    Endpoint { joints: Some(q.to_vec()), ..Endpoint::default() }
}

fn position(p: Vector3<f64>) -> Endpoint {
    Endpoint { position: Some([p.x, p.y, p.z]), ..Endpoint::default() }
}

fn request() -> PlanRequest {
    PlanRequest { arm: Some(ArmInput::Urdf(spheres_arm())), self_collision: true, seed: 3, ..PlanRequest::default() }
}

/// Distance (mm) of `p` from the segment `a`–`b`.
fn off_segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let d = b - a;
    let t = ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
    (p - (a + d * t)).norm()
}

fn assert_no_self_collision(check: &UrdfCheck, samples: &[Vec<f64>]) {
    let disabled = disabled_pairs(check, &read("ur5.srdf"));
    for (k, q) in samples.iter().enumerate() {
        let m = margin(check, &disabled, &[], q, true);
        assert!(m > 0.0, "sample {k} is {m} mm in self-collision");
    }
}

fn sample_joints(result: &eyrie::pipeline::PlanResult) -> Vec<Vec<f64>> {
    result.trajectory.as_ref().expect("a trajectory").points.iter().map(|p| p.positions.to_vec()).collect()
}

#[test]
fn urdf_lin_keeps_the_tool_on_the_line_by_an_independent_fk() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let from = tool(&check, &START);
    let a = from.translation.vector;
    let b = a + Vector3::new(-60.0, 80.0, 120.0);
    let mut r = request();
    r.motion = Motion::Lin;
    r.start = Some(joints(&START));
    r.goal = Some(position(b));
    let result = execute(&r, &mut RunControl::none()).expect("the line is inside the UR5's reach");
    let samples = sample_joints(&result);
    assert!(samples.len() > 10, "{} samples", samples.len());
    for (k, q) in samples.iter().enumerate() {
        let pose = tool(&check, q);
        let off = off_segment(&pose.translation.vector, &a, &b);
        assert!(off <= 0.1 + 1e-6, "sample {k} is {off} mm off the line");
        let turn = pose.rotation.angle_to(&from.rotation);
        assert!(turn <= 1e-4 + 1e-9, "sample {k} turned {turn} rad (a position goal keeps the orientation)");
    }
    let end = tool(&check, samples.last().unwrap()).translation.vector;
    assert!((end - b).norm() < 0.1, "the line ends {} mm from the goal", (end - b).norm());
    assert_eq!(samples[0], START.to_vec());
    assert_eq!(result.trajectory.as_ref().unwrap().joint_names, JOINTS.map(str::to_owned));
    assert_no_self_collision(&check, &samples);
}

#[test]
fn urdf_lin_out_of_reach_fails_with_the_fraction_achieved() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let a = tool(&check, &START).translation.vector;
    let mut r = request();
    r.motion = Motion::Lin;
    r.start = Some(joints(&START));
    // The UR5 reaches about 850 mm from the shoulder; 3 m away is past it.
    r.goal = Some(position(a + Vector3::new(3000.0, 0.0, 0.0)));
    let body = match execute(&r, &mut RunControl::none()) {
        Err(PlanError::PlanningFailed { details, .. }) => details,
        other => panic!("expected PLANNING_FAILED, got {other:?}"),
    };
    let fraction = body["fraction"].as_f64().expect("the fraction achieved");
    assert!(fraction > 0.0 && fraction < 0.5, "fraction {fraction}");
    assert!(["SINGULARITY", "JOINT_LIMIT"].contains(&body["reason"].as_str().unwrap()), "{body}");
}

#[test]
fn urdf_sequence_of_ptp_and_lin_segments_stops_at_each_goal() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let middle = [-0.4, -1.6, 1.7, -1.7, -1.57, -0.3];
    let lifted = tool(&check, &middle).translation.vector + Vector3::new(0.0, 0.0, 100.0);
    let mut r = request();
    r.start = Some(joints(&START));
    r.segments = Some(vec![
        Segment { goal: joints(&middle), motion: Some(Motion::Ptp), blend_radius: 0.0 },
        Segment { goal: position(lifted), motion: Some(Motion::Lin), blend_radius: 0.0 },
    ]);
    let result = execute(&r, &mut RunControl::none()).expect("both segments are plannable");
    let samples = sample_joints(&result);
    let reports = result.segments.as_ref().expect("segment reports");
    assert_eq!(reports.len(), 2);
    let stop = &samples[reports[0].end_sample];
    let off = stop.iter().zip(&middle).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(off < 1e-9, "the PTP segment stops {off} rad from its goal");
    let a = tool(&check, &middle).translation.vector;
    for (k, q) in samples.iter().enumerate().skip(reports[1].start_sample) {
        let d = off_segment(&tool(&check, q).translation.vector, &a, &lifted);
        assert!(d <= 0.1 + 1e-6, "LIN sample {k} is {d} mm off its line");
    }
    let end = tool(&check, samples.last().unwrap()).translation.vector;
    assert!((end - lifted).norm() < 0.1, "the sequence ends {} mm from the last goal", (end - lifted).norm());
    assert_no_self_collision(&check, &samples);
}

/// Point mode's sphere (mm) and the clearance every link keeps from it (mm).
const RADIUS: f64 = 40.0;
const CLEARANCE: f64 = 10.0;

#[test]
fn urdf_point_mode_follows_the_planned_tool_path_beside_a_sphere() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let a = tool(&check, &START).translation.vector;
    // Across the front of the base, a sphere on the outer side of the line at the tool's height,
    // far enough out that the gripper (150 mm of it around the tool point) passes it too.
    let outward = Vector3::new(a.x, a.y, 0.0).normalize();
    let across = Vector3::new(-a.y, a.x, 0.0).normalize();
    let b = a + across * 300.0;
    let centre = (a + b) / 2.0 + outward * 250.0;
    let mut r = request();
    r.mode = Some(Mode::Point);
    r.start = Some(joints(&START));
    r.goal = Some(position(b));
    r.obstacles = Some(vec![Obstacle::from(Sphere { center: [centre.x, centre.y, centre.z], radius: RADIUS })]);
    r.clearance = CLEARANCE;
    let (lo, hi) = (a.inf(&b) - Vector3::new(300.0, 300.0, 5.0), a.sup(&b) + Vector3::new(300.0, 300.0, 5.0));
    r.bounds = Some(Bounds { min: [lo.x, lo.y, lo.z], max: [hi.x, hi.y, hi.z] });
    r.population = 30;
    r.iterations = 100;
    let result = execute(&r, &mut RunControl::none()).expect("point mode plans");
    assert_eq!(result.mode, Mode::Point);
    assert!(result.warnings.is_empty(), "the arm follows the path: {:?}", result.warnings);
    for p in &result.path.points {
        let d = (Vector3::from(*p) - centre).norm();
        assert!(d >= RADIUS + CLEARANCE - 1e-6, "a path point is {d} mm from the sphere's centre");
    }
    let samples = sample_joints(&result);
    assert_eq!(samples[0], START.to_vec());
    let end = tool(&check, samples.last().unwrap()).translation.vector;
    assert!((end - b).norm() < 0.5, "the arm ends {} mm from the goal point", (end - b).norm());
    let disabled = disabled_pairs(&check, &read("ur5.srdf"));
    for (k, q) in samples.iter().enumerate() {
        let values: Vec<(&str, f64)> = JOINTS.iter().copied().zip(q.iter().copied()).collect();
        let poses = check.poses(&values);
        for (link, spheres) in check.spheres.iter().enumerate() {
            for (c, radius) in spheres {
                let d = (poses[link] * Point3::from(*c) - Point3::from(centre)).norm() - radius - RADIUS - CLEARANCE;
                assert!(d > -1e-6, "sample {k}: link {} is {d} mm inside the sphere's clearance", check.links[link]);
            }
        }
        assert!(margin(&check, &disabled, &[], q, true) > 0.0, "sample {k} in self-collision");
    }
}
