//! Jerk-limited timing of a joint polyline on the controller's clock: each straight joint
//! motion `q_a → q_b` (`q = q_a + s Δq`, `s ∈ [0, 1]`) follows the time-optimal rest-to-rest
//! S-curve ([`super::scurve`]) under the path-parameter bounds `V = min_j v_j/|Δq_j|`,
//! `A = min_j a_j/|Δq_j|`, `J = min_j j_j/|Δq_j|` (the tightest joint decides each), and
//! comes to rest at every waypoint, so the motion stays exactly on the certified polyline.
//!
//! **Clock.** Each motion's duration `T*` is rounded up to a whole number of periods,
//! `T = ⌈T*/dt⌉ dt`, by the uniform time scaling `s(t) = S(t T*/T)`: velocity, acceleration
//! and jerk shrink by `r = T*/T ≤ 1`, `r²`, `r³`, so every bound still holds, and every stop
//! lands exactly on a sample. Acceleration is continuous (zero at the stops); a straight move
//! is the synchronised (phase-synchronised, in Ruckig's terms) time-optimal motion plus less
//! than one period.

use super::scurve::SCurve;
use crate::math::Real;
use crate::motion::TrajectoryPoint;
use crate::motion::timing::error::TimingError;
use crate::motion::timing::grid::grid_periods as periods;

/// One timed straight joint motion.
#[derive(Debug, Clone, PartialEq)]
struct Motion {
    start: Vec<Real>,
    delta: Vec<Real>,
    /// Start time (s), a whole number of periods.
    t0: Real,
    /// Duration on the clock (s), a whole number of periods.
    duration: Real,
    /// Time scale `r = T*/T` (≤ 1).
    scale: Real,
    curve: SCurve,
}

/// A jerk-limited, stop-at-every-waypoint timing of a polyline, on a `dt` grid.
#[derive(Debug, Clone, PartialEq)]
pub struct JerkPath {
    motions: Vec<Motion>,
    end: Vec<Real>,
    dt: Real,
    periods: usize,
}

/// The path-parameter bound for `limits` along `delta`: `min_j limit_j / |Δq_j|`.
fn bound(limits: &[Real], delta: &[Real]) -> Real {
    limits.iter().zip(delta).map(|(l, d)| l / d.abs()).fold(Real::INFINITY, Real::min)
}

impl JerkPath {
    /// Times `path` (rad) under already scaled `vmax`, `amax`, `jmax` (rad/s, rad/s², rad/s³),
    /// on a `dt` (s) grid; `dt` grows when more than `max_points` samples would be needed.
    pub fn new(
        path: &[Vec<Real>],
        vmax: &[Real],
        amax: &[Real],
        jmax: &[Real],
        dt: Real,
        max_points: usize,
    ) -> Result<Self, TimingError> {
        let end = path.last().ok_or(TimingError::Empty)?.clone();
        for (joint, &jerk) in jmax.iter().enumerate() {
            if !(jerk > 0.0 && jerk.is_finite()) {
                return Err(TimingError::BadJerk { joint, jerk });
            }
        }
        let mut curves = Vec::with_capacity(path.len().saturating_sub(1));
        for w in path.windows(2) {
            let delta: Vec<Real> = w[0].iter().zip(&w[1]).map(|(a, b)| b - a).collect();
            let (v, a, j) = (bound(vmax, &delta), bound(amax, &delta), bound(jmax, &delta));
            if !(v.is_finite() && a.is_finite() && j.is_finite()) {
                continue; // a zero-length motion takes no time
            }
            curves.push((w[0].clone(), delta, SCurve::rest_to_rest(1.0, v, a, j)));
        }
        // Each motion rounds up by less than one period: grow `dt` so the samples fit.
        let total: Real = curves.iter().map(|c| c.2.duration()).sum();
        let budget = max_points.max(2 + curves.len()) - 1 - curves.len();
        let dt = if total / dt > budget as Real { total / budget as Real } else { dt };
        let mut motions = Vec::with_capacity(curves.len());
        let mut clock = 0;
        for (start, delta, curve) in curves {
            let n = periods(curve.duration(), dt).max(1);
            let duration = n as Real * dt;
            let scale = (curve.duration() / duration).min(1.0);
            motions.push(Motion { start, delta, t0: clock as Real * dt, duration, scale, curve });
            clock += n;
        }
        Ok(Self { motions, end, dt, periods: clock })
    }

    /// The sample period (s).
    pub fn dt(&self) -> Real {
        self.dt
    }

    /// Duration (s): a whole number of periods.
    pub fn duration(&self) -> Real {
        self.periods as Real * self.dt
    }

    /// Number of periods in the duration.
    pub fn periods(&self) -> usize {
        self.periods
    }

    /// Start and end times (s) of every straight motion.
    pub fn motion_times(&self) -> Vec<(Real, Real)> {
        self.motions.iter().map(|m| (m.t0, m.t0 + m.duration)).collect()
    }

    /// Positions (rad), velocities (rad/s) and accelerations (rad/s²) at `t` (s); at rest at
    /// the goal from the duration on.
    pub fn sample(&self, t: Real) -> TrajectoryPoint {
        let idx = self.motions.partition_point(|m| m.t0 + m.duration <= t);
        let Some(m) = self.motions.get(idx) else {
            return TrajectoryPoint::at_rest(t, &self.end);
        };
        let r = m.scale;
        let (s, ds, dds) = m.curve.state((t - m.t0) * r);
        let (ds, dds) = (ds * r, dds * r * r);
        TrajectoryPoint {
            time_from_start: t,
            positions: m.start.iter().zip(&m.delta).map(|(a, d)| a + s * d).collect(),
            velocities: m.delta.iter().map(|d| ds * d).collect(),
            accelerations: m.delta.iter().map(|d| dds * d).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stop_is_on_the_grid_and_the_bounds_hold_by_finite_differences() {
        let path = vec![vec![0.0, 0.0], vec![1.0, -0.5], vec![1.0, 0.7]];
        let (v, a, j) = ([3.0, 2.0], [10.0, 5.0], [50.0, 30.0]);
        let dt = 0.004;
        let timed = JerkPath::new(&path, &v, &a, &j, dt, 100_000).expect("timed");
        for (t0, t1) in timed.motion_times() {
            assert_eq!(periods(t0, dt) as Real * dt, t0);
            assert_eq!(periods(t1, dt) as Real * dt, t1);
            assert!(timed.sample(t1 - 1e-12).velocities.iter().all(|x| x.abs() < 1e-6));
        }
        let samples: Vec<_> = (0..=timed.periods()).map(|k| timed.sample(k as Real * dt)).collect();
        for w in samples.windows(2) {
            for jn in 0..2 {
                let jerk = (w[1].accelerations[jn] - w[0].accelerations[jn]) / dt;
                let acc = (w[1].velocities[jn] - w[0].velocities[jn]) / dt;
                assert!(jerk.abs() <= j[jn] * (1.0 + 1e-9), "jerk {jerk}");
                assert!(acc.abs() <= a[jn] * (1.0 + 1e-9), "acc {acc}");
            }
        }
        let last = samples.last().expect("samples");
        assert!(last.positions.iter().zip(&path[2]).all(|(x, y)| (x - y).abs() < 1e-12));
    }
}
