//! Differential evolution, DE/rand/1/bin (Storn & Price, "Differential Evolution – A Simple and
//! Efficient Heuristic for Global Optimization over Continuous Spaces", J. Global Optim. 11, 1997).

use rand::RngExt;
use rand::rngs::StdRng;

use crate::math::Real;
use crate::optimize::baseline::{ParameterError, check_range, uniform_population};
use crate::optimize::driver::{Counted, Driver};
use crate::optimize::optimizer::{Budget, Objective, Optimizer, Outcome, RunControl};

/// DE/rand/1/bin. Each generation, every target `x_i` gets the mutant `v = x_r1 + F (x_r2 - x_r3)`
/// (r1, r2, r3 distinct and not i), a binomial crossover with rate CR (one coordinate, `j_rand`,
/// always from the mutant) and a greedy one-to-one selection (the trial replaces its target when
/// it is no worse). The generation is synchronous: mutants are built from the previous one.
/// A mutant coordinate outside the box is put halfway between the target's coordinate and the
/// bound it crossed (Price, Storn & Lampinen, *Differential Evolution*, 2005, §4.4).
/// Defaults F = 0.5, CR = 0.9, Storn & Price's recommendation. Cost: N·(T+1) evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DifferentialEvolution {
    f: Real,
    cr: Real,
}

impl Default for DifferentialEvolution {
    fn default() -> Self {
        Self { f: 0.5, cr: 0.9 }
    }
}

impl DifferentialEvolution {
    /// With differential weight `f` in (0, 2] and crossover rate `cr` in [0, 1].
    pub fn new(f: Real, cr: Real) -> Result<Self, ParameterError> {
        let f = check_range("f", f, Real::MIN_POSITIVE, 2.0, "(0, 2]")?;
        let cr = check_range("cr", cr, 0.0, 1.0, "[0, 1]")?;
        Ok(Self { f, cr })
    }

    /// The differential weight F.
    pub fn f(&self) -> Real {
        self.f
    }

    /// The crossover rate CR.
    pub fn cr(&self) -> Real {
        self.cr
    }

    /// The trial vector for target `i` of `population` (mutation, bound repair, crossover).
    fn trial(&self, population: &[Vec<Real>], i: usize, objective: &dyn Objective, rng: &mut StdRng) -> Vec<Real> {
        let [r1, r2, r3] = distinct_others(population.len(), i, rng);
        let (lower, upper) = (objective.lower(), objective.upper());
        let target = &population[i];
        let j_rand = rng.random_range(0..target.len().max(1));
        (0..target.len())
            .map(|j| {
                if j != j_rand && rng.random::<Real>() >= self.cr {
                    return target[j];
                }
                let v = population[r1][j] + self.f * (population[r2][j] - population[r3][j]);
                if v < lower[j] {
                    0.5 * (target[j] + lower[j])
                } else if v > upper[j] {
                    0.5 * (target[j] + upper[j])
                } else {
                    v
                }
            })
            .collect()
    }
}

/// Three distinct indices in `0..n`, none equal to `i`. With fewer than four members the
/// draws may repeat (the mutant then degenerates towards a copy, never panics).
fn distinct_others(n: usize, i: usize, rng: &mut StdRng) -> [usize; 3] {
    if n < 4 {
        return [0; 3].map(|_| rng.random_range(0..n.max(1)));
    }
    let mut picked = [i; 3];
    for k in 0..3 {
        loop {
            let r = rng.random_range(0..n);
            if r != i && !picked[..k].contains(&r) {
                picked[k] = r;
                break;
            }
        }
    }
    picked
}

impl Optimizer for DifferentialEvolution {
    fn name(&self) -> &'static str {
        "de"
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
        let mut population = uniform_population(rng, objective, run.population());
        let mut values = run.evaluate_all(&population);
        let stop = run.drive(1, |run, _| {
            let trials: Vec<Vec<Real>> =
                (0..population.len()).map(|i| self.trial(&population, i, objective, rng)).collect();
            for (i, trial) in trials.into_iter().enumerate() {
                let Some(value) = run.evaluate(&trial) else { break };
                if value <= values[i] {
                    population[i] = trial;
                    values[i] = value;
                }
            }
            run.best_value()
        });
        run.best_outcome(stop)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_parameters_out_of_range() {
        assert!(DifferentialEvolution::new(0.0, 0.5).is_err());
        assert_eq!(DifferentialEvolution::new(0.8, 1.2).unwrap_err().name, "cr");
        assert_eq!(DifferentialEvolution::new(0.8, 0.3).map(|d| d.cr()), Ok(0.3));
    }

    #[test]
    fn mutants_use_three_distinct_other_members() {
        let mut rng = rand::SeedableRng::seed_from_u64(9);
        for i in 0..5 {
            let [a, b, c] = distinct_others(5, i, &mut rng);
            assert!(a != b && b != c && a != c && ![a, b, c].contains(&i));
        }
    }
}
