//! IGEO's returned path on scenes it was never tuned on: paper-like scenes (1-4 radius-100
//! spheres placed as in `scenarios/paper.json`) and cluttered ones (6-20 spheres of radius
//! 40-90 mm), against an independent shortest-length reference (`planning_support`).

use crate::planning_support;

use std::time::Instant;

use rand::SeedableRng;
use rand::rngs::StdRng;

use eyrie::optimize::local::refine::{RefineOptions, polyline_length, strictly_clear};
use eyrie::optimize::local::refine_select::{SelectOptions, refine_candidates};
use eyrie::optimize::swarm::igeo::Igeo;
use eyrie::optimize::{Budget, Optimizer, PointProblem, RunControl};
use eyrie::scenarios;
use planning_support::{Scene, cluttered, paper_like, reference_length};

fn problem(scene: &Scene) -> PointProblem {
    PointProblem::new(scene.start, scene.goal, scene.spheres.clone(), 0.0, 3)
}

/// Ratios (returned length / reference) of IGEO 50 × 200 + refinement over `seeds` seeds.
fn ratios(scene: &Scene, reference: f64, seeds: u64) -> Vec<f64> {
    let p = problem(scene);
    (0..seeds)
        .map(|seed| {
            let mut rng = StdRng::seed_from_u64(seed);
            let out = Igeo::default().run(&p, &Budget::new(50, 200), &mut rng, &mut RunControl::none());
            let refined = refine_candidates(
                &p,
                &out.candidates,
                &RefineOptions::default(),
                &SelectOptions::default(),
                &RunControl::none(),
                None,
            )
            .expect("no deadline, no cancel");
            let path = refined.points;
            assert!(strictly_clear(&p, &path), "{} seed {seed}: returned path collides", scene.name);
            let points: Vec<[f64; 3]> = path.clone();
            assert!(planning_support::clearance(&points, &scene.spheres) > 0.0, "{} seed {seed}", scene.name);
            polyline_length(&path) / reference
        })
        .collect()
}

#[test]
fn the_reference_matches_the_recorded_shortest_lengths() {
    for s in scenarios::with_prefix("paper/") {
        let scene = Scene {
            name: s.name.clone(),
            start: s.start.position.expect("position"),
            goal: s.goal.position.expect("position"),
            spheres: s.obstacles.clone(),
        };
        let t = Instant::now();
        let r = reference_length(&scene);
        let recorded = s.shortest_length.expect("recorded");
        eprintln!("{}: reference {r:.3} recorded {recorded:.3} ({:.2?})", s.name, t.elapsed());
        assert!((r / recorded - 1.0).abs() < 2e-4, "{}: {r} vs {recorded}", s.name);
    }
}

fn mean_and_worst(r: &[f64]) -> (f64, f64) {
    (r.iter().sum::<f64>() / r.len() as f64, r.iter().copied().fold(0.0, f64::max))
}

/// Paper-like scenes on which the optimiser's best alone lands in a longer class in up to 9 of
/// 30 runs (before candidate selection: means up to 1.0022, worst up to 1.026).
#[test]
fn paper_like_scenes_reach_the_shortest_length() {
    for scene in [paper_like(101, 2), paper_like(102, 3), paper_like(102, 4), paper_like(104, 4)] {
        let reference = reference_length(&scene);
        let (mean, worst) = mean_and_worst(&ratios(&scene, reference, 30));
        eprintln!("{}: mean {mean:.5} worst {worst:.5} (x reference {reference:.3})", scene.name);
        assert!(mean <= 1.001 && worst <= 1.005, "{}: mean {mean} worst {worst}", scene.name);
    }
}

/// Cluttered scenes (11 and 14 spheres of radius 40-90 mm) the options were tuned on: every
/// path clear, mean within 1.001 x, worst within 1.005 x.
#[test]
fn cluttered_scenes_reach_the_shortest_length() {
    for scene in [cluttered(202, 11), cluttered(203, 14)] {
        let reference = reference_length(&scene);
        let (mean, worst) = mean_and_worst(&ratios(&scene, reference, 30));
        eprintln!("{}: mean {mean:.5} worst {worst:.5} (x reference {reference:.3})", scene.name);
        assert!(mean <= 1.001 && worst <= 1.005, "{}: mean {mean} worst {worst}", scene.name);
    }
}

/// Generator seeds never looked at while choosing the options (paper-like 150-153, cluttered
/// 250-253 with 6-20 spheres): the same targets, every path clear. `cluttered n=20 seed=253`
/// missed (mean 1.01716, worst 1.02834: the shortest path threads 27-58 mm off the line
/// between spheres, a class the flock's memories rarely reach) until the straight line became
/// a refined candidate; since then every scene is within 1.00014 (2026-12-16).
///
/// In two tests (paper-like, cluttered), so that the test threads share them out.
#[test]
fn unseen_generator_seeds_reach_the_shortest_length_paper_like() {
    check_unseen(&[paper_like(150, 1), paper_like(151, 2), paper_like(152, 3), paper_like(153, 4)]);
}

/// See [`unseen_generator_seeds_reach_the_shortest_length_paper_like`].
#[test]
fn unseen_generator_seeds_reach_the_shortest_length_cluttered() {
    check_unseen(&[cluttered(250, 6), cluttered(251, 10), cluttered(252, 16), cluttered(253, 20)]);
}

/// Mean ≤ 1.001 and worst ≤ 1.005 × the reference on every scene of `scenes`, 30 seeds each.
fn check_unseen(scenes: &[Scene]) {
    let mut failed = Vec::new();
    for scene in scenes {
        let reference = reference_length(scene);
        let (mean, worst) = mean_and_worst(&ratios(scene, reference, 30));
        eprintln!("{}: mean {mean:.5} worst {worst:.5} (x reference {reference:.3})", scene.name);
        if mean > 1.001 || worst > 1.005 {
            failed.push(format!("{}: mean {mean} worst {worst}", scene.name));
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}

#[test]
#[ignore = "measurement: the scenes where the optimiser's best class was often wrong"]
fn measure_hard_scenes() {
    let scenes = [
        paper_like(101, 2),
        paper_like(102, 3),
        paper_like(102, 4),
        cluttered(202, 11),
        cluttered(203, 14),
        cluttered(205, 20),
    ];
    for scene in &scenes {
        let reference = reference_length(scene);
        let r = ratios(scene, reference, 30);
        let mean = r.iter().sum::<f64>() / r.len() as f64;
        let worst = r.iter().copied().fold(0.0, f64::max);
        let bad = r.iter().filter(|v| **v > 1.001).count();
        eprintln!("{:28} ref {reference:8.3} mean {mean:.5} worst {worst:.5} >1.001: {bad}", scene.name);
    }
}

#[test]
#[ignore = "measurement: prints the ratio distribution over many scenes"]
fn measure_unseen_scenes() {
    let mut scenes: Vec<Scene> = Vec::new();
    for seed in 0..6 {
        for k in 1..=4 {
            scenes.push(paper_like(100 + seed, k));
        }
    }
    for seed in 0..6 {
        scenes.push(cluttered(200 + seed, 6 + (seed as usize * 14) / 5));
    }
    for scene in &scenes {
        let t = Instant::now();
        let reference = reference_length(scene);
        let rt = t.elapsed();
        let r = ratios(scene, reference, 30);
        let mean = r.iter().sum::<f64>() / r.len() as f64;
        let worst = r.iter().copied().fold(0.0, f64::max);
        let bad = r.iter().filter(|v| **v > 1.001).count();
        eprintln!("{:28} ref {reference:8.3} ({rt:.1?}) mean {mean:.5} worst {worst:.5} >1.001: {bad}", scene.name);
    }
}

/// Mean and worst ratio and mean refinement evaluations of IGEO 50 × 200 + refinement with
/// `refine` / `select` over `seeds` seeds.
fn measure_with(scene: &Scene, reference: f64, seeds: u64, refine: &RefineOptions, select: &SelectOptions) -> String {
    let p = problem(scene);
    let mut r = Vec::new();
    let mut evaluations = 0;
    for seed in 0..seeds {
        let mut rng = StdRng::seed_from_u64(seed);
        let out = Igeo::default().run(&p, &Budget::new(50, 200), &mut rng, &mut RunControl::none());
        let refined = refine_candidates(&p, &out.candidates, refine, select, &RunControl::none(), None).expect("runs");
        assert!(strictly_clear(&p, &refined.points));
        evaluations += refined.evaluations;
        r.push(polyline_length(&refined.points) / reference);
    }
    let (mean, worst) = mean_and_worst(&r);
    format!("mean {mean:.5} worst {worst:.5} evals {}", evaluations / seeds)
}

#[test]
#[ignore = "measurement: refinement options on the hardest cluttered scene"]
fn measure_refine_options() {
    let scene = cluttered(203, 14);
    let reference = reference_length(&scene);
    let d = (RefineOptions::default(), SelectOptions::default());
    let variants: Vec<(&str, RefineOptions, SelectOptions)> = vec![
        ("default", d.0, d.1),
        ("no final stage", d.0, SelectOptions { final_evaluations: 0, ..d.1 }),
        ("final 2000", d.0, SelectOptions { final_evaluations: 2_000, ..d.1 }),
        ("final 12000", d.0, SelectOptions { final_evaluations: 12_000, ..d.1 }),
        (
            "fine evals 8000, no final",
            RefineOptions { max_evaluations: 8_000, ..d.0 },
            SelectOptions { final_evaluations: 0, ..d.1 },
        ),
    ];
    for (name, r, s) in &variants {
        let t = Instant::now();
        eprintln!("{name:20} {} ({:.1?})", measure_with(&scene, reference, 6, r, s), t.elapsed());
    }
}

/// On the paper's scenarios the final stage runs too (seeds 0-9 on 2026-12-16: 0 paths changed
/// on paper/one, 5 on paper/two, 10 on paper/three and paper/four); it never makes one longer
/// or unclear.
#[test]
fn the_final_stage_never_lengthens_the_paper_paths() {
    for s in scenarios::with_prefix("paper/") {
        let p = |e: &eyrie::pipeline::Endpoint| e.position.expect("position");
        let problem = PointProblem::new(p(&s.start), p(&s.goal), s.obstacles.clone(), 0.0, 3);
        let mut changed = 0;
        for seed in 0..10 {
            let mut rng = StdRng::seed_from_u64(seed);
            let out = Igeo::default().run(&problem, &Budget::new(50, 200), &mut rng, &mut RunControl::none());
            let run = |select: &SelectOptions| {
                refine_candidates(
                    &problem,
                    &out.candidates,
                    &RefineOptions::default(),
                    select,
                    &RunControl::none(),
                    None,
                )
                .expect("runs")
            };
            let with = run(&SelectOptions::default());
            let without = run(&SelectOptions { final_evaluations: 0, ..SelectOptions::default() });
            assert!(strictly_clear(&problem, &with.points), "{} seed {seed}", s.name);
            assert!(polyline_length(&with.points) <= polyline_length(&without.points), "{} seed {seed}", s.name);
            changed += usize::from(with.points != without.points);
        }
        eprintln!("{}: the final stage changed {changed} of 10 paths", s.name);
    }
}

/// Where a path runs: offset (mm) and angle (°) around the start–goal line at 1/4, 1/2, 3/4.
fn profile(scene: &Scene, points: &[[f64; 3]]) -> String {
    [0.25, 0.5, 0.75]
        .map(|t| {
            let (r, phi) = planning_support::offset_from_line(scene, &planning_support::at_fraction(points, t));
            format!("{r:6.1}@{:5.0}", phi.to_degrees())
        })
        .join(" ")
}

#[test]
#[ignore = "measurement: which class the reference and IGEO's paths take on the missed scene"]
fn measure_classes_on_the_missed_scene() {
    let scene = cluttered(253, 20);
    let reference = planning_support::reference_path(&scene).expect("a clear reference");
    let length = planning_support::length(&reference);
    eprintln!("reference {length:.3}: {}", profile(&scene, &reference));
    let p = problem(&scene);
    for seed in 0..8 {
        let mut rng = StdRng::seed_from_u64(seed);
        let out = Igeo::default().run(&p, &Budget::new(50, 200), &mut rng, &mut RunControl::none());
        let refined = refine_candidates(
            &p,
            &out.candidates,
            &RefineOptions::default(),
            &SelectOptions::default(),
            &RunControl::none(),
            None,
        )
        .expect("runs");
        let ratio = polyline_length(&refined.points) / length;
        eprintln!(
            "seed {seed}: {ratio:.5} {} ({} candidates, {} evals)",
            profile(&scene, &refined.points),
            refined.candidates,
            refined.evaluations
        );
    }
}

#[test]
#[ignore = "measurement: the missed scene with and without the BVH over its spheres"]
fn measure_the_missed_scene_without_the_bvh() {
    let scene = cluttered(253, 20);
    let reference = reference_length(&scene);
    let p = problem(&scene);
    let d = (RefineOptions::default(), SelectOptions::default());
    for (name, q) in [("bvh", p.clone()), ("plain scan", p.with_plain_scan())] {
        let mut r = Vec::new();
        for seed in 0..30 {
            let mut rng = StdRng::seed_from_u64(seed);
            let out = Igeo::default().run(&q, &Budget::new(50, 200), &mut rng, &mut RunControl::none());
            let refined = refine_candidates(&q, &out.candidates, &d.0, &d.1, &RunControl::none(), None).expect("runs");
            r.push(polyline_length(&refined.points) / reference);
        }
        let (mean, worst) = mean_and_worst(&r);
        let bad = r.iter().filter(|v| **v > 1.001).count();
        eprintln!("{name}: mean {mean:.5} worst {worst:.5} >1.001: {bad}");
    }
}
