//! The names of the optimisers a caller may pick.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// An optimiser: IGEO (the paper's) or a baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Algorithm {
    /// Improved Golden Eagle Optimizer: GEO plus gradient step (eq. 23) and Cauchy mutation (eqs. 24-25).
    #[default]
    Igeo,
    /// The reference Golden Eagle Optimizer (Mohammadi-Balani et al. 2021).
    Geo,
    /// Differential evolution, DE/rand/1/bin.
    De,
    /// Real-coded genetic algorithm with elitism.
    Ga,
    /// Simulated annealing.
    Sa,
    /// Particle swarm optimisation.
    Pso,
}

impl Algorithm {
    /// Every algorithm, IGEO first.
    pub const ALL: [Algorithm; 6] =
        [Algorithm::Igeo, Algorithm::Geo, Algorithm::De, Algorithm::Ga, Algorithm::Sa, Algorithm::Pso];

    /// The lower-case name used in requests and tables.
    pub fn as_str(self) -> &'static str {
        match self {
            Algorithm::Igeo => "igeo",
            Algorithm::Geo => "geo",
            Algorithm::De => "de",
            Algorithm::Ga => "ga",
            Algorithm::Sa => "sa",
            Algorithm::Pso => "pso",
        }
    }

    /// Parses a lower-case name.
    pub fn parse(name: &str) -> Option<Algorithm> {
        Algorithm::ALL.into_iter().find(|a| a.as_str() == name)
    }
}

impl std::fmt::Display for Algorithm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
