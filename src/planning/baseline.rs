//! What the baseline optimisers (DE, GA, SA, PSO) share: the evaluation budget and stop rules of
//! [`Budget`], the best point so far, the convergence curve and the observer ([`BudgetedRun`]),
//! bound handling, sampling helpers and parameter validation.

use std::time::Instant;

use rand::RngExt;
use rand::rngs::StdRng;

use crate::math::Real;
use crate::planning::optimizer::{Budget, Objective, Outcome, Progress, RunControl, StopReason};

/// A baseline parameter outside its valid range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} = {value} is outside {range}")]
pub struct ParameterError {
    /// The parameter's name.
    pub name: &'static str,
    /// The rejected value.
    pub value: Real,
    /// The valid range, in words.
    pub range: &'static str,
}

/// Checks `low <= value <= high` (finite), naming the parameter when it fails.
pub fn check_range(
    name: &'static str,
    value: Real,
    low: Real,
    high: Real,
    range: &'static str,
) -> Result<Real, ParameterError> {
    if value.is_finite() && value >= low && value <= high {
        Ok(value)
    } else {
        Err(ParameterError { name, value, range })
    }
}

/// One optimiser run's bookkeeping: counts evaluations against `Budget::max_evaluations`, keeps
/// the best point ever evaluated, records the curve and reports every iteration to the observer.
/// A run costs `population` evaluations up front and `population` per iteration, N·(T+1) in all.
pub struct BudgetedRun<'a, 'c> {
    objective: &'a dyn Objective,
    budget: &'a Budget,
    control: &'a mut RunControl<'c>,
    cap: u64,
    evaluations: u64,
    refused: bool,
    best: Vec<Real>,
    best_value: Real,
    curve: Vec<Real>,
}

impl<'a, 'c> BudgetedRun<'a, 'c> {
    /// Starts a run of `objective` under `budget`, observed through `control`.
    pub fn new(objective: &'a dyn Objective, budget: &'a Budget, control: &'a mut RunControl<'c>) -> Self {
        let cap = budget.max_evaluations.unwrap_or(u64::MAX).max(1);
        let best = objective.lower().to_vec();
        let curve = Vec::with_capacity(budget.iterations);
        Self {
            objective,
            budget,
            control,
            cap,
            evaluations: 0,
            refused: false,
            best,
            best_value: Real::INFINITY,
            curve,
        }
    }

    /// The population size the run uses (at least 1).
    pub fn population(&self) -> usize {
        self.budget.population.max(1)
    }

    /// The objective's value at `x` (NaN counts as +∞), or `None` once the evaluation budget is spent.
    pub fn evaluate(&mut self, x: &[Real]) -> Option<Real> {
        if self.evaluations >= self.cap {
            self.refused = true;
            return None;
        }
        self.evaluations += 1;
        let value = self.objective.value(x);
        let value = if value.is_nan() { Real::INFINITY } else { value };
        if value < self.best_value || self.evaluations == 1 {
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

    /// The best value evaluated so far.
    pub fn best_value(&self) -> Real {
        self.best_value
    }

    /// Runs `iteration` up to `Budget::iterations` times, checking cancellation, the deadline and
    /// the evaluation budget before each one and reporting to the observer after each one.
    pub fn drive(mut self, rng: &mut StdRng, mut iteration: impl FnMut(&mut Self, &mut StdRng)) -> Outcome {
        for _ in 0..self.budget.iterations {
            if let Some(stop) = self.stop_reason() {
                return self.finish(stop);
            }
            iteration(&mut self, rng);
            self.curve.push(self.best_value);
            let progress = Progress {
                iteration: self.curve.len(),
                iterations: self.budget.iterations,
                best_fitness: self.best_value,
                evaluations: self.evaluations,
            };
            self.control.report(&progress);
        }
        let stop = if self.refused { StopReason::EvaluationBudget } else { StopReason::Completed };
        self.finish(stop)
    }

    fn stop_reason(&self) -> Option<StopReason> {
        if self.control.cancelled() {
            Some(StopReason::Cancelled)
        } else if self.budget.deadline.is_some_and(|d| Instant::now() >= d) {
            Some(StopReason::Deadline)
        } else if self.refused || self.evaluations >= self.cap {
            Some(StopReason::EvaluationBudget)
        } else {
            None
        }
    }

    fn finish(self, stop: StopReason) -> Outcome {
        let candidates = vec![self.best.clone()];
        Outcome {
            best: self.best,
            best_value: self.best_value,
            curve: self.curve,
            evaluations: self.evaluations,
            stop,
            candidates,
        }
    }
}

/// A point drawn uniformly in the box `[lower, upper]`.
pub fn uniform_point(rng: &mut StdRng, lower: &[Real], upper: &[Real]) -> Vec<Real> {
    lower.iter().zip(upper).map(|(&lo, &hi)| lo + rng.random::<Real>() * (hi - lo)).collect()
}

/// `population` points drawn uniformly in the box.
pub fn uniform_population(rng: &mut StdRng, objective: &dyn Objective, population: usize) -> Vec<Vec<Real>> {
    (0..population).map(|_| uniform_point(rng, objective.lower(), objective.upper())).collect()
}

/// Clamps every coordinate of `x` into `[lower, upper]`.
pub fn clamp_into(x: &mut [Real], lower: &[Real], upper: &[Real]) {
    for ((v, &lo), &hi) in x.iter_mut().zip(lower).zip(upper) {
        *v = v.clamp(lo, hi);
    }
}

/// Mirrors every coordinate of `x` that left `[lower, upper]` back across the bound it crossed,
/// then clamps (for steps longer than the box).
pub fn reflect_into(x: &mut [Real], lower: &[Real], upper: &[Real]) {
    for ((v, &lo), &hi) in x.iter_mut().zip(lower).zip(upper) {
        if *v < lo {
            *v = 2.0 * lo - *v;
        } else if *v > hi {
            *v = 2.0 * hi - *v;
        }
        *v = v.clamp(lo, hi);
    }
}

/// A standard normal deviate (Box–Muller transform; one of the pair).
pub fn standard_normal(rng: &mut StdRng) -> Real {
    let u1 = 1.0 - rng.random::<Real>(); // (0, 1]
    let u2 = rng.random::<Real>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Index of the smallest value (the first one on ties); 0 for an empty slice.
pub fn argmin(values: &[Real]) -> usize {
    let mut best = 0;
    for (i, &v) in values.iter().enumerate() {
        if v < values[best] {
            best = i;
        }
    }
    best
}

#[cfg(test)]
pub(crate) mod testing {
    //! The contract every baseline must keep, checked on shifted sphere functions.

    use std::sync::Mutex;
    use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
    use std::time::Instant;

    use rand::SeedableRng;
    use rand::rngs::StdRng;

    use crate::math::Real;
    use crate::planning::optimizer::{Budget, Objective, Optimizer, Outcome, Progress, RunControl, StopReason};

    /// `sum (x_i - c_i)^2` over a box, counting evaluations and recording bound violations.
    pub(crate) struct Sphere {
        pub centre: Vec<Real>,
        pub lower: Vec<Real>,
        pub upper: Vec<Real>,
        pub calls: AtomicU64,
        pub out_of_bounds: AtomicBool,
    }

    impl Sphere {
        /// The box `[-5, 5]^n` with the minimum at `centre`.
        pub(crate) fn new(centre: &[Real]) -> Self {
            let n = centre.len();
            Self {
                centre: centre.to_vec(),
                lower: vec![-5.0; n],
                upper: vec![5.0; n],
                calls: AtomicU64::new(0),
                out_of_bounds: AtomicBool::new(false),
            }
        }
    }

    impl Objective for Sphere {
        fn dim(&self) -> usize {
            self.centre.len()
        }
        fn lower(&self) -> &[Real] {
            &self.lower
        }
        fn upper(&self) -> &[Real] {
            &self.upper
        }
        fn value(&self, x: &[Real]) -> Real {
            self.calls.fetch_add(1, Ordering::Relaxed);
            if x.iter().zip(&self.lower).zip(&self.upper).any(|((v, lo), hi)| v < lo || v > hi) {
                self.out_of_bounds.store(true, Ordering::Relaxed);
            }
            x.iter().zip(&self.centre).map(|(a, c)| (a - c) * (a - c)).sum()
        }
    }

    /// 2-D Rosenbrock `(1-x)^2 + 100 (y-x^2)^2` on `[-2, 2]^2`, minimum 0 at (1, 1).
    pub(crate) struct Rosenbrock;

    impl Objective for Rosenbrock {
        fn dim(&self) -> usize {
            2
        }
        fn lower(&self) -> &[Real] {
            &[-2.0, -2.0]
        }
        fn upper(&self) -> &[Real] {
            &[2.0, 2.0]
        }
        fn value(&self, x: &[Real]) -> Real {
            (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
        }
    }

    fn run(opt: &dyn Optimizer, f: &dyn Objective, budget: &Budget, seed: u64) -> Outcome {
        opt.run(f, budget, &mut StdRng::seed_from_u64(seed), &mut RunControl::none())
    }

    /// Best value after 50 × 200 on `f` with seed `seed`.
    pub(crate) fn best_after_default_budget(opt: &dyn Optimizer, f: &dyn Objective, seed: u64) -> Outcome {
        run(opt, f, &Budget::new(50, 200), seed)
    }

    /// Checks budget accounting, bounds, determinism, cancellation, the evaluation cap and the
    /// deadline.
    pub(crate) fn check_contract(opt: &dyn Optimizer) {
        // A minimum outside the box: the best point must sit on the bound, every probe inside.
        let f = Sphere::new(&[7.0, 1.0, -2.0, 0.5]);
        let budget = Budget::new(20, 30);
        let a = run(opt, &f, &budget, 11);
        assert_eq!(a.evaluations, 20 * 31, "{}: N·(T+1) evaluations", opt.name());
        assert_eq!(f.calls.load(Ordering::Relaxed), a.evaluations, "{}: counted evaluations", opt.name());
        assert!(!f.out_of_bounds.load(Ordering::Relaxed), "{}: evaluated outside the box", opt.name());
        assert!(a.best.iter().zip(&f.lower).zip(&f.upper).all(|((v, lo), hi)| v >= lo && v <= hi));
        assert_eq!(a.stop, StopReason::Completed);
        assert_eq!(a.curve.len(), 30);
        assert!(a.curve.windows(2).all(|w| w[1] <= w[0]), "{}: the curve is the best so far", opt.name());
        assert_eq!(a.best_value, f.value(&a.best));
        assert_eq!(a.curve.last().copied(), Some(a.best_value));

        // Same seed, same run, bit for bit; another seed, another run.
        let b = run(opt, &f, &budget, 11);
        assert_eq!(a, b, "{}: deterministic per seed", opt.name());
        let c = run(opt, &f, &budget, 12);
        assert_ne!(a.best, c.best, "{}: the seed matters", opt.name());

        // The observer sees every iteration; raising the flag at iteration 3 stops before the 4th.
        let flag = AtomicBool::new(false);
        let seen = Mutex::new(Vec::<Progress>::new());
        let mut observer = |p: &Progress| {
            seen.lock().unwrap().push(*p);
            if p.iteration == 3 {
                flag.store(true, Ordering::Relaxed);
            }
        };
        let mut control = RunControl::new(Some(&flag), Some(&mut observer));
        let cancelled = opt.run(&f, &budget, &mut StdRng::seed_from_u64(1), &mut control);
        assert_eq!(cancelled.stop, StopReason::Cancelled, "{}", opt.name());
        assert_eq!(cancelled.curve.len(), 3);
        let seen = seen.into_inner().unwrap();
        assert_eq!(seen.iter().map(|p| p.iteration).collect::<Vec<_>>(), vec![1, 2, 3]);
        assert_eq!(seen[2].evaluations, 20 * 4);
        assert_eq!(seen[2].iterations, 30);

        // An evaluation cap that ends mid-iteration is never exceeded.
        let capped = Budget { max_evaluations: Some(123), ..budget };
        let d = run(opt, &f, &capped, 5);
        assert_eq!(d.evaluations, 123, "{}: uses the cap exactly", opt.name());
        assert_eq!(d.stop, StopReason::EvaluationBudget);
        assert!(d.best_value.is_finite());

        // A deadline already passed stops before the first iteration, with the initial best.
        let late = Budget { deadline: Some(Instant::now()), ..budget };
        let e = run(opt, &f, &late, 5);
        assert_eq!(e.stop, StopReason::Deadline);
        assert_eq!(e.evaluations, 20);
        assert!(e.curve.is_empty());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn reflect_mirrors_then_clamps() {
        let mut x = [-1.5, 2.5, 0.3, 9.0];
        reflect_into(&mut x, &[-1.0; 4], &[1.0; 4]);
        assert_eq!(x, [-0.5, -0.5, 0.3, -1.0]);
    }

    #[test]
    fn normal_deviates_have_unit_variance() {
        let mut rng = StdRng::seed_from_u64(3);
        let draws: Vec<Real> = (0..20_000).map(|_| standard_normal(&mut rng)).collect();
        let mean = draws.iter().sum::<Real>() / draws.len() as Real;
        let var = draws.iter().map(|d| (d - mean).powi(2)).sum::<Real>() / draws.len() as Real;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.05, "variance {var}");
    }

    #[test]
    fn parameters_out_of_range_are_named() {
        let err = check_range("cr", 1.5, 0.0, 1.0, "[0, 1]").unwrap_err();
        assert_eq!(err.to_string(), "cr = 1.5 is outside [0, 1]");
        assert!(check_range("cr", Real::NAN, 0.0, 1.0, "[0, 1]").is_err());
    }
}
