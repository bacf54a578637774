//! Which optimiser runs for an [`Algorithm`]: one `match`, one arm per algorithm.

use super::baseline::ParameterError;
use super::{Algorithm, Optimizer};

/// The optimiser for `alg`, with its documented defaults (a parameter out of range is an error).
pub fn optimizer(alg: Algorithm) -> Result<Box<dyn Optimizer>, ParameterError> {
    match alg {
        Algorithm::Igeo => Ok(Box::new(super::swarm::igeo::Igeo::default())),
        Algorithm::Geo => Ok(Box::new(super::swarm::geo::Geo)),
        Algorithm::De => Ok(Box::new(super::baseline::de::DifferentialEvolution::default())),
        Algorithm::Ga => Ok(Box::new(super::baseline::ga::GeneticAlgorithm::default())),
        Algorithm::Sa => Ok(Box::new(super::baseline::sa::SimulatedAnnealing::default())),
        Algorithm::Pso => Ok(Box::new(super::swarm::pso::ParticleSwarm::default())),
    }
}
