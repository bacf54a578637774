//! Simulated annealing (Kirkpatrick, Gelatt & Vecchi, "Optimization by Simulated Annealing",
//! Science 220, 1983) with Metropolis acceptance, an initial temperature from the spread of
//! random costs (White, ICCD 1984), geometric cooling and the step-size control of Corana et al.
//! ("Minimizing multimodal functions of continuous variables with the simulated annealing
//! algorithm", ACM TOMS 13, 1987).

use rand::RngExt;
use rand::rngs::StdRng;

use crate::math::Real;
use crate::optimize::baseline::{
    ParameterError, argmin, check_range, reflect_into, standard_normal, uniform_population,
};
use crate::optimize::driver::{Counted, Driver};
use crate::optimize::optimizer::{Budget, Objective, Optimizer, Outcome, RunControl};

/// One Markov chain, given the same budget as the population methods: the N initial random
/// points (evaluated like an initial population) set the initial temperature T₀ to their cost's
/// standard deviation and the chain starts at the best of them; each iteration then makes N
/// moves at one temperature, `T_t = T₀ · final_ratio^(t/T)`. A move adds a Gaussian step to every
/// coordinate, `σ_j = step · (upper_j - lower_j)`, reflected into the box, and is accepted with
/// probability `min(1, exp(-Δ/T))`. After each iteration the step grows when more than 60% of the
/// moves were accepted and shrinks below 40% (Corana's rule, c = 2). The best point ever seen is
/// returned. Defaults: initial step 0.1, final_ratio 1e-6. Cost: N·(T+1) evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulatedAnnealing {
    initial_step: Real,
    final_ratio: Real,
}

impl Default for SimulatedAnnealing {
    fn default() -> Self {
        Self { initial_step: 0.1, final_ratio: 1e-6 }
    }
}

/// Corana's step factor for an acceptance ratio `accepted`: >1 above 0.6, <1 below 0.4.
fn corana_factor(accepted: Real) -> Real {
    const C: Real = 2.0;
    if accepted > 0.6 {
        1.0 + C * (accepted - 0.6) / 0.4
    } else if accepted < 0.4 {
        1.0 / (1.0 + C * (0.4 - accepted) / 0.4)
    } else {
        1.0
    }
}

/// Standard deviation of the finite values (0 when fewer than two).
fn finite_std(values: &[Real]) -> Real {
    let finite: Vec<Real> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.len() < 2 {
        return 0.0;
    }
    let mean = finite.iter().sum::<Real>() / finite.len() as Real;
    (finite.iter().map(|v| (v - mean).powi(2)).sum::<Real>() / (finite.len() - 1) as Real).sqrt()
}

impl SimulatedAnnealing {
    /// With an initial step (fraction of the box, in (0, 1]) and a final/initial temperature
    /// ratio in (0, 1).
    pub fn new(initial_step: Real, final_ratio: Real) -> Result<Self, ParameterError> {
        Ok(Self {
            initial_step: check_range("initial_step", initial_step, Real::MIN_POSITIVE, 1.0, "(0, 1]")?,
            final_ratio: check_range("final_ratio", final_ratio, Real::MIN_POSITIVE, 1.0 - Real::EPSILON, "(0, 1)")?,
        })
    }

    /// A move from `x`: a Gaussian step of relative size `step` on every coordinate, reflected.
    fn neighbour(x: &[Real], step: Real, objective: &dyn Objective, rng: &mut StdRng) -> Vec<Real> {
        let (lower, upper) = (objective.lower(), objective.upper());
        let mut y: Vec<Real> =
            x.iter().enumerate().map(|(j, &v)| v + step * (upper[j] - lower[j]) * standard_normal(rng)).collect();
        reflect_into(&mut y, lower, upper);
        y
    }
}

impl Optimizer for SimulatedAnnealing {
    fn name(&self) -> &'static str {
        "sa"
    }

    fn run(
        &self,
        objective: &dyn Objective,
        budget: &Budget,
        rng: &mut StdRng,
        control: &mut RunControl<'_>,
    ) -> Outcome {
        let counted = Counted::new(objective);
        let mut run = Driver::new(&counted, budget, control);
        let moves = run.population();
        let samples = uniform_population(rng, objective, moves);
        let values = run.evaluate_all(&samples);
        let start = argmin(&values);
        let (mut x, mut fx) = (samples[start].clone(), values[start]);
        let t0 = finite_std(&values).max(Real::MIN_POSITIVE);
        let cooling = self.final_ratio.powf(1.0 / budget.iterations.max(1) as Real);
        let (mut temperature, mut step) = (t0, self.initial_step);
        let stop = run.drive(1, |run, _| {
            temperature *= cooling;
            let mut accepted = 0usize;
            for _ in 0..moves {
                let y = Self::neighbour(&x, step, objective, rng);
                let Some(fy) = run.evaluate(&y) else { break };
                let delta = fy - fx;
                if delta <= 0.0 || rng.random::<Real>() < (-delta / temperature).exp() {
                    (x, fx) = (y, fy);
                    accepted += 1;
                }
            }
            step = (step * corana_factor(accepted as Real / moves as Real)).clamp(1e-12, 1.0);
            run.best_value()
        });
        run.best_outcome(stop)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corana_rule_grows_and_shrinks_the_step() {
        assert_eq!(corana_factor(1.0), 3.0);
        assert_eq!(corana_factor(0.5), 1.0);
        assert_eq!(corana_factor(0.0), 1.0 / 3.0);
    }

    #[test]
    fn rejects_parameters_out_of_range() {
        assert_eq!(SimulatedAnnealing::new(0.0, 1e-3).unwrap_err().name, "initial_step");
        assert_eq!(SimulatedAnnealing::new(0.1, 1.0).unwrap_err().name, "final_ratio");
    }
}
