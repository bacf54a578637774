//! Kinematics benchmarks: FK, closed-form IK (all branches), numerical IK (mean over reachable
//! poses from a mid-range seed) and a 30,000-sample workspace sweep. `cargo bench --bench kinematics`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use eyrie::kinematics::ik::analytic::AnalyticIk;
use eyrie::kinematics::ik::joint_wrap::mid_range;
use eyrie::kinematics::ik::numeric::{NumericIk, NumericOptions};
use eyrie::kinematics::ik::{IkMethod, solve};
use eyrie::kinematics::robot::fk::{DhChain, flange_frame};
use eyrie::kinematics::workspace::{DEFAULT_WORKSPACE_SAMPLES, sweep};
use eyrie::kinematics::{ArmSpec, tool_pose};
use eyrie::math::Iso3;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

const Q: [f64; 6] = [0.4, -0.9, 1.1, 0.5, 0.8, -1.3];

fn random_poses(arm: &ArmSpec, n: usize) -> Vec<Iso3> {
    let mut rng = StdRng::seed_from_u64(99);
    (0..n)
        .map(|_| {
            let q: Vec<f64> = arm.joint_limits.iter().map(|l| rng.random_range(l.min..l.max)).collect();
            tool_pose(arm, &q)
        })
        .collect()
}

fn fk(c: &mut Criterion) {
    let arm = ArmSpec::paper();
    let chain = DhChain::new(&arm);
    c.bench_function("fk/flange_frame", |b| b.iter(|| flange_frame(black_box(&arm), black_box(&Q))));
    c.bench_function("fk/dh_chain", |b| b.iter(|| chain.flange(black_box(&Q))));
    c.bench_function("fk/tool_pose_iso3", |b| b.iter(|| tool_pose(black_box(&arm), black_box(&Q))));
}

fn ik_analytic(c: &mut Criterion) {
    let arm = ArmSpec::paper();
    let solver = AnalyticIk::new(&arm).expect("UR-type");
    let target = tool_pose(&arm, &Q);
    c.bench_function("ik/analytic_all_branches", |b| b.iter(|| solver.solve(black_box(&target), None)));
    c.bench_function("ik/analytic_all_branches_seeded", |b| b.iter(|| solver.solve(black_box(&target), Some(&Q))));
    c.bench_function("ik/solve_dispatch_auto", |b| b.iter(|| solve(&arm, black_box(&target), None, IkMethod::Auto)));
}

fn ik_numeric(c: &mut Criterion) {
    let arm = ArmSpec::paper();
    let solver = NumericIk::new(&arm);
    let poses = random_poses(&arm, 1_000);
    let seed = mid_range(&arm.joint_limits);
    let options = NumericOptions::default();
    let mut i = 0;
    c.bench_function("ik/numeric_mean_mid_range_seed", |b| {
        b.iter(|| {
            i = (i + 1) % poses.len();
            solver.solve(black_box(&poses[i]), Some(&seed), &options)
        })
    });
}

fn workspace(c: &mut Criterion) {
    let arm = ArmSpec::paper();
    c.bench_function("workspace/sweep_30000", |b| {
        b.iter(|| sweep(&arm, DEFAULT_WORKSPACE_SAMPLES, black_box(0), None))
    });
}

criterion_group!(benches, fk, ik_analytic, ik_numeric, workspace);
criterion_main!(benches);
