//! The time-optimal speed profile along a [`BlendedPath`] under per-joint velocity and
//! acceleration bounds, by reachability analysis on a grid of the arc length `s` (TOPP-RA,
//! Pham & Pham 2018, with the constraints of Kunz & Stilman 2012).
//!
//! **Model.** With `x = ṡ²` and `u = s̈`, the joint velocity is `q̇ = q'(s) ṡ` and the joint
//! acceleration `q̈ = q'(s) u + q''(s) x`. On each grid interval `[s_k, s_k + Δ]` the path
//! acceleration `u` is constant, so `x_{k+1} = x_k + 2Δu`. The bounds `|q̇_j| ≤ v_j` and
//! `|q̈_j| ≤ a_j` are imposed at *both* ends of every interval, with the derivatives of the
//! interval's own piece (one-sided at a line–arc junction, where `q''` jumps). Every constraint
//! is linear in `(x_k, u)`: `c_x x + c_u u ≤ b`.
//!
//! **Backward pass.** `K_N = {0}` (rest at the goal). The controllable set `K_k = [0, hi_k]` is
//! the set of `x_k` for which some `u` satisfies interval `k`'s constraints and lands in
//! `K_{k+1}`. For box bounds the feasible `u` at fixed `x` is one interval, so eliminating `u`
//! (Fourier–Motzkin: every lower bound on `u` paired with every upper bound) gives `hi_k`
//! exactly as the smallest of a few dozen linear bounds on `x`; no LP solver is needed.
//! **Forward pass.** From `x_0 = 0`, take the largest feasible `u` that stays in `K_{k+1}`.
//! Time per interval: `Δt = 2Δ / (√x_k + √x_{k+1})`.
//!
//! **Exactness.** On lines `q'` is constant and `q'' = 0`, so the bounds at the interval ends
//! hold over the whole interval. On arcs `q'` turns by at most `1/ARC_INTERVALS_PER_RAD` rad per
//! interval and the bounds are tightened by [`ARC_MARGIN`] to cover the interior; the profile is
//! then checked against the untightened limits at both ends and the middle of every interval.

use super::blend::{BlendedPath, Jet};
use super::timing::TimingError;
use crate::math::Real;

/// Target number of grid intervals over the whole path.
pub const GRID_INTERVALS: usize = 1000;
/// Smallest number of grid intervals per radian of arc turn.
pub const ARC_INTERVALS_PER_RAD: Real = 32.0;
/// Factor on the limits inside arcs, covering the interval interiors (see the module doc).
pub const ARC_MARGIN: Real = 0.995;
/// Relative tolerance of the profile's own limit check.
const CHECK_TOLERANCE: Real = 1e-12;

/// One linear constraint `cx·x + cu·u ≤ b` of an interval.
#[derive(Debug, Clone, Copy)]
struct Lin {
    cx: Real,
    cu: Real,
    b: Real,
}

/// One grid interval: a slice `[sigma, sigma + delta]` of piece `piece`.
#[derive(Debug, Clone, PartialEq)]
struct Interval {
    piece: usize,
    sigma: Real,
    delta: Real,
    /// Path derivatives at the left and right ends (one-sided, this piece's).
    left: Jet,
    right: Jet,
    /// Limit factor: 1 on lines, [`ARC_MARGIN`] on arcs.
    margin: Real,
}

/// The speed profile: `x_k = ṡ²` at the grid points, `u_k` and start times per interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    intervals: Vec<Interval>,
    x: Vec<Real>,
    u: Vec<Real>,
    t: Vec<Real>,
}

fn velocity_bound(jet: &Jet, vmax: &[Real], margin: Real) -> Real {
    jet.dq.iter().zip(vmax).filter(|(d, _)| **d != 0.0).map(|(d, v)| (margin * v / d).powi(2)).fold(Real::INFINITY, Real::min)
}

impl Interval {
    /// Constraints on `(x_k, u)` given `hi_next`, the top of `K_{k+1}`.
    fn constraints(&self, vmax: &[Real], amax: &[Real], hi_next: Real, out: &mut Vec<Lin>) {
        out.clear();
        let two_delta = 2.0 * self.delta;
        out.push(Lin { cx: 1.0, cu: 0.0, b: velocity_bound(&self.left, vmax, self.margin) });
        out.push(Lin { cx: -1.0, cu: 0.0, b: 0.0 });
        let right_speed = velocity_bound(&self.right, vmax, self.margin).min(hi_next);
        out.push(Lin { cx: 1.0, cu: two_delta, b: right_speed });
        out.push(Lin { cx: -1.0, cu: -two_delta, b: 0.0 });
        for (j, a) in amax.iter().enumerate() {
            let a = a * self.margin;
            let (dl, ddl) = (self.left.dq[j], self.left.ddq[j]);
            let (dr, ddr) = (self.right.dq[j], self.right.ddq[j]);
            // q̈ at the right end: q'_r u + q''_r (x + 2Δu).
            for (cx, cu) in [(ddl, dl), (ddr, dr + two_delta * ddr)] {
                out.push(Lin { cx, cu, b: a });
                out.push(Lin { cx: -cx, cu: -cu, b: a });
            }
        }
    }
}

/// Largest `x` for which some `u` satisfies all of `cons` (Fourier–Motzkin on `u`).
fn top_of_controllable(cons: &[Lin]) -> Real {
    let mut hi = Real::INFINITY;
    for c in cons.iter().filter(|c| c.cu == 0.0 && c.cx > 0.0) {
        hi = hi.min(c.b / c.cx);
    }
    for l in cons.iter().filter(|c| c.cu < 0.0) {
        for h in cons.iter().filter(|c| c.cu > 0.0) {
            let coef = h.cu * l.cx - l.cu * h.cx;
            if coef > 0.0 {
                hi = hi.min((h.cu * l.b - l.cu * h.b) / coef);
            }
        }
    }
    hi.max(0.0)
}

/// Largest `u` allowed by `cons` at `x`.
fn largest_control(cons: &[Lin], x: Real) -> Real {
    cons.iter().filter(|c| c.cu > 0.0).map(|c| (c.b - c.cx * x) / c.cu).fold(Real::INFINITY, Real::min)
}

fn grid(path: &BlendedPath) -> Vec<Interval> {
    let h = path.length() / GRID_INTERVALS as Real;
    let mut out = Vec::with_capacity(GRID_INTERVALS + 2 * path.pieces().len());
    for (index, p) in path.pieces().iter().enumerate() {
        let mut n = (p.length / h).ceil().max(1.0);
        if p.turn > 0.0 {
            n = n.max((p.turn * ARC_INTERVALS_PER_RAD).ceil()).max(2.0);
        }
        let margin = if p.turn > 0.0 { ARC_MARGIN } else { 1.0 };
        let n = n as usize;
        for i in 0..n {
            let (sigma, end) = (p.length * i as Real / n as Real, p.length * (i + 1) as Real / n as Real);
            let (mut left, mut right) = (Jet::default(), Jet::default());
            p.eval(sigma, &mut left);
            p.eval(end, &mut right);
            out.push(Interval { piece: index, sigma, delta: end - sigma, left, right, margin });
        }
    }
    out
}

impl Profile {
    /// Solves the profile of `path` under `vmax`, `amax` (rad/s, rad/s², already scaled).
    pub fn solve(path: &BlendedPath, vmax: &[Real], amax: &[Real]) -> Result<Self, TimingError> {
        let intervals = grid(path);
        let n = intervals.len();
        // Grid point k + 1 is a stop when interval k ends a piece that stops.
        let stop_after =
            |k: usize| k + 1 == n || (intervals[k + 1].piece != intervals[k].piece && path.pieces()[intervals[k].piece].stop_at_end);
        let mut hi = vec![0.0; n + 1];
        let mut cons = Vec::with_capacity(4 + 4 * amax.len());
        for k in (0..n).rev() {
            intervals[k].constraints(vmax, amax, hi[k + 1], &mut cons);
            hi[k] = if k == 0 || stop_after(k - 1) { 0.0 } else { top_of_controllable(&cons) };
        }
        let (mut x, mut u, mut t) = (vec![0.0; n + 1], vec![0.0; n], vec![0.0; n + 1]);
        for (k, iv) in intervals.iter().enumerate() {
            iv.constraints(vmax, amax, hi[k + 1], &mut cons);
            let two_delta = 2.0 * iv.delta;
            x[k + 1] = (x[k] + two_delta * largest_control(&cons, x[k])).clamp(0.0, hi[k + 1]);
            u[k] = (x[k + 1] - x[k]) / two_delta;
            let dt = two_delta / (x[k].sqrt() + x[k + 1].sqrt());
            if !dt.is_finite() {
                return Err(TimingError::Stalled { s: path.pieces()[iv.piece].s0 + iv.sigma });
            }
            t[k + 1] = t[k] + dt;
        }
        let profile = Profile { intervals, x, u, t };
        profile.check(path, vmax, amax)?;
        Ok(profile)
    }

    /// Duration (s).
    pub fn duration(&self) -> Real {
        self.t.last().copied().unwrap_or(0.0)
    }

    /// `(piece, σ, ṡ, s̈)` at time `t` (s): piece index, local arc length (rad), path speed
    /// (rad/s) and path acceleration (rad/s²).
    pub fn state(&self, t: Real) -> (usize, Real, Real, Real) {
        let k = self.t[1..].partition_point(|&end| end <= t).min(self.intervals.len().saturating_sub(1));
        self.state_in(k, t - self.t[k])
    }

    /// The state `tau` (s) after the start of interval `k`, clamped to the interval.
    fn state_in(&self, k: usize, tau: Real) -> (usize, Real, Real, Real) {
        let Some(iv) = self.intervals.get(k) else {
            return (0, 0.0, 0.0, 0.0);
        };
        let tau = tau.clamp(0.0, self.t[k + 1] - self.t[k]);
        let (v0, u) = (self.x[k].sqrt(), self.u[k]);
        let sigma = (v0 * tau + 0.5 * u * tau * tau).clamp(0.0, iv.delta);
        (iv.piece, iv.sigma + sigma, (v0 + u * tau).max(0.0), u)
    }

    /// Checks the untightened limits at both ends and the middle of every interval.
    fn check(&self, path: &BlendedPath, vmax: &[Real], amax: &[Real]) -> Result<(), TimingError> {
        let mut jet = Jet::default();
        for k in 0..self.intervals.len() {
            let span = self.t[k + 1] - self.t[k];
            for tau in [0.0, 0.5 * span, span] {
                let (piece, sigma, ds, dds) = self.state_in(k, tau);
                let piece = &path.pieces()[piece];
                piece.eval(sigma, &mut jet);
                for j in 0..vmax.len() {
                    let (v, a) = (jet.dq[j] * ds, jet.dq[j] * dds + jet.ddq[j] * ds * ds);
                    for (quantity, value, limit) in [("velocity", v, vmax[j]), ("acceleration", a, amax[j])] {
                        if value.abs() > limit * (1.0 + CHECK_TOLERANCE) || !value.is_finite() {
                            let s = piece.s0 + sigma;
                            return Err(TimingError::Limit { s, joint: j, quantity, value, limit });
                        }
                    }
                }
            }
        }
        Ok(())
    }
}
