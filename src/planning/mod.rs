//! Path planning: the paper's problem (eqs. 26-28), one file per optimiser behind one trait.
//! Section III and IV of the paper.

pub mod algorithm;
pub mod optimizer;

pub use algorithm::Algorithm;
pub use optimizer::{Budget, Objective, Optimizer, Outcome, Progress, RunControl, StopReason};
