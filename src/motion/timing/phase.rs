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

use super::blend::{BlendedPath, Jet, Piece};
use crate::math::Real;
use crate::motion::timing::error::TimingError;

/// Target number of grid intervals over the whole path.
pub const GRID_INTERVALS: usize = 1000;
/// Smallest number of grid intervals per radian of arc turn.
pub const ARC_INTERVALS_PER_RAD: Real = 32.0;
/// Factor on the limits inside arcs, covering the interval interiors (see the module doc).
pub const ARC_MARGIN: Real = 0.995;
/// Relative tolerance of the profile's own limit check.
const CHECK_TOLERANCE: Real = 1e-12;

/// One linear constraint `cx·x + cu·u ≤ b` of an interval.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Lin {
    cx: Real,
    cu: Real,
    b: Real,
}

/// The bounds of one interval apart from the reach constraint `0 ≤ x + 2Δu ≤ hi_{k+1}`.
#[derive(Debug, Clone, PartialEq)]
enum Bounds {
    /// On a line (`q'` constant, `q'' = 0`): `x ≤ x_max`, `|u| ≤ u_max`.
    Line { x_max: Real, u_max: Real },
    /// On an arc: `x ≤ x_max`, `x + 2Δu ≤ x_max_right`, and the acceleration bounds at both
    /// ends as linear constraints; `fixed_top` is the top of `K_k` from every constraint but
    /// the reach `x + 2Δu ≤ hi_{k+1}` (the only one that changes between passes).
    Arc { x_max: Real, x_max_right: Real, accel: Vec<Lin>, fixed_top: Real },
}

/// One grid interval: a slice `[sigma, sigma + delta]` of piece `piece`.
#[derive(Debug, Clone, PartialEq)]
struct Interval {
    piece: usize,
    sigma: Real,
    delta: Real,
    bounds: Bounds,
}

/// The speed profile: `x_k = ṡ²` at the grid points, `u_k` and start times per interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    intervals: Vec<Interval>,
    x: Vec<Real>,
    u: Vec<Real>,
    t: Vec<Real>,
}

/// Largest `x = ṡ²` allowed by the velocity bounds (tightened by [`ARC_MARGIN`]) at `jet`.
fn velocity_bound(jet: &Jet, vmax: &[Real]) -> Real {
    jet.dq.iter().zip(vmax).map(|(d, v)| (ARC_MARGIN * v / d).powi(2)).fold(Real::INFINITY, Real::min)
}

/// The constant bounds of a line with unit direction `dir`.
fn line_bounds(dir: &[Real], vmax: &[Real], amax: &[Real]) -> Bounds {
    let u_max = dir.iter().zip(amax).map(|(d, a)| a / d.abs()).fold(Real::INFINITY, Real::min);
    let x_max = dir.iter().zip(vmax).map(|(d, v)| (v / d).powi(2)).fold(Real::INFINITY, Real::min);
    Bounds::Line { x_max, u_max }
}

/// The bounds of the arc slice `[sigma, end]` of piece `p`.
fn arc_bounds(p: &Piece, sigma: Real, end: Real, vmax: &[Real], amax: &[Real]) -> Bounds {
    let (mut left, mut right) = (Jet::default(), Jet::default());
    p.eval(sigma, &mut left);
    p.eval(end, &mut right);
    let two_delta = 2.0 * (end - sigma);
    let mut accel = Vec::with_capacity(4 * amax.len());
    for (j, a) in amax.iter().enumerate() {
        let a = a * ARC_MARGIN;
        let (dl, ddl, dr, ddr) = (left.dq[j], left.ddq[j], right.dq[j], right.ddq[j]);
        // q̈ at the left end: q'_l u + q''_l x; at the right end: q'_r u + q''_r (x + 2Δu).
        for (cx, cu) in [(ddl, dl), (ddr, dr + two_delta * ddr)] {
            accel.push(Lin { cx, cu, b: a });
            accel.push(Lin { cx: -cx, cu: -cu, b: a });
        }
    }
    let (x_max, x_max_right) = (velocity_bound(&left, vmax), velocity_bound(&right, vmax));
    let mut fixed = accel.clone();
    fixed.extend(fixed_arc_constraints(x_max, two_delta));
    let fixed_top = top_of_controllable(&fixed);
    Bounds::Arc { x_max, x_max_right, accel, fixed_top }
}

/// An arc interval's constraints besides its acceleration bounds and the reach
/// `x + 2Δu ≤ hi_{k+1}`: `x ≤ x_max`, `x ≥ 0`, `x + 2Δu ≥ 0`.
fn fixed_arc_constraints(x_max: Real, two_delta: Real) -> [Lin; 3] {
    [Lin { cx: 1.0, cu: 0.0, b: x_max }, Lin { cx: -1.0, cu: 0.0, b: 0.0 }, Lin { cx: -1.0, cu: -two_delta, b: 0.0 }]
}

impl Interval {
    /// The reach constraint `x + 2Δu ≤ min(x_max_right, hi_next)` of an arc interval.
    fn reach(&self, x_max_right: Real, hi_next: Real) -> Lin {
        Lin { cx: 1.0, cu: 2.0 * self.delta, b: x_max_right.min(hi_next) }
    }

    /// The top of `K_k` given `hi_next`, the top of `K_{k+1}`: for an arc, the fixed top and
    /// the reach paired with every lower bound on `u` (the same pairs as eliminating all).
    fn top(&self, hi_next: Real) -> Real {
        match &self.bounds {
            Bounds::Line { x_max, u_max } => x_max.min(hi_next + 2.0 * self.delta * u_max),
            Bounds::Arc { x_max, x_max_right, accel, fixed_top } => {
                let reach = self.reach(*x_max_right, hi_next);
                let fixed = fixed_arc_constraints(*x_max, 2.0 * self.delta);
                fixed_top.min(paired_top(accel, &reach)).min(paired_top(&fixed, &reach)).max(0.0)
            }
        }
    }

    /// The largest `u` at `x` that lands in `[0, hi_next]`.
    fn largest_control(&self, x: Real, hi_next: Real) -> Real {
        match &self.bounds {
            Bounds::Line { x_max, u_max } => u_max.min((hi_next.min(*x_max) - x) / (2.0 * self.delta)),
            Bounds::Arc { x_max_right, accel, .. } => accel
                .iter()
                .chain(&[self.reach(*x_max_right, hi_next)])
                .filter(|c| c.cu > 0.0)
                .map(|c| (c.b - c.cx * x) / c.cu)
                .fold(Real::INFINITY, Real::min),
        }
    }
}

/// Largest `x` (at least 0) for which some `u` satisfies all of `cons` (Fourier–Motzkin on
/// `u`: the bounds `x ≤ b/cx`, and every lower bound on `u` paired with every upper bound).
fn top_of_controllable(cons: &[Lin]) -> Real {
    let mut hi = Real::INFINITY;
    for c in cons.iter().filter(|c| c.cu == 0.0 && c.cx > 0.0) {
        hi = hi.min(c.b / c.cx);
    }
    for h in cons.iter().filter(|c| c.cu > 0.0) {
        hi = hi.min(paired_top(cons, h));
    }
    hi.max(0.0)
}

/// The smallest bound on `x` from pairing the upper bound `h` on `u` with every lower bound
/// on `u` of `lows` (infinite when none pairs).
fn paired_top(lows: &[Lin], h: &Lin) -> Real {
    let mut hi = Real::INFINITY;
    for l in lows.iter().filter(|c| c.cu < 0.0) {
        let coef = h.cu * l.cx - l.cu * h.cx;
        if coef > 0.0 {
            hi = hi.min((h.cu * l.b - l.cu * h.b) / coef);
        }
    }
    hi
}

fn grid(path: &BlendedPath, vmax: &[Real], amax: &[Real]) -> Vec<Interval> {
    let h = path.length() / GRID_INTERVALS as Real;
    let mut out = Vec::with_capacity(GRID_INTERVALS + 2 * path.pieces().len());
    let mut jet = Jet::default();
    for (piece, p) in path.pieces().iter().enumerate() {
        let mut n = (p.length / h).ceil().max(1.0);
        if p.turn > 0.0 {
            n = n.max((p.turn * ARC_INTERVALS_PER_RAD).ceil()).max(2.0);
        }
        p.eval(0.0, &mut jet);
        let line = line_bounds(&jet.dq, vmax, amax);
        let n = n as usize;
        for i in 0..n {
            let (sigma, end) = (p.length * i as Real / n as Real, p.length * (i + 1) as Real / n as Real);
            let bounds = if p.turn > 0.0 { arc_bounds(p, sigma, end, vmax, amax) } else { line.clone() };
            out.push(Interval { piece, sigma, delta: end - sigma, bounds });
        }
    }
    out
}

impl Profile {
    /// Solves the profile of `path` under `vmax`, `amax` (rad/s, rad/s², already scaled).
    pub fn solve(path: &BlendedPath, vmax: &[Real], amax: &[Real]) -> Result<Self, TimingError> {
        let intervals = grid(path, vmax, amax);
        let n = intervals.len();
        // Grid point k + 1 is a stop when interval k ends a piece that stops.
        let stop_after = |k: usize| {
            k + 1 == n
                || (intervals[k + 1].piece != intervals[k].piece && path.pieces()[intervals[k].piece].stop_at_end)
        };
        let mut hi = vec![0.0; n + 1];
        for k in (0..n).rev() {
            hi[k] = if k == 0 || stop_after(k - 1) { 0.0 } else { intervals[k].top(hi[k + 1]).max(0.0) };
        }
        let (mut x, mut u, mut t) = (vec![0.0; n + 1], vec![0.0; n], vec![0.0; n + 1]);
        for (k, iv) in intervals.iter().enumerate() {
            let two_delta = 2.0 * iv.delta;
            x[k + 1] = (x[k] + two_delta * iv.largest_control(x[k], hi[k + 1])).clamp(0.0, hi[k + 1]);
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
        for (k, iv) in self.intervals.iter().enumerate() {
            let span = self.t[k + 1] - self.t[k];
            // On a line the speed is monotone and the acceleration constant within an interval.
            let middle = if matches!(iv.bounds, Bounds::Arc { .. }) { 0.5 * span } else { 0.0 };
            for tau in [0.0, middle, span] {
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
