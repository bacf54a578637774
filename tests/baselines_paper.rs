//! The four baselines on the paper's experiment (section IV), checked against values that do not
//! come from the code: the straight line between the scenario's endpoints (no path is shorter)
//! and the scenario file's `shortest_length` (no collision-free path is meaningfully shorter).

use eyrie::benchmark::{BenchSpec, run_bench};
use eyrie::optimize::Algorithm;
use eyrie::scenarios;

const BASELINES: [Algorithm; 4] = [Algorithm::De, Algorithm::Ga, Algorithm::Sa, Algorithm::Pso];

/// `shortest_length` comes from a 160-point polyline optimised to convergence; the continuous
/// optimum is at most that, so allow it a hair (0.01%) of slack.
const SHORTEST_SLACK: f64 = 1e-4;

fn straight_line(name: &str) -> f64 {
    let s = scenarios::find(name).unwrap();
    let (a, b) = (s.start.position.unwrap(), s.goal.position.unwrap());
    (0..3).map(|k| (b[k] - a[k]).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn baselines_are_never_shorter_than_the_bounds_and_mostly_succeed() {
    let spec = BenchSpec { algorithms: BASELINES.to_vec(), runs: 3, ..BenchSpec::default() };
    let report = run_bench(&spec, None, &|_| {}).unwrap();
    assert_eq!(report.rows.len(), 4 * 4);
    for row in &report.rows {
        let cell = format!("{} {}", row.scenario, row.algorithm);
        let shortest = scenarios::find(&row.scenario).and_then(|s| s.shortest_length).unwrap();
        assert!(row.mean_length >= straight_line(&row.scenario), "{cell}: shorter than the straight line");
        assert!(row.success_rate >= 2.0 / 3.0, "{cell}: success rate {}", row.success_rate);
        // With a success, the best fitness is a collision-free length (eq. 28 with collision 0).
        assert!(row.best >= shortest * (1.0 - SHORTEST_SLACK), "{cell}: best {} below {shortest}", row.best);
        // Honest baselines at the paper's budget get within 5% of the shortest path.
        assert!(row.best <= 1.05 * shortest, "{cell}: best {} far above {shortest}", row.best);
        assert!(row.worst >= row.mean && row.mean >= row.best, "{cell}");
        // A collision costs 101 lengths; without one the fitness is the length.
        if row.success_rate == 1.0 {
            assert!((row.mean - row.mean_length).abs() < 1e-9, "{cell}");
        } else {
            assert!(row.worst > 100.0 * straight_line(&row.scenario), "{cell}");
        }
    }
}
