//! IGEO's returned path among boxes, cylinders and meshes (point mode), against the test's
//! own shortest-length reference on parry shapes built from the obstacle definitions
//! (`planning_support::shapes`); target mean ≤ 1.001 × and worst ≤ 1.005 × over 30 seeds,
//! every path clear by the reference's own segment distances (asserted per run).

use crate::planning_support;

use rand::SeedableRng;
use rand::rngs::StdRng;

use eyrie::geometry::solids::Split;
use eyrie::limits::MAX_COORDINATE_MM;
use eyrie::optimize::local::refine::{RefineOptions, polyline_length, strictly_clear};
use eyrie::optimize::local::refine_select::{SelectOptions, refine_candidates};
use eyrie::optimize::swarm::igeo::Igeo;
use eyrie::optimize::{Budget, Optimizer, PointProblem, RunControl};
use planning_support::shapes::{ShapeScene, reference_shape, shape_clearance, shape_reference_length, shaped};

fn problem(scene: &ShapeScene) -> PointProblem {
    let fields: Vec<(String, _)> =
        scene.obstacles.iter().enumerate().map(|(i, o)| (format!("obstacles[{i}]"), o.clone())).collect();
    let split = Split::build(&fields, MAX_COORDINATE_MM).expect("valid obstacles");
    assert!(split.spheres.is_empty());
    PointProblem::with_solids(scene.start, scene.goal, split.spheres, split.solids, 0.0, 3)
}

/// Ratios (returned length / reference) of IGEO 50 × 200 + refinement over `seeds` seeds, and
/// the mean refinement evaluations.
fn ratios(scene: &ShapeScene, reference: f64, seeds: u64) -> (Vec<f64>, u64) {
    let p = problem(scene);
    let shapes: Vec<_> = scene.obstacles.iter().map(reference_shape).collect();
    let mut evaluations = 0;
    let r = (0..seeds)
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
            evaluations += refined.evaluations;
            assert!(strictly_clear(&p, &refined.points), "{} seed {seed}: returned path collides", scene.name);
            let c = shape_clearance(&refined.points, &shapes);
            assert!(c > 0.0, "{} seed {seed}: reference clearance {c}", scene.name);
            polyline_length(&refined.points) / reference
        })
        .collect();
    (r, evaluations / seeds)
}

/// Prints each scene's ratios, then asserts the targets on all of them (clearance is asserted
/// per run in [`ratios`]).
fn check(scenes: &[ShapeScene]) {
    let mut failed = Vec::new();
    for scene in scenes {
        let reference = shape_reference_length(scene);
        let (r, evaluations) = ratios(scene, reference, 30);
        let mean = r.iter().sum::<f64>() / r.len() as f64;
        let worst = r.iter().copied().fold(0.0, f64::max);
        eprintln!(
            "{}: mean {mean:.5} worst {worst:.5} (reference {reference:.3}, {evaluations} refine evals)",
            scene.name
        );
        if !reference.is_finite() || mean > 1.001 || worst > 1.005 {
            failed.push(format!("{}: mean {mean} worst {worst}", scene.name));
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}

/// One test per group of scenes, so that the test threads share them out.
macro_rules! scene_tests {
    ($($(#[$doc:meta])* $name:ident: [$($scene:expr),+];)+) => {
        $($(#[$doc])* #[test] fn $name() { check(&[$($scene),+]); })+
    };
}

scene_tests! {
    /// The scenes the selection was tuned on (detours from three stations along the line, five
    /// finalists): before, the worst seeds ended in a longer class (312: 1.0122 on 15 of 30
    /// seeds, 313: 1.0301, 311: 1.0113), now every seed is within 0.02 % of the reference
    /// (which IGEO's paths undercut by up to 0.02 %).
    igeo_reaches_the_shortest_length_among_solids_301: [shaped(301, 2)];
    /// See `_301`.
    igeo_reaches_the_shortest_length_among_solids_302: [shaped(302, 3)];
    /// See `_301`.
    igeo_reaches_the_shortest_length_among_solids_311: [shaped(311, 1)];
    /// See `_301`.
    igeo_reaches_the_shortest_length_among_solids_312: [shaped(312, 3)];
    /// See `_301`.
    igeo_reaches_the_shortest_length_among_solids_313: [shaped(313, 4)];
    /// Scenes drawn after the selection was fixed (seeds 321-324), none of them tuned on.
    igeo_reaches_the_shortest_length_among_unseen_solids_321_322: [shaped(321, 2), shaped(322, 3)];
    /// See `_321_322`.
    igeo_reaches_the_shortest_length_among_unseen_solids_323_324: [shaped(323, 4), shaped(324, 1)];
}

/// Per seed: the ratio with and without the straight-line candidate, on the scenes that miss.
#[test]
#[ignore = "measurement: the straight-line candidate among solids"]
fn measure_the_straight_line_candidate_among_solids() {
    for scene in [shaped(311, 1), shaped(302, 3)] {
        let reference = shape_reference_length(&scene);
        let p = problem(&scene);
        for seed in 0..30 {
            let mut rng = StdRng::seed_from_u64(seed);
            let out = Igeo::default().run(&p, &Budget::new(50, 200), &mut rng, &mut RunControl::none());
            let ratio = |straight_line| {
                let select = SelectOptions { straight_line, ..SelectOptions::default() };
                let r = refine_candidates(
                    &p,
                    &out.candidates,
                    &RefineOptions::default(),
                    &select,
                    &RunControl::none(),
                    None,
                )
                .expect("runs");
                polyline_length(&r.points) / reference
            };
            eprintln!("{} seed {seed}: with {:.5} without {:.5}", scene.name, ratio(true), ratio(false));
        }
    }
}

/// The reference on each shape scene, and how long it takes.
#[test]
#[ignore = "measurement: the reference among solids"]
fn measure_the_shape_reference() {
    let only = std::env::var("SCENE_SEED").ok();
    for scene in [shaped(301, 2), shaped(302, 3), shaped(311, 1), shaped(312, 3), shaped(313, 4)] {
        if only.as_ref().is_some_and(|s| !scene.name.ends_with(s.as_str())) {
            continue;
        }
        let t = std::time::Instant::now();
        let reference = shape_reference_length(&scene);
        eprintln!("{}: reference {reference:.4} in {:.1} s", scene.name, t.elapsed().as_secs_f64());
    }
}

/// [`check`] on the scenes named by `SCENE_SEED` (a seed, e.g. `312`; all five when unset),
/// printing every seed's ratio.
#[test]
#[ignore = "measurement: per-seed ratios among solids"]
fn measure_shape_scenes_per_seed() {
    let only = std::env::var("SCENE_SEED").ok();
    for scene in [shaped(301, 2), shaped(302, 3), shaped(311, 1), shaped(312, 3), shaped(313, 4)] {
        if only.as_ref().is_some_and(|s| !scene.name.ends_with(s.as_str())) {
            continue;
        }
        let reference = shape_reference_length(&scene);
        let (r, evaluations) = ratios(&scene, reference, 30);
        let per_seed: Vec<String> = r.iter().map(|x| format!("{x:.5}")).collect();
        let mean = r.iter().sum::<f64>() / r.len() as f64;
        let worst = r.iter().copied().fold(0.0, f64::max);
        eprintln!(
            "{}: reference {reference:.3} mean {mean:.5} worst {worst:.5} ({evaluations} refine evals)",
            scene.name
        );
        eprintln!("  {}", per_seed.join(" "));
    }
}
