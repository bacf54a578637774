//! One owned sample of a trajectory.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::math::Real;

// Owned: a timing's state at one instant, and the schema of every element of
// `Trajectory::points` (whose samples are stored flat).
/// One sample of the trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct TrajectoryPoint {
    /// Time since the start (s).
    pub time_from_start: Real,
    /// Joint angles (rad).
    pub positions: Vec<Real>,
    /// Joint velocities (rad/s).
    pub velocities: Vec<Real>,
    /// Joint accelerations (rad/s²).
    pub accelerations: Vec<Real>,
}

impl TrajectoryPoint {
    /// At rest at joints `positions` (rad) at time `t` (s): velocities and accelerations zero.
    pub fn at_rest(t: Real, positions: &[Real]) -> Self {
        let zeros = vec![0.0; positions.len()];
        Self { time_from_start: t, positions: positions.to_vec(), velocities: zeros.clone(), accelerations: zeros }
    }
}
