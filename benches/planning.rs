//! Planning speed: one fitness evaluation and one IGEO run (50 × 200) on `paper/four`, and the
//! same among 1, 10, 100 and 1,000 spheres (the BVH from 16 spheres on). `cargo bench --bench planning`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::hint::black_box;

use eyrie::geometry::Sphere;
use eyrie::optimize::swarm::igeo::Igeo;
use eyrie::optimize::{Budget, Objective, Optimizer, PointProblem, RunControl};
use eyrie::scenarios;

fn four() -> PointProblem {
    let s = scenarios::find("paper/four").expect("paper/four exists");
    let p = |e: &eyrie::pipeline::Endpoint| e.position.expect("paper scenarios give positions");
    PointProblem::new(p(&s.start), p(&s.goal), s.obstacles.clone(), 0.0, 3)
}

fn benches(c: &mut Criterion) {
    let problem = four();
    let x = [-280.0, 410.0, 380.0, -140.0, 430.0, 480.0, 185.0, 400.0, 610.0];
    c.bench_function("fitness/graded, 4 spheres, 3 waypoints", |b| b.iter(|| problem.value(black_box(&x))));
    c.bench_function("fitness/paper eq. 28, 4 spheres, 3 waypoints", |b| {
        b.iter(|| problem.paper_fitness(black_box(&x)))
    });
    let mut g = [0.0; 9];
    c.bench_function("fitness/graded + analytic gradient", |b| {
        b.iter(|| problem.value_and_gradient(black_box(&x), &mut g))
    });
    c.bench_function("igeo/50x200 paper/four", |b| {
        b.iter(|| {
            let mut rng = StdRng::seed_from_u64(1);
            Igeo::default().run(&problem, &Budget::new(50, 200), &mut rng, &mut RunControl::none())
        })
    });
}

/// `count` spheres of radius 15-30 mm drawn uniformly in a 2 m cube around the paper's start
/// and goal (constant region, so density grows with the count), none holding an endpoint.
fn scattered(count: usize) -> PointProblem {
    let (start, goal) = ([-400.0, 300.0, 300.0], [400.0, 500.0, 600.0]);
    let mut rng = StdRng::seed_from_u64(count as u64);
    let mut spheres = Vec::with_capacity(count);
    while spheres.len() < count {
        let center: [f64; 3] = [0, 1, 2].map(|k| 0.5 * (start[k] + goal[k]) + rng.random_range(-1000.0..1000.0));
        let radius = rng.random_range(15.0..30.0);
        let far = |p: &[f64; 3]| (0..3).map(|k| (p[k] - center[k]).powi(2)).sum::<f64>().sqrt() > radius + 20.0;
        if far(&start) && far(&goal) {
            spheres.push(Sphere { center, radius });
        }
    }
    PointProblem::new(start, goal, spheres, 0.0, 3)
}

fn scale(c: &mut Criterion) {
    let x = [-200.0, 350.0, 400.0, 0.0, 420.0, 470.0, 200.0, 460.0, 550.0];
    let mut group = c.benchmark_group("scale");
    for count in [1, 10, 100, 1_000] {
        let problem = scattered(count);
        group.bench_with_input(BenchmarkId::new("fitness/graded", count), &problem, |b, p| {
            b.iter(|| p.value(black_box(&x)))
        });
        group.bench_with_input(BenchmarkId::new("igeo/50x200", count), &problem, |b, p| {
            b.iter(|| {
                let mut rng = StdRng::seed_from_u64(1);
                Igeo::default().run(p, &Budget::new(50, 200), &mut rng, &mut RunControl::none())
            })
        });
    }
    group.bench_function("build problem, 1000 spheres (BVH)", |b| b.iter(|| scattered(black_box(1_000))));
    group.finish();
}

criterion_group!(planning, benches, scale);
criterion_main!(planning);
