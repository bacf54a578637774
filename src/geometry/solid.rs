//! A validated non-sphere obstacle on parry3d: its shape in its local frame, its pose, and the
//! exact segment queries every planner uses (signed distance, contact with gradient direction).
//! A mesh is a solid: a segment wholly inside it is in collision.

use std::fmt;

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Pose as ParryPose, Rot3, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::{Capsule, ConvexPolyhedron, Cuboid, Cylinder, Segment, SharedShape, TriMesh, TriMeshFlags};

use super::segment_sphere::P3;
use super::{GeometryError, Pose};
use crate::math::Real;

/// The shape of a solid in its local frame (mm).
#[derive(Debug, Clone, PartialEq)]
pub enum SolidKind {
    /// Box with edge lengths `size`, centred.
    Box {
        /// Edge lengths along local x, y, z (mm).
        size: [Real; 3],
    },
    /// Cylinder along the local z, centred.
    Cylinder {
        /// Radius (mm).
        radius: Real,
        /// Length along z (mm).
        length: Real,
    },
    /// Capsule: the segment of `length` along the local z, centred, swept by `radius`.
    Capsule {
        /// Radius (mm).
        radius: Real,
        /// Axis length (mm).
        length: Real,
    },
    /// Convex hull of the points.
    Convex {
        /// Points (mm).
        vertices: Vec<[Real; 3]>,
    },
    /// Closed triangle mesh, outward oriented, solid inside.
    Mesh {
        /// Vertices (mm).
        vertices: Vec<[Real; 3]>,
        /// Triangles (outward oriented).
        triangles: Vec<[u32; 3]>,
    },
}

/// A segment's closest approach to a solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentContact {
    /// Signed distance (mm): positive apart, negative penetrating.
    pub distance: Real,
    /// Parameter of the segment's witness point, in `[0, 1]`.
    pub t: Real,
    /// Unit direction in which moving the witness point increases `distance` fastest.
    pub ascent: P3,
}

/// A non-sphere obstacle, ready for queries.
#[derive(Clone)]
pub struct Solid {
    /// Index of the obstacle in the request's combined obstacle list.
    pub index: usize,
    /// The obstacle's `id`, when it has one.
    pub id: Option<String>,
    /// The shape in its local frame.
    pub kind: SolidKind,
    /// The pose as requested.
    pub pose: Pose,
    shape: SharedShape,
    /// The parry pose of `shape` (a cylinder's y axis turned to the requested z).
    iso: ParryPose,
    aabb: Aabb,
    /// Radius of a ball around the pose's origin holding the shape (mm).
    bounding_radius: Real,
}

impl fmt::Debug for Solid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Solid").field("index", &self.index).field("id", &self.id).field("kind", &self.kind).finish()
    }
}

fn v(p: &P3) -> Vector {
    Vector::new(p[0], p[1], p[2])
}

impl Solid {
    /// Builds the solid (the field is `field`, for errors from parry's constructors).
    pub fn new(
        field: &str,
        index: usize,
        id: Option<String>,
        kind: SolidKind,
        pose: Pose,
    ) -> Result<Self, GeometryError> {
        let base = pose.to_parry();
        let (shape, iso) = match &kind {
            SolidKind::Box { size } => {
                (SharedShape::new(Cuboid::new(Vector::new(size[0], size[1], size[2]) * 0.5)), base)
            }
            SolidKind::Cylinder { radius, length } => {
                let to_z = ParryPose::from_rotation(Rot3::from_rotation_x(std::f64::consts::FRAC_PI_2));
                (SharedShape::new(Cylinder::new(0.5 * length, *radius)), base * to_z)
            }
            SolidKind::Capsule { radius, length } => (SharedShape::new(Capsule::new_z(0.5 * length, *radius)), base),
            SolidKind::Convex { vertices } => {
                let pts: Vec<Vector> = vertices.iter().map(v).collect();
                let hull = ConvexPolyhedron::from_convex_hull(&pts).ok_or_else(|| {
                    GeometryError::invalid(
                        format!("{field}.vertices"),
                        "the points have no 3-D convex hull (fewer than 4 points, or all in one plane)",
                    )
                })?;
                (SharedShape::new(hull), base)
            }
            SolidKind::Mesh { vertices, triangles } => {
                let pts: Vec<Vector> = vertices.iter().map(v).collect();
                let mesh = TriMesh::with_flags(pts, triangles.clone(), TriMeshFlags::ORIENTED).map_err(|e| {
                    GeometryError::invalid(format!("{field}.triangles"), format!("not a valid mesh: {e}"))
                })?;
                (SharedShape::new(mesh), base)
            }
        };
        let aabb = shape.compute_aabb(&iso);
        let local = shape.compute_local_aabb();
        let bounding_radius =
            local.mins.abs().max(local.maxs.abs()).length() + iso.translation.distance(base.translation);
        Ok(Self { index, id, kind, pose, shape, iso, aabb, bounding_radius })
    }

    /// The world-frame bounding box (mm).
    pub fn aabb(&self) -> Aabb {
        self.aabb
    }

    /// Radius of a ball about the pose's position that holds the shape (mm).
    pub fn bounding_radius(&self) -> Real {
        self.bounding_radius
    }

    fn is_mesh(&self) -> bool {
        matches!(self.kind, SolidKind::Mesh { .. })
    }

    /// True for a mesh (solid inside, but parry's distance sees only its surface).
    pub(super) fn is_solid_mesh(&self) -> bool {
        self.is_mesh()
    }

    /// The parry shape and its world pose.
    pub(super) fn parry(&self) -> (&dyn parry3d_f64::shape::Shape, &ParryPose) {
        (self.shape.as_ref(), &self.iso)
    }

    /// The parry shape and its pose in the solid's parent frame (the world for an obstacle, the
    /// flange or tool frame for a tool shape).
    pub fn shared_shape(&self) -> (SharedShape, ParryPose) {
        (self.shape.clone(), self.iso)
    }

    /// True when point `p` (mm) is inside or on the solid.
    pub fn contains(&self, p: &P3) -> bool {
        self.shape.contains_point(&self.iso, v(p))
    }

    /// Signed distance from point `p` to the solid's surface (mm, negative inside).
    pub fn point_signed_distance(&self, p: &P3) -> Real {
        let proj = self.shape.project_point(&self.iso, v(p), false);
        let d = proj.point.distance(v(p));
        if proj.is_inside || self.contains(p) { -d } else { d }
    }

    /// Exact closest approach of segment `a`–`b` (mm), when its signed distance is below
    /// `prediction` (mm); `None` when it is farther.
    pub fn segment_contact(&self, a: &P3, b: &P3, prediction: Real) -> Option<SegmentContact> {
        if prediction > 0.0 && self.segment_beyond(a, b, prediction) {
            return None;
        }
        let (va, vb) = (v(a), v(b));
        let seg = Segment::new(va, vb);
        let identity = ParryPose::identity();
        let found = query::contact(&identity, &seg, &self.iso, self.shape.as_ref(), prediction.max(0.0)).ok().flatten();
        if self.is_mesh() && found.is_none_or(|c| c.dist > 0.0) && self.contains(a) {
            // Wholly inside the solid mesh: as deep as the start point is from the surface.
            let proj = self.shape.project_point(&self.iso, va, false).point;
            let d = proj.distance(va);
            let dir = if d > 0.0 { (proj - va) / d } else { Vector::ZERO };
            return Some(SegmentContact { distance: -d, t: 0.0, ascent: dir.to_array() });
        }
        let c = found?;
        if c.dist >= prediction && prediction > 0.0 {
            return None;
        }
        let ab = vb - va;
        let len2 = ab.length_squared();
        let t = if len2 > 0.0 { ((c.point1 - va).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
        Some(SegmentContact { distance: c.dist, t, ascent: (-c.normal1).to_array() })
    }

    /// True when segment `a`–`b` is proven farther than `d` (mm) from the solid by its
    /// bounding ball alone (the ball around the pose's origin holding the shape).
    pub fn segment_beyond(&self, a: &P3, b: &P3, d: Real) -> bool {
        let c = self.pose.position;
        let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let ac = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
        let dot = ab[0] * ac[0] + ab[1] * ac[1] + ab[2] * ac[2];
        let t = if len2 > 0.0 { (dot / len2).clamp(0.0, 1.0) } else { 0.0 };
        let off: Real = (0..3).map(|k| (ac[k] - t * ab[k]).powi(2)).sum();
        off.sqrt() - self.bounding_radius > d
    }

    /// Signed distance from segment `a`–`b` to the solid (mm, negative penetrating).
    pub fn segment_signed_distance(&self, a: &P3, b: &P3) -> Real {
        let seg = Segment::new(v(a), v(b));
        let identity = ParryPose::identity();
        let d = query::distance(&identity, &seg, &self.iso, self.shape.as_ref()).map_or(0.0, |d| d.distance);
        if d > 0.0 {
            if self.is_mesh() && self.contains(a) { -d } else { d }
        } else {
            self.segment_contact(a, b, 0.0).map_or(0.0, |c| c.distance.min(0.0))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(kind: SolidKind, pose: Pose) -> Solid {
        Solid::new("s", 0, None, kind, pose).unwrap()
    }

    #[test]
    fn box_distances_are_the_box_definition() {
        let b = solid(
            SolidKind::Box { size: [200.0, 100.0, 50.0] },
            Pose { position: [0.0, 0.0, 100.0], ..Pose::default() },
        );
        // A segment 30 mm above the top face (z = 125).
        assert!((b.segment_signed_distance(&[-500.0, 0.0, 155.0], &[500.0, 0.0, 155.0]) - 30.0).abs() < 1e-9);
        // Through the box: penetration 25 mm (half the height) from the middle plane.
        let d = b.segment_signed_distance(&[-500.0, 0.0, 100.0], &[500.0, 0.0, 100.0]);
        assert!((d + 25.0).abs() < 1e-6, "{d}");
        assert!(b.contains(&[90.0, 40.0, 120.0]) && !b.contains(&[110.0, 0.0, 100.0]));
    }

    #[test]
    fn cylinder_axis_is_the_local_z() {
        let c = solid(SolidKind::Cylinder { radius: 50.0, length: 400.0 }, Pose::default());
        assert!(c.contains(&[0.0, 0.0, 190.0]) && !c.contains(&[0.0, 190.0, 0.0]));
        let d = c.segment_signed_distance(&[100.0, -300.0, 0.0], &[100.0, 300.0, 0.0]);
        assert!((d - 50.0).abs() < 1e-9, "{d}");
    }

    #[test]
    fn a_segment_inside_a_mesh_is_in_collision() {
        // A 100 mm cube as 12 outward triangles.
        let v: Vec<[Real; 3]> = (0..8)
            .map(|i| [(i & 1) as Real * 100.0, ((i >> 1) & 1) as Real * 100.0, ((i >> 2) & 1) as Real * 100.0])
            .collect();
        let t: Vec<[u64; 3]> = vec![
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        let t = super::super::mesh::check_closed_oriented("m", &v, &t).unwrap();
        let m = solid(SolidKind::Mesh { vertices: v, triangles: t }, Pose::default());
        let d = m.segment_signed_distance(&[40.0, 50.0, 50.0], &[60.0, 50.0, 50.0]);
        assert!((d + 40.0).abs() < 1e-9, "{d}");
        let d = m.segment_signed_distance(&[150.0, 50.0, 50.0], &[150.0, 50.0, 90.0]);
        assert!((d - 50.0).abs() < 1e-9, "{d}");
        let c = m.segment_contact(&[40.0, 50.0, 50.0], &[60.0, 50.0, 50.0], 1.0).unwrap();
        assert!(c.distance < 0.0);
    }

    #[test]
    fn the_bounding_ball_proves_only_true_distances() {
        let turned = Pose { position: [30.0, -20.0, 60.0], quaternion: [0.2, 0.3, 0.1, 0.927_361_849_549_570_3] };
        let shapes = [
            solid(SolidKind::Box { size: [200.0, 100.0, 50.0] }, turned),
            solid(SolidKind::Cylinder { radius: 50.0, length: 400.0 }, turned),
            solid(SolidKind::Capsule { radius: 40.0, length: 120.0 }, turned),
        ];
        // Segments on a grid of chords around the shapes, at several distances.
        let mut proven = 0;
        for s in &shapes {
            for k in 0..400 {
                let f = k as Real;
                let a = [(f * 37.0) % 900.0 - 450.0, (f * 53.0) % 900.0 - 450.0, (f * 71.0) % 900.0 - 450.0];
                let b = [a[1] * 0.5 + 40.0, a[2] - 30.0, a[0] * 0.7];
                let d = s.segment_signed_distance(&a, &b);
                for limit in [0.0, 10.0, 50.0, 150.0] {
                    if s.segment_beyond(&a, &b, limit) {
                        proven += 1;
                        assert!(d > limit, "{:?}: proven beyond {limit} at distance {d}", s.kind);
                        assert!(s.segment_contact(&a, &b, limit).is_none());
                    }
                }
            }
        }
        assert!(proven > 100, "the ball proved {proven} of 4800");
    }
}
