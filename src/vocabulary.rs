//! The words every layer shares: what is planned (mode), a request's endpoints and a result's
//! warnings. They live low
//! so that motion can speak them without importing the pipeline above it.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use crate::math::Real;

/// What is planned: the tool point's path (the paper's problem) or the whole arm's motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Plan the tool point's polyline among the spheres, then try to follow it with the arm.
    #[default]
    Point,
    /// Plan joint-space waypoints so that every link capsule avoids the spheres.
    Arm,
}

/// A start or goal: a tool position (optionally with orientation), or a joint vector.
/// Give exactly one of `position` or `joints`; `quaternion` goes with `position`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Endpoint {
    /// Tool position (mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position: Option<[Real; 3]>,
    /// Tool orientation as a unit quaternion `[x, y, z, w]`; with `position` only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quaternion: Option<[Real; 4]>,
    /// Joint angles (rad), one per joint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joints: Option<Vec<Real>>,
    /// Preferred closed-form IK branch index (0-7, `4*shoulder + 2*wrist + elbow`) for a pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub branch: Option<u8>,
    /// A named pose of a URDF arm's SRDF (`group_state`, e.g. `"ready"`), in place of `joints`;
    /// a bare string `"start": "ready"` is the same.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub named: Option<String>,
}

/// Deserializes an optional endpoint given as an object or as the name of a named pose.
pub fn endpoint_or_name<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Endpoint>, D::Error> {
    use serde::de::Error;
    match Option::<serde_json::Value>::deserialize(d)? {
        None => Ok(None),
        Some(serde_json::Value::String(name)) => Ok(Some(Endpoint { named: Some(name), ..Endpoint::default() })),
        Some(value) => serde_path_to_error::deserialize(value)
            .map(Some)
            .map_err(|e| D::Error::custom(format!("{}: {}", e.path(), e.inner()))),
    }
}

/// A non-fatal finding, such as why no trajectory could be made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Warning {
    /// Machine-readable code, e.g. `GOAL_UNREACHABLE`.
    pub code: String,
    /// What happened, with the numbers.
    pub message: String,
    /// The numbers, machine-readable.
    #[serde(default)]
    #[schema(value_type = Object)]
    pub details: serde_json::Value,
}
