//! Shapes and exact distance queries: segments against spheres, link capsules against spheres.

pub mod sphere;

pub use sphere::Sphere;
