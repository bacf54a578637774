//! Arm model (D-H), forward kinematics, closed-form and numerical inverse kinematics, workspace.
//! Section II of the paper.
//!
//! Entry points: [`robot::fk::tool_pose`] (FK), [`ik::solve`] (IK, closed form or numerical),
//! [`workspace::sweep`] (Monte Carlo workspace) and [`reach::reach_check`] (cheap "out of reach"
//! verdict with distance and reach).

pub mod error;
pub mod ik;
pub mod reach;
pub mod resolved;
pub mod robot;
pub mod workspace;

pub use error::KinematicsError;
pub use ik::types::{Branch, IkSolution, Unreachable, UnreachableCode};
pub use ik::{IkMethod, IkResult, solve};
pub use reach::{ReachKind, ReachModel, ReachVerdict, reach_check};
pub use resolved::Robot;
pub use robot::arm::{ArmSpec, DhConvention, DhJoint, JointLimit, ToolTransform};
pub use robot::arm_input::{ArmInput, UrdfArm};
pub use robot::builtin::builtin;
pub use robot::chain::{ChainJoint, JointMotion, KinematicChain};
pub use robot::fk::{flange_pose, joint_frames, link_polyline, tool_pose};
pub use robot::frame::Frame;
pub use robot::joint_bounds::JointBounds;
pub use robot::model::{PlacedShape, RobotLink, RobotModel, SelfContact};
pub use workspace::{WorkspaceReport, sweep, sweep_until};
