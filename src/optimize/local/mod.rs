//! Local refinement of a path: BFGS polishing, shortcut-and-polish refinement of the
//! optimiser's points and the choice among several candidates.

pub mod polish;
pub mod refine;
pub mod refine_select;

// The words the family's files share, imported once here (`super::PointProblem` in them).
use super::{Objective, PointProblem, RunControl, StopReason};
