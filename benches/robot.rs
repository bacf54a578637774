//! Robot-model benchmarks: FK on the general chain (the paper's arm as a chain, and the
//! MotionBenchMaker UR5 URDF), placing every collision shape, and one self-collision check.
//! `cargo bench --bench robot`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use eyrie::kinematics::robot::from_urdf::{UrdfInput, build};
use eyrie::kinematics::{ArmSpec, KinematicChain, RobotModel};

const Q: [f64; 6] = [0.4, -0.9, 1.1, 0.5, 0.8, -1.3];

fn mbm_ur5() -> RobotModel {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/benchmarks/mbm-ur5");
    let urdf = std::fs::read_to_string(format!("{dir}/ur5_spherized.urdf")).expect("urdf");
    let srdf = std::fs::read_to_string(format!("{dir}/ur5.srdf")).expect("srdf");
    build(&UrdfInput { urdf: &urdf, srdf: Some(&srdf), group: Some("manipulator"), ..UrdfInput::default() })
        .expect("loads")
}

fn robot(c: &mut Criterion) {
    let paper = KinematicChain::from_dh(&ArmSpec::paper());
    c.bench_function("chain/fk_paper", |b| b.iter(|| paper.flange(black_box(&Q))));
    let ur5 = mbm_ur5();
    c.bench_function("chain/fk_urdf_ur5", |b| b.iter(|| ur5.chain.flange(black_box(&Q))));
    c.bench_function("robot/shapes_at_urdf_ur5", |b| b.iter(|| ur5.shapes_at(black_box(&Q)).len()));
    c.bench_function("robot/self_distance_urdf_ur5", |b| b.iter(|| ur5.self_distance(black_box(&Q))));
    let dh = RobotModel::from_dh(&ArmSpec::paper());
    c.bench_function("robot/self_distance_paper_capsules", |b| b.iter(|| dh.self_distance(black_box(&Q))));
}

criterion_group!(benches, robot);
criterion_main!(benches);
