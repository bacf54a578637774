//! The one loop every optimiser runs in (argmin's `Executor`): it counts every objective
//! evaluation, owns the stop ladder — cancelled, deadline, evaluation budget, converged — and
//! records the convergence curve and the progress reports. An optimiser writes one iteration.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use super::optimizer::{Budget, Objective, Outcome, Progress, RunControl, StopReason};
use crate::math::Real;

/// An objective that counts its evaluations: one per `value` or `value_and_gradient` call.
pub struct Counted<'a> {
    inner: &'a dyn Objective,
    calls: AtomicU64,
}

impl<'a> Counted<'a> {
    /// Wraps `inner`, with no evaluation counted yet.
    pub fn new(inner: &'a dyn Objective) -> Self {
        Self { inner, calls: AtomicU64::new(0) }
    }

    /// Evaluations so far.
    pub fn calls(&self) -> u64 {
        self.calls.load(Ordering::Relaxed)
    }
}

impl Objective for Counted<'_> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn lower(&self) -> &[Real] {
        self.inner.lower()
    }
    fn upper(&self) -> &[Real] {
        self.inner.upper()
    }
    fn value(&self, x: &[Real]) -> Real {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.value(x)
    }
    fn value_and_gradient(&self, x: &[Real], grad: &mut [Real]) -> Real {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.value_and_gradient(x, grad)
    }
}

/// One run's driver. Every evaluation goes through its [`Counted`] objective, whether the
/// optimiser calls [`Driver::evaluate`] (budget-checked, best tracked) or the objective itself
/// (a flock's whole-iteration moves, a gradient stage).
pub struct Driver<'a, 'c> {
    objective: &'a Counted<'a>,
    budget: &'a Budget,
    control: &'a mut RunControl<'c>,
    cap: u64,
    refused: bool,
    best: Vec<Real>,
    best_value: Real,
    curve: Vec<Real>,
}

impl<'a, 'c> Driver<'a, 'c> {
    /// Starts a run of `objective` under `budget` (at least one evaluation), observed and
    /// stopped through `control`.
    pub fn new(objective: &'a Counted<'a>, budget: &'a Budget, control: &'a mut RunControl<'c>) -> Self {
        Self {
            objective,
            budget,
            control,
            cap: budget.max_evaluations.unwrap_or(u64::MAX).max(1),
            refused: false,
            best: objective.lower().to_vec(),
            best_value: Real::INFINITY,
            curve: Vec::with_capacity(budget.iterations),
        }
    }

    /// The population size the run uses (at least 1).
    pub fn population(&self) -> usize {
        self.budget.population.max(1)
    }

    /// Evaluations so far, every call to the objective counted.
    pub fn evaluations(&self) -> u64 {
        self.objective.calls()
    }

    /// The objective's value at `x` (NaN counts as +∞), or `None` once the evaluation budget is
    /// spent. Keeps the best point evaluated this way.
    pub fn evaluate(&mut self, x: &[Real]) -> Option<Real> {
        if self.evaluations() >= self.cap {
            self.refused = true;
            return None;
        }
        let value = self.objective.value(x);
        let value = if value.is_nan() { Real::INFINITY } else { value };
        if value < self.best_value || self.evaluations() == 1 {
            self.best_value = value;
            self.best.clear();
            self.best.extend_from_slice(x);
        }
        Some(value)
    }

    /// Evaluates each point of `points` while the budget lasts; missing values are +∞.
    pub fn evaluate_all(&mut self, points: &[Vec<Real>]) -> Vec<Real> {
        points.iter().map(|p| self.evaluate(p).unwrap_or(Real::INFINITY)).collect()
    }

    /// The best value [`Driver::evaluate`] has seen.
    pub fn best_value(&self) -> Real {
        self.best_value
    }

    /// Runs `iteration(self, t)` for t = 1 ..= `Budget::iterations`; each returns the best value
    /// so far. Before each: the stop ladder, with `needed` the evaluations the iteration must
    /// have left (a whole-iteration optimiser gives its population, one that stops mid-iteration
    /// 1). After each: the curve, the observer, the caller's convergence rule.
    pub fn drive(&mut self, needed: u64, mut iteration: impl FnMut(&mut Self, usize) -> Real) -> StopReason {
        for t in 1..=self.budget.iterations {
            if let Some(stop) = self.stop_before(needed) {
                return stop;
            }
            let best = iteration(self, t);
            self.curve.push(best);
            let progress = Progress {
                iteration: t,
                iterations: self.budget.iterations,
                best_fitness: best,
                evaluations: self.evaluations(),
            };
            self.control.report(&progress);
            if self.control.converged(&progress) {
                return StopReason::Converged;
            }
        }
        if self.refused { StopReason::EvaluationBudget } else { StopReason::Completed }
    }

    /// The stop ladder: cancelled, deadline, then the evaluation budget.
    fn stop_before(&self, needed: u64) -> Option<StopReason> {
        if self.control.cancelled() {
            Some(StopReason::Cancelled)
        } else if self.budget.deadline.is_some_and(|d| Instant::now() >= d) {
            Some(StopReason::Deadline)
        } else if self.refused || self.evaluations().saturating_add(needed) > self.cap {
            Some(StopReason::EvaluationBudget)
        } else {
            None
        }
    }

    /// The outcome with the optimiser's own best and end points (best first).
    pub fn outcome(self, best: Vec<Real>, best_value: Real, candidates: Vec<Vec<Real>>, stop: StopReason) -> Outcome {
        Outcome { best, best_value, curve: self.curve, evaluations: self.objective.calls(), stop, candidates }
    }

    /// The outcome with the best point [`Driver::evaluate`] has seen as its only candidate.
    pub fn best_outcome(self, stop: StopReason) -> Outcome {
        let Self { objective, best, best_value, curve, .. } = self;
        Outcome { candidates: vec![best.clone()], best, best_value, curve, evaluations: objective.calls(), stop }
    }
}
