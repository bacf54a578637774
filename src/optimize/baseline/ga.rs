//! Real-coded genetic algorithm with elitism: binary tournament selection (Goldberg & Deb 1991),
//! simulated binary crossover (SBX; Deb & Agrawal, Complex Systems 9, 1995) and polynomial
//! mutation (Deb & Goyal 1996), both in the bounded form of Deb's NSGA-II reference code.

use rand::RngExt;
use rand::rngs::StdRng;

use crate::math::Real;
use crate::optimize::baseline::{ParameterError, check_range, uniform_population};
use crate::optimize::driver::{Counted, Driver};
use crate::optimize::optimizer::{Budget, Objective, Optimizer, Outcome, RunControl};

/// A generational real-coded GA. Each generation breeds N children: two parents by binary
/// tournament, SBX with probability `crossover` (each coordinate exchanged with probability ½),
/// then polynomial mutation of each coordinate with probability `mutation` (default 1/n).
/// Elitism: the `elites` best parents compete with the children, and the best N of both form the
/// next generation, so the best point never gets lost. Defaults: crossover 0.9, η_c = 15,
/// η_m = 20, 2 elites (Deb's usual settings). Cost: N·(T+1) evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneticAlgorithm {
    crossover: Real,
    eta_c: Real,
    mutation: Option<Real>,
    eta_m: Real,
    elites: usize,
}

impl Default for GeneticAlgorithm {
    fn default() -> Self {
        Self { crossover: 0.9, eta_c: 15.0, mutation: None, eta_m: 20.0, elites: 2 }
    }
}

impl GeneticAlgorithm {
    /// With crossover probability in [0, 1], SBX index η_c ≥ 0, polynomial-mutation index η_m ≥ 0.
    pub fn new(crossover: Real, eta_c: Real, eta_m: Real) -> Result<Self, ParameterError> {
        Ok(Self {
            crossover: check_range("crossover", crossover, 0.0, 1.0, "[0, 1]")?,
            eta_c: check_range("eta_c", eta_c, 0.0, 1e3, "[0, 1000]")?,
            eta_m: check_range("eta_m", eta_m, 0.0, 1e3, "[0, 1000]")?,
            ..Self::default()
        })
    }

    /// With a per-coordinate mutation probability in [0, 1] instead of 1/n.
    pub fn with_mutation(self, probability: Real) -> Result<Self, ParameterError> {
        Ok(Self { mutation: Some(check_range("mutation", probability, 0.0, 1.0, "[0, 1]")?), ..self })
    }

    /// With `elites` parents carried into the selection of the next generation.
    pub fn with_elites(self, elites: usize) -> Self {
        Self { elites, ..self }
    }

    /// Breeds two children from two parents (SBX, then mutation).
    fn breed(&self, p1: &[Real], p2: &[Real], objective: &dyn Objective, rng: &mut StdRng) -> [Vec<Real>; 2] {
        let (lower, upper) = (objective.lower(), objective.upper());
        let mut c1 = p1.to_vec();
        let mut c2 = p2.to_vec();
        if rng.random::<Real>() < self.crossover {
            for j in 0..c1.len() {
                if rng.random::<Real>() < 0.5 {
                    (c1[j], c2[j]) = sbx(p1[j], p2[j], lower[j], upper[j], self.eta_c, rng);
                }
            }
        }
        let pm = self.mutation.unwrap_or(1.0 / p1.len().max(1) as Real);
        for child in [&mut c1, &mut c2] {
            for j in 0..child.len() {
                if rng.random::<Real>() < pm {
                    child[j] = polynomial_mutation(child[j], lower[j], upper[j], self.eta_m, rng);
                }
            }
        }
        [c1, c2]
    }
}

/// Bounded SBX of one coordinate (Deb's `realcross`): two children spread around the parents
/// with spread factor β drawn so that a larger η_c keeps children closer, then clamped.
fn sbx(a: Real, b: Real, lo: Real, hi: Real, eta: Real, rng: &mut StdRng) -> (Real, Real) {
    if (a - b).abs() <= 1e-14 || hi <= lo {
        return (a, b);
    }
    let (y1, y2) = if a < b { (a, b) } else { (b, a) };
    let u = rng.random::<Real>();
    let spread = |beta: Real| {
        let alpha = 2.0 - beta.powf(-(eta + 1.0));
        if u <= 1.0 / alpha {
            (u * alpha).powf(1.0 / (eta + 1.0))
        } else {
            (1.0 / (2.0 - u * alpha)).powf(1.0 / (eta + 1.0))
        }
    };
    let beta_low = spread(1.0 + 2.0 * (y1 - lo) / (y2 - y1));
    let beta_high = spread(1.0 + 2.0 * (hi - y2) / (y2 - y1));
    let c1 = (0.5 * ((y1 + y2) - beta_low * (y2 - y1))).clamp(lo, hi);
    let c2 = (0.5 * ((y1 + y2) + beta_high * (y2 - y1))).clamp(lo, hi);
    if rng.random::<Real>() < 0.5 { (c2, c1) } else { (c1, c2) }
}

/// Bounded polynomial mutation of one coordinate (Deb's `real_mutate_ind`).
fn polynomial_mutation(y: Real, lo: Real, hi: Real, eta: Real, rng: &mut StdRng) -> Real {
    let range = hi - lo;
    if range <= 0.0 {
        return y;
    }
    let u = rng.random::<Real>();
    let power = 1.0 / (eta + 1.0);
    let delta_q = if u < 0.5 {
        let xy = 1.0 - (y - lo) / range;
        (2.0 * u + (1.0 - 2.0 * u) * xy.powf(eta + 1.0)).powf(power) - 1.0
    } else {
        let xy = 1.0 - (hi - y) / range;
        1.0 - (2.0 * (1.0 - u) + 2.0 * (u - 0.5) * xy.powf(eta + 1.0)).powf(power)
    };
    (y + delta_q * range).clamp(lo, hi)
}

/// Binary tournament: the better of two members drawn at random.
fn tournament(values: &[Real], rng: &mut StdRng) -> usize {
    let a = rng.random_range(0..values.len());
    let b = rng.random_range(0..values.len());
    if values[b] < values[a] { b } else { a }
}

/// Indices of the `keep` smallest values, best first (stable on ties).
fn best_indices(values: &[Real], keep: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    order.truncate(keep);
    order
}

impl Optimizer for GeneticAlgorithm {
    fn name(&self) -> &'static str {
        "ga"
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
        let n = run.population();
        let mut population = uniform_population(rng, objective, n);
        let mut values = run.evaluate_all(&population);
        let stop = run.drive(1, |run, _| {
            let mut children = Vec::with_capacity(n + 1);
            while children.len() < n {
                let p1 = &population[tournament(&values, rng)];
                let p2 = &population[tournament(&values, rng)];
                children.extend(self.breed(p1, p2, objective, rng));
            }
            children.truncate(n);
            let mut child_values = run.evaluate_all(&children);
            for &e in &best_indices(&values, self.elites.min(n)) {
                children.push(population[e].clone());
                child_values.push(values[e]);
            }
            let survivors = best_indices(&child_values, n);
            population = survivors.iter().map(|&i| children[i].clone()).collect();
            values = survivors.iter().map(|&i| child_values[i]).collect();
            run.best_value()
        });
        run.best_outcome(stop)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn operators_stay_in_bounds_and_sbx_keeps_the_mean() {
        let mut rng = StdRng::seed_from_u64(4);
        for _ in 0..1000 {
            let (c1, c2) = sbx(-0.9, 0.95, -1.0, 1.0, 15.0, &mut rng);
            assert!((-1.0..=1.0).contains(&c1) && (-1.0..=1.0).contains(&c2));
            let m = polynomial_mutation(0.99, -1.0, 1.0, 20.0, &mut rng);
            assert!((-1.0..=1.0).contains(&m));
        }
        // Far from the bounds SBX is symmetric: the children's mean is the parents' mean.
        let (c1, c2) = sbx(10.0, 12.0, -1e6, 1e6, 15.0, &mut rng);
        assert!(((c1 + c2) / 2.0 - 11.0).abs() < 1e-9);
    }

    #[test]
    fn rejects_parameters_out_of_range() {
        assert_eq!(GeneticAlgorithm::new(1.1, 15.0, 20.0).unwrap_err().name, "crossover");
        assert_eq!(GeneticAlgorithm::default().with_mutation(-0.1).unwrap_err().name, "mutation");
    }
}
