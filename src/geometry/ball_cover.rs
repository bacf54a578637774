//! A few balls whose union contains a convex polytope, for sphere-speed checks of a mesh link.
//!
//! **How.** The polytope (its vertices and edges) is cut along its longest principal axis `a`
//! (the covariance eigenvector of its vertices whose projection is longest) into `k` slabs of
//! equal thickness. The part of the polytope inside a slab is the convex hull of the vertices
//! inside the slab and of the points where the polytope's edges cross the slab's two planes;
//! each slab gets a ball enclosing those points (Ritter's ball, then the smaller of it and the
//! ball on their box's middle, its radius grown to the farthest point and by [`MARGIN`] mm).
//!
//! **Conservative.** A ball is convex, so a ball holding a slab's clipped points holds their
//! hull, which is the polytope's part in that slab; the slabs together hold the whole polytope,
//! so the union of the balls contains it. [`MARGIN`] covers the rounding of the crossing points
//! (far below 1e-9 mm at robot scale).
//!
//! **How tight.** `k` is the smallest number of slabs (at most [`MAX_SLABS`]) for which every
//! ball's radius is at least [`RADIUS_PER_HALF_SLAB`] times the slab's half-thickness `h`: where
//! a ball's radius is `r ≥ 2h`, its section at the slab planes has radius
//! `√(r² − h²) ≥ 0.87 r`, so the ball overshoots the slab's own cross-section by at most about
//! 13 % of its radius at the planes. Measured on the MotionBenchMaker UR5 and Panda links:
//! `docs/robots.md`.

use parry3d_f64::math::Vector;
use parry3d_f64::shape::Shape;

use crate::math::{Mat3, Real, Vec3};

/// Most slabs (balls) per polytope.
pub const MAX_SLABS: usize = 8;
/// A slab count is accepted when every ball's radius is at least this many half-thicknesses.
pub const RADIUS_PER_HALF_SLAB: Real = 2.0;
/// Added to every radius (mm), for the rounding of the clipped points.
pub const MARGIN: Real = 1e-6;

/// One covering ball (mm, in the polytope's frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoverBall {
    /// Centre (mm).
    pub center: Vec3,
    /// Radius (mm).
    pub radius: Real,
}

/// Sides of the prism circumscribing a cylinder before it is covered.
const CYLINDER_SIDES: usize = 16;

/// True for a convex hull (a mesh link's shape).
pub fn is_hull(shape: &dyn Shape) -> bool {
    shape.as_convex_polyhedron().is_some()
}

/// Balls covering `shape` in its own frame: a convex hull, a box, or a cylinder (through the
/// prism of [`CYLINDER_SIDES`] sides around it); `None` for any other shape.
pub fn cover_shape(shape: &dyn Shape) -> Option<Vec<CoverBall>> {
    let to_vec3 = |v: &Vector| Vec3::new(v.x, v.y, v.z);
    if let Some(hull) = shape.as_convex_polyhedron() {
        let points: Vec<Vec3> = hull.points().iter().map(to_vec3).collect();
        let edges: Vec<[usize; 2]> =
            hull.edges().iter().map(|e| [e.vertices[0] as usize, e.vertices[1] as usize]).collect();
        return Some(cover_convex(&points, &edges));
    }
    if let Some(cuboid) = shape.as_cuboid() {
        let h = to_vec3(&cuboid.half_extents);
        let points: Vec<Vec3> =
            (0..8).map(|i| Vec3::new(corner(i, 1, h.x), corner(i, 2, h.y), corner(i, 4, h.z))).collect();
        let edges: Vec<[usize; 2]> =
            (0..8).flat_map(|i| [1, 2, 4].into_iter().filter(move |b| i & b == 0).map(move |b| [i, i | b])).collect();
        return Some(cover_convex(&points, &edges));
    }
    if let Some(c) = shape.as_cylinder() {
        // The prism's sides touch the circle: its corners lie at radius r / cos(π / n).
        let n = CYLINDER_SIDES;
        let corner_radius = c.radius / (crate::math::PI / n as Real).cos();
        let mut points = Vec::with_capacity(2 * n);
        for k in 0..n {
            let (s, co) = (crate::math::TAU * k as Real / n as Real).sin_cos();
            for y in [-c.half_height, c.half_height] {
                points.push(Vec3::new(corner_radius * co, y, corner_radius * s));
            }
        }
        let mut edges = Vec::with_capacity(3 * n);
        for k in 0..n {
            let next = (k + 1) % n;
            edges.extend([[2 * k, 2 * k + 1], [2 * k, 2 * next], [2 * k + 1, 2 * next + 1]]);
        }
        return Some(cover_convex(&points, &edges));
    }
    None
}

/// Coordinate of box corner `i` (bit `bit` set: `+h`, clear: `−h`).
fn corner(i: usize, bit: usize, h: Real) -> Real {
    if i & bit == 0 { -h } else { h }
}

/// Balls whose union contains the convex hull of `points` (mm), whose edges are `edges`
/// (vertex index pairs); empty for no points.
pub fn cover_convex(points: &[Vec3], edges: &[[usize; 2]]) -> Vec<CoverBall> {
    if points.is_empty() {
        return Vec::new();
    }
    let axis = longest_axis(points);
    let along: Vec<Real> = points.iter().map(|p| p.dot(&axis)).collect();
    let lo = along.iter().copied().fold(Real::INFINITY, Real::min);
    let hi = along.iter().copied().fold(Real::NEG_INFINITY, Real::max);
    let Some(whole) = enclosing_ball(points) else { return Vec::new() };
    let mut balls = vec![whole];
    let mut k = 1;
    while k < MAX_SLABS && hi > lo {
        let half = 0.5 * (hi - lo) / k as Real;
        if balls.iter().all(|b| b.radius >= RADIUS_PER_HALF_SLAB * half) {
            break;
        }
        k += 1;
        balls = (0..k)
            .filter_map(|j| {
                let t0 = if j == 0 { lo } else { lo + (hi - lo) * j as Real / k as Real };
                let t1 = if j + 1 == k { hi } else { lo + (hi - lo) * (j + 1) as Real / k as Real };
                enclosing_ball(&slab_points(points, edges, &along, t0, t1))
            })
            .collect();
    }
    balls
}

/// The vertices with `along` in `[t0, t1]` and the edges' crossings of the planes `t0`, `t1`.
fn slab_points(points: &[Vec3], edges: &[[usize; 2]], along: &[Real], t0: Real, t1: Real) -> Vec<Vec3> {
    let mut out: Vec<Vec3> =
        points.iter().zip(along).filter(|(_, s)| (t0..=t1).contains(*s)).map(|(p, _)| *p).collect();
    for &[u, v] in edges {
        let (Some(pu), Some(pv), Some(&su), Some(&sv)) = (points.get(u), points.get(v), along.get(u), along.get(v))
        else {
            continue;
        };
        for t in [t0, t1] {
            if (su < t && t < sv) || (sv < t && t < su) {
                out.push(pu + (pv - pu) * ((t - su) / (sv - su)));
            }
        }
    }
    out
}

/// The unit direction along which `points` spread farthest among their principal axes.
fn longest_axis(points: &[Vec3]) -> Vec3 {
    let n = points.len() as Real;
    let mean = points.iter().fold(Vec3::zeros(), |a, p| a + p) / n;
    let cov = points.iter().fold(Mat3::zeros(), |a, p| a + (p - mean) * (p - mean).transpose());
    let eigen = nalgebra::SymmetricEigen::new(cov);
    let extent = |axis: &Vec3| {
        let s = points.iter().map(|p| p.dot(axis));
        s.clone().fold(Real::NEG_INFINITY, Real::max) - s.fold(Real::INFINITY, Real::min)
    };
    let mut best = Vec3::x();
    let mut best_extent = Real::NEG_INFINITY;
    for axis in eigen.eigenvectors.column_iter().map(|c| c.into_owned()) {
        let norm = axis.norm();
        if !norm.is_finite() || norm == 0.0 {
            continue;
        }
        let axis = axis / norm;
        let e = extent(&axis);
        if e > best_extent {
            (best, best_extent) = (axis, e);
        }
    }
    best
}

/// A ball holding every point of `points` (`None` for none): the smaller of Ritter's ball and the
/// ball on the points' box middle, each grown to the farthest point, plus [`MARGIN`].
fn enclosing_ball(points: &[Vec3]) -> Option<CoverBall> {
    let first = points.first()?;
    let reach = |c: &Vec3| points.iter().map(|p| (p - c).norm()).fold(0.0, Real::max);
    let (lo, hi) = points
        .iter()
        .fold((Vec3::repeat(Real::INFINITY), Vec3::repeat(Real::NEG_INFINITY)), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let boxed = 0.5 * (lo + hi);
    let ritter = ritter_center(first, points);
    let (rb, rr) = (reach(&boxed), reach(&ritter));
    let (center, radius) = if rr < rb { (ritter, rr) } else { (boxed, rb) };
    Some(CoverBall { center, radius: radius + MARGIN })
}

/// The centre of Ritter's approximate bounding ball of `points`, starting from `first`.
fn ritter_center(first: &Vec3, points: &[Vec3]) -> Vec3 {
    let farthest = |from: &Vec3| {
        points
            .iter()
            .copied()
            .fold((*from, 0.0), |(b, d), p| if (p - from).norm() > d { (p, (p - from).norm()) } else { (b, d) })
            .0
    };
    let a = farthest(first);
    let b = farthest(&a);
    let mut center = 0.5 * (a + b);
    let mut radius = 0.5 * (b - a).norm();
    for p in points {
        let d = (p - center).norm();
        if d > radius {
            let grown = 0.5 * (radius + d);
            center += (p - center) * ((grown - radius) / d);
            radius = grown;
        }
    }
    center
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_box_gets_several_balls_holding_its_corners_and_edge_midpoints() {
        let (hx, hy, hz) = (200.0, 30.0, 20.0);
        let mut points = Vec::new();
        for i in 0..8 {
            let s = |bit: usize, h: Real| if i & bit == 0 { -h } else { h };
            points.push(Vec3::new(s(1, hx), s(2, hy), s(4, hz)));
        }
        let edges: Vec<[usize; 2]> =
            (0..8).flat_map(|i| [1, 2, 4].into_iter().filter(move |b| i & b == 0).map(move |b| [i, i | b])).collect();
        let balls = cover_convex(&points, &edges);
        assert!(balls.len() > 2, "{}", balls.len());
        for e in &edges {
            for t in [0.0, 0.13, 0.5, 0.77, 1.0] {
                let p = points[e[0]] + (points[e[1]] - points[e[0]]) * t;
                assert!(balls.iter().any(|b| (p - b.center).norm() <= b.radius), "{p:?}");
            }
        }
    }
}
