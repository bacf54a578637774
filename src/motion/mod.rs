//! Whole-arm motion: tool path → joint path → time-parameterised trajectory, with collision
//! certificates and verified limits.

pub mod trajectory;

pub use trajectory::{Trajectory, TrajectoryPoint};
