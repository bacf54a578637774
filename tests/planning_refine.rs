//! The path returned to users: from IGEO's best on each paper scenario (30 seeds, 50 × 200),
//! refined; every one strictly collision-free, mean length ≤ 1.001 × and worst ≤ 1.005 × the
//! scenario file's `shortest_length`.

use rand::SeedableRng;
use rand::rngs::StdRng;

use eyrie::optimize::local::refine::{RefineOptions, polyline_length, refine, strictly_clear};
use eyrie::optimize::swarm::igeo::Igeo;
use eyrie::optimize::{Budget, Optimizer, PointProblem, RunControl};
use eyrie::scenarios;

#[test]
fn refined_paths_are_collision_free_and_near_the_shortest() {
    for s in scenarios::with_prefix("paper/") {
        let p = |e: &eyrie::pipeline::Endpoint| e.position.expect("paper scenarios give positions");
        let problem = PointProblem::new(p(&s.start), p(&s.goal), s.obstacles.clone(), 0.0, 3);
        let shortest = s.shortest_length.expect("paper scenarios have shortest_length");
        let mut lengths = Vec::new();
        for seed in 0..30 {
            let mut rng = StdRng::seed_from_u64(seed);
            let out = Igeo::default().run(&problem, &Budget::new(50, 200), &mut rng, &mut RunControl::none());
            let path = refine(&problem, &out.best, &RefineOptions::default(), &RunControl::none(), None)
                .expect("no deadline, no cancel");
            assert!(strictly_clear(&problem, &path), "{} seed {seed}: refined path collides", s.name);
            lengths.push(polyline_length(&path));
        }
        let mean = lengths.iter().sum::<f64>() / lengths.len() as f64;
        let worst = lengths.iter().copied().fold(0.0, f64::max);
        eprintln!("{}: mean {:.5} worst {:.5} (× shortest)", s.name, mean / shortest, worst / shortest);
        assert!(mean <= 1.001 * shortest, "{}: mean {mean} vs shortest {shortest}", s.name);
        assert!(worst <= 1.005 * shortest, "{}: worst {worst} vs shortest {shortest}", s.name);
    }
}
