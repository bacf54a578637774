//! The swarm family: the Golden Eagle Optimizer, the paper's IGEO and particle swarm.

pub mod geo;
pub mod igeo;
pub mod pso;
