//! The batched collision core against the independent checker of `robot_support::mbm`
//! (the test's own FK of the UR5 spheres URDF, sphere–box and sphere–cylinder distances, the
//! SRDF's pairs): its verdict on random configurations, and its certified sweep of random
//! motions near the bookshelf against a dense check at 1e-3 rad.

use eyrie::collision::batch::{F32_TOLERANCE, Verdict};
use eyrie::collision::certificate::MotionBound;
use eyrie::collision::model::CollisionModel;
use eyrie::collision::precheck::{PrecheckScratch, swept_free};
use eyrie::kinematics::ArmInput;
use eyrie::pipeline::validate::validate;
use eyrie::pipeline::{Endpoint, PlanRequest};

use crate::robot_support::mbm::{Primitive, disabled_pairs, margin, read, request, scene, spheres_arm};
use crate::robot_support::{UrdfCheck, yaml};

/// The model of bookshelf problem `k`, its primitives and its start.
fn problem(k: usize) -> (CollisionModel, Vec<Primitive>, Vec<f64>) {
    let family = "bookshelf_small_ur5";
    let [start, goal] = request(&format!("{family}/request{k:04}.yaml"));
    let scene_file = format!("{family}/scene{k:04}.yaml");
    let req = PlanRequest {
        arm: Some(ArmInput::Urdf(spheres_arm())),
        planning_scene: Some(yaml(&read(&scene_file))),
        start: Some(Endpoint { joints: Some(start.clone()), ..Endpoint::default() }),
        goal: Some(Endpoint { joints: Some(goal), ..Endpoint::default() }),
        ..PlanRequest::default()
    };
    let valid = validate(&req).expect("a valid problem");
    let robot = valid.robot.urdf_model().expect("a URDF arm").clone();
    let model = CollisionModel::from_robot(&robot, &valid.obstacles, 0.0, true).with_solids(valid.solids.clone());
    (model, scene(&scene_file), start)
}

/// A seeded uniform number in `[-0.5, 0.5)`.
fn uniform(state: &mut u64) -> f64 {
    *state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}

#[test]
fn the_batched_verdict_is_the_independent_checkers_outside_the_f32_tolerance() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let disabled = disabled_pairs(&check, &read("ur5.srdf"));
    let mut state = 11u64;
    let (mut free, mut hit) = (0, 0);
    for k in 1..=4 {
        let (model, prims, start) = problem(k);
        let core = model.batch().expect("spheres and analytic solids: the batched core applies");
        let mut pts = Vec::new();
        for _ in 0..1000 {
            // Half the configurations near the start (near the shelf), half anywhere.
            let spread = if state.is_multiple_of(2) { 1.0 } else { 2.0 * std::f64::consts::PI };
            let q: Vec<f64> = start.iter().map(|a| a + spread * uniform(&mut state)).collect();
            let m = margin(&check, &disabled, &prims, &q, true);
            let verdict = core.verdict(&q);
            // One configuration alone (lanes across the links) and in a batch of eight (lanes
            // across configurations) give the same verdict.
            let eight = core.verdicts(&[&q]);
            let in_batch = if eight.hit[0] {
                Verdict::Hit
            } else if eight.near[0] {
                Verdict::Near
            } else {
                Verdict::Free
            };
            assert_eq!(verdict, in_batch, "alone and in a batch at {q:?}");
            let band = 2.0 * F32_TOLERANCE as f64;
            match verdict {
                Verdict::Free => assert!(m > -1e-9, "batched free, independent margin {m} at {q:?}"),
                Verdict::Hit => assert!(m < 1e-9, "batched hit, independent margin {m} at {q:?}"),
                Verdict::Near => assert!(m.abs() < band, "batched near, independent margin {m} at {q:?}"),
            }
            // The model's verdict (batched, the exact check within the band) is the checker's.
            if m.abs() > 1e-6 {
                assert_eq!(model.is_free(&q, &mut pts), m > 0.0, "margin {m} at {q:?}");
            }
            free += usize::from(verdict == Verdict::Free);
            hit += usize::from(verdict == Verdict::Hit);
        }
    }
    assert!(free > 200 && hit > 200, "{free} free, {hit} hit: the configurations test too little");
}

#[test]
fn a_batched_sweep_says_free_only_where_a_dense_check_finds_no_collision() {
    let check = UrdfCheck::new(&read("ur5_spherized.urdf"));
    let disabled = disabled_pairs(&check, &read("ur5.srdf"));
    let mut state = 5u64;
    let (mut certified, mut refused) = (0, 0);
    for k in 1..=3 {
        let (model, prims, start) = problem(k);
        let bound = MotionBound::for_model(&model);
        let mut s = PrecheckScratch::default();
        for _ in 0..150 {
            let qa: Vec<f64> = start.iter().map(|a| a + 0.6 * uniform(&mut state)).collect();
            let qb: Vec<f64> = qa.iter().map(|a| a + 0.8 * uniform(&mut state)).collect();
            let Some(verdict) = swept_free(&model, &bound, &qa, &qb, &mut s) else { continue };
            let len = qa.iter().zip(&qb).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
            let steps = (len / 1e-3).ceil() as usize;
            let dense = (0..=steps)
                .map(|i| {
                    let t = i as f64 / steps as f64;
                    let q: Vec<f64> = qa.iter().zip(&qb).map(|(a, b)| a + t * (b - a)).collect();
                    margin(&check, &disabled, &prims, &q, true)
                })
                .fold(f64::INFINITY, f64::min);
            if verdict {
                assert!(dense > 0.0, "swept free, but the dense check finds margin {dense} (problem {k})");
                certified += 1;
            } else {
                // A blocked sample lies within 1e-3 rad of a dense one: within 1 mm of its margin.
                assert!(dense < 1.0, "swept blocked, but the dense check finds margin {dense} (problem {k})");
                refused += 1;
            }
        }
    }
    assert!(certified > 30, "{certified} certified, {refused} blocked: the edges test too little");
}
