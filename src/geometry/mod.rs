//! Shapes and exact distance queries: segments against spheres, link capsules against spheres,
//! and every other obstacle shape (box, cylinder, capsule, convex, mesh) on parry3d.

pub mod ball_cover;
pub mod error;
pub mod mesh;
pub mod obstacle;
pub mod point_solid;
pub mod pose;
pub mod robot_body;
pub mod scene;
pub mod scene_robot;
mod scene_values;
pub mod segment_sphere;
pub mod solid;
pub mod solids;
mod solids_serde;
pub mod sphere;
pub mod wireframe;

pub use error::GeometryError;
pub use obstacle::{Obstacle, ShapeKind};
pub use pose::Pose;
pub use robot_body::RobotBody;
pub use solid::{SegmentContact, Solid, SolidKind};
pub use solids::Solids;
pub use sphere::Sphere;
