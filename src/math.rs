//! Math aliases shared by every module, so `Real`, `Vec3` and `Iso3` read the same everywhere.

/// The scalar type: millimetres, radians and seconds are all `f64`.
pub type Real = f64;
/// A 3-vector (mm, or unitless for directions).
pub type Vec3 = nalgebra::Vector3<Real>;
/// A point in space (mm).
pub type Point3 = nalgebra::Point3<Real>;
/// A 3×3 rotation matrix.
pub type Mat3 = nalgebra::Matrix3<Real>;
/// A rigid transform (rotation plus translation in mm).
pub type Iso3 = nalgebra::Isometry3<Real>;
/// A unit quaternion.
pub type UnitQuat = nalgebra::UnitQuaternion<Real>;

/// 2π, one full joint turn (rad).
pub const TAU: Real = std::f64::consts::TAU;
/// π (rad).
pub const PI: Real = std::f64::consts::PI;
