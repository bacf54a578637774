//! Analytic signed distances from a point to a box, cylinder, capsule or sphere, for balls of
//! a sphere-approximated robot (the hot loop): the ball's distance is the centre's minus its
//! radius. Each solid is kept as a world-to-local rotation (rows), its origin and its half
//! sizes, in one small `Copy` struct, so a scene is one contiguous array. Other shapes
//! (convex hulls, meshes) return `None` from [`PointSolid::new`] and stay with parry.

use super::Solid;
use super::solid::SolidKind;
use crate::math::Real;

/// The local shape of a [`PointSolid`] (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LocalShape {
    /// A box centred on the origin with these half extents.
    Box([Real; 3]),
    /// A cylinder along z: radius, half length.
    Cylinder(Real, Real),
    /// A capsule along z: radius, half length of its segment.
    Capsule(Real, Real),
}

/// A solid ready for analytic point queries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointSolid {
    /// World-to-local rotation, by rows.
    rows: [[Real; 3]; 3],
    /// The solid's origin in the world (mm).
    origin: [Real; 3],
    /// The local shape.
    pub shape: LocalShape,
    /// World bounding box, min corner (mm).
    pub lo: [Real; 3],
    /// World bounding box, max corner (mm).
    pub hi: [Real; 3],
    /// The obstacle's request index.
    pub index: usize,
}

impl PointSolid {
    /// The analytic form of `solid`, `None` for convex hulls and meshes.
    pub fn new(solid: &Solid) -> Option<Self> {
        let shape = match solid.kind {
            SolidKind::Box { size } => LocalShape::Box(size.map(|s| 0.5 * s)),
            SolidKind::Cylinder { radius, length } => LocalShape::Cylinder(radius, 0.5 * length),
            SolidKind::Capsule { radius, length } => LocalShape::Capsule(radius, 0.5 * length),
            _ => return None,
        };
        let pose = solid.pose.to_parry();
        let m = parry3d_f64::math::Matrix::from_quat(pose.rotation);
        // Columns of `m` are the local axes in the world: the inverse's rows.
        let rows = [m.x_axis.to_array(), m.y_axis.to_array(), m.z_axis.to_array()];
        let bb = solid.aabb();
        Some(Self {
            rows,
            origin: pose.translation.to_array(),
            shape,
            lo: bb.mins.to_array(),
            hi: bb.maxs.to_array(),
            index: solid.index,
        })
    }

    /// The world-to-local rotation, by rows.
    pub fn rows(&self) -> [[Real; 3]; 3] {
        self.rows
    }

    /// The solid's origin in the world (mm).
    pub fn origin(&self) -> &[Real; 3] {
        &self.origin
    }

    /// Signed distance from point `p` (mm, world) to the solid's surface, negative inside.
    #[inline]
    pub fn signed_distance(&self, p: [Real; 3]) -> Real {
        let d = [p[0] - self.origin[0], p[1] - self.origin[1], p[2] - self.origin[2]];
        let r = &self.rows;
        let l = [
            r[0][0] * d[0] + r[0][1] * d[1] + r[0][2] * d[2],
            r[1][0] * d[0] + r[1][1] * d[1] + r[1][2] * d[2],
            r[2][0] * d[0] + r[2][1] * d[1] + r[2][2] * d[2],
        ];
        match self.shape {
            LocalShape::Box(h) => {
                let q = [l[0].abs() - h[0], l[1].abs() - h[1], l[2].abs() - h[2]];
                let o = [q[0].max(0.0), q[1].max(0.0), q[2].max(0.0)];
                let outside = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt();
                outside + q[0].max(q[1]).max(q[2]).min(0.0)
            }
            LocalShape::Cylinder(radius, half) => {
                let dr = l[0].hypot(l[1]) - radius;
                let dz = l[2].abs() - half;
                dr.max(dz).min(0.0) + dr.max(0.0).hypot(dz.max(0.0))
            }
            LocalShape::Capsule(radius, half) => {
                let z = l[2] - l[2].clamp(-half, half);
                (l[0] * l[0] + l[1] * l[1] + z * z).sqrt() - radius
            }
        }
    }

    /// A lower bound of the distance from any point of the box `lo`–`hi` to the solid (mm):
    /// the gap between the two bounding boxes (0 when they overlap).
    #[inline]
    pub fn box_gap(&self, lo: &[Real; 3], hi: &[Real; 3]) -> Real {
        self.box_gap_squared(lo, hi).sqrt()
    }

    /// The square of [`Self::box_gap`] (mm²), for comparisons without the root.
    #[inline]
    pub fn box_gap_squared(&self, lo: &[Real; 3], hi: &[Real; 3]) -> Real {
        let g = |k: usize| (self.lo[k] - hi[k]).max(lo[k] - self.hi[k]).max(0.0);
        let (x, y, z) = (g(0), g(1), g(2));
        x * x + y * y + z * z
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose;
    use parry3d_f64::math::Vector;
    use parry3d_f64::query::PointQuery;
    use parry3d_f64::shape::{Capsule, Cuboid, Cylinder};

    /// Parry's signed distance from `p` to the same shape, posed by hand.
    fn parry_distance(kind: &SolidKind, pose: &Pose, p: [Real; 3]) -> Real {
        let iso = pose.to_parry();
        let turn = parry3d_f64::math::Pose::from_rotation(parry3d_f64::math::Rotation::from_rotation_x(
            std::f64::consts::FRAC_PI_2,
        ));
        let pt = Vector::from_array(p);
        let proj = match *kind {
            SolidKind::Box { size } => Cuboid::new(Vector::from_array(size) * 0.5).project_point(&iso, pt, false),
            SolidKind::Cylinder { radius, length } => {
                Cylinder::new(0.5 * length, radius).project_point(&(iso * turn), pt, false)
            }
            SolidKind::Capsule { radius, length } => {
                Capsule::new_z(0.5 * length, radius).project_point(&iso, pt, false)
            }
            _ => unreachable!(),
        };
        let d = proj.point.distance(pt);
        if proj.is_inside { -d } else { d }
    }

    #[test]
    fn analytic_distances_equal_parrys_queries() {
        let kinds = [
            SolidKind::Box { size: [200.0, 100.0, 50.0] },
            SolidKind::Cylinder { radius: 40.0, length: 300.0 },
            SolidKind::Capsule { radius: 25.0, length: 120.0 },
        ];
        let pose = Pose { position: [100.0, -50.0, 300.0], quaternion: [0.2, -0.3, 0.1, 0.927_361_849_549_570_4] };
        let mut state = 7u64;
        let mut rand = move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as Real / (1u64 << 53) as Real - 0.5
        };
        for kind in &kinds {
            let solid = Solid::new("s", 3, None, kind.clone(), pose).unwrap();
            let fast = PointSolid::new(&solid).unwrap();
            assert_eq!(fast.index, 3);
            for _ in 0..2000 {
                let p = [100.0 + 500.0 * rand(), -50.0 + 500.0 * rand(), 300.0 + 500.0 * rand()];
                let (a, b) = (fast.signed_distance(p), parry_distance(kind, &pose, p));
                assert!((a - b).abs() < 1e-7, "{kind:?} at {p:?}: {a} vs parry {b}");
                // The box gap never exceeds the true distance.
                assert!(fast.box_gap(&p, &p) <= a.max(0.0) + 1e-9);
            }
        }
    }
}
