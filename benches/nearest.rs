//! Nearest-neighbour queries of the tree search: the k-d tree (`motion::search::nearest`)
//! against the flat scan it replaces, over 1,000, 5,000 and 20,000 (the node cap) random
//! 7-joint vectors within ±π, seed 0.

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use eyrie::motion::search::nearest::{JointIndex, scan};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

const DOF: usize = 7;

fn nearest(c: &mut Criterion) {
    let mut rng = StdRng::seed_from_u64(0);
    let mut random = move || -> Vec<f64> { (0..DOF).map(|_| rng.random_range(-PI..PI)).collect() };
    let targets: Vec<Vec<f64>> = (0..256).map(|_| random()).collect();
    let mut group = c.benchmark_group("nearest");
    for n in [1_000, 5_000, 20_000] {
        let mut index = JointIndex::new(&random());
        let mut flat = index.point(0).to_vec();
        for _ in 1..n {
            let q = random();
            flat.extend_from_slice(&q);
            index.push(&q);
        }
        let mut k = 0;
        group.bench_function(BenchmarkId::new("kd_tree", n), |b| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                black_box(index.nearest(&targets[k]))
            })
        });
        group.bench_function(BenchmarkId::new("flat_scan", n), |b| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                black_box(scan(&flat, DOF, &targets[k]))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, nearest);
criterion_main!(benches);
