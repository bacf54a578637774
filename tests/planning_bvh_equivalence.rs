//! The BVH over spheres (`planning::balls`) only prunes: on the scene where IGEO missed the
//! shortest length (`cluttered n=20 seed=253`, BVH active), every figure the optimisers see is
//! the plain scan's, and whole runs are bit-identical.

mod planning_support;

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

use eyrie::optimize::local::refine::{RefineOptions, polyline_length, strictly_clear};
use eyrie::optimize::local::refine_select::{SelectOptions, refine_candidates};
use eyrie::optimize::swarm::igeo::Igeo;
use eyrie::optimize::{Budget, Optimizer, PointProblem, RunControl};
use planning_support::cluttered;

fn scene_problem(waypoints: usize) -> PointProblem {
    let scene = cluttered(253, 20);
    PointProblem::new(scene.start, scene.goal, scene.spheres, 0.0, waypoints)
}

/// Random paths around the spheres: fitness, collision verdict and strict clearance equal;
/// graded value and gradient equal up to the order in which overlapping spheres are summed.
#[test]
fn the_bvh_gives_the_plain_scans_figures_on_the_missed_scene() {
    for waypoints in [3, 12, 48] {
        let bvh = scene_problem(waypoints);
        assert!(bvh.spheres_have_bvh());
        let plain = bvh.with_plain_scan();
        assert!(!plain.spheres_have_bvh());
        let (lo, hi) = bvh.bounds();
        let mut rng = StdRng::seed_from_u64(waypoints as u64);
        let (mut hits, mut clears) = (0, 0);
        for _ in 0..3_000 {
            // Start → a random via → goal, the points jittered by up to 5 mm: clear and colliding.
            let via: [f64; 3] = std::array::from_fn(|k| rng.random_range(lo[k]..hi[k]));
            let (s, g) = (bvh.start(), bvh.goal());
            let x: Vec<f64> = (1..=waypoints)
                .flat_map(|i| {
                    let t = 2.0 * i as f64 / (waypoints + 1) as f64;
                    let (a, b, t) = if t <= 1.0 { (s, via, t) } else { (via, g, t - 1.0) };
                    std::array::from_fn::<f64, 3, _>(|k| a[k] + t * (b[k] - a[k]))
                })
                .map(|v| v + rng.random_range(-5.0..5.0))
                .collect();
            assert_eq!(bvh.paper_fitness(&x).to_bits(), plain.paper_fitness(&x).to_bits());
            let free = bvh.collision_free(&x);
            assert_eq!(free, plain.collision_free(&x));
            hits += usize::from(!free);
            let points = bvh.points(&x);
            let clear = strictly_clear(&bvh, &points);
            assert_eq!(clear, strictly_clear(&plain, &points));
            clears += usize::from(clear);
            let (g1, g2) = (bvh.graded(&x), plain.graded(&x));
            assert!((g1 - g2).abs() <= 1e-12 * g2.abs(), "{g1} vs {g2}");
            let (mut d1, mut d2) = (vec![0.0; x.len()], vec![0.0; x.len()]);
            bvh.graded_with_gradient(&x, &mut d1);
            plain.graded_with_gradient(&x, &mut d2);
            for (a, b) in d1.iter().zip(&d2) {
                assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()), "{a} vs {b}");
            }
        }
        // Both verdicts occur, so the comparison means something.
        assert!(hits > 0 && clears > 0, "{waypoints} waypoints: {hits} hits, {clears} clear");
    }
}

/// IGEO 50 × 200 and the refinement give the same bits with and without the BVH.
#[test]
fn whole_runs_are_identical_with_and_without_the_bvh() {
    let bvh = scene_problem(3);
    let plain = bvh.with_plain_scan();
    for seed in 0..3 {
        let run = |p: &PointProblem| {
            let mut rng = StdRng::seed_from_u64(seed);
            let out = Igeo::default().run(p, &Budget::new(50, 200), &mut rng, &mut RunControl::none());
            let refined = refine_candidates(
                p,
                &out.candidates,
                &RefineOptions::default(),
                &SelectOptions::default(),
                &RunControl::none(),
                None,
            )
            .expect("runs");
            (out.candidates, refined)
        };
        let (c1, r1) = run(&bvh);
        let (c2, r2) = run(&plain);
        eprintln!("seed {seed}: length {:.4} / {:.4}", polyline_length(&r1.points), polyline_length(&r2.points));
        assert!(c1 == c2, "seed {seed}: candidates differ");
        assert!(r1 == r2, "seed {seed}: refined paths differ");
    }
}
