//! The paper's Table 2, reproduced: every scenario × algorithm × run, each run an optimiser run
//! on the point-path problem of section IV, summarised as best / worst / mean fitness (eq. 28),
//! mean length (eq. 26), success rate (collision-free, eq. 27) and time per run.
//!
//! `eyrie bench` spreads runs over all cores (rayon); a benchmark job runs them one after the
//! other on its worker thread, so `--workers` bounds it. Run `r` of every cell uses the seed `seed + r`, the seed a
//! plan request takes, so any run can be replayed with `eyrie plan` and the table is the same
//! whatever the thread count (only `mean_ms` changes).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand::rngs::StdRng;
use rayon::prelude::*;

mod report;
mod spec;
pub mod stats;
pub mod table;

pub use report::{BenchCurve, BenchProgress, BenchReport, BenchRow};
pub use spec::BenchSpec;

use self::spec::bench_problem;
use self::stats::RunRecord;
use crate::optimize::{Budget, Optimizer, PointProblem, RunControl, StopReason, registry};
use crate::pipeline::PlanError;

/// One optimiser run of the bench; `Err` when it was cancelled or ran past `deadline_ms`.
fn one_run(
    problem: &PointProblem,
    optimizer: &dyn Optimizer,
    budget: &Budget,
    seed: u64,
    cancel: Option<&AtomicBool>,
    deadline_ms: Option<u64>,
) -> Result<RunRecord, PlanError> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut control = RunControl::new(cancel, None);
    let started = Instant::now();
    let outcome = optimizer.run(problem, budget, &mut rng, &mut control);
    let ms = started.elapsed().as_secs_f64() * 1e3;
    PlanError::check_stop(outcome.stop, deadline_ms)?;
    Ok(RunRecord {
        fitness: problem.paper_fitness(&outcome.best),
        length: problem.length(&outcome.best),
        collision_free: problem.collision_free(&outcome.best),
        ms,
        curve: outcome.curve,
    })
}

/// Where the bench's runs execute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Threads {
    /// Over the current rayon pool (`eyrie bench`).
    Rayon,
    /// One after the other on the calling thread (a job on the worker pool).
    Caller,
}

/// Runs the bench over the rayon pool; see [`run_bench_on`].
pub fn run_bench(
    spec: &BenchSpec,
    cancel: Option<&AtomicBool>,
    progress: &(dyn Fn(BenchProgress) + Sync),
) -> Result<BenchReport, PlanError> {
    run_bench_on(Threads::Rayon, spec, cancel, progress)
}

/// Runs the bench: validates `spec`, builds each scenario's problem as a point-mode plan request
/// would, and runs every scenario × algorithm × run on `threads` with the budget N·(T+1)
/// evaluations. `progress` is called (from any thread) after every finished run. A raised
/// `cancel` flag ends it with `PlanError::Cancelled`, `spec.deadline_ms` past with
/// `PlanError::TimedOut` (the running optimisers stop at their next iteration).
pub fn run_bench_on(
    threads: Threads,
    spec: &BenchSpec,
    cancel: Option<&AtomicBool>,
    progress: &(dyn Fn(BenchProgress) + Sync),
) -> Result<BenchReport, PlanError> {
    spec.validate()?;
    let deadline = spec.deadline_ms.map(|ms| Instant::now() + Duration::from_millis(ms));
    let problems = spec
        .scenarios
        .iter()
        .enumerate()
        .map(|(i, name)| bench_problem(i, name, spec))
        .collect::<Result<Vec<_>, _>>()?;
    let optimizers = spec.algorithms.iter().map(|&a| registry::optimizer(a)).collect::<Result<Vec<_>, _>>()?;
    let budget = Budget {
        max_evaluations: Some(spec.evaluations_per_run()),
        deadline,
        ..Budget::new(spec.population, spec.iterations)
    };
    let total = spec.total_runs();
    let completed = AtomicUsize::new(0);
    let task = |task: usize| -> Result<RunRecord, PlanError> {
        let (cell, run) = (task / spec.runs, task % spec.runs);
        let (s, a) = (cell / spec.algorithms.len(), cell % spec.algorithms.len());
        if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            PlanError::check_stop(StopReason::Cancelled, spec.deadline_ms)?;
        }
        if deadline.is_some_and(|d| Instant::now() >= d) {
            PlanError::check_stop(StopReason::Deadline, spec.deadline_ms)?;
        }
        let (problem, optimizer) = (&problems[s], optimizers[a].as_ref());
        let record = one_run(problem, optimizer, &budget, spec.run_seed(run), cancel, spec.deadline_ms)?;
        progress(BenchProgress { completed: completed.fetch_add(1, Ordering::Relaxed) + 1, total });
        Ok(record)
    };
    let records: Vec<RunRecord> = match threads {
        Threads::Rayon => (0..total).into_par_iter().map(task).collect::<Result<_, _>>()?,
        Threads::Caller => (0..total).map(task).collect::<Result<_, _>>()?,
    };
    let mut rows = Vec::new();
    let mut curves = Vec::new();
    for (cell, runs) in records.chunks(spec.runs).enumerate() {
        let scenario = &spec.scenarios[cell / spec.algorithms.len()];
        let algorithm = spec.algorithms[cell % spec.algorithms.len()];
        rows.push(stats::row(scenario, algorithm, runs));
        curves.push(stats::curve(scenario, algorithm, runs));
    }
    Ok(BenchReport { spec: spec.clone(), rows, curves })
}
