//! The trajectory a robot cell executes, in the ROS `trajectory_msgs/JointTrajectory` layout.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

mod point;
mod samples;

pub use point::TrajectoryPoint;
pub use samples::{Iter, Sample, SampleMut, Samples, SamplesError};

use crate::math::Real;

/// A time-parameterised joint trajectory, starting and ending at rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Trajectory {
    /// Joint names, in the order of every vector below.
    pub joint_names: Vec<String>,
    /// Samples every `dt` seconds, plus the final one.
    #[schema(value_type = Vec<TrajectoryPoint>)]
    pub points: Samples,
    /// Total duration (s).
    pub duration: Real,
    /// Smallest distance from any link body to any obstacle surface at the trajectory's
    /// samples, less the clearance (mm): a sampled value (`path.min_clearance` is the bound);
    /// `null` when there is no obstacle.
    pub min_clearance: Option<Real>,
}
