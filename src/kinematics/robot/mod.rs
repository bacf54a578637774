//! The robot description: the D-H table ([`arm`]) or a URDF/SRDF with STL, COLLADA and OBJ meshes, the general
//! serial chain with its forward kinematics, the request's arm input, and the built-in models.

pub mod archive;
pub mod arm;
pub mod arm_input;
pub mod builtin;
pub mod cache;
pub mod chain;
pub mod check;
pub mod fk;
pub mod frame;
pub mod from_dh;
pub mod from_urdf;
pub mod jacobian;
pub mod joint_bounds;
pub mod mesh_file;
pub mod model;
pub mod names;
pub mod package;
pub mod scene;
pub mod srdf;
pub mod srdf_group;
pub mod stl;
pub mod tool_shapes;
pub mod urdf;
pub mod xml_depth;
