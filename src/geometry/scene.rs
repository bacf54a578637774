//! A MoveIt `PlanningScene` message as JSON (as a scene YAML file converts): its
//! `world.collision_objects` become obstacles. Boxes, spheres and cylinders from `primitives` +
//! `primitive_poses`, meshes from `meshes` + `mesh_poses`, each relative to the object's
//! optional `pose`. Metres in, mm out. Fields Eyrie does not use are listed, not refused.

use serde_json::Value;

use super::{GeometryError, Obstacle, Pose, ShapeKind};
use crate::math::Real;

/// Millimetres per metre.
const MM: Real = 1000.0;

/// The obstacles of a scene and the fields it carried that Eyrie does not use.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SceneObstacles {
    /// One obstacle per primitive or mesh, with the field path it came from.
    pub obstacles: Vec<(String, Obstacle)>,
    /// JSON paths of the fields that were accepted but not used.
    pub ignored: Vec<String>,
}

/// Longest MoveIt object `id` (characters): with a part's suffix it stays within
/// [`super::obstacle::MAX_OBSTACLE_ID`].
pub const MAX_SCENE_ID: usize = super::obstacle::MAX_OBSTACLE_ID - 32;

fn invalid(field: &str, message: impl Into<String>) -> GeometryError {
    GeometryError::invalid(field, message)
}

fn number(field: &str, v: &Value) -> Result<Real, GeometryError> {
    v.as_f64().ok_or_else(|| invalid(field, format!("must be a number, got {v}")))
}

/// A `[x, y, z]` array or an `{x, y, z}` object.
fn vector3(field: &str, v: &Value) -> Result<[Real; 3], GeometryError> {
    match v {
        Value::Array(a) if a.len() == 3 => Ok([
            number(&format!("{field}[0]"), &a[0])?,
            number(&format!("{field}[1]"), &a[1])?,
            number(&format!("{field}[2]"), &a[2])?,
        ]),
        Value::Object(o) => {
            let get = |k: &str| o.get(k).map_or(Ok(0.0), |x| number(&format!("{field}.{k}"), x));
            Ok([get("x")?, get("y")?, get("z")?])
        }
        _ => Err(invalid(field, "must be [x, y, z] or {x, y, z}")),
    }
}

/// A `[x, y, z, w]` array or an `{x, y, z, w}` object.
fn quaternion(field: &str, v: &Value) -> Result<[Real; 4], GeometryError> {
    match v {
        Value::Array(a) if a.len() == 4 => {
            let mut q = [0.0; 4];
            for (k, x) in a.iter().enumerate() {
                q[k] = number(&format!("{field}[{k}]"), x)?;
            }
            Ok(q)
        }
        Value::Object(o) => {
            let get = |k: &str, d: Real| o.get(k).map_or(Ok(d), |x| number(&format!("{field}.{k}"), x));
            Ok([get("x", 0.0)?, get("y", 0.0)?, get("z", 0.0)?, get("w", 1.0)?])
        }
        _ => Err(invalid(field, "must be [x, y, z, w] or {x, y, z, w}")),
    }
}

/// A `geometry_msgs/Pose` in metres, as a [`Pose`] in mm.
fn pose(field: &str, v: &Value) -> Result<Pose, GeometryError> {
    let o = v.as_object().ok_or_else(|| invalid(field, "must be {position, orientation}"))?;
    let position = o.get("position").map_or(Ok([0.0; 3]), |p| vector3(&format!("{field}.position"), p))?;
    let quaternion =
        o.get("orientation").map_or(Ok([0.0, 0.0, 0.0, 1.0]), |q| quaternion(&format!("{field}.orientation"), q))?;
    let pose = Pose { position: position.map(|c| c * MM), quaternion };
    pose.check(field, crate::limits::MAX_COORDINATE_MM)?;
    Ok(pose)
}

fn array<'a>(field: &str, v: Option<&'a Value>) -> Result<&'a [Value], GeometryError> {
    match v {
        None | Some(Value::Null) => Ok(&[]),
        Some(Value::Array(a)) => Ok(a),
        Some(_) => Err(invalid(field, "must be an array")),
    }
}

fn poses(field: &str, v: Option<&Value>, count: usize) -> Result<Vec<Pose>, GeometryError> {
    let list = array(field, v)?;
    if list.len() != count {
        return Err(invalid(field, format!("needs one pose per shape: {count} shapes, {} poses", list.len())));
    }
    list.iter().enumerate().map(|(k, p)| pose(&format!("{field}[{k}]"), p)).collect()
}

fn primitive(field: &str, v: &Value, at: Pose) -> Result<Obstacle, GeometryError> {
    let kind = match v.get("type") {
        Some(Value::String(s)) => s.to_ascii_lowercase(),
        Some(Value::Number(n)) => match n.as_u64() {
            Some(1) => "box".into(),
            Some(2) => "sphere".into(),
            Some(3) => "cylinder".into(),
            Some(4) => "cone".into(),
            _ => format!("{n}"),
        },
        _ => return Err(invalid(&format!("{field}.type"), "is required: box, sphere or cylinder")),
    };
    let dims = array(&format!("{field}.dimensions"), v.get("dimensions"))?;
    let dims: Vec<Real> = dims
        .iter()
        .enumerate()
        .map(|(k, d)| number(&format!("{field}.dimensions[{k}]"), d).map(|x| x * MM))
        .collect::<Result<_, _>>()?;
    let need = |n: usize, what: &str| {
        if dims.len() == n {
            Ok(())
        } else {
            Err(invalid(
                &format!("{field}.dimensions"),
                format!("a {kind} needs {n} dimensions ({what}), got {}", dims.len()),
            ))
        }
    };
    Ok(match kind.as_str() {
        "box" => {
            need(3, "x, y, z")?;
            Obstacle {
                shape: Some(ShapeKind::Box),
                size: Some([dims[0], dims[1], dims[2]]),
                pose: Some(at),
                ..Obstacle::default()
            }
        }
        "sphere" => {
            need(1, "radius")?;
            Obstacle { center: Some(at.position), radius: Some(dims[0]), ..Obstacle::default() }
        }
        "cylinder" => {
            need(2, "height, radius")?;
            Obstacle {
                shape: Some(ShapeKind::Cylinder),
                length: Some(dims[0]),
                radius: Some(dims[1]),
                pose: Some(at),
                ..Obstacle::default()
            }
        }
        "cone" => return Err(invalid(&format!("{field}.type"), "cones are not supported; use a cylinder or a mesh")),
        other => {
            return Err(invalid(
                &format!("{field}.type"),
                format!("unknown primitive `{other}`: box, sphere or cylinder"),
            ));
        }
    })
}

fn mesh(field: &str, v: &Value, at: Pose) -> Result<Obstacle, GeometryError> {
    let vertices = array(&format!("{field}.vertices"), v.get("vertices"))?
        .iter()
        .enumerate()
        .map(|(k, p)| vector3(&format!("{field}.vertices[{k}]"), p).map(|p| p.map(|c| c * MM)))
        .collect::<Result<Vec<_>, _>>()?;
    let triangles = array(&format!("{field}.triangles"), v.get("triangles"))?
        .iter()
        .enumerate()
        .map(|(k, t)| {
            let f = format!("{field}.triangles[{k}]");
            let idx = t.get("vertex_indices").unwrap_or(t);
            match idx.as_array() {
                Some(a) if a.len() == 3 => {
                    let mut out = [0u64; 3];
                    for (j, x) in a.iter().enumerate() {
                        out[j] = x.as_u64().ok_or_else(|| invalid(&format!("{f}[{j}]"), "must be a vertex index"))?;
                    }
                    Ok(out)
                }
                _ => Err(invalid(&f, "must be {vertex_indices: [a, b, c]} or [a, b, c]")),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Obstacle {
        shape: Some(ShapeKind::Mesh),
        vertices: Some(vertices),
        triangles: Some(triangles),
        pose: Some(at),
        ..Obstacle::default()
    })
}

/// Converts `scene` (the request's `planning_scene`, reported as field `field`).
pub fn from_planning_scene(field: &str, scene: &Value) -> Result<SceneObstacles, GeometryError> {
    let top = scene.as_object().ok_or_else(|| invalid(field, "must be a MoveIt PlanningScene object"))?;
    let mut out = SceneObstacles::default();
    for key in top.keys().filter(|k| k.as_str() != "world") {
        out.ignored.push(format!("{field}.{key}"));
    }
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
        let base = o.get("pose").map_or(Ok(Pose::default()), |p| pose(&format!("{of}.pose"), p))?;
        let prims = array(&format!("{of}.primitives"), o.get("primitives"))?;
        let prim_poses = poses(&format!("{of}.primitive_poses"), o.get("primitive_poses"), prims.len())?;
        let meshes = array(&format!("{of}.meshes"), o.get("meshes"))?;
        let mesh_poses = poses(&format!("{of}.mesh_poses"), o.get("mesh_poses"), meshes.len())?;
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
        assert_eq!(out.ignored, vec!["planning_scene.name", "planning_scene.robot_state"]);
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
