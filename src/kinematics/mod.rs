//! Arm model (D-H), forward kinematics, closed-form and numerical inverse kinematics, workspace.
//! Section II of the paper.

pub mod arm;
pub mod error;
pub mod fk;

pub use arm::{ArmSpec, DhConvention, DhJoint, JointLimit, ToolTransform};
pub use error::KinematicsError;
pub use fk::{flange_pose, joint_frames, link_polyline, tool_pose};
