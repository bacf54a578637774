//! Shapes and exact distance queries: segments against spheres, link capsules against spheres.

pub mod segment_sphere;
pub mod sphere;

pub use sphere::Sphere;
