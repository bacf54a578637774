//! URDF arms in arm mode: the MotionBenchMaker UR5 spheres URDF (with its SRDF) plans among a
//! MoveIt scene's boxes and cylinders through the general collision model; every returned path
//! is collision-free under an independent dense check (sphere–primitive distances and the SRDF
//! pairs from the test's own URDF FK); the general motion bound holds against dense sampling;
//! the certificate never certifies an edge that dense sampling finds in collision.

use crate::robot_support;

use eyrie::collision::certificate::{MotionBound, Scratch, certify_edge};
use eyrie::collision::model::CollisionModel;
use eyrie::kinematics::robot::from_urdf::{UrdfInput, build};
use eyrie::kinematics::{ArmInput, RobotModel};
use eyrie::optimize::RunControl;
use eyrie::pipeline::{Endpoint, Mode, PlanRequest, execute};
use nalgebra::{Point3, Vector3};
use robot_support::mbm::{JOINTS, Primitive, disabled_pairs, margin, read, request, scene, spheres_arm};
use robot_support::{UrdfCheck, yaml};

fn spheres_robot() -> RobotModel {
    let (urdf, srdf) = (read("ur5_spherized.urdf"), read("ur5.srdf"));
    build(&UrdfInput { urdf: &urdf, srdf: Some(&srdf), group: Some("manipulator"), ..UrdfInput::default() }).unwrap()
}

/// Smallest independent margin along the joint polyline, sampled every `step` rad at most.
fn dense_margin(
    check: &UrdfCheck,
    disabled: &[(usize, usize)],
    prims: &[Primitive],
    path: &[Vec<f64>],
    step: f64,
) -> f64 {
    let mut min = f64::INFINITY;
    for w in path.windows(2) {
        let span = w[0].iter().zip(&w[1]).map(|(a, b)| (b - a).abs()).fold(0.0, f64::max);
        let n = ((span / step).ceil() as usize).max(1);
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let q: Vec<f64> = w[0].iter().zip(&w[1]).map(|(a, b)| a + t * (b - a)).collect();
            min = min.min(margin(check, disabled, prims, &q, true));
        }
    }
    min
}

fn valid_problems(family: &str, count: usize) -> Vec<(usize, [Vec<f64>; 2])> {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let disabled = disabled_pairs(&check, &read("ur5.srdf"));
    (1..=100)
        .filter_map(|k| {
            let prims = scene(&format!("{family}/scene{k:04}.yaml"));
            let q = request(&format!("{family}/request{k:04}.yaml"));
            q.iter().all(|q| margin(&check, &disabled, &prims, q, true) > 0.0).then_some((k, q))
        })
        .take(count)
        .collect()
}

#[test]
fn urdf_arm_plans_mbm_problems_collision_free_under_an_independent_dense_check() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let disabled = disabled_pairs(&check, &read("ur5.srdf"));
    let mut solved = 0;
    let mut tried = 0;
    for family in ["table_pick_ur5", "bookshelf_small_ur5"] {
        for (k, [start, goal]) in valid_problems(family, 2) {
            tried += 1;
            let scene_json = yaml(&read(&format!("{family}/scene{k:04}.yaml")));
            let request = PlanRequest {
                arm: Some(ArmInput::Urdf(spheres_arm())),
                mode: Some(Mode::Arm),
                planning_scene: Some(scene_json),
                start: Some(Endpoint { joints: Some(start.clone()), ..Endpoint::default() }),
                goal: Some(Endpoint { joints: Some(goal.clone()), ..Endpoint::default() }),
                seed: 1,
                ..PlanRequest::default()
            };
            let result = match execute(&request, &mut RunControl::none()) {
                Ok(r) => r,
                Err(e) => {
                    eprintln!("{family} {k}: {e}");
                    continue;
                }
            };
            solved += 1;
            let joints = result.path.joints.clone().expect("arm mode returns joints");
            assert_eq!(joints.first(), Some(&start));
            assert_eq!(joints.last(), Some(&goal));
            let prims = scene(&format!("{family}/scene{k:04}.yaml"));
            let m = dense_margin(&check, &disabled, &prims, &joints, 0.002);
            assert!(m > 0.0, "{family} {k}: the planned path comes {m} mm into collision");
            let trajectory = result.trajectory.expect("a trajectory");
            assert_eq!(trajectory.joint_names, JOINTS.map(str::to_owned));
            let samples: Vec<Vec<f64>> = trajectory.points.iter().map(|p| p.positions.to_vec()).collect();
            let m = dense_margin(&check, &disabled, &prims, &samples, 0.002);
            assert!(m > 0.0, "{family} {k}: the trajectory comes {m} mm into collision");
        }
    }
    eprintln!("solved {solved} of {tried}");
    assert_eq!(tried, 4, "valid problems found: {tried}");
    assert!(solved >= 2, "solved {solved} of {tried}");
}

/// World points on body `b`'s bounding ball, from the test's own FK: centre and six poles.
fn body_points(check: &UrdfCheck, model: &CollisionModel, robot: &RobotModel, q: &[f64]) -> Vec<Vec<Point3<f64>>> {
    let values: Vec<(&str, f64)> = JOINTS.iter().copied().zip(q.iter().copied()).collect();
    let poses = check.poses(&values);
    let bodies = model.robot_bodies().unwrap();
    let mut seen = vec![0usize; robot.links.len()];
    bodies
        .bodies
        .iter()
        .map(|b| {
            let link = check.link(&robot.links[b.link].name);
            let (c, r) = check.spheres[link][seen[b.link]];
            seen[b.link] += 1;
            let p = poses[link] * Point3::from(c);
            let mut out = vec![p];
            for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
                out.push(p + axis * r);
                out.push(p - axis * r);
            }
            out
        })
        .collect()
}

#[test]
fn general_motion_bound_holds_against_dense_sampling() {
    let robot = spheres_robot();
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let model = CollisionModel::from_robot(&robot, &[], 0.0, true);
    let bound = MotionBound::for_model(&model);
    let mut state = 0x2545f4914f6cdd1du64;
    let mut rand = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut tight = 0.0f64;
    for _ in 0..40 {
        let qa: Vec<f64> = (0..6).map(|_| rand() * 6.0).collect();
        let dq: Vec<f64> = (0..6).map(|_| rand() * 1.5).collect();
        let start = body_points(&check, &model, &robot, &qa);
        for k in 1..=200 {
            let t = k as f64 / 200.0;
            let q: Vec<f64> = qa.iter().zip(&dq).map(|(a, d)| a + t * d).collect();
            let now = body_points(&check, &model, &robot, &q);
            for (b, (p0, p1)) in start.iter().zip(&now).enumerate() {
                let moved = p0.iter().zip(p1).map(|(a, c)| (c - a).norm()).fold(0.0, f64::max);
                let scaled: Vec<f64> = dq.iter().map(|d| d * t).collect();
                let m = bound.segment_movement(b, &scaled);
                assert!(moved <= m + 1e-9, "body {b} moved {moved} mm > bound {m} mm");
                tight = tight.max(moved / m.max(1e-12));
            }
        }
    }
    // The bound is not vacuous: some body comes within a factor of 3 of it.
    assert!(tight > 1.0 / 3.0, "tightest ratio {tight}");
}

#[test]
fn certificate_never_certifies_an_edge_dense_sampling_finds_in_collision() {
    let robot = spheres_robot();
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let disabled = disabled_pairs(&check, &read("ur5.srdf"));
    let family = "bookshelf_small_ur5";
    let (mut certified, mut colliding) = (0, 0);
    for (k, [start, goal]) in valid_problems(family, 4) {
        let request = PlanRequest {
            arm: Some(ArmInput::Urdf(spheres_arm())),
            planning_scene: Some(yaml(&read(&format!("{family}/scene{k:04}.yaml")))),
            start: Some(Endpoint { joints: Some(start.clone()), ..Endpoint::default() }),
            goal: Some(Endpoint { joints: Some(goal.clone()), ..Endpoint::default() }),
            ..PlanRequest::default()
        };
        let valid = eyrie::pipeline::validate::validate(&request).unwrap();
        let model = CollisionModel::from_robot(&robot, &valid.obstacles, 0.0, true).with_solids(valid.solids.clone());
        let bound = MotionBound::for_model(&model);
        let prims = scene(&format!("{family}/scene{k:04}.yaml"));
        let mut scratch = Scratch::default();
        // Edges from the start towards the goal and towards points around it.
        for e in 0..6 {
            let qb: Vec<f64> = start
                .iter()
                .zip(&goal)
                .enumerate()
                .map(|(j, (a, b))| a + (b - a) * (e as f64 + 1.0) / 6.0 + if j == e { 0.4 } else { 0.0 })
                .collect();
            let edge = vec![start.clone(), qb.clone()];
            let dense = dense_margin(&check, &disabled, &prims, &edge, 0.001);
            let free = certify_edge(&model, &bound, &start, &qb, &mut scratch).is_free();
            if free {
                certified += 1;
                assert!(dense > 0.0, "problem {k} edge {e}: certified but dense sampling finds {dense} mm");
            }
            if dense < 0.0 {
                colliding += 1;
            }
        }
    }
    eprintln!("{certified} edges certified, {colliding} colliding under dense sampling");
    assert!(certified > 0 && colliding > 0, "the edges test both sides: {certified} certified, {colliding} colliding");
}

#[test]
fn hot_loop_agrees_with_the_parry_path_and_its_verdicts_with_the_independent_checker() {
    use eyrie::collision::fast::{FAR_GAP, FastScene, SELF_FAR_GAP};
    let robot = spheres_robot();
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let disabled = disabled_pairs(&check, &read("ur5.srdf"));
    let family = "bookshelf_small_ur5";
    let mut state = 0x853c49e6748fea9bu64;
    let mut rand = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let (mut free, mut hit) = (0, 0);
    for k in 1..=5 {
        let request = PlanRequest {
            arm: Some(ArmInput::Urdf(spheres_arm())),
            planning_scene: Some(yaml(&read(&format!("{family}/scene{k:04}.yaml")))),
            start: Some(Endpoint { joints: Some(vec![0.0; 6]), ..Endpoint::default() }),
            goal: Some(Endpoint { joints: Some(vec![0.1; 6]), ..Endpoint::default() }),
            ..PlanRequest::default()
        };
        let Ok(valid) = eyrie::pipeline::validate::validate(&request) else { continue };
        let model = CollisionModel::from_robot(&robot, &valid.obstacles, 0.0, true).with_solids(valid.solids.clone());
        let bodies = model.robot_bodies().unwrap();
        assert!(bodies.all_balls());
        let scene_fast = FastScene::new(&valid.obstacles, &valid.solids, 0.0, 500.0);
        let prims = scene(&format!("{family}/scene{k:04}.yaml"));
        let mut pts = Vec::new();
        for _ in 0..200 {
            let q: Vec<f64> = (0..6).map(|_| rand() * 2.0 * std::f64::consts::PI).collect();
            let (mut fb, mut fp, mut gb, mut gp) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            bodies.fast_clearances(&q, &mut pts, &scene_fast, &valid.solids, None, &mut fb, &mut fp);
            bodies.clearances_into(&q, &mut pts, &valid.obstacles, &valid.solids, 0.0, 500.0, &mut gb, &mut gp);
            for (a, b) in fb.iter().zip(&gb) {
                // Exact where near; a lower bound where culled.
                assert!(*a <= b + 1e-6, "{a} > {b}");
                if *b < FAR_GAP {
                    assert!((a - b).abs() < 1e-6, "{a} vs {b}");
                }
            }
            for (a, b) in fp.iter().zip(&gp) {
                // Exact where near; a lower bound where the link pair is culled.
                assert!(*a <= b + 1e-9, "{a} > {b}");
                if *b < SELF_FAR_GAP {
                    assert!((a - b).abs() < 1e-9, "{a} vs {b}");
                }
            }
            let want = margin(&check, &disabled, &prims, &q, true) > 0.0;
            assert_eq!(model.is_free(&q, &mut pts), want, "scene {k} at {q:?}");
            if want {
                free += 1;
            } else {
                hit += 1;
            }
        }
    }
    assert!(free > 50 && hit > 50, "{free} free, {hit} in collision");
}

#[test]
fn collision_check_names_the_closest_pair_and_measures_it_as_the_independent_checker() {
    use eyrie::api::routes::collision::{CollisionRequest, check};
    let check_urdf = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let disabled = disabled_pairs(&check_urdf, &read("ur5.srdf"));
    let family = "bookshelf_small_ur5";
    let prims = scene(&format!("{family}/scene0001.yaml"));
    let mut state = 0x9e3779b97f4a7c15u64;
    let mut rand = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let configurations: Vec<Vec<f64>> =
        (0..100).map(|_| (0..6).map(|_| rand() * 2.0 * std::f64::consts::PI).collect()).collect();
    let request = CollisionRequest {
        arm: Some(ArmInput::Urdf(spheres_arm())),
        obstacles: None,
        planning_scene: Some(yaml(&read(&format!("{family}/scene0001.yaml")))),
        clearance: 0.0,
        configurations: configurations.clone(),
    };
    let answer = check(&request).expect("a valid request");
    let (mut free, mut hit) = (0, 0);
    for (q, v) in configurations.iter().zip(&answer.results) {
        let m = margin(&check_urdf, &disabled, &prims, q, true);
        assert_eq!(v.collision_free, m > 0.0, "{q:?}: {v:?} vs margin {m}");
        let pair = v.closest.as_ref().expect("a closest pair");
        assert!(check_urdf.links.contains(&pair.link_name), "{}", pair.link_name);
        match (&pair.obstacle_id, &pair.other_link_name) {
            (Some(id), None) => assert!(!id.is_empty()),
            (None, Some(other)) => assert!(check_urdf.links.contains(other), "{other}"),
            other => panic!("a pair names an obstacle or a second link: {other:?}"),
        }
        if m > 0.0 {
            free += 1;
            let d = v.distance_mm.unwrap();
            assert!((d - m).abs() < 1e-6, "{q:?}: distance {d} vs independent {m}");
        } else {
            hit += 1;
        }
    }
    assert!(free > 10 && hit > 10, "{free} free, {hit} in collision");
}
