//! Wireframes of solids for figures: world-space polylines (mm) along a shape's edges (box),
//! rims and sides (cylinder, capsule) or triangle edges (convex hull, mesh; at most
//! [`MAX_WIRE_TRIANGLES`] drawn).

use parry3d_f64::math::Vector;
use parry3d_f64::shape::ConvexPolyhedron;

use super::{Solid, SolidKind};
use crate::math::Real;

/// Most triangles of one mesh or hull drawn; larger ones are thinned evenly.
pub const MAX_WIRE_TRIANGLES: usize = 2_000;
/// Vertices of a drawn circle.
const CIRCLE: usize = 32;

fn circle(radius: Real, z: Real) -> Vec<[Real; 3]> {
    (0..=CIRCLE)
        .map(|i| {
            let t = std::f64::consts::TAU * i as Real / CIRCLE as Real;
            [radius * t.cos(), radius * t.sin(), z]
        })
        .collect()
}

fn triangles(vertices: &[[Real; 3]], tris: &[[u32; 3]]) -> Vec<Vec<[Real; 3]>> {
    let step = tris.len().div_ceil(MAX_WIRE_TRIANGLES).max(1);
    tris.iter()
        .step_by(step)
        .map(|t| [t[0], t[1], t[2], t[0]].iter().map(|&i| vertices[i as usize]).collect())
        .collect()
}

impl Solid {
    /// The shape's wireframe in its local frame (mm).
    fn local_wireframe(&self) -> Vec<Vec<[Real; 3]>> {
        match &self.kind {
            SolidKind::Box { size } => {
                let h = size.map(|s| s / 2.0);
                let c = |i: usize| {
                    [
                        if i & 1 == 0 { -h[0] } else { h[0] },
                        if i & 2 == 0 { -h[1] } else { h[1] },
                        if i & 4 == 0 { -h[2] } else { h[2] },
                    ]
                };
                vec![
                    vec![c(0), c(1), c(3), c(2), c(0)],
                    vec![c(4), c(5), c(7), c(6), c(4)],
                    vec![c(0), c(4)],
                    vec![c(1), c(5)],
                    vec![c(2), c(6)],
                    vec![c(3), c(7)],
                ]
            }
            SolidKind::Cylinder { radius, length } | SolidKind::Capsule { radius, length } => {
                let capsule = matches!(self.kind, SolidKind::Capsule { .. });
                let (r, h) = (*radius, length / 2.0);
                let mut out = vec![circle(r, -h), circle(r, h)];
                for k in 0..4 {
                    let t = std::f64::consts::FRAC_PI_2 * k as Real;
                    let (x, y) = (r * t.cos(), r * t.sin());
                    if capsule {
                        // Side line and the two half-circle caps in this plane.
                        let mut arc: Vec<[Real; 3]> = (0..=CIRCLE / 2)
                            .map(|i| {
                                let a = std::f64::consts::PI * i as Real / (CIRCLE / 2) as Real;
                                [x * a.cos(), y * a.cos(), -h - r * a.sin()]
                            })
                            .collect();
                        arc.extend((0..=CIRCLE / 2).map(|i| {
                            let a = std::f64::consts::PI * i as Real / (CIRCLE / 2) as Real;
                            [-x * a.cos(), -y * a.cos(), h + r * a.sin()]
                        }));
                        arc.push(arc[0]);
                        out.push(arc);
                    } else {
                        out.push(vec![[x, y, -h], [x, y, h]]);
                    }
                }
                out
            }
            SolidKind::Convex { vertices } => {
                let pts: Vec<Vector> = vertices.iter().map(|p| Vector::new(p[0], p[1], p[2])).collect();
                match ConvexPolyhedron::from_convex_hull(&pts) {
                    Some(hull) => {
                        let (v, t) = hull.to_trimesh();
                        let v: Vec<[Real; 3]> = v.iter().map(|p| p.to_array()).collect();
                        triangles(&v, &t)
                    }
                    None => Vec::new(),
                }
            }
            SolidKind::Mesh { vertices, triangles: tris } => triangles(vertices, tris),
        }
    }

    /// The shape's wireframe in the world (mm).
    pub fn wireframe(&self) -> Vec<Vec<[Real; 3]>> {
        let pose = self.pose.to_parry();
        self.local_wireframe()
            .into_iter()
            .map(|line| line.into_iter().map(|p| (pose * Vector::new(p[0], p[1], p[2])).to_array()).collect())
            .collect()
    }
}
