//! The plan request, as the API and `eyrie plan` take it. All lengths mm, angles rad, times s.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::JointRateLimits;
use crate::geometry::Obstacle;
use crate::kinematics::ArmInput;
use crate::math::Real;
use crate::optimize::Algorithm;
use crate::vocabulary::{Endpoint, Mode};

/// How the tool moves from start to goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Motion {
    /// Point to point: the planner's path, timed in joint space (today's behaviour).
    #[default]
    Ptp,
    /// Straight tool line from the start pose to the goal pose, orientation by slerp.
    Lin,
}

/// What the answer carries of the trajectory. The plan, its verification and a job's exports
/// always use every sample; this only shapes the answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum TrajectoryForm {
    /// Every sample, `dt` apart (the default).
    #[default]
    Samples,
    /// The samples nearest the joint path's waypoints, the first and last sample, and each
    /// segment's start and end: the same values as in `samples` at those instants.
    Waypoints,
    /// No trajectory and no tool path; the path, the convergence curve and the timing stay.
    None,
}

impl TrajectoryForm {
    /// True for the default, [`TrajectoryForm::Samples`].
    pub fn is_samples(&self) -> bool {
        *self == Self::Samples
    }
}

/// An axis-aligned search box for the waypoints (mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lower corner (mm).
    pub min: [Real; 3],
    /// Upper corner (mm).
    pub max: [Real; 3],
}

/// One planning request. Every field but the endpoints has a default; a `scenario` supplies the
/// endpoints and obstacles, and explicit fields override it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"scenario": "paper/four", "algorithm": "igeo", "seed": 7}))]
pub struct PlanRequest {
    /// The arm: a D-H arm, a URDF robot, or a name (`paper`, `ur5`, `ur5e`, `ur10e`, or one
    /// registered with `PUT /v1/arms/{name}`); the paper's Table 1 arm when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<ArmInput>,
    /// A built-in preset, `paper/<name>` or `arm/<name>`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario: Option<String>,
    /// Start (overrides the scenario's).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::vocabulary::endpoint_or_name"
    )]
    pub start: Option<Endpoint>,
    /// Goal (overrides the scenario's).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::vocabulary::endpoint_or_name"
    )]
    pub goal: Option<Endpoint>,
    /// Obstacles (override the scenario's): spheres `{center, radius}` or any `shape`; at most
    /// 1,000 with `planning_scene`'s, and 100,000 mesh triangles in all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacles: Option<Vec<Obstacle>>,
    /// `point` (default) or `arm`; a scenario from `arm/` defaults to `arm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<Mode>,
    /// The optimiser, `igeo` by default.
    #[serde(default)]
    pub algorithm: Algorithm,
    /// Population size, default 50, at most 10,000.
    #[serde(default = "default_population")]
    pub population: usize,
    /// Iterations, default 200, at most 100,000.
    #[serde(default = "default_iterations")]
    pub iterations: usize,
    /// Interpolation points between start and goal, default 3, at most 64.
    #[serde(default = "default_waypoints")]
    pub waypoints: usize,
    /// RNG seed; the same request and seed give the same result bit for bit.
    #[serde(default)]
    pub seed: u64,
    /// Extra distance to keep from every sphere (mm), default 0.
    #[serde(default)]
    pub clearance: Real,
    /// Search box for the waypoints (mm); by default the box around start, goal and spheres,
    /// grown by the largest radius plus 100 mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<Bounds>,
    /// Deadline (ms). A synchronous plan gets the server's default when absent (counted from
    /// arrival); a job gets the server's maximum (counted from its start). Never above the maximum.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deadline_ms: Option<u64>,
    /// Fraction of each joint's `max_velocity` the trajectory may use, in (0, 1].
    #[serde(default = "one")]
    pub velocity_scaling: Real,
    /// Fraction of each joint's `max_acceleration` the trajectory may use, in (0, 1].
    #[serde(default = "one")]
    pub acceleration_scaling: Real,
    /// Trajectory sample period (s), default 0.01.
    #[serde(default = "default_dt")]
    pub dt: Real,
    /// Refine the optimiser's path towards the shortest collision-free path (default true).
    #[serde(default = "yes")]
    pub refine: bool,
    /// Per-joint velocity, acceleration and jerk limits overriding the arm's; a jerk limit
    /// makes the trajectory jerk-limited.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<JointRateLimits>,
    /// A MoveIt `PlanningScene` message as JSON (as a scene YAML file converts): its
    /// `world.collision_objects` (metres) become obstacles after `obstacles`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Object>)]
    pub planning_scene: Option<serde_json::Value>,
    /// Check the arm against itself (default true): every link pair except those on one rigid
    /// body, bodies joined by one joint, and the SRDF's disabled pairs.
    #[serde(default = "yes")]
    pub self_collision: bool,
    /// `ptp` (default) or `lin`: the tool on the straight line start → goal, within 0.1 mm and
    /// 0.1 mrad at every sample.
    #[serde(default)]
    pub motion: Motion,
    /// Largest tool speed (mm/s) of a `lin` motion, 1 to 10,000.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_tool_speed: Option<Real>,
    /// A sequence of goals planned as one continuous trajectory, instead of `goal` (give
    /// exactly one of the two); 1 to 64 segments, planned in arm mode.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segments: Option<Vec<Segment>>,
    /// What the answer carries of the trajectory: `samples` (default, every sample),
    /// `waypoints` (the samples at the path's waypoints and segment ends) or `none`.
    #[serde(default, skip_serializing_if = "TrajectoryForm::is_samples")]
    pub trajectory: TrajectoryForm,
}

/// One segment of a sequence: a goal, how to move there, and whether to stop at it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// The segment's goal: joints or a tool pose (a position alone keeps the previous
    /// goal's orientation).
    pub goal: Endpoint,
    /// `ptp` (arm-mode planner, collision-free) or `lin` (straight tool line); the request's
    /// `motion` when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<Motion>,
    /// Blend radius (mm, 0 to 1,000): 0 (default) stops exactly at the goal; a positive radius
    /// passes the goal without stopping, the tool within this distance of the goal's position
    /// during the blend. The last segment always stops (its radius must be 0).
    #[serde(default)]
    pub blend_radius: Real,
}

fn default_population() -> usize {
    50
}
fn default_iterations() -> usize {
    200
}
fn default_waypoints() -> usize {
    3
}
fn one() -> Real {
    1.0
}
fn default_dt() -> Real {
    0.01
}
fn yes() -> bool {
    true
}

impl Default for PlanRequest {
    fn default() -> Self {
        Self {
            arm: None,
            scenario: None,
            start: None,
            goal: None,
            obstacles: None,
            mode: None,
            algorithm: Algorithm::default(),
            population: default_population(),
            iterations: default_iterations(),
            waypoints: default_waypoints(),
            seed: 0,
            clearance: 0.0,
            bounds: None,
            deadline_ms: None,
            velocity_scaling: 1.0,
            acceleration_scaling: 1.0,
            dt: default_dt(),
            refine: true,
            limits: None,
            planning_scene: None,
            self_collision: true,
            motion: Motion::Ptp,
            max_tool_speed: None,
            segments: None,
            trajectory: TrajectoryForm::Samples,
        }
    }
}
