//! Whole-arm motion: tool path → joint path → time-parameterised trajectory, with collision
//! certificates and verified limits.

pub mod arm_kinematics;
pub mod arm_objective;
pub mod arm_plan;
pub mod blend;
pub mod certificate;
pub mod clearance_bound;
pub mod collision;
pub mod deliver;
pub mod endpoint;
pub mod error;
pub mod export;
pub mod follow;
pub mod jerk_blend;
pub mod jerk_chain;
pub mod jerk_timing;
pub mod lin;
pub mod phase;
pub mod polyline_certificate;
pub mod precheck;
pub mod robot_collision;
pub mod robot_fast;
pub mod rrt_connect;
pub mod scurve;
pub mod sequence;
pub mod shorten;
pub mod spline;
pub mod timing;
pub mod trajectory;
pub mod verify;
pub mod verify_clock;

pub use error::MotionError;
pub use trajectory::{Trajectory, TrajectoryPoint};
