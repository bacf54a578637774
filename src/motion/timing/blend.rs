//! A joint polyline with circular blends at its corners (Kunz & Stilman 2012, "Time-optimal
//! trajectory generation for path following with bounded acceleration and velocity"),
//! parameterised by arc length `s` (rad of joint-space Euclidean length).
//!
//! At the corner `q_i` between unit directions `u_{i-1}` and `u_i`, turning by
//! `α = ∠(u_{i-1}, u_i)`, the blend is the circle tangent to both segments at distance
//! `ℓ = min(L_{i-1}/2, L_i/2, δ sin(α/2) / (1 − cos(α/2)))` from the corner, of radius
//! `r = ℓ / tan(α/2)` (Kunz & Stilman's blend): the arc's midpoint, its farthest point from the
//! polyline, is at most `δ` from the corner, and the half-segment rule keeps neighbouring
//! blends apart. The arc lies in the triangle `(q_i − ℓu_{i-1}, q_i, q_i + ℓu_i)`, so it stays
//! inside any box (joint limits) that holds the polyline. A corner that turns back (`α ≈ π`) or
//! whose arc would be degenerate keeps its sharp corner and becomes a stop (the tangent jumps
//! there).

use crate::math::Real;

/// Default largest distance (rad, joint-space Euclidean) of a blend from its corner: MoveIt's
/// TOTG default `path_tolerance`. For the paper's arm it moves the tool at most about 79 mm off
/// the corner (788 mm/rad); the result is re-verified for collision before it is returned.
pub const DEFAULT_MAX_DEVIATION: Real = 0.1;
/// Turns smaller than this (rad) are treated as straight.
const STRAIGHT_TURN: Real = 1e-9;
/// Turns closer than this (rad) to a reversal keep their sharp corner and stop there.
const REVERSAL_MARGIN: Real = 1e-6;
/// Points closer than this (rad) to the previous one are dropped.
const DUPLICATE: Real = 1e-12;

/// The shape of one piece of the blended path, in its local arc length `σ ∈ [0, length]`.
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// `q = start + σ dir`, `|dir| = 1`.
    Line { start: Vec<Real>, dir: Vec<Real> },
    /// `q = center + r (x cos(σ/r) + y sin(σ/r))`, `x ⟂ y` unit vectors.
    Arc { center: Vec<Real>, x: Vec<Real>, y: Vec<Real>, radius: Real },
}

/// One line or arc of the blended path.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    shape: Shape,
    /// Arc length at the start of the piece (rad).
    pub s0: Real,
    /// Length of the piece (rad).
    pub length: Real,
    /// Turning angle (rad): 0 for a line.
    pub turn: Real,
    /// The tangent jumps at the end of this piece, so the motion must be at rest there.
    pub stop_at_end: bool,
}

/// Position `q` (rad), tangent `dq/ds` and curvature vector `d²q/ds²` (1/rad) at one `s`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Jet {
    /// `q(s)` (rad).
    pub q: Vec<Real>,
    /// `q'(s)`, unit length.
    pub dq: Vec<Real>,
    /// `q''(s)` (1/rad).
    pub ddq: Vec<Real>,
}

impl Piece {
    /// True for a straight piece (a stretch of one of the polyline's edges).
    pub fn is_line(&self) -> bool {
        matches!(self.shape, Shape::Line { .. })
    }

    /// Writes the jet at local arc length `sigma` (rad, clamped to the piece) into `out`.
    pub fn eval(&self, sigma: Real, out: &mut Jet) {
        let sigma = sigma.clamp(0.0, self.length);
        out.q.clear();
        out.dq.clear();
        out.ddq.clear();
        match &self.shape {
            Shape::Line { start, dir } => {
                out.q.extend(start.iter().zip(dir).map(|(a, d)| a + sigma * d));
                out.dq.extend_from_slice(dir);
                out.ddq.extend(dir.iter().map(|_| 0.0));
            }
            Shape::Arc { center, x, y, radius } => {
                let (sin, cos) = (sigma / radius).sin_cos();
                for ((c, xi), yi) in center.iter().zip(x).zip(y) {
                    out.q.push(c + radius * (xi * cos + yi * sin));
                    out.dq.push(-xi * sin + yi * cos);
                    out.ddq.push(-(xi * cos + yi * sin) / radius);
                }
            }
        }
    }
}

/// The blended path: lines and arcs, joined with a continuous tangent except at stops.
#[derive(Debug, Clone, PartialEq)]
pub struct BlendedPath {
    pieces: Vec<Piece>,
    length: Real,
    arcs: usize,
}

fn sub(a: &[Real], b: &[Real]) -> Vec<Real> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

fn norm(a: &[Real]) -> Real {
    a.iter().map(|x| x * x).sum::<Real>().sqrt()
}

fn axpy(a: &[Real], k: Real, d: &[Real]) -> Vec<Real> {
    a.iter().zip(d).map(|(x, y)| x + k * y).collect()
}

impl BlendedPath {
    /// Blends the corners of `path` (rad) with arcs at most `max_deviation` (rad) from them; a
    /// non-positive `max_deviation` keeps every corner sharp (a stop).
    pub fn new(path: &[Vec<Real>], max_deviation: Real) -> Self {
        let mut pts: Vec<&Vec<Real>> = Vec::with_capacity(path.len());
        for p in path {
            if pts.last().is_none_or(|last| norm(&sub(p, last)) > DUPLICATE) {
                pts.push(p);
            }
        }
        let lens: Vec<Real> = pts.windows(2).map(|w| norm(&sub(w[1], w[0]))).collect();
        let dirs: Vec<Vec<Real>> =
            pts.windows(2).zip(&lens).map(|(w, l)| sub(w[1], w[0]).iter().map(|d| d / l).collect()).collect();
        // Per corner: (turn α, blend distance ℓ, stop).
        let mut corners = vec![(0.0, 0.0, false)];
        for i in 1..dirs.len() {
            let alpha = 2.0 * (norm(&sub(&dirs[i], &dirs[i - 1])) / 2.0).min(1.0).asin();
            let half = alpha / 2.0;
            let ell = (lens[i - 1] / 2.0).min(lens[i] / 2.0).min(max_deviation * half.sin() / (1.0 - half.cos()));
            let radius = ell / half.tan();
            corners.push(if alpha < STRAIGHT_TURN {
                (0.0, 0.0, false)
            } else if alpha > std::f64::consts::PI - REVERSAL_MARGIN || radius.is_nan() || radius <= DUPLICATE {
                (0.0, 0.0, true)
            } else {
                (alpha, ell, false)
            });
        }
        corners.push((0.0, 0.0, false));
        let mut path = BlendedPath { pieces: Vec::new(), length: 0.0, arcs: 0 };
        for (i, dir) in dirs.iter().enumerate() {
            let (_, ell_in, _) = corners[i];
            let (turn, ell_out, stop) = corners[i + 1];
            let start = if ell_in > 0.0 { axpy(pts[i], ell_in, dir) } else { pts[i].clone() };
            let line = Shape::Line { start, dir: dir.clone() };
            path.push(line, lens[i] - ell_in - ell_out, 0.0, stop || (i + 1 == dirs.len()));
            if turn > 0.0 {
                let next = &dirs[i + 1];
                let radius = ell_out / (turn / 2.0).tan();
                let inward = axpy(next, -next.iter().zip(dir).map(|(a, b)| a * b).sum::<Real>(), dir);
                let n = norm(&inward);
                let x: Vec<Real> = inward.iter().map(|v| -v / n).collect();
                let arc_start = axpy(pts[i + 1], -ell_out, dir);
                let center = axpy(&arc_start, -radius, &x);
                path.push(Shape::Arc { center, x, y: dir.clone(), radius }, turn * radius, turn, false);
                path.arcs += 1;
            }
        }
        path
    }

    fn push(&mut self, shape: Shape, length: Real, turn: Real, stop_at_end: bool) {
        if length > DUPLICATE {
            self.pieces.push(Piece { shape, s0: self.length, length, turn, stop_at_end });
            self.length += length;
        } else if let Some(last) = self.pieces.last_mut() {
            last.stop_at_end |= stop_at_end;
        }
    }

    /// Total arc length (rad).
    pub fn length(&self) -> Real {
        self.length
    }

    /// The lines and arcs, in order.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// Number of blended corners.
    pub fn arcs(&self) -> usize {
        self.arcs
    }

    /// Index of the piece holding arc length `s` (rad); the later one at a junction.
    pub fn piece_at(&self, s: Real) -> usize {
        self.pieces.partition_point(|p| p.s0 + p.length <= s).min(self.pieces.len().saturating_sub(1))
    }

    /// The jet at arc length `s` (rad, clamped to the path); `None` for an empty path.
    pub fn eval(&self, s: Real) -> Option<Jet> {
        let piece = self.pieces.get(self.piece_at(s))?;
        let mut jet = Jet::default();
        piece.eval(s - piece.s0, &mut jet);
        Some(jet)
    }
}
