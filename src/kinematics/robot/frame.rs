//! A rigid frame (rotation matrix and translation in mm), the currency of forward kinematics.

use crate::math::{Iso3, Mat3, UnitQuat, Vec3};

/// A rigid frame as a rotation matrix and a translation (mm); cheaper to chain than `Iso3`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Orientation: columns are the frame's x, y, z axes in the base frame.
    pub rotation: Mat3,
    /// Origin in the base frame (mm).
    pub origin: Vec3,
}

impl Frame {
    /// The base frame.
    pub fn identity() -> Self {
        Self { rotation: Mat3::identity(), origin: Vec3::zeros() }
    }

    /// `self * other`.
    #[inline]
    pub fn then(&self, other: &Frame) -> Frame {
        Frame { rotation: self.rotation * other.rotation, origin: self.origin + self.rotation * other.origin }
    }

    /// As an isometry (direct matrix-to-quaternion conversion; the rotation must be orthonormal).
    pub fn isometry(&self) -> Iso3 {
        let q = UnitQuat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(self.rotation));
        Iso3::from_parts(self.origin.into(), q)
    }

    /// The inverse transform.
    #[inline]
    pub fn inverse(&self) -> Frame {
        let rt = self.rotation.transpose();
        Frame { rotation: rt, origin: -(rt * self.origin) }
    }

    /// From an isometry.
    pub fn from_isometry(iso: &Iso3) -> Self {
        Self { rotation: iso.rotation.to_rotation_matrix().into_inner(), origin: iso.translation.vector }
    }
}
