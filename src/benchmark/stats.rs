//! Turning the runs of one bench cell (scenario × algorithm) into its Table 2 row and its
//! convergence band. Pure arithmetic in a fixed order, so the numbers never depend on threads.

use super::report::{BenchCurve, BenchRow};
use crate::math::Real;
use crate::optimize::Algorithm;

/// What one optimiser run left behind.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// The paper's fitness of the optimiser's best point, eq. (28) (mm).
    pub fitness: Real,
    /// Its length, eq. (26) (mm).
    pub length: Real,
    /// Whether it misses every sphere by the clearance, eq. (27).
    pub collision_free: bool,
    /// Wall-clock time of the optimiser run (ms).
    pub ms: Real,
    /// The optimiser's best objective value after each iteration.
    pub curve: Vec<Real>,
}

fn mean(values: impl ExactSizeIterator<Item = Real>) -> Real {
    let n = values.len();
    if n == 0 { Real::NAN } else { values.sum::<Real>() / n as Real }
}

/// The Table 2 row of `runs` (best, worst and mean fitness, mean length, success rate, time).
pub fn row(scenario: &str, algorithm: Algorithm, runs: &[RunRecord]) -> BenchRow {
    let best = runs.iter().map(|r| r.fitness).fold(Real::INFINITY, Real::min);
    let worst = runs.iter().map(|r| r.fitness).fold(Real::NEG_INFINITY, Real::max);
    let successes = runs.iter().filter(|r| r.collision_free).count();
    BenchRow {
        scenario: scenario.to_owned(),
        algorithm,
        runs: runs.len(),
        best,
        worst,
        mean: mean(runs.iter().map(|r| r.fitness)),
        mean_length: mean(runs.iter().map(|r| r.length)),
        success_rate: if runs.is_empty() { 0.0 } else { successes as Real / runs.len() as Real },
        mean_ms: mean(runs.iter().map(|r| r.ms)),
    }
}

/// Mean, best and worst over `runs` of the best objective after each iteration (as long as the
/// shortest curve).
pub fn curve(scenario: &str, algorithm: Algorithm, runs: &[RunRecord]) -> BenchCurve {
    let len = runs.iter().map(|r| r.curve.len()).min().unwrap_or(0);
    let column = |t: usize| runs.iter().map(move |r| r.curve[t]);
    BenchCurve {
        scenario: scenario.to_owned(),
        algorithm,
        mean: (0..len).map(|t| mean(column(t))).collect(),
        best: (0..len).map(|t| column(t).fold(Real::INFINITY, Real::min)).collect(),
        worst: (0..len).map(|t| column(t).fold(Real::NEG_INFINITY, Real::max)).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(fitness: Real, collision_free: bool, curve: Vec<Real>) -> RunRecord {
        RunRecord {
            fitness,
            length: fitness / if collision_free { 1.0 } else { 101.0 },
            collision_free,
            ms: 2.0,
            curve,
        }
    }

    #[test]
    fn a_row_summarises_its_runs() {
        let runs = [record(850.0, true, vec![900.0, 850.0]), record(101.0 * 860.0, false, vec![95_000.0, 86_860.0])];
        let r = row("paper/one", Algorithm::De, &runs);
        assert_eq!((r.runs, r.best, r.worst), (2, 850.0, 86_860.0));
        assert_eq!(r.mean, (850.0 + 86_860.0) / 2.0);
        assert_eq!(r.mean_length, 855.0);
        assert_eq!(r.success_rate, 0.5);
        assert_eq!(r.mean_ms, 2.0);
    }

    #[test]
    fn a_curve_bands_the_runs_per_iteration() {
        let runs = [record(1.0, true, vec![4.0, 2.0, 1.0]), record(1.0, true, vec![6.0, 3.0])];
        let c = curve("paper/one", Algorithm::Ga, &runs);
        assert_eq!(c.mean, vec![5.0, 2.5]);
        assert_eq!(c.best, vec![4.0, 2.0]);
        assert_eq!(c.worst, vec![6.0, 3.0]);
    }
}
