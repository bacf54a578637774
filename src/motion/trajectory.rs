//! The trajectory a robot cell executes, in the ROS `trajectory_msgs/JointTrajectory` layout.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::math::Real;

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

/// A time-parameterised joint trajectory, starting and ending at rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Trajectory {
    /// Joint names, in the order of every vector below.
    pub joint_names: Vec<String>,
    /// Samples every `dt` seconds, plus the final one.
    pub points: Vec<TrajectoryPoint>,
    /// Total duration (s).
    pub duration: Real,
    /// Smallest distance from any link body to any obstacle surface at the trajectory's
    /// samples, less the clearance (mm): a sampled value (`path.min_clearance` is the bound);
    /// `null` when there is no obstacle.
    pub min_clearance: Option<Real>,
}
