//! The scene a job's page draws, as one JSON document (`GET /v1/jobs/{id}/scene`): every
//! obstacle, the robot's collision bodies once (in their link frames), the link poses per
//! trajectory frame, the tool path, the joint profiles against the limits, the convergence
//! curve, the minimum clearance and where it occurs, and for a failed plan the endpoint with the
//! colliding pair. Lengths mm, angles rad, times s; poses `[x, y, z, qx, qy, qz, qw]`.

mod bodies;
mod build;
mod clearance;
mod joints;

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

pub use build::{SceneError, scene_of};

use crate::error_code::ErrorDetail;
use crate::geometry::Obstacle;
use crate::jobs::JobStatus;
use crate::kinematics::JointLimit;
use crate::math::Real;
use crate::pipeline::Mode;

/// Most trajectory frames a scene carries; a longer trajectory is subsampled evenly (its first
/// and last samples kept).
pub const MAX_SCENE_FRAMES: usize = 400;
/// Most tool-path points a scene carries; a longer path is subsampled evenly.
pub const MAX_TOOL_PATH_POINTS: usize = 2000;
/// Most vertices of one robot body's hull; a larger hull is replaced by the hull of an even
/// subsample of its vertices.
pub const MAX_HULL_VERTICES: usize = 512;

/// A pose: position (mm) then unit quaternion, `[x, y, z, qx, qy, qz, qw]`.
pub type Pose7 = [Real; 7];

/// The whole scene of one job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Scene {
    /// The job's id.
    pub job: String,
    /// Where the job is.
    pub status: JobStatus,
    /// `arm` or `point`.
    pub mode: Mode,
    /// Every obstacle in request order (`obstacles`, then the planning scene's objects).
    pub obstacles: Vec<SceneObstacle>,
    /// The robot's collision bodies, in arm mode.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<SceneRobot>,
    /// Trajectory samples sent (at most [`MAX_SCENE_FRAMES`]), each with the link poses.
    pub frames: Vec<SceneFrame>,
    /// Samples in the whole trajectory.
    pub trajectory_samples: usize,
    /// Tool positions along the motion (mm), at most [`MAX_TOOL_PATH_POINTS`].
    pub tool_path: Vec<[Real; 3]>,
    /// The planned path's points (mm): the tool at each waypoint (arm mode), the point path
    /// (point mode).
    pub path: Vec<[Real; 3]>,
    /// Tool position of the start (mm).
    pub start_point: [Real; 3],
    /// Tool position of the goal (mm).
    pub goal_point: [Real; 3],
    /// Joint profiles at the frames and their limits, when there is a trajectory.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joints: Option<JointSeries>,
    /// Best objective value after each optimiser iteration (mm).
    pub convergence: Vec<Real>,
    /// The closest approach along the sent frames, when anything is checked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance: Option<ClearanceMark>,
    /// For a failed job: its error and, when it names one, the endpoint with the colliding pair.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<SceneFailure>,
}

/// One obstacle: its request index, name and shape as given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SceneObstacle {
    /// Index in the request's obstacles (planning scene objects after them).
    pub index: usize,
    /// Its `id`, else `obstacles[i]`: the name errors' `details.pair` uses.
    pub name: String,
    /// The shape (a sphere has `center` and `radius` and no `shape`).
    pub obstacle: Obstacle,
    /// For a `convex` obstacle: its hull as a mesh in the obstacle's frame, so that a client
    /// need not compute one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hull: Option<BodyShape>,
}

/// The robot's links and their collision bodies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SceneRobot {
    /// A label.
    pub name: String,
    /// The links, in the order of every frame's `links`.
    pub links: Vec<SceneLink>,
}

/// One link and its bodies, fixed in the link frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SceneLink {
    /// The link's name, as errors name it.
    pub name: String,
    /// Its collision bodies.
    pub bodies: Vec<SceneBody>,
}

/// One collision body: a shape at a pose in its link's frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SceneBody {
    /// Pose in the link frame.
    pub pose: [Real; 7],
    /// The shape.
    pub shape: BodyShape,
}

/// A body's shape, in its own frame (mm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BodyShape {
    /// A ball at the origin.
    Ball {
        /// Radius (mm).
        radius: Real,
    },
    /// The segment `a`–`b` swept by `radius`.
    Capsule {
        /// Axis start (mm).
        a: [Real; 3],
        /// Axis end (mm).
        b: [Real; 3],
        /// Radius (mm).
        radius: Real,
    },
    /// A box centred on the origin.
    Cuboid {
        /// Half edge lengths along x, y, z (mm).
        half_extents: [Real; 3],
    },
    /// A cylinder along the local y axis, centred (parry's convention).
    Cylinder {
        /// Half the length (mm).
        half_height: Real,
        /// Radius (mm).
        radius: Real,
    },
    /// A triangle mesh: a convex hull (at most [`MAX_HULL_VERTICES`] vertices) or a mesh.
    Mesh {
        /// Vertices (mm).
        vertices: Vec<[Real; 3]>,
        /// Triangles, three vertex indices each.
        triangles: Vec<[u32; 3]>,
    },
}

/// One trajectory sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SceneFrame {
    /// Index of the sample in the whole trajectory.
    pub sample: usize,
    /// Time since the start (s).
    pub time: Real,
    /// Joint angles (rad).
    pub joints: Vec<Real>,
    /// Each link's world pose, in the order of `robot.links`.
    pub links: Vec<[Real; 7]>,
    /// The tool position (mm).
    pub tool: [Real; 3],
}

/// Joint profiles at the sent frames, with the limits they were timed under.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct JointSeries {
    /// Joint names.
    pub names: Vec<String>,
    /// Positions per frame (rad).
    pub position: Vec<Vec<Real>>,
    /// Velocities per frame (rad/s).
    pub velocity: Vec<Vec<Real>>,
    /// Accelerations per frame (rad/s²).
    pub acceleration: Vec<Vec<Real>>,
    /// Jerks per frame (rad/s³): the forward difference of the accelerations at full rate.
    pub jerk: Vec<Vec<Real>>,
    /// Position limits per joint (rad).
    pub position_limits: Vec<JointLimit>,
    /// Speed limit per joint (rad/s), after `velocity_scaling`.
    pub max_velocity: Vec<Real>,
    /// Acceleration limit per joint (rad/s²), after `acceleration_scaling`.
    pub max_acceleration: Vec<Real>,
    /// Jerk limit per joint (rad/s³), when the trajectory is jerk-limited.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_jerk: Option<Vec<Real>>,
    /// Largest |velocity|, |acceleration|, |jerk| per joint over every sample, not only the
    /// frames sent.
    pub peaks: JointPeaks,
}

/// Peak magnitudes per joint over the whole trajectory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct JointPeaks {
    /// rad/s.
    pub velocity: Vec<Real>,
    /// rad/s².
    pub acceleration: Vec<Real>,
    /// rad/s³.
    pub jerk: Vec<Real>,
}

/// The closest approach of the robot (or the point path) to an obstacle or itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ClearanceMark {
    /// Signed surface distance less the plan's clearance (mm; negative: penetration).
    pub distance: Real,
    /// The clearance the plan kept (mm).
    pub clearance: Real,
    /// The plan's own minimum clearance over the whole motion (mm), as the result reports it:
    /// the trajectory's `min_clearance`, else the path's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan_min_clearance: Option<Real>,
    /// Index into `frames` where it occurs (arm mode).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<usize>,
    /// Time (s) where it occurs (arm mode).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<Real>,
    /// The two bodies: a link and an obstacle's name, or two links.
    pub pair: [String; 2],
    /// `obstacle` or `self`.
    pub kind: String,
    /// Closest point on the first body (mm).
    pub point: [Real; 3],
    /// Closest point on the second body (mm).
    pub other_point: [Real; 3],
}

/// A failed job's error, and the endpoint it names.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SceneFailure {
    /// The job's error (`details.pair` names a colliding pair).
    pub error: ErrorDetail,
    /// `start` or `goal`, when the error is about one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub endpoint: Option<String>,
    /// The colliding pair from `details.pair`: a link and an obstacle's name, or two links.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pair: Option<[String; 2]>,
    /// The robot at that endpoint, when its joints resolve.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<SceneFrame>,
    /// The closest contact at that endpoint, with its points.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<ClearanceMark>,
}
