//! The plan result, the same document from the API and from `eyrie plan`.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::{Mode, Motion};
use crate::geometry::{Obstacle, Sphere};
use crate::math::Real;
use crate::motion::Trajectory;
use crate::optimize::Algorithm;
use crate::vocabulary::Warning;

/// A path with its quality figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PathReport {
    /// Tool points from start to goal (mm).
    pub points: Vec<[Real; 3]>,
    /// Polyline length (mm), eq. (26).
    pub length: Real,
    /// Smallest distance from the path (point mode) or any link body (arm mode) to any
    /// obstacle surface, less the clearance, and in arm mode with `self_collision` also between
    /// the checked link pairs (mm); negative means penetration; `null` when nothing is checked.
    /// In arm mode a certified lower bound over the straight joint motions between the
    /// waypoints (within 0.05 mm of the smallest value measured), never a sampled value.
    pub min_clearance: Option<Real>,
    /// True when no segment comes closer to a sphere than radius + clearance, eq. (27).
    pub collision_free: bool,
    /// Joint waypoints (rad), in arm mode and when the arm followed the path.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joints: Option<Vec<Vec<Real>>>,
}

/// Everything a plan returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct PlanResult {
    /// The optimiser that ran.
    pub algorithm: Algorithm,
    /// The seed used.
    pub seed: u64,
    /// `point` or `arm`.
    pub mode: Mode,
    /// The paper's fitness, eq. (28), of the optimiser's own best (mm): `L + collision·L`.
    pub fitness: Real,
    /// The optimiser's own best path: what Table 2 compares.
    pub optimizer_path: PathReport,
    /// The path returned to users, refined beyond the optimiser's when `refine` is on.
    pub path: PathReport,
    /// Best objective value after each iteration.
    pub convergence: Vec<Real>,
    /// Objective evaluations used.
    pub evaluations: u64,
    /// Wall-clock planning time (ms).
    pub elapsed_ms: Real,
    /// The time-parameterised joint trajectory, or `null` with the reason in `warnings`.
    pub trajectory: Option<Trajectory>,
    /// The tool path the trajectory actually follows (mm), when there is a trajectory.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tool_path: Option<Vec<[Real; 3]>>,
    /// Non-fatal findings.
    pub warnings: Vec<Warning>,
    /// The spheres the plan avoided (mm), as resolved from the scenario and the request, so
    /// that the result alone can be drawn (`/v1/jobs/{id}/plots/path.svg`).
    #[serde(default)]
    pub obstacles: Vec<Sphere>,
    /// The jerk limit per joint the trajectory was timed under (rad/s³, after
    /// `acceleration_scaling`), when it is jerk-limited.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jerk_limit: Option<Vec<Real>>,
    /// Objective evaluations the point-path refinement spent on top of `evaluations`
    /// (candidate scoring, coarse and fine gradient stages); 0 in arm mode, whose shortcutting
    /// uses certificate checks, and without `refine`.
    #[serde(default)]
    pub refine_evaluations: u64,
    /// The other obstacles (boxes, cylinders, capsules, convex shapes, meshes; mm), in request
    /// order after `obstacles` and the planning scene, for the figure. Absent when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shapes: Vec<Obstacle>,
    /// For a request with `segments`: where each segment starts and ends in the trajectory.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segments: Option<Vec<SegmentReport>>,
    /// What each planning stage did, in arm mode: `planner`, `path_length_rad` (joint-space
    /// length, the sum of per-edge Euclidean norms), and per stage (`rrt_connect`, `shortcut`,
    /// `polish`) the nodes, edges certified, evaluations, lengths (rad) and times (ms).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Object)]
    pub details: Option<serde_json::Value>,
}

/// Where one segment of a sequence lies in the trajectory. A blended segment overlaps the
/// next: the next starts (`start_time`) before this one ends (`end_time`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SegmentReport {
    /// Index in `segments`.
    pub index: usize,
    /// `ptp` or `lin`.
    pub motion: Motion,
    /// Time (s) the segment's motion starts, a whole number of `dt`.
    pub start_time: Real,
    /// Time (s) the segment's motion ends (the goal is reached, or the blend is over).
    pub end_time: Real,
    /// Index of the trajectory sample at `start_time`.
    pub start_sample: usize,
    /// Index of the trajectory sample at `end_time`.
    pub end_sample: usize,
    /// The blend radius asked for (mm).
    pub blend_radius: Real,
    /// True when the motion passes this segment's goal without stopping (blend from
    /// `blend_start_time` to `end_time`); false when it stops exactly at the goal.
    pub blended: bool,
    /// Time (s) the blend into the next segment starts, when `blended`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blend_start_time: Option<Real>,
    /// Closest the tool comes to the goal's position (mm) during the blend, when `blended`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blend_distance: Option<Real>,
    /// The goal's joints (rad), as resolved (IK for a pose).
    pub goal_joints: Vec<Real>,
}
