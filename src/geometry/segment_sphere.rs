//! Exact segment–point queries: distance from a segment to a sphere's centre, penetration depth
//! and their gradients with respect to the segment's endpoints. Segments are treated as whole
//! line pieces, never as sample points, so a segment cannot tunnel through a sphere unnoticed.

use crate::math::Real;

/// A point or vector in space (mm), as a plain array so hot loops stay allocation-free.
pub type P3 = [Real; 3];

#[inline]
fn sub(a: &P3, b: &P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
fn dot(a: &P3, b: &P3) -> Real {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The closest approach of segment `a`–`b` to a point `c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    /// Parameter of the closest point on the segment, in `[0, 1]` (0 at `a`, 1 at `b`).
    pub t: Real,
    /// Vector from `c` to the closest point (mm).
    pub offset: P3,
    /// Squared distance from `c` to the segment (mm²).
    pub distance_squared: Real,
}

impl Closest {
    /// Distance from the point to the segment (mm).
    #[inline]
    pub fn distance(&self) -> Real {
        self.distance_squared.sqrt()
    }
}

/// Closest point of segment `a`–`b` to `c`: the exact minimiser of `|a + t (b - a) - c|` over
/// `t ∈ [0, 1]`. A degenerate segment (`a == b`) gives `t = 0`.
#[inline]
pub fn closest(a: &P3, b: &P3, c: &P3) -> Closest {
    let ab = sub(b, a);
    let ac = sub(c, a);
    let len2 = dot(&ab, &ab);
    let t = if len2 > 0.0 { (dot(&ac, &ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    let offset = [a[0] + t * ab[0] - c[0], a[1] + t * ab[1] - c[1], a[2] + t * ab[2] - c[2]];
    Closest { t, offset, distance_squared: dot(&offset, &offset) }
}

/// Distance from segment `a`–`b` to point `c` (mm).
#[inline]
pub fn segment_point_distance(a: &P3, b: &P3, c: &P3) -> Real {
    closest(a, b, c).distance()
}

/// How deep segment `a`–`b` reaches inside the ball of `radius` around `c` (mm): `radius`
/// less the segment's distance to `c`, or 0 when the segment stays outside.
#[inline]
pub fn penetration_depth(a: &P3, b: &P3, c: &P3, radius: Real) -> Real {
    (radius - segment_point_distance(a, b, c)).max(0.0)
}

/// Gradient of the segment-to-point distance with respect to `a` and `b` (unitless), given the
/// closest approach `q` of that segment. With `n` the unit vector from `c` to the closest point
/// and `t` its parameter, `∂d/∂a = (1 - t) n` and `∂d/∂b = t n` (the closest parameter is
/// stationary, so it does not contribute). At zero distance the direction is undefined and
/// both gradients are zero.
#[inline]
pub fn distance_gradient(q: &Closest) -> (P3, P3) {
    let d = q.distance();
    if d <= 0.0 {
        return ([0.0; 3], [0.0; 3]);
    }
    let n = [q.offset[0] / d, q.offset[1] / d, q.offset[2] / d];
    let s = 1.0 - q.t;
    ([s * n[0], s * n[1], s * n[2]], [q.t * n[0], q.t * n[1], q.t * n[2]])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_through_a_sphere_is_detected_although_its_endpoints_are_outside() {
        // Endpoints 200 mm either side of a radius-100 sphere; the middle passes the centre at 10 mm.
        let (a, b, c) = ([-200.0, 10.0, 0.0], [200.0, 10.0, 0.0], [0.0, 0.0, 0.0]);
        assert!(segment_point_distance(&a, &a, &c) > 100.0);
        assert!(segment_point_distance(&b, &b, &c) > 100.0);
        assert_eq!(segment_point_distance(&a, &b, &c), 10.0);
        assert_eq!(penetration_depth(&a, &b, &c, 100.0), 90.0);
    }

    #[test]
    fn closest_point_clamps_to_the_endpoints() {
        // c lies beyond b: distance is |b - c| = 5 (3-4-5 triangle), t = 1.
        let q = closest(&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], &[4.0, 4.0, 0.0]);
        assert_eq!(q.t, 1.0);
        assert_eq!(q.distance(), 5.0);
        let q = closest(&[0.0, 0.0, 0.0], &[4.0, 0.0, 0.0], &[1.0, 2.0, 0.0]);
        assert_eq!(q.t, 0.25);
        assert_eq!(q.distance(), 2.0);
    }

    #[test]
    fn gradient_matches_central_differences() {
        let (a, b, c) = ([-3.0, 1.0, 0.5], [4.0, 2.0, -1.0], [0.5, -1.0, 2.0]);
        let (ga, gb) = distance_gradient(&closest(&a, &b, &c));
        let h = 1e-6;
        for k in 0..3 {
            let (mut ap, mut am, mut bp, mut bm) = (a, a, b, b);
            ap[k] += h;
            am[k] -= h;
            bp[k] += h;
            bm[k] -= h;
            let fa = (segment_point_distance(&ap, &b, &c) - segment_point_distance(&am, &b, &c)) / (2.0 * h);
            let fb = (segment_point_distance(&a, &bp, &c) - segment_point_distance(&a, &bm, &c)) / (2.0 * h);
            assert!((fa - ga[k]).abs() < 1e-6, "a[{k}]: {fa} vs {}", ga[k]);
            assert!((fb - gb[k]).abs() < 1e-6, "b[{k}]: {fb} vs {}", gb[k]);
        }
    }
}
