//! Tool geometry of a D-H arm: `tool_shapes` fixed to the flange (a gripper) and
//! `payload_shapes` attached to the tool frame (a payload). Each is an obstacle-like shape
//! (sphere, box, cylinder or capsule, mm, posed in its frame), validated as obstacles are and
//! turned into parry shapes for [`crate::kinematics::RobotModel::from_dh`].

use parry3d_f64::math::Pose as ParryPose;
use parry3d_f64::shape::SharedShape;

use super::frame::Frame;
use crate::geometry::obstacle::Built;
use crate::geometry::{GeometryError, Obstacle, ShapeKind};
use crate::kinematics::KinematicsError;
use crate::limits::MAX_LENGTH_MM;
use crate::math::{Mat3, Vec3};

/// Most shapes in each of `tool_shapes` and `payload_shapes`.
pub const MAX_TOOL_SHAPES: usize = 16;

/// The two lists of tool geometry, with their field names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ToolPart {
    /// `tool_shapes`: in the flange frame.
    Gripper,
    /// `payload_shapes`: in the tool frame (`tool` applied after the flange).
    Payload,
}

impl ToolPart {
    /// The field name in the arm description.
    pub fn field(self) -> &'static str {
        match self {
            ToolPart::Gripper => "tool_shapes",
            ToolPart::Payload => "payload_shapes",
        }
    }
}

fn to_kinematics(e: GeometryError) -> KinematicsError {
    let GeometryError::InvalidField { field, message } = e;
    KinematicsError::field(field, message)
}

/// Validates one list (`prefix` is the arm's JSON path, e.g. `arm`) and builds its shapes:
/// per shape, its pose in the list's frame (mm) and the parry shape.
pub fn build(prefix: &str, part: ToolPart, shapes: &[Obstacle]) -> Result<Vec<(Frame, SharedShape)>, KinematicsError> {
    let list = format!("{prefix}.{}", part.field());
    if shapes.len() > MAX_TOOL_SHAPES {
        return Err(KinematicsError::field(list, format!("at most {MAX_TOOL_SHAPES} shapes, got {}", shapes.len())));
    }
    let mut out = Vec::with_capacity(shapes.len());
    for (i, o) in shapes.iter().enumerate() {
        let field = format!("{list}[{i}]");
        if matches!(o.kind(), ShapeKind::Convex | ShapeKind::Mesh) {
            return Err(KinematicsError::field(
                format!("{field}.shape"),
                "a tool shape is a sphere, box, cylinder or capsule",
            ));
        }
        out.push(match o.build(&field, i, MAX_LENGTH_MM).map_err(to_kinematics)? {
            Built::Sphere(s) => {
                (Frame { rotation: Mat3::identity(), origin: Vec3::from(s.center) }, SharedShape::ball(s.radius))
            }
            Built::Solid(solid) => {
                let (shape, pose) = solid.shared_shape();
                (parry_frame(&pose), shape)
            }
        });
    }
    Ok(out)
}

/// A parry pose as a [`Frame`] (mm).
pub(super) fn parry_frame(p: &ParryPose) -> Frame {
    let m = parry3d_f64::math::Matrix::from_quat(p.rotation);
    let rotation = Mat3::from_fn(|r, c| m.col(c)[r]);
    let t = p.translation;
    Frame { rotation, origin: Vec3::new(t.x, t.y, t.z) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::robot::model::frame_pose;

    #[test]
    fn parry_frame_inverts_frame_pose() {
        let p = ParryPose::from_parts(
            parry3d_f64::math::Vector::new(1.0, -2.0, 3.0),
            parry3d_f64::math::Rot3::from_xyzw(0.1, 0.2, 0.3, 0.9).normalize(),
        );
        let back = frame_pose(&parry_frame(&p));
        assert!((back.translation - p.translation).length() < 1e-12);
        assert!(back.rotation.angle_between(p.rotation) < 1e-9);
    }
}
