//! The arm-mode hot loop on MotionBenchMaker: one configuration's check of the UR5 spheres
//! URDF (with its SRDF's self-collision pairs) against a bookshelf scene, as a verdict
//! (`is_free`, stops at the first hit) and as per-body clearances (what the certificate uses),
//! one edge's continuous certification, and a trajectory-like dense polyline certified from
//! anchors against edge by edge. `cargo bench --bench collision`.

#[path = "../tests/robot_support/mod.rs"]
mod robot_support;

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use eyrie::collision::certificate::{MotionBound, Scratch, certify_edge, certify_path};
use eyrie::collision::model::{Clearances, CollisionModel};
use eyrie::collision::polyline::certify_polyline;
use eyrie::collision::precheck::{PrecheckScratch, swept_free};
use eyrie::kinematics::{ArmInput, UrdfArm};
use eyrie::pipeline::validate::validate;
use eyrie::pipeline::{Endpoint, PlanRequest};
use robot_support::mbm::{read, request};
use robot_support::yaml;

/// The model of bookshelf problem `k` and its start and goal.
fn problem(k: usize) -> (CollisionModel, Vec<f64>, Vec<f64>) {
    let family = "bookshelf_small_ur5";
    let [start, goal] = request(&format!("{family}/request{k:04}.yaml"));
    let arm = UrdfArm {
        urdf: read("ur5_spherized.urdf"),
        srdf: Some(read("ur5.srdf")),
        group: Some("manipulator".into()),
        tip_link: None,
        meshes: Default::default(),
        max_acceleration: None,
        max_jerk: None,
        convex_parts: None,
    };
    let req = PlanRequest {
        arm: Some(ArmInput::Urdf(arm)),
        planning_scene: Some(yaml(&read(&format!("{family}/scene{k:04}.yaml")))),
        start: Some(Endpoint { joints: Some(start.clone()), ..Endpoint::default() }),
        goal: Some(Endpoint { joints: Some(goal.clone()), ..Endpoint::default() }),
        ..PlanRequest::default()
    };
    let valid = validate(&req).expect("a valid problem");
    let robot = valid.robot.urdf_model().expect("a URDF arm").clone();
    let model = CollisionModel::from_robot(&robot, &valid.obstacles, 0.0, true).with_solids(valid.solids.clone());
    (model, start, goal)
}

fn benches(c: &mut Criterion) {
    let (model, start, goal) = problem(1);
    // Configurations along the start–goal line: some free, some in collision.
    let qs: Vec<Vec<f64>> = (0..64)
        .map(|i| {
            let t = i as f64 / 63.0;
            start.iter().zip(&goal).map(|(a, b)| a + t * (b - a)).collect()
        })
        .collect();
    let mut pts = Vec::new();
    let free = qs.iter().filter(|q| model.is_free(q, &mut pts)).count();
    eprintln!(
        "{} bodies, {} self pairs; {free} of 64 configurations free",
        model.capsules().len(),
        model.self_pairs().len()
    );
    let mut i = 0;
    c.bench_function("collision/is_free, UR5 spheres, bookshelf (64 configs along start-goal)", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            model.is_free(black_box(&qs[i]), &mut pts)
        })
    });
    c.bench_function("collision/is_free, UR5 spheres, bookshelf, start (free)", |b| {
        b.iter(|| model.is_free(black_box(&start), &mut pts))
    });
    let core = model.batch().expect("the batched core applies to the UR5 spheres among boxes");
    c.bench_function("batch/verdict, UR5 spheres, bookshelf, start (free)", |b| {
        b.iter(|| core.verdict(black_box(&start)))
    });
    c.bench_function("batch/verdict, UR5 spheres, bookshelf (64 configs along start-goal)", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            core.verdict(black_box(&qs[i]))
        })
    });
    let eight: Vec<&[f64]> = qs[..8].iter().map(Vec::as_slice).collect();
    let near_start: Vec<Vec<f64>> = (0..8).map(|k| start.iter().map(|a| a + 0.01 * k as f64).collect()).collect();
    let near_start: Vec<&[f64]> = near_start.iter().map(Vec::as_slice).collect();
    c.bench_function("batch/verdicts of 8, UR5 spheres, bookshelf, near the start (free)", |b| {
        b.iter(|| core.verdicts(black_box(&near_start)))
    });
    c.bench_function("batch/verdicts of 8, UR5 spheres, bookshelf, first 8 along start-goal", |b| {
        b.iter(|| core.verdicts(black_box(&eight)))
    });
    let mut out = Clearances::default();
    c.bench_function("collision/clearances_into, UR5 spheres, bookshelf, start", |b| {
        b.iter(|| model.clearances_into(black_box(&start), &mut pts, &mut out))
    });
    let bound = MotionBound::for_model(&model);
    let mut scratch = Scratch::default();
    // A short edge from the start (0.05 rad per joint), certified free.
    let near: Vec<f64> = start.iter().map(|a| a + 0.05).collect();
    let check = certify_edge(&model, &bound, &start, &near, &mut scratch);
    eprintln!("short edge: {check:?}");
    c.bench_function("certificate/certify_edge, UR5 spheres, bookshelf, 0.05 rad/joint", |b| {
        b.iter(|| certify_edge(&model, &bound, black_box(&start), black_box(&near), &mut scratch))
    });
    // One 0.5 rad edge from the start (Euclidean joint norm), by the batched sweep.
    let half: Vec<f64> = start.iter().map(|a| a + 0.5 / (start.len() as f64).sqrt()).collect();
    let mut pre = PrecheckScratch::default();
    eprintln!("0.5 rad edge, batched sweep: {:?}", swept_free(&model, &bound, &start, &half, &mut pre));
    c.bench_function("batch/swept_free, UR5 spheres, bookshelf, 0.5 rad edge", |b| {
        b.iter(|| swept_free(&model, &bound, black_box(&start), black_box(&half), &mut pre))
    });
    c.bench_function("certificate/certify_edge, UR5 spheres, bookshelf, 0.5 rad edge", |b| {
        b.iter(|| certify_edge(&model, &bound, black_box(&start), black_box(&half), &mut scratch))
    });
    let mid: Vec<f64> = start.iter().zip(&goal).map(|(a, b)| a + 0.25 * (b - a)).collect();
    let check = certify_edge(&model, &bound, &start, &mid, &mut scratch);
    eprintln!("quarter edge: {check:?}");
    c.bench_function("certificate/certify_edge, UR5 spheres, bookshelf, start to 1/4 of goal", |b| {
        b.iter(|| certify_edge(&model, &bound, black_box(&start), black_box(&mid), &mut scratch))
    });
    // 200 samples of the start to 1/4 motion, as a trajectory's verification sees them.
    let dense: Vec<Vec<f64>> =
        (0..=200).map(|i| start.iter().zip(&mid).map(|(a, b)| a + (b - a) * i as f64 / 200.0).collect()).collect();
    eprintln!("dense polyline: {:?}", certify_polyline(&model, &bound, dense.iter().map(Vec::as_slice)));
    c.bench_function("certificate/certify_polyline, 200 samples, start to 1/4 of goal", |b| {
        b.iter(|| certify_polyline(&model, &bound, black_box(&dense).iter().map(Vec::as_slice)))
    });
    c.bench_function("certificate/certify_path edge by edge, 200 samples, start to 1/4 of goal", |b| {
        b.iter(|| certify_path(&model, &bound, black_box(&dense)))
    });
}

criterion_group!(collision, benches);
criterion_main!(collision);
