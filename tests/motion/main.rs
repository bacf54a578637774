//! Motion tests: joint-path search, timing (jerk-limited, blends), delivery of trajectories.

mod dh_support;
#[path = "../robot_support/mod.rs"]
mod robot_support;

mod arm;
mod ball_cover;
mod certificate;
mod jerk;
mod jerk_blend;
mod lin;
mod narrow;
mod pick_place;
mod point;
mod scene_joint_state;
mod scene_world_acm;
mod segments;
mod timing;
mod tool_shapes;
mod urdf;
mod urdf_modes;
