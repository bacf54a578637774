//! Which optimiser runs for an [`Algorithm`]: one `match`, one arm per algorithm.

use super::{Algorithm, Optimizer};
use crate::plan::PlanError;

/// The optimiser for `alg`, with its documented defaults.
pub fn optimizer(alg: Algorithm) -> Result<Box<dyn Optimizer>, PlanError> {
    match alg {
        Algorithm::Igeo => Ok(Box::new(super::igeo::Igeo::default())),
        Algorithm::Geo => Ok(Box::new(super::geo::Geo)),
        Algorithm::De => Ok(Box::new(super::de::DifferentialEvolution::default())),
        Algorithm::Ga => Ok(Box::new(super::ga::GeneticAlgorithm::default())),
        Algorithm::Sa => Ok(Box::new(super::sa::SimulatedAnnealing::default())),
        Algorithm::Pso => Ok(Box::new(super::pso::ParticleSwarm::default())),
    }
}
