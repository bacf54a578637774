//! A MoveIt `PlanningScene` message as JSON (as a scene YAML file converts): its
//! `world.collision_objects` become obstacles. Boxes, spheres and cylinders from `primitives` +
//! `primitive_poses`, meshes from `meshes` + `mesh_poses`, each relative to the object's
//! optional `pose`. Metres in, mm out. Fields Eyrie does not use are listed, not refused.

use serde_json::Value;

use super::scene_values::{array, invalid, mesh, pose, poses, primitive};
use super::{GeometryError, Obstacle, Pose};

/// The obstacles of a scene and the fields it carried that Eyrie does not use.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SceneObstacles {
    /// One obstacle per primitive or mesh, with the field path it came from.
    pub obstacles: Vec<(String, Obstacle)>,
    /// JSON paths of the fields that were accepted but not used.
    pub ignored: Vec<String>,
    /// The robot's part: attached objects, allowed collisions, link padding.
    pub robot: super::scene_robot::SceneRobot,
}

/// Longest MoveIt object `id` (characters): with a part's suffix it stays within
/// [`super::obstacle::MAX_OBSTACLE_ID`].
pub const MAX_SCENE_ID: usize = super::obstacle::MAX_OBSTACLE_ID - 32;

/// Converts `scene` (the request's `planning_scene`, reported as field `field`) for a robot
/// without link names (a D-H arm, or no robot): every world object is an obstacle.
pub fn from_planning_scene(field: &str, scene: &Value) -> Result<SceneObstacles, GeometryError> {
    from_planning_scene_for(field, scene, &|_| false)
}

/// Converts `scene` for a robot whose links `is_link` names: a world object that the
/// allowed-collision matrix lets touch a link (or an attached object) becomes one of
/// [`super::scene_robot::SceneRobot::world_objects`], checked against the robot's other links
/// only; every other world object is an obstacle.
pub fn from_planning_scene_for(
    field: &str,
    scene: &Value,
    is_link: &dyn Fn(&str) -> bool,
) -> Result<SceneObstacles, GeometryError> {
    let top = scene.as_object().ok_or_else(|| invalid(field, "must be a MoveIt PlanningScene object"))?;
    let mut out = SceneObstacles::default();
    const READ: [&str; 4] = ["world", "robot_state", "allowed_collision_matrix", "link_padding"];
    for key in top.keys().filter(|k| !READ.contains(&k.as_str())) {
        out.ignored.push(format!("{field}.{key}"));
    }
    out.robot = super::scene_robot::scene_robot(field, scene, &mut out.ignored)?;
    let Some(world) = top.get("world") else { return Ok(out) };
    let world = world.as_object().ok_or_else(|| invalid(&format!("{field}.world"), "must be an object"))?;
    for key in world.keys().filter(|k| k.as_str() != "collision_objects") {
        out.ignored.push(format!("{field}.world.{key}"));
    }
    let objects = array(&format!("{field}.world.collision_objects"), world.get("collision_objects"))?;
    for (i, object) in objects.iter().enumerate() {
        let of = format!("{field}.world.collision_objects[{i}]");
        let o = object.as_object().ok_or_else(|| invalid(&of, "must be a CollisionObject"))?;
        const USED: [&str; 6] = ["id", "pose", "primitives", "primitive_poses", "meshes", "mesh_poses"];
        for key in o.keys().filter(|k| !USED.contains(&k.as_str())) {
            out.ignored.push(format!("{of}.{key}"));
        }
        let id = o.get("id").and_then(Value::as_str).unwrap_or_default().to_owned();
        if id.chars().count() > MAX_SCENE_ID {
            return Err(invalid(&format!("{of}.id"), format!("must be at most {MAX_SCENE_ID} characters")));
        }
        if !id.is_empty() && out.robot.allowed_always.contains(&id) {
            // Allowed to touch everything: MoveIt never checks it.
            continue;
        }
        // A carried part is on the robot's side when it hangs on one of its links (a D-H arm has
        // none: its matrix is not read, and every world object stays an obstacle).
        let robot_side =
            |name: &str| is_link(name) || out.robot.attached.iter().any(|a| a.id == name && is_link(&a.link));
        // A link (or carried part) allowed to touch everything touches this object too.
        let always = out.robot.allowed_always.iter().any(|n| robot_side(n));
        let touches_robot = always
            || !id.is_empty()
                && out.robot.allowed.iter().any(|(a, b)| (*a == id && robot_side(b)) || (*b == id && robot_side(a)));
        // An unnamed object is named by its place in the scene.
        let id = if id.is_empty() && touches_robot { of.clone() } else { id };
        let base = o.get("pose").map_or(Ok(Pose::default()), |p| pose(&format!("{of}.pose"), p))?;
        let prims = array(&format!("{of}.primitives"), o.get("primitives"))?;
        let prim_poses = poses(&format!("{of}.primitive_poses"), o.get("primitive_poses"), prims.len())?;
        let meshes = array(&format!("{of}.meshes"), o.get("meshes"))?;
        let mesh_poses = poses(&format!("{of}.mesh_poses"), o.get("mesh_poses"), meshes.len())?;
        let first = out.obstacles.len();
        let single = prims.len() + meshes.len() == 1;
        let name = |what: &str, k: usize| if single { id.clone() } else { format!("{id}/{what}[{k}]") };
        for (k, (p, at)) in prims.iter().zip(&prim_poses).enumerate() {
            let f = format!("{of}.primitives[{k}]");
            let mut obstacle = primitive(&f, p, base.compose(at))?;
            obstacle.id = Some(name("primitives", k));
            out.obstacles.push((f, obstacle));
        }
        for (k, (m, at)) in meshes.iter().zip(&mesh_poses).enumerate() {
            let f = format!("{of}.meshes[{k}]");
            let mut obstacle = mesh(&f, m, base.compose(at))?;
            obstacle.id = Some(name("meshes", k));
            out.obstacles.push((f, obstacle));
        }
        if touches_robot {
            let shapes = out.obstacles.drain(first..).map(|(_, o)| o).collect();
            out.robot.world_objects.push(super::scene_robot::WorldObject { id, shapes, field: of });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn primitive_poses_are_relative_to_the_object_pose_and_metres_become_mm() {
        let scene = json!({"name": "", "robot_state": {}, "world": {"collision_objects": [{
            "id": "Can", "pose": {"position": [0.1, 0.0, 0.0], "orientation": [0, 0, 0, 1]},
            "primitives": [{"type": "cylinder", "dimensions": [0.12, 0.03]}],
            "primitive_poses": [{"position": [0.85, 0, 0.8], "orientation": [0, 0, 0, 1]}]}]}});
        let out = from_planning_scene("planning_scene", &scene).unwrap();
        assert_eq!(out.ignored, vec!["planning_scene.name"]);
        let (_, o) = &out.obstacles[0];
        assert_eq!(o.id.as_deref(), Some("Can"));
        assert_eq!((o.length, o.radius), (Some(120.0), Some(30.0)));
        let p = o.pose.unwrap().position;
        assert!((p[0] - 950.0).abs() < 1e-9 && p[1].abs() < 1e-12 && (p[2] - 800.0).abs() < 1e-9, "{p:?}");
    }

    #[test]
    fn a_cone_is_refused_naming_the_primitive() {
        let scene = json!({"world": {"collision_objects": [{"id": "c",
            "primitives": [{"type": "cone", "dimensions": [0.1, 0.1]}], "primitive_poses": [{}]}]}});
        let err = from_planning_scene("planning_scene", &scene).unwrap_err();
        assert_eq!(
            err.to_string().split(':').next(),
            Some("planning_scene.world.collision_objects[0].primitives[0].type")
        );
    }
}
