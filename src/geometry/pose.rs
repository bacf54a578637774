//! A rigid pose as requests give it: position (mm) and unit quaternion `[x, y, z, w]`.

use parry3d_f64::math::{Pose as ParryPose, Rot3, Vector};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::GeometryError;
use crate::math::Real;

/// Largest allowed deviation of a quaternion's norm from 1.
pub const QUATERNION_NORM_TOLERANCE: Real = 1e-6;

/// A pose: `position` (mm) and `quaternion` `[x, y, z, w]`; identity when left out.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = ShapePose, example = json!({"position": [400.0, 0.0, 200.0], "quaternion": [0.0, 0.0, 0.0, 1.0]}))]
pub struct Pose {
    /// Position (mm).
    #[serde(default)]
    pub position: [Real; 3],
    /// Orientation as a unit quaternion `[x, y, z, w]` (norm within 1e-6 of 1).
    #[serde(default = "identity_quaternion")]
    pub quaternion: [Real; 4],
}

fn identity_quaternion() -> [Real; 4] {
    [0.0, 0.0, 0.0, 1.0]
}

impl Default for Pose {
    fn default() -> Self {
        Self { position: [0.0; 3], quaternion: identity_quaternion() }
    }
}

impl Pose {
    /// Checks the pose: finite coordinates within `max_coordinate` (mm), quaternion norm 1 ± 1e-6.
    pub fn check(&self, field: &str, max_coordinate: Real) -> Result<(), GeometryError> {
        for (k, v) in self.position.iter().enumerate() {
            if !v.is_finite() || v.abs() > max_coordinate {
                return Err(GeometryError::invalid(
                    format!("{field}.position[{k}]"),
                    format!("must be a finite number within ±{max_coordinate} mm, got {v}"),
                ));
            }
        }
        let norm = self.quaternion.iter().map(|c| c * c).sum::<Real>().sqrt();
        if !norm.is_finite() || (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
            return Err(GeometryError::invalid(
                format!("{field}.quaternion"),
                format!("must be a unit quaternion [x, y, z, w] (norm within 1e-6 of 1), got norm {norm}"),
            ));
        }
        Ok(())
    }

    /// This pose as parry's rigid transform (renormalised quaternion).
    pub fn to_parry(&self) -> ParryPose {
        let [x, y, z, w] = self.quaternion;
        let rotation = Rot3::from_xyzw(x, y, z, w).normalize();
        ParryPose::from_parts(Vector::from_array(self.position), rotation)
    }

    /// The pose `self ∘ other` (apply `other`, then `self`).
    pub fn compose(&self, other: &Pose) -> Pose {
        let p = self.to_parry() * other.to_parry();
        let q = p.rotation;
        Pose { position: p.translation.to_array(), quaternion: [q.x, q.y, q.z, q.w] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_norm_is_checked_to_1e6() {
        let mut p = Pose::default();
        assert!(p.check("pose", 1e5).is_ok());
        p.quaternion = [0.0, 0.0, 0.0, 1.0 + 2e-6];
        let err = p.check("obstacles[0].pose", 1e5).unwrap_err();
        assert_eq!(
            err,
            GeometryError::invalid(
                "obstacles[0].pose.quaternion",
                match err.clone() {
                    GeometryError::InvalidField { message, .. } => message,
                }
            )
        );
    }

    #[test]
    fn composition_applies_the_inner_pose_first() {
        // A quarter turn about z, then a shift by (10, 0, 0): the point (1, 0, 0) goes to (10, 1, 0).
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let outer = Pose { position: [10.0, 0.0, 0.0], quaternion: [0.0, 0.0, h, h] };
        let inner = Pose { position: [1.0, 0.0, 0.0], quaternion: [0.0, 0.0, 0.0, 1.0] };
        let p = outer.compose(&inner).position;
        assert!((p[0] - 10.0).abs() < 1e-12 && (p[1] - 1.0).abs() < 1e-12 && p[2].abs() < 1e-12, "{p:?}");
    }
}
