//! IGEO's ablation on the paper's four scenarios (30 seeds, 50 × 200): IGEO, GEO, IGEO without
//! the gradient step and IGEO without the Cauchy mutation. Prints the README's table:
//! `cargo test --release --test planning_ablation -- --ignored --nocapture`.

use rand::SeedableRng;
use rand::rngs::StdRng;

use eyrie::optimize::swarm::geo::Geo;
use eyrie::optimize::swarm::igeo::Igeo;
use eyrie::optimize::{Budget, Optimizer, PointProblem, RunControl};
use eyrie::scenarios;

const SEEDS: u64 = 30;

fn problem(s: &scenarios::Scenario, waypoints: usize) -> PointProblem {
    let p = |e: &eyrie::pipeline::Endpoint| e.position.expect("paper scenarios give positions");
    PointProblem::new(p(&s.start), p(&s.goal), s.obstacles.clone(), 0.0, waypoints)
}

/// (mean, best, worst) paper fitness over the seeds.
fn stats(opt: &dyn Optimizer, problem: &PointProblem) -> (f64, f64, f64, usize) {
    let budget = Budget::new(50, 200);
    let mut values = Vec::new();
    for seed in 0..SEEDS {
        let mut rng = StdRng::seed_from_u64(seed);
        let out = opt.run(problem, &budget, &mut rng, &mut RunControl::none());
        values.push(problem.paper_fitness(&out.best));
    }
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let best = values.iter().copied().fold(f64::INFINITY, f64::min);
    let worst = values.iter().copied().fold(0.0, f64::max);
    let free = values.iter().filter(|v| **v < 10_000.0).count();
    (mean, best, worst, free)
}

#[test]
#[ignore = "prints the ablation table; run in release"]
fn ablation_table() {
    let variants: Vec<(&str, Box<dyn Optimizer>)> = vec![
        ("igeo", Box::new(Igeo::default())),
        ("geo", Box::new(Geo)),
        ("igeo, no gradient", Box::new(Igeo::without_gradient())),
        ("igeo, no Cauchy", Box::new(Igeo::without_cauchy())),
    ];
    println!("| scenario | variant | mean | best | worst | collision-free | mean / shortest |");
    println!("| --- | --- | ---: | ---: | ---: | ---: | ---: |");
    for s in scenarios::with_prefix("paper/") {
        let p = problem(s, 3);
        let shortest = s.shortest_length.expect("paper scenarios have shortest_length");
        for (name, opt) in &variants {
            let (mean, best, worst, free) = stats(opt.as_ref(), &p);
            println!(
                "| {} | {name} | {mean:.2} | {best:.2} | {worst:.2} | {free}/{SEEDS} | {:.5} |",
                s.name,
                mean / shortest
            );
        }
    }
}

#[test]
#[ignore = "parameter sweep; run in release"]
fn sweep() {
    let shares: Vec<f64> =
        std::env::var("SHARES").unwrap_or("0.1".into()).split(',').map(|v| v.parse().unwrap()).collect();
    let stag: Vec<f64> =
        std::env::var("STAG").unwrap_or("0.05".into()).split(',').map(|v| v.parse().unwrap()).collect();
    let basin: Vec<f64> =
        std::env::var("BASIN").unwrap_or("0.01".into()).split(',').map(|v| v.parse().unwrap()).collect();
    for s in scenarios::with_prefix("paper/") {
        let p = problem(s, 3);
        for &b in &basin {
            for &g in &shares {
                for &st in &stag {
                    let opt = Igeo { gradient_share: g, stagnation_share: st, basin_share: b, ..Igeo::default() };
                    let (mean, best, worst, _) = stats(&opt, &p);
                    println!("{} b={b} g={g} st={st}: mean {mean:.2} best {best:.2} worst {worst:.2}", s.name);
                }
            }
        }
    }
}
