//! IGEO's own 3-waypoint result against the baselines and the CMA-ES figures recorded in
//! `scenarios/paper.json` (30 seeds, 50 × 200, paper fitness eq. 28), and determinism.

use rand::SeedableRng;
use rand::rngs::StdRng;

use eyrie::optimize::{Algorithm, Budget, PointProblem, RunControl, registry};
use eyrie::scenarios::{self, Scenario};

fn problem(s: &Scenario) -> PointProblem {
    let p = |e: &eyrie::pipeline::Endpoint| e.position.expect("paper scenarios give positions");
    PointProblem::new(p(&s.start), p(&s.goal), s.obstacles.clone(), 0.0, 3)
}

fn mean_fitness(alg: Algorithm, problem: &PointProblem) -> f64 {
    let opt = registry::optimizer(alg).expect("every algorithm is registered");
    let total: f64 = (0..30)
        .map(|seed| {
            let mut rng = StdRng::seed_from_u64(seed);
            let out = opt.run(problem, &Budget::new(50, 200), &mut rng, &mut RunControl::none());
            problem.paper_fitness(&out.best)
        })
        .sum();
    total / 30.0
}

#[test]
fn igeo_mean_beats_every_baseline_and_cma_es() {
    for s in scenarios::with_prefix("paper/") {
        let p = problem(s);
        let igeo = mean_fitness(Algorithm::Igeo, &p);
        let cma = s.peers["cma-es"]["mean"].as_f64().expect("paper.json records the CMA-ES mean");
        assert!(igeo <= cma, "{}: IGEO mean {igeo} above CMA-ES {cma}", s.name);
        for alg in Algorithm::ALL.into_iter().filter(|a| *a != Algorithm::Igeo) {
            let other = mean_fitness(alg, &p);
            assert!(igeo < other, "{}: IGEO mean {igeo} does not beat {alg} {other}", s.name);
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_bits() {
    let s = scenarios::find("paper/four").expect("paper/four exists");
    let p = problem(s);
    for alg in [Algorithm::Igeo, Algorithm::Geo] {
        let opt = registry::optimizer(alg).expect("registered");
        let run = |seed| {
            let mut rng = StdRng::seed_from_u64(seed);
            opt.run(&p, &Budget::new(20, 40), &mut rng, &mut RunControl::none())
        };
        let (a, b, c) = (run(9), run(9), run(10));
        assert_eq!(
            a.best.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            b.best.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        assert_eq!(a.curve, b.curve);
        assert_ne!(a.best, c.best, "{alg}: another seed should give another run");
    }
}
