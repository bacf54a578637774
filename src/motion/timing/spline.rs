//! A C² cubic spline through joint waypoints, for motions that pass through them without
//! stopping ([`super::jerk_blend`]).
//!
//! **Parameter.** Chord length: knot `u_0 = 0`, `u_{i+1} = u_i + |q_{i+1} − q_i|` (rad,
//! joint-space Euclidean), so `|q'| ≈ 1` and a dense sampling of a smooth curve (a LIN motion's
//! IK subdivision) is followed closely. Zero-length edges are dropped.
//!
//! **Ends.** Clamped, each joint's end slope that of the parabola through the three waypoints
//! at that end (the chord's slope with two waypoints), so the first and last pieces follow the
//! waypoints to second order as the inner ones do. Per piece `[u_i, u_{i+1}]` of length `h`,
//! with second derivatives `M` at the knots (`a = u_{i+1} − u`, `b = u − u_i`):
//! `q = M_i a³/6h + M_{i+1} b³/6h + (q_i/h − M_i h/6) a + (q_{i+1}/h − M_{i+1} h/6) b`.

use crate::math::Real;

/// Per-joint largest `|q'|`, `|q''|`, `|q'''|` on one piece (rad/rad, 1/rad, 1/rad²).
#[derive(Debug, Clone, PartialEq)]
pub struct PieceBounds {
    /// Largest `|q_j'|` per joint.
    pub d1: Vec<Real>,
    /// Largest `|q_j''|` per joint.
    pub d2: Vec<Real>,
    /// `|q_j'''|` per joint (constant on a piece).
    pub d3: Vec<Real>,
}

/// A clamped cubic spline `q(u)` through joint waypoints, `u` the chord length (rad).
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpline {
    /// Knots `u_i` (rad), increasing from 0.
    knots: Vec<Real>,
    /// Waypoints `q_i` (rad).
    points: Vec<Vec<Real>>,
    /// Second derivatives `M_i` at the knots, per joint (1/rad).
    second: Vec<Vec<Real>>,
}

/// `(q, q', q'')` of one joint on a piece of length `h` at `a = u_{i+1} − u`, `b = u − u_i`.
fn piece_jet(y: (Real, Real), m: (Real, Real), h: Real, a: Real, b: Real) -> (Real, Real, Real) {
    let (c0, c1) = (y.0 / h - m.0 * h / 6.0, y.1 / h - m.1 * h / 6.0);
    let q = m.0 * a.powi(3) / (6.0 * h) + m.1 * b.powi(3) / (6.0 * h) + c0 * a + c1 * b;
    let dq = -m.0 * a * a / (2.0 * h) + m.1 * b * b / (2.0 * h) - c0 + c1;
    let ddq = (m.0 * a + m.1 * b) / h;
    (q, dq, ddq)
}

/// Solves the tridiagonal system `sub_i x_{i−1} + diag_i x_i + sup_i x_{i+1} = rhs_i` (Thomas).
fn tridiagonal(sub: &[Real], diag: &[Real], sup: &[Real], rhs: &[Real]) -> Vec<Real> {
    let n = diag.len();
    let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..n {
        let below = if i > 0 { sub[i] } else { 0.0 };
        let (cp, dp) = if i > 0 { (c[i - 1], d[i - 1]) } else { (0.0, 0.0) };
        let w = diag[i] - below * cp;
        c[i] = sup[i] / w;
        d[i] = (rhs[i] - below * dp) / w;
    }
    for i in (0..n.saturating_sub(1)).rev() {
        d[i] -= c[i] * d[i + 1];
    }
    d
}

/// End slopes `(q'(u_0), q'(u_n))` of one joint: the parabola's through three waypoints.
fn end_slopes(y: &[Real], h: &[Real]) -> (Real, Real) {
    let n = h.len();
    if n == 1 {
        let s = (y[1] - y[0]) / h[0];
        return (s, s);
    }
    let (h0, h1) = (h[0], h[1]);
    let start =
        -(2.0 * h0 + h1) / (h0 * (h0 + h1)) * y[0] + (h0 + h1) / (h0 * h1) * y[1] - h0 / (h1 * (h0 + h1)) * y[2];
    let (g0, g1) = (h[n - 2], h[n - 1]);
    let end =
        g1 / (g0 * (g0 + g1)) * y[n - 2] - (g0 + g1) / (g0 * g1) * y[n - 1] + (2.0 * g1 + g0) / (g1 * (g0 + g1)) * y[n];
    (start, end)
}

impl JointSpline {
    /// The spline through `path` (rad); `None` when fewer than two distinct waypoints remain.
    pub fn new(path: &[Vec<Real>]) -> Option<Self> {
        let mut points: Vec<Vec<Real>> = Vec::with_capacity(path.len());
        let mut knots: Vec<Real> = Vec::with_capacity(path.len());
        for q in path {
            let step =
                points.last().map(|p: &Vec<Real>| p.iter().zip(q).map(|(a, b)| (a - b).powi(2)).sum::<Real>().sqrt());
            match step {
                None => knots.push(0.0),
                Some(d) if d > 0.0 => knots.push(knots.last().copied().unwrap_or(0.0) + d),
                Some(_) => continue,
            }
            points.push(q.clone());
        }
        if points.len() < 2 {
            return None;
        }
        let h: Vec<Real> = knots.windows(2).map(|w| w[1] - w[0]).collect();
        let n = h.len();
        let dof = points[0].len();
        let mut second = vec![vec![0.0; dof]; n + 1];
        for j in 0..dof {
            let y: Vec<Real> = points.iter().map(|p| p[j]).collect();
            let (s0, s1) = end_slopes(&y, &h);
            let (mut sub, mut diag, mut sup, mut rhs) =
                (vec![0.0; n + 1], vec![0.0; n + 1], vec![0.0; n + 1], vec![0.0; n + 1]);
            diag[0] = 2.0 * h[0];
            sup[0] = h[0];
            rhs[0] = 6.0 * ((y[1] - y[0]) / h[0] - s0);
            for i in 1..n {
                sub[i] = h[i - 1];
                diag[i] = 2.0 * (h[i - 1] + h[i]);
                sup[i] = h[i];
                rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
            }
            sub[n] = h[n - 1];
            diag[n] = 2.0 * h[n - 1];
            rhs[n] = 6.0 * (s1 - (y[n] - y[n - 1]) / h[n - 1]);
            for (i, m) in tridiagonal(&sub, &diag, &sup, &rhs).into_iter().enumerate() {
                second[i][j] = m;
            }
        }
        Some(Self { knots, points, second })
    }

    /// Total chord length (rad): the parameter runs over `[0, length]`.
    pub fn length(&self) -> Real {
        self.knots.last().copied().unwrap_or(0.0)
    }

    /// Number of pieces.
    pub fn pieces(&self) -> usize {
        self.knots.len() - 1
    }

    /// `(q, q', q'')` (rad, rad/rad, 1/rad) at parameter `u` (rad, clamped to the range); the
    /// waypoints exactly at their knots.
    pub fn eval(&self, u: Real) -> (Vec<Real>, Vec<Real>, Vec<Real>) {
        let u = u.clamp(0.0, self.length());
        let i = self.knots.partition_point(|&k| k <= u).clamp(1, self.pieces()) - 1;
        let (u0, u1) = (self.knots[i], self.knots[i + 1]);
        let h = u1 - u0;
        let dof = self.points[0].len();
        let (mut q, mut dq, mut ddq) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
        for j in 0..dof {
            let y = (self.points[i][j], self.points[i + 1][j]);
            let m = (self.second[i][j], self.second[i + 1][j]);
            (q[j], dq[j], ddq[j]) = piece_jet(y, m, h, u1 - u, u - u0);
        }
        (q, dq, ddq)
    }

    /// The derivative bounds of piece `i`: `|q'|` at its ends and at the vertex of the quadratic
    /// `q'` when inside, `|q''|` at its ends (it is linear), `|q'''|` its constant value.
    pub fn piece_bounds(&self, i: usize) -> PieceBounds {
        let h = self.knots[i + 1] - self.knots[i];
        let dof = self.points[0].len();
        let mut out = PieceBounds { d1: vec![0.0; dof], d2: vec![0.0; dof], d3: vec![0.0; dof] };
        for j in 0..dof {
            let y = (self.points[i][j], self.points[i + 1][j]);
            let m = (self.second[i][j], self.second[i + 1][j]);
            let slope = |b: Real| piece_jet(y, m, h, h - b, b).1.abs();
            let mut d1 = slope(0.0).max(slope(h));
            if m.0 * m.1 < 0.0 {
                // q'' = (M_i a + M_{i+1} b)/h vanishes inside the piece.
                d1 = d1.max(slope(m.0 * h / (m.0 - m.1)));
            }
            out.d1[j] = d1;
            out.d2[j] = m.0.abs().max(m.1.abs());
            out.d3[j] = (m.1 - m.0).abs() / h;
        }
        out
    }

    /// The last waypoint (rad).
    pub fn end(&self) -> &[Real] {
        &self.points[self.points.len() - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_the_waypoints_and_keeps_a_line_straight() {
        // One joint on uneven knots: chord length = u, and the spline is the line itself.
        let us = [0.0, 0.3, 0.5, 0.9, 1.2];
        let path: Vec<Vec<Real>> = us.iter().map(|&u| vec![u]).collect();
        let s = JointSpline::new(&path).expect("spline");
        for (u, p) in us.iter().zip(&path) {
            assert!((s.eval(*u).0[0] - p[0]).abs() < 1e-12);
        }
        let (_, d, dd) = s.eval(0.7);
        assert!((d[0] - 1.0).abs() < 1e-9 && dd[0].abs() < 1e-9, "a line stays a line: {d:?} {dd:?}");
        // C¹ and C² at an inner knot.
        let (a, b) = (s.eval(0.5 - 1e-9), s.eval(0.5 + 1e-9));
        assert!((a.1[0] - b.1[0]).abs() < 1e-6 && (a.2[0] - b.2[0]).abs() < 1e-6);
    }
}
