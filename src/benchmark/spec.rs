//! What a Table 2 run is asked ([`BenchSpec`], validated within the limits) and the problem
//! each of its runs solves: exactly the one the pipeline builds for a point-mode plan request
//! naming the scenario, with the bench's waypoints and budget.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::limits;
use crate::optimize::Algorithm;
use crate::optimize::PointProblem;
use crate::pipeline::execute::point_problem;
use crate::pipeline::validate::check_budget;
use crate::pipeline::validate::validate;
use crate::pipeline::{Mode, PlanError, PlanRequest};

/// The plan request a bench run of `scenario` corresponds to (seed and algorithm aside).
pub fn bench_request(scenario: &str, spec: &BenchSpec) -> PlanRequest {
    PlanRequest {
        scenario: Some(scenario.to_owned()),
        mode: Some(Mode::Point),
        population: spec.population,
        iterations: spec.iterations,
        waypoints: spec.waypoints,
        refine: false,
        ..PlanRequest::default()
    }
}

/// The point problem of `scenario` as a point-mode plan request would build it; errors name the
/// field of the bench spec (`scenarios[i]`) when the scenario is unknown or not a point problem.
pub fn bench_problem(index: usize, scenario: &str, spec: &BenchSpec) -> Result<PointProblem, PlanError> {
    let field = format!("scenarios[{index}]");
    let preset = crate::scenarios::find(scenario)
        .ok_or_else(|| PlanError::invalid(&field, format!("unknown scenario `{scenario}`")))?;
    if preset.mode != Mode::Point {
        return Err(PlanError::invalid(
            &field,
            format!("`{scenario}` is a whole-arm scenario; the bench needs a point one"),
        ));
    }
    let request = bench_request(scenario, spec);
    let valid = validate(&request).map_err(|e| PlanError::invalid(&field, e.to_string()))?;
    Ok(point_problem(&request, &valid))
}

/// What to run. Every field has a default: the paper's four scenarios, all six algorithms,
/// 30 runs of 50 × 200 with 3 waypoints, seeds from 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, default)]
#[schema(example = json!({"scenarios": ["paper/four"], "algorithms": ["igeo", "geo"], "runs": 10}))]
pub struct BenchSpec {
    /// Point-mode built-in scenarios, e.g. `paper/four`.
    pub scenarios: Vec<String>,
    /// The optimisers to compare.
    pub algorithms: Vec<Algorithm>,
    /// Runs per scenario × algorithm, 1 to `limits::MAX_BENCH_RUNS` (100).
    pub runs: usize,
    /// Population size of every run (the paper: 50).
    pub population: usize,
    /// Iterations of every run (the paper: 200).
    pub iterations: usize,
    /// Interpolation points of every path (the paper: 3).
    pub waypoints: usize,
    /// Seed of run 0; run `r` uses `seed + r` (wrapping).
    pub seed: u64,
    /// Wall-clock limit of the whole bench (ms), from its start; past it the bench stops with
    /// `TIMED_OUT`. A job takes the server's maximum when absent and refuses one above it.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 1)]
    pub deadline_ms: Option<u64>,
}

impl Default for BenchSpec {
    fn default() -> Self {
        Self {
            scenarios: crate::scenarios::with_prefix("paper/").map(|s| s.name.clone()).collect(),
            algorithms: Algorithm::ALL.to_vec(),
            runs: 30,
            population: 50,
            iterations: 200,
            waypoints: 3,
            seed: 0,
            deadline_ms: None,
        }
    }
}

impl BenchSpec {
    /// Checks every field, naming the first one that is wrong.
    pub fn validate(&self) -> Result<(), PlanError> {
        if self.scenarios.is_empty() {
            return Err(PlanError::invalid("scenarios", "name at least one scenario"));
        }
        if self.algorithms.is_empty() {
            return Err(PlanError::invalid("algorithms", "name at least one algorithm"));
        }
        let known = crate::scenarios::all().len();
        if self.scenarios.len() > known {
            return Err(PlanError::invalid(
                "scenarios",
                format!("at most {known} scenarios, got {}", self.scenarios.len()),
            ));
        }
        if self.algorithms.len() > Algorithm::ALL.len() {
            let message = format!("at most {} algorithms, got {}", Algorithm::ALL.len(), self.algorithms.len());
            return Err(PlanError::invalid("algorithms", message));
        }
        for (i, name) in self.scenarios.iter().enumerate() {
            if self.scenarios[..i].contains(name) {
                return Err(PlanError::invalid(format!("scenarios[{i}]"), format!("{name} is listed twice")));
            }
        }
        for (i, alg) in self.algorithms.iter().enumerate() {
            if self.algorithms[..i].contains(alg) {
                return Err(PlanError::invalid(format!("algorithms[{i}]"), format!("{alg} is listed twice")));
            }
        }
        if self.deadline_ms == Some(0) {
            return Err(PlanError::invalid("deadline_ms", "must be at least 1 ms"));
        }
        if !(1..=limits::MAX_BENCH_RUNS).contains(&self.runs) {
            return Err(PlanError::invalid(
                "runs",
                format!("must be between 1 and {}, got {}", limits::MAX_BENCH_RUNS, self.runs),
            ));
        }
        check_budget(&bench_request(&self.scenarios[0], self))?;
        let total = self.total_runs() as u64 * self.evaluations_per_run();
        if total > limits::MAX_BENCH_EVALUATIONS {
            let message = format!(
                "scenarios × algorithms × runs × population × (iterations + 1) = {total} evaluations exceeds {}",
                limits::MAX_BENCH_EVALUATIONS
            );
            return Err(PlanError::invalid("runs", message));
        }
        Ok(())
    }

    /// The evaluation budget every run gets, GEO's N·(T+1).
    pub fn evaluations_per_run(&self) -> u64 {
        self.population as u64 * (self.iterations as u64 + 1)
    }

    /// The seed of run `run` (the same in every cell): `seed + run`.
    pub fn run_seed(&self, run: usize) -> u64 {
        self.seed.wrapping_add(run as u64)
    }

    /// Number of optimiser runs in all.
    pub fn total_runs(&self) -> usize {
        self.scenarios.len() * self.algorithms.len() * self.runs
    }
}
