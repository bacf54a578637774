//! Jerk-limited timing that passes through a polyline's inner waypoints without stopping: the
//! joints follow a C² cubic spline through the waypoints ([`super::spline`], parameter `u` the
//! chord length), and `u(t)` is one time-optimal rest-to-rest S-curve ([`super::scurve`]) with
//! path bounds `V`, `A`, `J` chosen so that every joint keeps its limits everywhere:
//!
//! - velocity `q̇ = q' u̇`: `|q_j'| V ≤ v_j`;
//! - acceleration `q̈ = q'' u̇² + q' ü`: `|q_j'| A + |q_j''| V² ≤ a_j`;
//! - jerk `q⃛ = q''' u̇³ + 3 q'' u̇ ü + q' u⃛`: `|q_j'| J + 3 |q_j''| V A + |q_j'''| V³ ≤ j_j`,
//!
//! each with the largest `|q'|`, `|q''|`, `|q'''|` of every spline piece (exact: `q'` is
//! quadratic, `q''` linear, `q'''` constant on a piece). The S-curve's speed, acceleration and
//! jerk never exceed `V`, `A`, `J`, so the joint limits hold at every instant, and the
//! acceleration is continuous (`q''` and `u̇`, `ü` are). Among a grid of `V` (fractions of its
//! largest value) and `A` (fractions of the largest the `V` leaves), the `J` they leave gives
//! the S-curve, and the shortest one is kept. At rest at both ends (`u̇ = ü = 0`).
//!
//! [`super::jerk_chain`] decides which waypoints a motion stops at (runs of these splines). The
//! spline leaves the certified polyline (it passes through its waypoints, not along its
//! edges), so [`crate::motion::delivery::deliver`] verifies the samples against the continuous collision
//! certificate and falls back to stopping at every waypoint ([`super::jerk_timing`]).

use super::scurve::SCurve;
use super::spline::{JointSpline, PieceBounds};
use crate::math::Real;
use crate::motion::TrajectoryPoint;

/// Share of each limit the bounds use (the rest absorbs round-off).
const MARGIN: Real = 1.0 - 1e-6;
/// Fractions of the largest path speed tried.
const SPEED_STEPS: usize = 20;
/// Fractions of the largest path acceleration tried for each speed.
const ACCELERATION_STEPS: usize = 10;

/// A spline through the waypoints timed by one S-curve (see the module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct JerkSpline {
    spline: JointSpline,
    curve: SCurve,
}

/// The largest `x ≥ 0` with `d·x + used ≤ limit` for every entry: `(limit − used)/d`; infinite
/// where `d = 0` and the limit holds, negative where `used` already exceeds it.
fn room(limit: Real, used: Real, d: Real) -> Real {
    let left = limit * MARGIN - used;
    if d > 0.0 {
        left / d
    } else if left >= 0.0 {
        Real::INFINITY
    } else {
        -1.0
    }
}

/// The smallest `room` over every piece and joint, `used` computed from the piece's bounds.
fn min_room(bounds: &[PieceBounds], limits: &[Real], used: impl Fn(&PieceBounds, usize) -> Real) -> Real {
    bounds
        .iter()
        .flat_map(|b| (0..limits.len()).map(move |j| (b, j)))
        .map(|(b, j)| room(limits[j], used(b, j), b.d1[j]))
        .fold(Real::INFINITY, Real::min)
}

impl JerkSpline {
    /// Times `path` (rad) under already scaled `vmax`, `amax`, `jmax` (rad/s, rad/s², rad/s³);
    /// `None` with fewer than three distinct waypoints (a straight move keeps its exact
    /// S-curve) or when the spline's curvature leaves no room for motion.
    pub fn new(path: &[Vec<Real>], vmax: &[Real], amax: &[Real], jmax: &[Real]) -> Option<Self> {
        Self::through(path, vmax, amax, jmax).filter(|s| s.spline.pieces() >= 2)
    }

    /// As [`JerkSpline::new`], two distinct waypoints included (the spline is then their chord,
    /// and the S-curve the straight move's).
    pub fn through(path: &[Vec<Real>], vmax: &[Real], amax: &[Real], jmax: &[Real]) -> Option<Self> {
        let spline = JointSpline::new(path)?;
        let bounds: Vec<PieceBounds> = (0..spline.pieces()).map(|i| spline.piece_bounds(i)).collect();
        let top_speed = min_room(&bounds, vmax, |_, _| 0.0);
        let mut best: Option<SCurve> = None;
        for vi in 1..=SPEED_STEPS {
            let v = top_speed * vi as Real / SPEED_STEPS as Real;
            let top_acc = min_room(&bounds, amax, |b, j| b.d2[j] * v * v);
            if !(v.is_finite() && v > 0.0 && top_acc > 0.0 && top_acc.is_finite()) {
                continue;
            }
            for ai in 1..=ACCELERATION_STEPS {
                let a = top_acc * ai as Real / ACCELERATION_STEPS as Real;
                let jerk = min_room(&bounds, jmax, |b, j| 3.0 * b.d2[j] * v * a + b.d3[j] * v.powi(3));
                if !(jerk > 0.0 && jerk.is_finite()) {
                    continue;
                }
                let curve = SCurve::rest_to_rest(spline.length(), v, a, jerk);
                if best.is_none_or(|b| curve.duration() < b.duration()) {
                    best = Some(curve);
                }
            }
        }
        let curve = best.filter(|c| c.duration().is_finite())?;
        Some(Self { spline, curve })
    }

    /// Duration (s) before rounding to the clock.
    pub fn duration(&self) -> Real {
        self.curve.duration()
    }

    /// The last waypoint (rad).
    pub fn end(&self) -> &[Real] {
        self.spline.end()
    }

    /// Positions (rad), velocities (rad/s) and accelerations (rad/s²) at `t` (s), clamped to
    /// `[0, duration]`.
    pub fn sample(&self, t: Real) -> TrajectoryPoint {
        let (u, du, ddu) = self.curve.state(t);
        let (q, d1, d2) = self.spline.eval(u);
        TrajectoryPoint {
            time_from_start: t,
            velocities: d1.iter().map(|d| d * du).collect(),
            accelerations: d1.iter().zip(&d2).map(|(d, dd)| dd * du * du + d * ddu).collect(),
            positions: q,
        }
    }
}
