//! The short description of an arm that `/v1/arms` lists and the store keeps.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// What an arm is, in short.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ArmSummary {
    /// The name it is known by.
    pub name: String,
    /// `builtin` or `registered`.
    pub source: String,
    /// `dh` or `urdf`.
    pub kind: String,
    /// Joints of the planning chain.
    pub dof: usize,
    /// Their names, base first.
    pub joint_names: Vec<String>,
    /// Links that carry collision geometry.
    pub collision_links: Vec<String>,
    /// Link pairs checked for self-collision.
    pub self_collision_pairs: usize,
}
