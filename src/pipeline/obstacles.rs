//! The request's obstacles resolved: the scenario's or the request's `obstacles`, then the
//! `planning_scene`'s collision objects, validated against the limits and split into spheres
//! (the paper's fast path) and other solids.

use super::PlanError;
use crate::geometry::scene::from_planning_scene_for;
use crate::geometry::scene_robot::SceneRobot;
use crate::geometry::solids::Split;
use crate::geometry::{GeometryError, Obstacle, Solids, Sphere};
use crate::kinematics::Robot;
use crate::limits::{MAX_COORDINATE_MM, MAX_OBSTACLES, MAX_TRIANGLES};
use crate::math::Real;

impl From<GeometryError> for PlanError {
    fn from(e: GeometryError) -> Self {
        match e {
            GeometryError::InvalidField { field, message } => PlanError::InvalidRequest { field, message },
        }
    }
}

/// Every obstacle of a request, resolved and validated.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct World {
    /// The spheres, in order.
    pub spheres: Vec<Sphere>,
    /// Every other shape, and the request index of each sphere.
    pub solids: Solids,
    /// Fields of the planning scene that were accepted but not used.
    pub ignored: Vec<String>,
    /// The scene's robot part: attached objects, allowed collisions, link padding.
    pub robot: SceneRobot,
}

/// Resolves `obstacles` (named `obstacles[i]`) followed by `planning_scene`'s objects.
pub fn resolve(obstacles: &[Obstacle], planning_scene: Option<&serde_json::Value>) -> Result<World, PlanError> {
    resolve_for(obstacles, planning_scene, None)
}

/// As [`resolve`], for `robot`: the scene's world objects that the allowed-collision matrix
/// lets touch one of its links go to the scene's robot part instead of the obstacles.
pub fn resolve_for(
    obstacles: &[Obstacle],
    planning_scene: Option<&serde_json::Value>,
    robot: Option<&Robot>,
) -> Result<World, PlanError> {
    let mut all: Vec<(String, Obstacle)> =
        obstacles.iter().enumerate().map(|(i, o)| (format!("obstacles[{i}]"), o.clone())).collect();
    let (mut ignored, mut robot_part) = (Vec::new(), SceneRobot::default());
    if let Some(scene) = planning_scene {
        let is_link = |name: &str| robot.and_then(Robot::urdf_model).is_some_and(|m| m.link_index(name).is_some());
        let converted = from_planning_scene_for("planning_scene", scene, &is_link)?;
        all.extend(converted.obstacles);
        ignored = converted.ignored;
        robot_part = converted.robot;
    }
    let moved: usize = robot_part.world_objects.iter().map(|o| o.shapes.len()).sum();
    if all.len() + moved > MAX_OBSTACLES {
        return Err(PlanError::invalid(
            if obstacles.len() > MAX_OBSTACLES { "obstacles" } else { "planning_scene" },
            format!("at most {MAX_OBSTACLES} obstacles in all, got {}", all.len() + moved),
        ));
    }
    let triangles: usize = all.iter().map(|(_, o)| o.triangle_count()).sum();
    if triangles > MAX_TRIANGLES {
        return Err(PlanError::invalid(
            "obstacles",
            format!("at most {MAX_TRIANGLES} mesh triangles in all, got {triangles}"),
        ));
    }
    let split = Split::build(&all, MAX_COORDINATE_MM)?;
    Ok(World { spheres: split.spheres, solids: split.solids, ignored, robot: robot_part })
}

impl World {
    /// The first obstacle (request index, signed surface distance in mm) that point `p` is
    /// inside of, the clearance included.
    pub fn containing(&self, p: &[Real; 3], clearance: Real) -> Option<(usize, Real)> {
        sphere_containing(p, &self.spheres, clearance).map(|(i, d)| (self.solids.sphere_index(i), d)).or_else(|| {
            self.solids.all().iter().find_map(|s| {
                let d = s.point_signed_distance(p);
                (d < clearance).then_some((s.index, d))
            })
        })
    }
}

/// The first sphere (index, surface distance in mm) that point `p` is inside of, the
/// clearance included.
pub fn sphere_containing(p: &[Real; 3], obstacles: &[Sphere], clearance: Real) -> Option<(usize, Real)> {
    obstacles.iter().enumerate().find_map(|(i, s)| {
        let d = (0..3).map(|k| (p[k] - s.center[k]).powi(2)).sum::<Real>().sqrt() - s.radius;
        (d < clearance).then_some((i, d))
    })
}
