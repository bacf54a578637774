//! A spherical obstacle.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::math::{Point3, Real};

/// A sphere obstacle: centre (mm) and radius (mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"center": [-25.0, 330.0, 465.0], "radius": 100.0}))]
pub struct Sphere {
    /// Centre (mm).
    pub center: [Real; 3],
    /// Radius (mm), positive.
    pub radius: Real,
}

impl Sphere {
    /// The centre as a point.
    pub fn center_point(&self) -> Point3 {
        Point3::from(self.center)
    }
}
