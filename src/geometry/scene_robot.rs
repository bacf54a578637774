//! The robot's part of a MoveIt `PlanningScene` (JSON, metres in, mm out):
//! `robot_state.attached_collision_objects` (carried parts, posed in the frame of the link they
//! hang on), the `allowed_collision_matrix` (pairs of links, carried parts or world objects
//! that may touch) and `link_padding` (each link's shapes grown by a distance).

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::scene_values::{array, invalid, mesh, number, pose, poses, primitive};
use super::{GeometryError, Obstacle, Pose};
use crate::math::Real;

/// Most attached objects in one scene.
pub const MAX_ATTACHED_OBJECTS: usize = 16;
/// Most shapes of one attached object.
pub const MAX_ATTACHED_SHAPES: usize = 16;
/// Most names in the allowed-collision matrix.
pub const MAX_ACM_NAMES: usize = 1024;
/// Most joints in `robot_state.joint_state`.
pub const MAX_JOINT_STATE_NAMES: usize = 512;
/// Largest link padding (mm).
pub const MAX_LINK_PADDING_MM: Real = 1000.0;

/// A part attached to a link: it moves with the link, is checked against the world and the
/// robot except its link and `touch_links`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AttachedObject {
    /// The object's id (its name in contacts and in the matrix).
    pub id: String,
    /// The link it is attached to.
    pub link: String,
    /// Links it may touch (besides its own).
    pub touch_links: Vec<String>,
    /// Its shapes, posed in the link frame (mm).
    pub shapes: Vec<Obstacle>,
    /// Its JSON path, for errors.
    pub field: String,
}

/// A world object that the allowed-collision matrix lets touch some robot link: checked against
/// every other link as a body fixed in the world (not with the world's obstacles).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldObject {
    /// The object's id (its name in the matrix and in contacts).
    pub id: String,
    /// Its shapes, posed in the world (mm).
    pub shapes: Vec<Obstacle>,
    /// Its JSON path, for errors.
    pub field: String,
}

/// What the scene says about the robot.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SceneRobot {
    /// Carried parts.
    pub attached: Vec<AttachedObject>,
    /// Name pairs allowed to touch (links, attached ids, world ids), each once, sorted.
    pub allowed: Vec<(String, String)>,
    /// Names allowed to touch everything (`default_entry_values` true).
    pub allowed_always: Vec<String>,
    /// Padding per link (mm).
    pub padding: Vec<(String, Real)>,
    /// `robot_state.joint_state` as `(joint name, position in rad or m)`, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joint_values: Vec<(String, Real)>,
    /// World objects allowed to touch some robot link (moved here from the obstacles).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub world_objects: Vec<WorldObject>,
}

impl SceneRobot {
    /// True when the scene changes nothing about the robot.
    pub fn is_empty(&self) -> bool {
        self.attached.is_empty()
            && self.allowed.is_empty()
            && self.allowed_always.is_empty()
            && self.padding.is_empty()
            && self.joint_values.is_empty()
            && self.world_objects.is_empty()
    }

    /// True when `a` and `b` may touch.
    pub fn allows(&self, a: &str, b: &str) -> bool {
        let (x, y) = if a <= b { (a, b) } else { (b, a) };
        self.allowed_always.iter().any(|n| n == a || n == b)
            || self.allowed.binary_search_by(|(p, q)| (p.as_str(), q.as_str()).cmp(&(x, y))).is_ok()
    }
}

fn string(field: &str, v: Option<&Value>) -> Result<String, GeometryError> {
    match v {
        Some(Value::String(s)) => Ok(s.clone()),
        None | Some(Value::Null) => Ok(String::new()),
        Some(_) => Err(invalid(field, "must be a string")),
    }
}

fn strings(field: &str, v: Option<&Value>) -> Result<Vec<String>, GeometryError> {
    array(field, v)?.iter().enumerate().map(|(k, s)| string(&format!("{field}[{k}]"), Some(s))).collect()
}

fn boolean(field: &str, v: &Value) -> Result<bool, GeometryError> {
    v.as_bool().ok_or_else(|| invalid(field, format!("must be true or false, got {v}")))
}

/// One attached object (`robot_state.attached_collision_objects[i]`).
fn attached(field: &str, v: &Value) -> Result<AttachedObject, GeometryError> {
    let link = string(&format!("{field}.link_name"), v.get("link_name"))?;
    if link.is_empty() {
        return Err(invalid(&format!("{field}.link_name"), "is required: the link the object hangs on"));
    }
    let of = format!("{field}.object");
    let o = v.get("object").and_then(Value::as_object).ok_or_else(|| invalid(&of, "is required: a CollisionObject"))?;
    let frame = o.get("header").map(|h| string(&format!("{of}.header.frame_id"), h.get("frame_id"))).transpose()?;
    if let Some(frame) = frame.filter(|f| !f.is_empty() && *f != link) {
        return Err(invalid(
            &format!("{of}.header.frame_id"),
            format!(
                "is \"{frame}\"; an attached object is read in the frame of its link (\"{link}\"): give its poses \
                 there and leave frame_id empty or \"{link}\""
            ),
        ));
    }
    if let Some(op) = o.get("operation").and_then(Value::as_u64).filter(|&op| op != 0) {
        return Err(invalid(&format!("{of}.operation"), format!("is {op}; only ADD (0) is read")));
    }
    let id = string(&format!("{of}.id"), o.get("id"))?;
    if id.is_empty() {
        return Err(invalid(&format!("{of}.id"), "is required: the object's name"));
    }
    let base = o.get("pose").map_or(Ok(Pose::default()), |p| pose(&format!("{of}.pose"), p))?;
    let prims = array(&format!("{of}.primitives"), o.get("primitives"))?;
    let prim_poses = poses(&format!("{of}.primitive_poses"), o.get("primitive_poses"), prims.len())?;
    let meshes = array(&format!("{of}.meshes"), o.get("meshes"))?;
    let mesh_poses = poses(&format!("{of}.mesh_poses"), o.get("mesh_poses"), meshes.len())?;
    if prims.len() + meshes.len() > MAX_ATTACHED_SHAPES {
        return Err(invalid(&of, format!("at most {MAX_ATTACHED_SHAPES} shapes, got {}", prims.len() + meshes.len())));
    }
    if prims.is_empty() && meshes.is_empty() {
        return Err(invalid(&of, "has no shape (primitives or meshes)"));
    }
    let mut shapes = Vec::new();
    for (k, (p, at)) in prims.iter().zip(&prim_poses).enumerate() {
        shapes.push(primitive(&format!("{of}.primitives[{k}]"), p, base.compose(at))?);
    }
    for (k, (m, at)) in meshes.iter().zip(&mesh_poses).enumerate() {
        shapes.push(mesh(&format!("{of}.meshes[{k}]"), m, base.compose(at))?);
    }
    let touch_links = strings(&format!("{field}.touch_links"), v.get("touch_links"))?;
    Ok(AttachedObject { id, link, touch_links, shapes, field: field.to_owned() })
}

/// A row of `entry_values`: `[true, ...]` (scene YAML) or `{enabled: [...]}` (the message).
fn row<'a>(field: &str, v: &'a Value) -> Result<&'a [Value], GeometryError> {
    match v {
        Value::Array(a) => Ok(a),
        Value::Object(o) => array(&format!("{field}.enabled"), o.get("enabled")),
        _ => Err(invalid(field, "must be [true, false, ...] or {enabled: [...]}")),
    }
}

/// The allowed-collision matrix (`allowed_collision_matrix`), as allowed pairs.
fn matrix(field: &str, v: &Value, out: &mut SceneRobot) -> Result<(), GeometryError> {
    let names = strings(&format!("{field}.entry_names"), v.get("entry_names"))?;
    if names.len() > MAX_ACM_NAMES {
        return Err(invalid(&format!("{field}.entry_names"), format!("at most {MAX_ACM_NAMES} names")));
    }
    let rows = array(&format!("{field}.entry_values"), v.get("entry_values"))?;
    if rows.len() != names.len() {
        return Err(invalid(
            &format!("{field}.entry_values"),
            format!("needs one row per name: {} names, {} rows", names.len(), rows.len()),
        ));
    }
    for (i, r) in rows.iter().enumerate() {
        let rf = format!("{field}.entry_values[{i}]");
        let values = row(&rf, r)?;
        if values.len() != names.len() {
            return Err(invalid(&rf, format!("needs one value per name ({}), got {}", names.len(), values.len())));
        }
        for (j, value) in values.iter().enumerate() {
            if boolean(&format!("{rf}[{j}]"), value)? && i != j {
                let (a, b) = (&names[i], &names[j]);
                out.allowed.push(if a <= b { (a.clone(), b.clone()) } else { (b.clone(), a.clone()) });
            }
        }
    }
    let defaults = strings(&format!("{field}.default_entry_names"), v.get("default_entry_names"))?;
    let values = array(&format!("{field}.default_entry_values"), v.get("default_entry_values"))?;
    if values.len() != defaults.len() {
        return Err(invalid(
            &format!("{field}.default_entry_values"),
            format!("needs one value per default entry name: {} names, {} values", defaults.len(), values.len()),
        ));
    }
    for (k, (name, value)) in defaults.iter().zip(values).enumerate() {
        if boolean(&format!("{field}.default_entry_values[{k}]"), value)? {
            out.allowed_always.push(name.clone());
        }
    }
    out.allowed.sort();
    out.allowed.dedup();
    Ok(())
}

/// `robot_state.joint_state`: `name` and `position` (rad, or m for prismatic joints), one
/// position per name; `velocity`, `effort` and `header` are not used.
fn joint_state(field: &str, v: Option<&Value>) -> Result<Vec<(String, Real)>, GeometryError> {
    let Some(state) = v.filter(|s| !s.is_null()) else { return Ok(Vec::new()) };
    let names = strings(&format!("{field}.name"), state.get("name"))?;
    if names.len() > MAX_JOINT_STATE_NAMES {
        return Err(invalid(&format!("{field}.name"), format!("at most {MAX_JOINT_STATE_NAMES} joints")));
    }
    let positions = array(&format!("{field}.position"), state.get("position"))?;
    if positions.len() != names.len() {
        return Err(invalid(
            &format!("{field}.position"),
            format!("needs one position per name: {} names, {} positions", names.len(), positions.len()),
        ));
    }
    let mut out: Vec<(String, Real)> = Vec::with_capacity(names.len());
    for (k, (name, p)) in names.into_iter().zip(positions).enumerate() {
        let value = number(&format!("{field}.position[{k}]"), p)?;
        if out.iter().any(|(n, _)| *n == name) {
            return Err(invalid(&format!("{field}.name[{k}]"), format!("joint \"{name}\" is named twice")));
        }
        out.push((name, value));
    }
    Ok(out)
}

/// `link_padding`: `[{link_name, padding}]` (metres).
fn padding(field: &str, v: Option<&Value>) -> Result<Vec<(String, Real)>, GeometryError> {
    let mut out = Vec::new();
    for (k, p) in array(field, v)?.iter().enumerate() {
        let f = format!("{field}[{k}]");
        let link = string(&format!("{f}.link_name"), p.get("link_name"))?;
        let pad = p.get("padding").map_or(Ok(0.0), |x| number(&format!("{f}.padding"), x))? * 1000.0;
        if !(0.0..=MAX_LINK_PADDING_MM).contains(&pad) {
            return Err(invalid(&format!("{f}.padding"), format!("must be 0 to {} m", MAX_LINK_PADDING_MM / 1000.0)));
        }
        if pad > 0.0 {
            out.push((link, pad));
        }
    }
    Ok(out)
}

/// Reads the robot's part of `scene` (reported as `field`); `ignored` gets the robot-state
/// fields that are not read.
pub fn scene_robot(field: &str, scene: &Value, ignored: &mut Vec<String>) -> Result<SceneRobot, GeometryError> {
    let mut out = SceneRobot::default();
    let Some(top) = scene.as_object() else { return Ok(out) };
    if let Some(state) = top.get("robot_state").filter(|s| !s.is_null()) {
        let sf = format!("{field}.robot_state");
        let s = state.as_object().ok_or_else(|| invalid(&sf, "must be a RobotState object"))?;
        for key in s.keys().filter(|k| k.as_str() != "attached_collision_objects") {
            // A joint state with names is read; an empty one carries nothing.
            if key == "joint_state" && s.get(key).and_then(|j| j.get("name")).is_some_and(|n| !n.is_null()) {
                continue;
            }
            ignored.push(format!("{sf}.{key}"));
        }
        out.joint_values = joint_state(&format!("{sf}.joint_state"), s.get("joint_state"))?;
        let list = array(&format!("{sf}.attached_collision_objects"), s.get("attached_collision_objects"))?;
        if list.len() > MAX_ATTACHED_OBJECTS {
            return Err(invalid(
                &format!("{sf}.attached_collision_objects"),
                format!("at most {MAX_ATTACHED_OBJECTS} objects"),
            ));
        }
        for (i, a) in list.iter().enumerate() {
            out.attached.push(attached(&format!("{sf}.attached_collision_objects[{i}]"), a)?);
        }
    }
    if let Some(acm) = top.get("allowed_collision_matrix").filter(|m| !m.is_null()) {
        matrix(&format!("{field}.allowed_collision_matrix"), acm, &mut out)?;
    }
    out.padding = padding(&format!("{field}.link_padding"), top.get("link_padding"))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn an_attached_box_and_the_matrix_are_read_in_mm_and_as_pairs() {
        let scene = json!({
            "robot_state": {"joint_state": {}, "attached_collision_objects": [{"link_name": "tool0",
                "touch_links": ["wrist_3_link"], "object": {"id": "part", "header": {"frame_id": "tool0"},
                "primitives": [{"type": "box", "dimensions": [0.1, 0.2, 0.3]}],
                "primitive_poses": [{"position": [0, 0, 0.15]}]}}]},
            "allowed_collision_matrix": {"entry_names": ["a", "b", "c"],
                "entry_values": [[false, true, false], {"enabled": [true, false, false]}, [false, false, false]],
                "default_entry_names": ["c"], "default_entry_values": [true]},
            "link_padding": [{"link_name": "a", "padding": 0.01}]});
        let mut ignored = Vec::new();
        let r = scene_robot("planning_scene", &scene, &mut ignored).unwrap();
        assert_eq!(ignored, vec!["planning_scene.robot_state.joint_state"]);
        let part = &r.attached[0];
        assert_eq!((part.id.as_str(), part.link.as_str()), ("part", "tool0"));
        assert_eq!(part.shapes[0].size, Some([100.0, 200.0, 300.0]));
        assert!((part.shapes[0].pose.unwrap().position[2] - 150.0).abs() < 1e-9);
        assert_eq!(r.allowed, vec![("a".to_owned(), "b".to_owned())]);
        assert!(r.allows("b", "a") && r.allows("c", "x") && !r.allows("a", "x"));
        assert_eq!(r.padding, vec![("a".to_owned(), 10.0)]);
    }

    #[test]
    fn an_attached_object_in_another_frame_is_refused_naming_the_field() {
        let scene = json!({"robot_state": {"attached_collision_objects": [{"link_name": "tool0",
            "object": {"id": "p", "header": {"frame_id": "world"}, "primitives": [{"type": "sphere", "dimensions": [0.1]}],
            "primitive_poses": [{}]}}]}});
        let err = scene_robot("planning_scene", &scene, &mut Vec::new()).unwrap_err().to_string();
        assert!(
            err.starts_with("planning_scene.robot_state.attached_collision_objects[0].object.header.frame_id"),
            "{err}"
        );
    }
}
