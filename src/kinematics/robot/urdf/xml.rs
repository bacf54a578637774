//! Reading URDF elements: numbers, triples, `<origin>` frames and `<geometry>` shapes, in mm.

use roxmltree::Node;

use super::tree::{MAX_MESH_SCALE, MIN_MESH_SCALE, UrdfGeometry};
use crate::kinematics::KinematicsError;
use crate::kinematics::robot::frame::Frame;
use crate::math::{Mat3, Real, Vec3};

/// Millimetres per metre.
const MM: Real = 1000.0;

pub(super) fn err(message: impl Into<String>) -> KinematicsError {
    KinematicsError::field("arm.urdf", message)
}

/// Rotation of URDF roll-pitch-yaw (rad): `Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rpy_rotation(roll: Real, pitch: Real, yaw: Real) -> Mat3 {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    Mat3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

pub(super) fn triple(text: &str, what: &str) -> Result<[Real; 3], KinematicsError> {
    let v: Vec<Real> = text
        .split_whitespace()
        .map(|t| t.parse::<Real>().map_err(|_| err(format!("{what}: \"{t}\" is not a number"))))
        .collect::<Result<_, _>>()?;
    match <[Real; 3]>::try_from(v) {
        Ok(a) if a.iter().all(|x| x.is_finite() && x.abs() <= 1e4) => Ok(a),
        Ok(_) => Err(err(format!("{what}: values must be finite and within ±1e4"))),
        Err(v) => Err(err(format!("{what}: needs 3 numbers, got {}", v.len()))),
    }
}

pub(super) fn number(node: Node<'_, '_>, attr: &str, what: &str) -> Result<Real, KinematicsError> {
    let text = node.attribute(attr).ok_or_else(|| err(format!("{what}: attribute \"{attr}\" is missing")))?;
    match text.trim().parse::<Real>() {
        Ok(v) if v.is_finite() && v.abs() <= 1e6 => Ok(v),
        _ => Err(err(format!("{what}: {attr}=\"{text}\" is not a finite number"))),
    }
}

fn positive_length(node: Node<'_, '_>, attr: &str, what: &str) -> Result<Real, KinematicsError> {
    let v = number(node, attr, what)?;
    if v > 0.0 && v <= 100.0 { Ok(v * MM) } else { Err(err(format!("{what}: {attr} must be in (0, 100] m, got {v}"))) }
}

pub(super) fn child<'a, 'i>(node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(tag))
}

/// `<origin xyz rpy>` as a frame in mm (identity when absent).
pub(super) fn origin(node: Node<'_, '_>, what: &str) -> Result<Frame, KinematicsError> {
    let Some(o) = child(node, "origin") else { return Ok(Frame::identity()) };
    let xyz = o.attribute("xyz").map_or(Ok([0.0; 3]), |t| triple(t, &format!("{what} origin xyz")))?;
    let rpy = o.attribute("rpy").map_or(Ok([0.0; 3]), |t| triple(t, &format!("{what} origin rpy")))?;
    Ok(Frame { rotation: rpy_rotation(rpy[0], rpy[1], rpy[2]), origin: Vec3::from(xyz) * MM })
}

pub(super) fn geometry(node: Node<'_, '_>, what: &str) -> Result<UrdfGeometry, KinematicsError> {
    let g = child(node, "geometry").ok_or_else(|| err(format!("{what}: <geometry> is missing")))?;
    let shape = g.children().find(|c| c.is_element()).ok_or_else(|| err(format!("{what}: <geometry> is empty")))?;
    let what = format!("{what} <{}>", shape.tag_name().name());
    match shape.tag_name().name() {
        "sphere" => Ok(UrdfGeometry::Sphere { radius: positive_length(shape, "radius", &what)? }),
        "cylinder" => Ok(UrdfGeometry::Cylinder {
            radius: positive_length(shape, "radius", &what)?,
            length: positive_length(shape, "length", &what)?,
        }),
        "box" => {
            let size = triple(shape.attribute("size").unwrap_or(""), &format!("{what} size"))?;
            if size.iter().any(|&s| s <= 0.0 || s > 100.0) {
                return Err(err(format!("{what}: size must be in (0, 100] m on every axis")));
            }
            Ok(UrdfGeometry::Box { size: size.map(|s| s * MM) })
        }
        "mesh" => {
            let filename = shape.attribute("filename").ok_or_else(|| err(format!("{what}: filename is missing")))?;
            let scale = shape.attribute("scale").map_or(Ok([1.0; 3]), |t| triple(t, &format!("{what} scale")))?;
            if let Some(s) = scale.iter().find(|s| !(MIN_MESH_SCALE..=MAX_MESH_SCALE).contains(&s.abs())) {
                return Err(err(format!(
                    "{what} (\"{filename}\"): scale {s} is outside ±[{MIN_MESH_SCALE}, {MAX_MESH_SCALE}] on an axis; \
                     urdfdom reads any number, but a zero scale flattens the mesh (no volume to collide with) and \
                     a scale this large makes kilometre-sized links: give the factor from the mesh's unit to metres"
                )));
            }
            Ok(UrdfGeometry::Mesh { filename: filename.to_owned(), scale })
        }
        other => Err(err(format!("{what}: unsupported geometry <{other}> (sphere, box, cylinder or mesh)"))),
    }
}
