//! The request's obstacles for the batched core, in `f32`: spheres, and oriented boxes,
//! cylinders and capsules (from [`PointSolid`]). Each obstacle gives, for ball centres in
//! lanes, a value `v` and a growth `g` (mm) such that a ball of radius `r` comes within the
//! clearance of it exactly when `v ≤ (g + r)²`: `v` is the squared distance from the centre
//! to the obstacle's core (the centre of a sphere, the axis segment of a capsule, the solid
//! itself for a box or cylinder, 0 inside), `g` the core's radius plus the clearance.
//! A scene with any other solid (a convex hull, a mesh) has no batched form.

use super::lanes::Lanes;
use crate::geometry::point_solid::{LocalShape, PointSolid};
use crate::geometry::{Solids, Sphere};
use crate::math::Real;

/// An obstacle's local shape in `f32` (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LaneShape {
    /// A sphere: its centre is the core.
    Sphere,
    /// A box with these half extents.
    Box([f32; 3]),
    /// A cylinder along z: radius, half length.
    Cylinder(f32, f32),
    /// A capsule along z: half length of its axis segment (the radius is in the growth).
    Capsule(f32),
}

/// One obstacle: world-to-local rotation by rows, origin (mm), shape, growth (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaneObstacle {
    /// World-to-local rotation, by rows.
    pub rows: [[f32; 3]; 3],
    /// Origin (mm).
    pub origin: [f32; 3],
    /// Shape.
    pub shape: LaneShape,
    /// Core radius plus clearance (mm).
    pub grow: f32,
}

/// The scene for the batched core: spheres first, then the solids in request order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LaneScene {
    /// The obstacles.
    pub obstacles: Vec<LaneObstacle>,
    /// The clearance kept from every obstacle (mm).
    pub clearance: Real,
}

const IDENTITY: [[f32; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn f32s(v: &[Real; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

impl LaneScene {
    /// The scene of `spheres` and `solids`, keeping `clearance` (mm); `None` when a solid is
    /// neither a box, a cylinder nor a capsule.
    pub fn new(spheres: &[Sphere], solids: &Solids, clearance: Real) -> Option<Self> {
        let mut obstacles: Vec<LaneObstacle> = spheres
            .iter()
            .map(|s| LaneObstacle {
                rows: IDENTITY,
                origin: f32s(&s.center),
                shape: LaneShape::Sphere,
                grow: (s.radius + clearance) as f32,
            })
            .collect();
        for s in solids.all() {
            let p = PointSolid::new(s)?;
            let (shape, core) = match p.shape {
                LocalShape::Box(h) => (LaneShape::Box(f32s(&h)), 0.0),
                LocalShape::Cylinder(r, h) => (LaneShape::Cylinder(r as f32, h as f32), 0.0),
                LocalShape::Capsule(r, h) => (LaneShape::Capsule(h as f32), r),
            };
            let rows = p.rows().map(|r| f32s(&r));
            obstacles.push(LaneObstacle { rows, origin: f32s(p.origin()), shape, grow: (core + clearance) as f32 });
        }
        Some(Self { obstacles, clearance })
    }
}

impl LaneObstacle {
    /// The squared distance from centres `c` (mm, lanes) to the obstacle's core (mm²).
    #[inline(always)]
    pub fn value<const L: usize>(&self, c: &[Lanes<L>; 3]) -> Lanes<L> {
        let mut out = [0.0; L];
        let o = &self.origin;
        // One lane loop per shape, so that each vectorises (a match inside the loop does not).
        let r = &self.rows;
        let local = |k: usize| {
            let (x, y, z) = (c[0][k] - o[0], c[1][k] - o[1], c[2][k] - o[2]);
            (
                r[0][0] * x + r[0][1] * y + r[0][2] * z,
                r[1][0] * x + r[1][1] * y + r[1][2] * z,
                r[2][0] * x + r[2][1] * y + r[2][2] * z,
            )
        };
        match self.shape {
            LaneShape::Box(h) => {
                for k in 0..L {
                    let (l0, l1, l2) = local(k);
                    let q0 = (l0.abs() - h[0]).max(0.0);
                    let q1 = (l1.abs() - h[1]).max(0.0);
                    let q2 = (l2.abs() - h[2]).max(0.0);
                    out[k] = q0 * q0 + q1 * q1 + q2 * q2;
                }
            }
            LaneShape::Cylinder(radius, half) => {
                for k in 0..L {
                    let (l0, l1, l2) = local(k);
                    let dr = ((l0 * l0 + l1 * l1).sqrt() - radius).max(0.0);
                    let dz = (l2.abs() - half).max(0.0);
                    out[k] = dr * dr + dz * dz;
                }
            }
            LaneShape::Capsule(half) => {
                for k in 0..L {
                    let (l0, l1, l2) = local(k);
                    let z = l2 - l2.clamp(-half, half);
                    out[k] = l0 * l0 + l1 * l1 + z * z;
                }
            }
            LaneShape::Sphere => {
                for k in 0..L {
                    let (x, y, z) = (c[0][k] - o[0], c[1][k] - o[1], c[2][k] - o[2]);
                    out[k] = x * x + y * y + z * z;
                }
            }
        }
        out
    }
}
