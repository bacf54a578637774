//! URDF parsing: links with their `<collision>` geometry, joints with origin, axis and limits.
//! Lengths are converted from metres to mm. Every failure names the link, joint or attribute.

mod joints;
mod parse;
mod tree;
mod xml;

pub use parse::parse;
pub(crate) use parse::robot_document;
pub use tree::{
    JointKind, MAX_JOINT_VELOCITY, MAX_LINK_NAME, MAX_MESH_SCALE, MAX_URDF_BYTES, MAX_URDF_COLLISIONS, MAX_URDF_LINKS,
    MIN_MESH_SCALE, Mimic, Urdf, UrdfCollision, UrdfGeometry, UrdfJoint, UrdfLink,
};
pub use xml::rpy_rotation;
