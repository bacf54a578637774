//! Readers of a MoveIt message's JSON values (numbers, vectors, quaternions, poses, arrays,
//! shape primitives and meshes), metres in, mm out; every failure names the field.

use serde_json::Value;

use super::{GeometryError, Obstacle, Pose, ShapeKind};
use crate::math::Real;

/// Millimetres per metre.
const MM: Real = 1000.0;

pub(super) fn invalid(field: &str, message: impl Into<String>) -> GeometryError {
    GeometryError::invalid(field, message)
}

pub(super) fn number(field: &str, v: &Value) -> Result<Real, GeometryError> {
    v.as_f64().ok_or_else(|| invalid(field, format!("must be a number, got {v}")))
}

/// A `[x, y, z]` array or an `{x, y, z}` object.
pub(super) fn vector3(field: &str, v: &Value) -> Result<[Real; 3], GeometryError> {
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
pub(super) fn quaternion(field: &str, v: &Value) -> Result<[Real; 4], GeometryError> {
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
pub(super) fn pose(field: &str, v: &Value) -> Result<Pose, GeometryError> {
    let o = v.as_object().ok_or_else(|| invalid(field, "must be {position, orientation}"))?;
    let position = o.get("position").map_or(Ok([0.0; 3]), |p| vector3(&format!("{field}.position"), p))?;
    let quaternion =
        o.get("orientation").map_or(Ok([0.0, 0.0, 0.0, 1.0]), |q| quaternion(&format!("{field}.orientation"), q))?;
    let pose = Pose { position: position.map(|c| c * MM), quaternion };
    pose.check(field, crate::limits::MAX_COORDINATE_MM)?;
    Ok(pose)
}

pub(super) fn array<'a>(field: &str, v: Option<&'a Value>) -> Result<&'a [Value], GeometryError> {
    match v {
        None | Some(Value::Null) => Ok(&[]),
        Some(Value::Array(a)) => Ok(a),
        Some(_) => Err(invalid(field, "must be an array")),
    }
}

pub(super) fn poses(field: &str, v: Option<&Value>, count: usize) -> Result<Vec<Pose>, GeometryError> {
    let list = array(field, v)?;
    if list.len() != count {
        return Err(invalid(field, format!("needs one pose per shape: {count} shapes, {} poses", list.len())));
    }
    list.iter().enumerate().map(|(k, p)| pose(&format!("{field}[{k}]"), p)).collect()
}

pub(super) fn primitive(field: &str, v: &Value, at: Pose) -> Result<Obstacle, GeometryError> {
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

pub(super) fn mesh(field: &str, v: &Value, at: Pose) -> Result<Obstacle, GeometryError> {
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
