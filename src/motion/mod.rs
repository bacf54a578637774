//! Whole-arm motion: tool path → joint path → time-parameterised trajectory, with collision
//! certificates and verified limits.

pub mod arm_objective;
pub mod arm_plan;
pub mod blend;
pub mod certificate;
pub mod collision;
pub mod deliver;
pub mod endpoint;
pub mod follow;
pub mod phase;
pub mod timing;
pub mod trajectory;
pub mod verify;

pub use trajectory::{Trajectory, TrajectoryPoint};
