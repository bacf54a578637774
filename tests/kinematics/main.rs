//! Kinematics tests: forward and inverse kinematics, D-H and URDF robots, the workspace.

#[path = "../robot_support/mod.rs"]
mod robot_support;

mod corpus;
mod fk;
mod ik_analytic;
mod ik_numeric;
mod robot_dh;
mod urdf;
mod workspace;
