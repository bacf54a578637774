//! The optimiser trait, its budget, its observer and its result. Every optimiser minimises an
//! [`Objective`] over a box, with an injected RNG so a seed reproduces a run bit for bit.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rand::rngs::StdRng;

use crate::math::Real;

/// A function to minimise over the box `[lower, upper]`.
pub trait Objective: Sync {
    /// Number of decision variables.
    fn dim(&self) -> usize;
    /// Lower bound per variable.
    fn lower(&self) -> &[Real];
    /// Upper bound per variable.
    fn upper(&self) -> &[Real];
    /// The value to minimise at `x`.
    fn value(&self, x: &[Real]) -> Real;
    /// The value at `x`, writing its gradient into `grad`. The default uses central differences;
    /// objectives with an analytic gradient override it.
    fn value_and_gradient(&self, x: &[Real], grad: &mut [Real]) -> Real {
        let mut probe = x.to_vec();
        for i in 0..x.len() {
            let h = 1e-6 * (1.0 + x[i].abs());
            probe[i] = x[i] + h;
            let up = self.value(&probe);
            probe[i] = x[i] - h;
            let down = self.value(&probe);
            probe[i] = x[i];
            grad[i] = (up - down) / (2.0 * h);
        }
        self.value(x)
    }
    /// A known good point (a feasible path to polish): GEO-family flocks start one eagle on it,
    /// the rest uniform in the box. `None` (the default) leaves every start uniform.
    fn seed_point(&self) -> Option<&[Real]> {
        None
    }
}

/// How much work a run may do. It stops at whichever limit it reaches first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Population size (eagles, individuals, particles; SA runs this many chains' worth of moves).
    pub population: usize,
    /// Iterations (generations).
    pub iterations: usize,
    /// Most objective evaluations, counting the initial population.
    pub max_evaluations: Option<u64>,
    /// Wall-clock deadline.
    pub deadline: Option<Instant>,
}

impl Budget {
    /// `population` × `iterations`, no evaluation cap, no deadline.
    pub fn new(population: usize, iterations: usize) -> Self {
        Self { population, iterations, max_evaluations: None, deadline: None }
    }
}

/// What an observer sees after each iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Iterations completed, 1-based.
    pub iteration: usize,
    /// Iterations planned.
    pub iterations: usize,
    /// Best objective value so far.
    pub best_fitness: Real,
    /// Objective evaluations so far.
    pub evaluations: u64,
}

/// A caller's convergence rule: true after an iteration ends the run with
/// [`StopReason::Converged`].
pub type ConvergenceRule<'a> = &'a mut (dyn FnMut(&Progress) -> bool + Send);

/// Cancellation, observation and the caller's convergence rule for one run.
pub struct RunControl<'a> {
    cancel: Option<&'a AtomicBool>,
    observer: Option<&'a mut (dyn FnMut(&Progress) + Send)>,
    convergence: Option<ConvergenceRule<'a>>,
}

impl<'a> RunControl<'a> {
    /// No cancellation, no observer.
    pub fn none() -> Self {
        Self { cancel: None, observer: None, convergence: None }
    }

    /// With a cancellation flag and an observer.
    pub fn new(cancel: Option<&'a AtomicBool>, observer: Option<&'a mut (dyn FnMut(&Progress) + Send)>) -> Self {
        Self { cancel, observer, convergence: None }
    }

    /// With `rule` deciding, after each iteration, whether the run has converged.
    pub fn with_convergence(self, rule: ConvergenceRule<'a>) -> Self {
        Self { convergence: Some(rule), ..self }
    }

    /// True once the flag has been raised.
    pub fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// Reports one finished iteration to the observer.
    pub fn report(&mut self, progress: &Progress) {
        if let Some(obs) = self.observer.as_mut() {
            obs(progress);
        }
    }

    /// True when the caller's convergence rule says the run may stop after `progress`.
    pub fn converged(&mut self, progress: &Progress) -> bool {
        self.convergence.as_mut().is_some_and(|rule| rule(progress))
    }

    /// The cancellation flag, to hand to a nested stage.
    pub fn cancel_flag(&self) -> Option<&'a AtomicBool> {
        self.cancel
    }
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// All iterations ran.
    Completed,
    /// The evaluation budget ran out.
    EvaluationBudget,
    /// The deadline passed.
    Deadline,
    /// The cancellation flag was raised.
    Cancelled,
    /// The caller's convergence rule ([`RunControl::with_convergence`]) was met.
    Converged,
}

impl StopReason {
    /// True when the run was cut short before giving its answer (cancelled, deadline passed);
    /// false when its best is the answer (completed, budget spent, converged).
    pub fn interrupted(self) -> bool {
        match self {
            StopReason::Cancelled | StopReason::Deadline => true,
            StopReason::Completed | StopReason::EvaluationBudget | StopReason::Converged => false,
        }
    }
}

/// The result of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The best point found.
    pub best: Vec<Real>,
    /// Its objective value.
    pub best_value: Real,
    /// Best objective value after each iteration.
    pub curve: Vec<Real>,
    /// Objective evaluations used.
    pub evaluations: u64,
    /// Why it stopped.
    pub stop: StopReason,
    /// Points the run ends with, best first (the best included): a GEO-family flock's
    /// memories; a baseline's best only. A refiner may start from several of them.
    pub candidates: Vec<Vec<Real>>,
}

/// One optimisation algorithm.
pub trait Optimizer: Send + Sync {
    /// Its name in requests and tables.
    fn name(&self) -> &'static str;
    /// Minimises `objective` within `budget`, drawing randomness only from `rng`, checking
    /// `control` for cancellation and reporting to it after every iteration.
    fn run(
        &self,
        objective: &dyn Objective,
        budget: &Budget,
        rng: &mut StdRng,
        control: &mut RunControl<'_>,
    ) -> Outcome;
}
