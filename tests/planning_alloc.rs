//! One fitness evaluation allocates nothing: a counting global allocator (`stats_alloc`) in a
//! test binary of its own. The allocator counts every thread, and the test harness's main thread
//! may allocate once while the test runs (on a loaded machine it can be late to block on its
//! channel), so the same 1,000 evaluations are counted in three rounds and the quietest round
//! must be zero: an evaluation that allocates does so in every round.

use std::alloc::System;

use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};

use eyrie::geometry::Sphere;
use eyrie::optimize::{Objective, PointProblem};
use eyrie::scenarios;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn paper_four() -> PointProblem {
    let s = scenarios::find("paper/four").expect("paper/four exists");
    let p = |e: &eyrie::pipeline::Endpoint| e.position.expect("paper scenarios give positions");
    PointProblem::new(p(&s.start), p(&s.goal), s.obstacles.clone(), 0.0, 3)
}

/// 200 spheres on a grid, so queries go through the BVH.
fn many() -> PointProblem {
    let spheres = (0..200)
        .map(|i| Sphere {
            center: [
                (i % 10) as f64 * 80.0 - 400.0,
                ((i / 10) % 5) as f64 * 80.0 + 200.0,
                (i / 50) as f64 * 80.0 + 300.0,
            ],
            radius: 20.0,
        })
        .collect();
    PointProblem::new([-500.0, 0.0, 200.0], [500.0, 600.0, 700.0], spheres, 1.0, 3)
}

#[test]
fn fitness_evaluations_allocate_nothing() {
    let x = [-280.0, 410.0, 380.0, -140.0, 430.0, 480.0, 185.0, 400.0, 610.0];
    let mut g = [0.0; 9];
    for problem in [paper_four(), many()] {
        assert_eq!(problem.spheres_have_bvh(), problem.spheres().len() > 100);
        // Warm up (lazy statics, first-touch), then count.
        let warm = problem.value(&x) + problem.paper_fitness(&x) + problem.value_and_gradient(&x, &mut g);
        assert!(warm.is_finite());
        let rounds = [(); 3].map(|()| {
            let region = Region::new(GLOBAL);
            let mut sum = 0.0;
            for k in 0..1_000 {
                let mut y = x;
                y[k % 9] += k as f64 * 0.01;
                sum += problem.value(&y);
                sum += problem.paper_fitness(&y);
                sum += problem.value_and_gradient(&y, &mut g);
                sum += problem.min_clearance(&y);
                sum += f64::from(u8::from(problem.collision_free(&y)));
            }
            assert!(sum.is_finite());
            region.change()
        });
        let change = rounds.iter().min_by_key(|c| c.allocations + c.reallocations).expect("three rounds");
        assert_eq!(
            (change.allocations, change.reallocations),
            (0, 0),
            "{} spheres: {} bytes allocated",
            problem.spheres().len(),
            change.bytes_allocated
        );
    }
}
