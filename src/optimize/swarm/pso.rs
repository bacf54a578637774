//! Particle swarm optimisation with Clerc & Kennedy's constriction coefficient ("The particle
//! swarm – explosion, stability, and convergence in a multidimensional complex space", IEEE
//! TEVC 6, 2002), global-best topology, and the velocity limit V_max = X_max that Eberhart & Shi
//! ("Comparing inertia weights and constriction factors in particle swarm optimization", CEC 2000)
//! found best with constriction.

use rand::RngExt;
use rand::rngs::StdRng;

use crate::math::Real;
use crate::optimize::baseline::{ParameterError, argmin, check_range, uniform_point, uniform_population};
use crate::optimize::driver::{Counted, Driver};
use crate::optimize::optimizer::{Budget, Objective, Optimizer, Outcome, RunControl};

/// Constriction PSO, gbest. Per particle and coordinate,
/// `v ← χ (v + φ₁ r₁ (p − x) + φ₂ r₂ (g − x))`, clamped to `±(upper − lower)`, then `x ← x + v`;
/// a coordinate that leaves the box is clamped onto the bound and its velocity zeroed
/// (absorbing walls). `p` is the particle's best, `g` the swarm's best at the start of the
/// iteration (synchronous update). Initial velocities are `(u − x)/2` with `u` uniform in the box
/// (SPSO 2007). Defaults φ₁ = φ₂ = 2.05, so χ = 2 / |2 − φ − √(φ² − 4φ)| ≈ 0.7298.
/// Cost: N·(T+1) evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleSwarm {
    phi_personal: Real,
    phi_global: Real,
}

impl Default for ParticleSwarm {
    fn default() -> Self {
        Self { phi_personal: 2.05, phi_global: 2.05 }
    }
}

impl ParticleSwarm {
    /// With acceleration coefficients φ₁, φ₂ ≥ 0 whose sum φ exceeds 4 (constriction needs φ > 4).
    pub fn new(phi_personal: Real, phi_global: Real) -> Result<Self, ParameterError> {
        let phi_personal = check_range("phi_personal", phi_personal, 0.0, 10.0, "[0, 10]")?;
        let phi_global = check_range("phi_global", phi_global, 0.0, 10.0, "[0, 10]")?;
        check_range("phi_personal + phi_global", phi_personal + phi_global, 4.0 + 1e-9, 20.0, "(4, 20]")?;
        Ok(Self { phi_personal, phi_global })
    }

    /// The constriction coefficient χ = 2 / |2 − φ − √(φ² − 4φ)|, φ = φ₁ + φ₂.
    pub fn chi(&self) -> Real {
        let phi = self.phi_personal + self.phi_global;
        2.0 / (2.0 - phi - (phi * phi - 4.0 * phi).sqrt()).abs()
    }
}

/// One particle: position, velocity, personal best and its value.
struct Particle {
    x: Vec<Real>,
    v: Vec<Real>,
    best: Vec<Real>,
    best_value: Real,
}

impl Optimizer for ParticleSwarm {
    fn name(&self) -> &'static str {
        "pso"
    }

    fn run(
        &self,
        objective: &dyn Objective,
        budget: &Budget,
        rng: &mut StdRng,
        control: &mut RunControl<'_>,
    ) -> Outcome {
        let (lower, upper) = (objective.lower(), objective.upper());
        let chi = self.chi();
        let counted = Counted::new(objective);
        let mut run = Driver::new(&counted, budget, control);
        let positions = uniform_population(rng, objective, run.population());
        let values = run.evaluate_all(&positions);
        let mut swarm: Vec<Particle> = positions
            .into_iter()
            .zip(&values)
            .map(|(x, &value)| {
                let u = uniform_point(rng, lower, upper);
                let v = u.iter().zip(&x).map(|(u, x)| 0.5 * (u - x)).collect();
                Particle { best: x.clone(), x, v, best_value: value }
            })
            .collect();
        let mut global = swarm[argmin(&values)].best.clone();
        let stop = run.drive(1, |run, _| {
            for p in swarm.iter_mut() {
                for j in 0..p.x.len() {
                    let v_max = upper[j] - lower[j];
                    let pull = self.phi_personal * rng.random::<Real>() * (p.best[j] - p.x[j])
                        + self.phi_global * rng.random::<Real>() * (global[j] - p.x[j]);
                    p.v[j] = (chi * (p.v[j] + pull)).clamp(-v_max, v_max);
                    p.x[j] += p.v[j];
                    if p.x[j] < lower[j] || p.x[j] > upper[j] {
                        p.x[j] = p.x[j].clamp(lower[j], upper[j]);
                        p.v[j] = 0.0;
                    }
                }
                let Some(value) = run.evaluate(&p.x) else { break };
                if value < p.best_value {
                    p.best.clone_from(&p.x);
                    p.best_value = value;
                }
            }
            let leader = swarm.iter().min_by(|a, b| a.best_value.total_cmp(&b.best_value));
            if let Some(leader) = leader {
                global.clone_from(&leader.best);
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
    fn constriction_coefficient_matches_clerc_and_kennedy() {
        assert!((ParticleSwarm::default().chi() - 0.729_843_788).abs() < 1e-8);
    }

    #[test]
    fn rejects_parameters_out_of_range() {
        assert_eq!(ParticleSwarm::new(1.0, 1.0).unwrap_err().name, "phi_personal + phi_global");
        assert_eq!(ParticleSwarm::new(-1.0, 5.0).unwrap_err().name, "phi_personal");
    }
}
