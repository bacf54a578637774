//! An obstacle as a request gives it: an optional `id` and a `shape`; without `shape` it is the
//! paper's sphere `{center, radius}`. Lengths mm. [`Obstacle::build`] validates it.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::solid::{Solid, SolidKind};
use super::{GeometryError, Pose, Sphere, mesh};
use crate::math::Real;

/// The shape of an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    /// `{center, radius}`: a ball.
    Sphere,
    /// `{size: [x, y, z], pose}`: a box centred on its pose.
    Box,
    /// `{radius, length, pose}`: axis along the local z, centred (MoveIt's convention).
    Cylinder,
    /// `{radius, length, pose}`: the segment of `length` along the local z, centred, swept by `radius`.
    Capsule,
    /// `{vertices, pose}`: the convex hull of the points.
    Convex,
    /// `{vertices, triangles, pose}`: a closed, consistently oriented triangle mesh, solid inside.
    Mesh,
}

/// One obstacle. Give the fields of its `shape` only (lengths mm, a `pose` is identity when
/// left out). Without `shape` it is a sphere `{center, radius}`, as in the paper.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!({"id": "table", "shape": "box", "size": [800.0, 600.0, 40.0],
    "pose": {"position": [500.0, 0.0, -20.0], "quaternion": [0.0, 0.0, 0.0, 1.0]}}))]
pub struct Obstacle {
    /// A name, echoed in errors, collision reports and figures; at most 128 printable characters.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(max_length = 128)]
    pub id: Option<String>,
    /// The shape; `sphere` when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<ShapeKind>,
    /// Sphere centre (mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[Real; 3]>,
    /// Sphere, cylinder or capsule radius (mm), positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<Real>,
    /// Box edge lengths along its local x, y, z (mm), positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<[Real; 3]>,
    /// Cylinder or capsule axis length along the local z (mm), positive.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<Real>,
    /// Where the shape's local frame sits (box, cylinder, capsule, convex, mesh).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<Pose>,
    /// Convex or mesh vertices in the local frame (mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertices: Option<Vec<[Real; 3]>>,
    /// Mesh triangles: three vertex indices each, counter-clockwise seen from outside.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub triangles: Option<Vec<[u64; 3]>>,
}

impl From<Sphere> for Obstacle {
    fn from(s: Sphere) -> Self {
        Self { center: Some(s.center), radius: Some(s.radius), ..Self::default() }
    }
}

/// Longest obstacle `id` (characters): an id is repeated in every per-configuration result, so
/// it is bounded (a MoveIt object's parts get `<id>/primitives[k]`, within the same bound).
pub const MAX_OBSTACLE_ID: usize = 128;

/// What an obstacle is once validated: a sphere (the fast path) or any other solid.
#[derive(Debug, Clone)]
pub enum Built {
    /// A sphere, kept as the paper's `{center, radius}`.
    Sphere(Sphere),
    /// Any other shape, on parry3d.
    Solid(Box<Solid>),
}

fn finite(field: &str, v: Real, max: Real) -> Result<(), GeometryError> {
    if v.is_finite() && v.abs() <= max {
        Ok(())
    } else {
        Err(GeometryError::invalid(field, format!("must be a finite number within ±{max} mm, got {v}")))
    }
}

fn positive(field: &str, v: Option<Real>, max: Real) -> Result<Real, GeometryError> {
    let v = v.ok_or_else(|| GeometryError::invalid(field, "is required for this shape"))?;
    finite(field, v, max)?;
    if v <= 0.0 {
        return Err(GeometryError::invalid(field, format!("must be positive, got {v}")));
    }
    Ok(v)
}

fn points(field: &str, v: &[[Real; 3]], max: Real) -> Result<(), GeometryError> {
    for (i, p) in v.iter().enumerate() {
        for (k, c) in p.iter().enumerate() {
            finite(&format!("{field}[{i}][{k}]"), *c, max)?;
        }
    }
    Ok(())
}

/// True when the points span a solid: some four of them bound a tetrahedron of volume above
/// 1e-9 of their extent cubed (p0, the farthest from it, the farthest from that line, then any).
fn spans_3d(v: &[[Real; 3]]) -> bool {
    let sub = |a: &[Real; 3], b: &[Real; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let cross =
        |a: [Real; 3], b: [Real; 3]| [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
    let dot = |a: [Real; 3], b: [Real; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let Some(p0) = v.first() else { return false };
    let far = |f: &dyn Fn(&[Real; 3]) -> Real| v.iter().max_by(|a, b| f(a).total_cmp(&f(b)));
    let Some(p1) = far(&|p| dot(sub(p, p0), sub(p, p0))) else { return false };
    let e = sub(p1, p0);
    let scale = dot(e, e).sqrt();
    let Some(p2) = far(&|p| {
        let c = cross(e, sub(p, p0));
        dot(c, c)
    }) else {
        return false;
    };
    let n = cross(e, sub(p2, p0));
    v.iter().any(|p| dot(n, sub(p, p0)).abs() > 1e-9 * scale * scale * scale)
}

impl Obstacle {
    /// The shape, `sphere` when absent.
    pub fn kind(&self) -> ShapeKind {
        self.shape.unwrap_or(ShapeKind::Sphere)
    }

    /// Triangles this obstacle contributes to the request's total (a mesh's count, else 0).
    pub fn triangle_count(&self) -> usize {
        if self.kind() == ShapeKind::Mesh { self.triangles.as_ref().map_or(0, Vec::len) } else { 0 }
    }

    fn refuse_others(&self, field: &str, allowed: &[&str]) -> Result<(), GeometryError> {
        let given = [
            ("center", self.center.is_some()),
            ("radius", self.radius.is_some()),
            ("size", self.size.is_some()),
            ("length", self.length.is_some()),
            ("pose", self.pose.is_some()),
            ("vertices", self.vertices.is_some()),
            ("triangles", self.triangles.is_some()),
        ];
        match given.iter().find(|(name, set)| *set && !allowed.contains(name)) {
            Some((name, _)) => Err(GeometryError::invalid(
                format!("{field}.{name}"),
                format!("does not belong to a {:?} (its fields: {})", self.kind(), allowed.join(", ")).to_lowercase(),
            )),
            None => Ok(()),
        }
    }

    /// Validates obstacle `index` (its field is `field`, e.g. `obstacles[3]`) and builds it.
    /// Coordinates and lengths must be finite and within `max` (mm).
    pub fn build(&self, field: &str, index: usize, max: Real) -> Result<Built, GeometryError> {
        if let Some(id) = &self.id
            && (id.chars().count() > MAX_OBSTACLE_ID || id.chars().any(char::is_control))
        {
            return Err(GeometryError::invalid(
                format!("{field}.id"),
                format!("must be at most {MAX_OBSTACLE_ID} printable characters, got {}", id.chars().count()),
            ));
        }
        let pose = match &self.pose {
            Some(p) => {
                p.check(&format!("{field}.pose"), max)?;
                *p
            }
            None => Pose::default(),
        };
        let kind = match self.kind() {
            ShapeKind::Sphere => {
                self.refuse_others(field, &["center", "radius"])?;
                let center =
                    self.center.ok_or_else(|| GeometryError::invalid(format!("{field}.center"), "is required"))?;
                for (k, c) in center.iter().enumerate() {
                    finite(&format!("{field}.center[{k}]"), *c, max)?;
                }
                let radius = positive(&format!("{field}.radius"), self.radius, max)?;
                return Ok(Built::Sphere(Sphere { center, radius }));
            }
            ShapeKind::Box => {
                self.refuse_others(field, &["size", "pose"])?;
                let size = self.size.ok_or_else(|| GeometryError::invalid(format!("{field}.size"), "is required"))?;
                for (k, s) in size.iter().enumerate() {
                    positive(&format!("{field}.size[{k}]"), Some(*s), max)?;
                }
                SolidKind::Box { size }
            }
            ShapeKind::Cylinder | ShapeKind::Capsule => {
                self.refuse_others(field, &["radius", "length", "pose"])?;
                let radius = positive(&format!("{field}.radius"), self.radius, max)?;
                let length = positive(&format!("{field}.length"), self.length, max)?;
                if self.kind() == ShapeKind::Cylinder {
                    SolidKind::Cylinder { radius, length }
                } else {
                    SolidKind::Capsule { radius, length }
                }
            }
            ShapeKind::Convex => {
                self.refuse_others(field, &["vertices", "pose"])?;
                let vertices = self
                    .vertices
                    .clone()
                    .ok_or_else(|| GeometryError::invalid(format!("{field}.vertices"), "is required"))?;
                points(&format!("{field}.vertices"), &vertices, max)?;
                if !spans_3d(&vertices) {
                    return Err(GeometryError::invalid(
                        format!("{field}.vertices"),
                        "the points have no 3-D convex hull (fewer than 4 points, or all in one plane)",
                    ));
                }
                SolidKind::Convex { vertices }
            }
            ShapeKind::Mesh => {
                self.refuse_others(field, &["vertices", "triangles", "pose"])?;
                let vertices = self
                    .vertices
                    .clone()
                    .ok_or_else(|| GeometryError::invalid(format!("{field}.vertices"), "is required"))?;
                points(&format!("{field}.vertices"), &vertices, max)?;
                let triangles = self
                    .triangles
                    .as_ref()
                    .ok_or_else(|| GeometryError::invalid(format!("{field}.triangles"), "is required"))?;
                let triangles = mesh::check_closed_oriented(field, &vertices, triangles)?;
                SolidKind::Mesh { vertices, triangles }
            }
        };
        Ok(Built::Solid(Box::new(Solid::new(field, index, self.id.clone(), kind, pose)?)))
    }
}
