//! The optimisers of path planning: the paper's problem (eqs. 26-28), one file per optimiser behind one trait,
//! grouped by family (`swarm/`, `baseline/`, `local/` refinement), all run by one [`driver`].
//! Section III and IV of the paper.

pub mod algorithm;
mod ball;
pub mod balls;
pub mod baseline;
pub mod driver;
pub mod fitness;
mod fitness_solids;
pub mod local;
pub mod optimizer;
pub mod problem;
pub mod registry;
pub mod swarm;

pub use algorithm::Algorithm;
pub use optimizer::{Budget, ConvergenceRule, Objective, Optimizer, Outcome, Progress, RunControl, StopReason};
pub use problem::PointProblem;
