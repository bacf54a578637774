//! What a Table 2 run answers: one row and one convergence curve per scenario × algorithm,
//! and its progress.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::spec::BenchSpec;
use crate::math::Real;
use crate::optimize::Algorithm;

/// One cell of Table 2: a scenario × algorithm over its runs. Fitness and lengths in mm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct BenchRow {
    /// The scenario, e.g. `paper/four`.
    pub scenario: String,
    /// The optimiser.
    pub algorithm: Algorithm,
    /// Number of runs.
    pub runs: usize,
    /// Best (lowest) paper fitness over the runs, eq. (28) (mm).
    pub best: Real,
    /// Worst (highest) paper fitness, eq. (28) (mm); 101 × length when a run's path collides.
    pub worst: Real,
    /// Mean paper fitness, eq. (28) (mm).
    pub mean: Real,
    /// Mean path length, eq. (26) (mm).
    pub mean_length: Real,
    /// Fraction of runs whose path is collision-free, eq. (27), in [0, 1].
    pub success_rate: Real,
    /// Mean wall-clock time of one optimiser run (ms), with the runs sharing the cores.
    pub mean_ms: Real,
}

/// One cell's convergence: the optimiser's best objective after each iteration (mm; the length
/// plus the optimiser's internal penalty, equal to the length once collision-free).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct BenchCurve {
    /// The scenario.
    pub scenario: String,
    /// The optimiser.
    pub algorithm: Algorithm,
    /// Mean over the runs, per iteration.
    pub mean: Vec<Real>,
    /// Best run, per iteration.
    pub best: Vec<Real>,
    /// Worst run, per iteration.
    pub worst: Vec<Real>,
}

/// The reproduced Table 2 and the convergence of every cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct BenchReport {
    /// What was run.
    pub spec: BenchSpec,
    /// One row per scenario × algorithm, scenarios outermost, in the spec's order.
    pub rows: Vec<BenchRow>,
    /// One curve per row, same order.
    pub curves: Vec<BenchCurve>,
}

/// How far a bench has got, reported after every finished run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, ToSchema)]
pub struct BenchProgress {
    /// Runs finished.
    pub completed: usize,
    /// Runs in all.
    pub total: usize,
}
