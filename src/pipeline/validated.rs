//! A plan request after validation: everything resolved and checked, the only form the
//! pipeline's later stages read.

use super::{Bounds, Endpoint, Mode};
use crate::geometry::{Solids, Sphere};
use crate::kinematics::Robot;
use crate::math::Real;

/// A request after validation: everything resolved and checked.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Validated {
    /// The mode to plan in.
    pub mode: Mode,
    /// The robot, resolved once: the paper's arm when the request has none (with a built-in
    /// scenario's capsule radius), with the request's `limits` and the scene's robot part.
    pub robot: Robot,
    /// The endpoints as given (after the scenario's defaults).
    pub start: Endpoint,
    /// See `start`.
    pub goal: Endpoint,
    /// Tool position of the start (mm): the position, or FK of the joints.
    pub start_point: [Real; 3],
    /// Tool position of the goal (mm).
    pub goal_point: [Real; 3],
    /// The spheres.
    pub obstacles: Vec<Sphere>,
    /// The search box, when the request sets one.
    pub bounds: Option<Bounds>,
    /// Every non-sphere obstacle (request order: `obstacles`, then the planning scene's).
    pub solids: Solids,
    /// Fields of `planning_scene` that were accepted but not used.
    pub scene_ignored: Vec<String>,
}
