//! Arm model (D-H), forward kinematics, closed-form and numerical inverse kinematics, workspace.
//! Section II of the paper.
//!
//! Entry points: [`fk::tool_pose`] (FK), [`ik::solve`] (IK, closed form or numerical),
//! [`workspace::sweep`] (Monte Carlo workspace) and [`reach::reach_check`] (cheap "out of reach"
//! verdict with distance and reach).

pub mod arm;
pub mod arm_input;
pub mod builtin;
pub mod chain;
pub mod error;
pub mod fk;
pub mod ik;
pub mod ik_analytic;
pub mod ik_numeric;
pub mod ik_robot;
pub mod ik_types;
pub mod jacobian;
pub mod joint_wrap;
pub mod mesh_file;
pub mod plan_robot;
pub mod pose_error;
pub mod reach;
pub mod robot;
pub mod robot_cache;
pub mod robot_dh;
pub mod robot_urdf;
pub mod srdf;
pub mod srdf_group;
pub mod stl;
pub mod tool_shapes;
pub mod ur_geometry;
pub mod urdf;
pub mod workspace;

pub use arm::{ArmSpec, DhConvention, DhJoint, JointLimit, ToolTransform};
pub use arm_input::{ArmInput, UrdfArm};
pub use builtin::builtin;
pub use chain::{ChainJoint, JointMotion, KinematicChain};
pub use error::KinematicsError;
pub use fk::Frame;
pub use fk::{flange_pose, joint_frames, link_polyline, tool_pose};
pub use ik::{IkMethod, IkResult, solve};
pub use ik_types::{Branch, IkSolution, Unreachable, UnreachableCode};
pub use plan_robot::PlanRobot;
pub use reach::{ReachKind, ReachModel, ReachVerdict, reach_check};
pub use robot::{PlacedShape, RobotLink, RobotModel, SelfContact};
pub use workspace::{WorkspaceReport, sweep, sweep_until};
