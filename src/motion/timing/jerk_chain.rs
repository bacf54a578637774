//! Which inner waypoints a jerk-limited motion stops at: a chain of rest-to-rest motions, each
//! one S-curve along a spline through consecutive waypoints ([`super::jerk_blend`]), on the
//! controller's clock.
//!
//! One S-curve along the whole spline is bounded by its sharpest bend; stopping at every
//! waypoint pays an acceleration and a deceleration per waypoint. Between the two, the chain
//! stops only where that is faster: by dynamic programming over the waypoints, the shortest
//! total of whole periods `Σ ⌈T_k/dt⌉` over every split of the path into runs of consecutive
//! waypoints (fewer stops on a tie). Paths of more than [`SPLIT_WAYPOINTS`] waypoints (a LIN
//! move's dense subdivision, smooth by construction) are timed as one run. Each run is rounded
//! up to whole periods by the uniform time scaling `t ↦ t T/(n dt)` (velocity, acceleration and
//! jerk × `r`, `r²`, `r³`, `r ≤ 1`), so every stop lands on a sample and every limit still holds.

use super::jerk_blend::JerkSpline;
use crate::math::Real;
use crate::motion::TrajectoryPoint;
use crate::motion::timing::grid::grid_periods;

/// Largest number of waypoints whose splits are searched.
pub const SPLIT_WAYPOINTS: usize = 24;

/// One run of the chain on the clock.
#[derive(Debug, Clone, PartialEq)]
struct Run {
    /// Start time (s), a whole number of periods.
    t0: Real,
    /// Duration on the clock (s), a whole number of periods.
    duration: Real,
    /// Time scale `r = T*/T` (≤ 1).
    scale: Real,
    spline: JerkSpline,
}

/// A jerk-limited motion through a polyline's waypoints, stopping only between its runs.
#[derive(Debug, Clone, PartialEq)]
pub struct JerkChain {
    runs: Vec<Run>,
    end: Vec<Real>,
    dt: Real,
    periods: usize,
}

/// `path` without repeated waypoints.
fn distinct(path: &[Vec<Real>]) -> Vec<Vec<Real>> {
    let mut out: Vec<Vec<Real>> = Vec::with_capacity(path.len());
    for q in path {
        if out.last().is_none_or(|p| p != q) {
            out.push(q.clone());
        }
    }
    out
}

impl JerkChain {
    /// Times `path` (rad) under already scaled `vmax`, `amax`, `jmax` (rad/s, rad/s², rad/s³)
    /// on a `dt` (s) grid. `None` when the best chain stops at every waypoint (the exact
    /// polyline timing of [`super::jerk_timing`] is then the same motion), when the path has no
    /// inner waypoint, or when more than `max_points` samples would be needed.
    pub fn new(
        path: &[Vec<Real>],
        (vmax, amax, jmax): (&[Real], &[Real], &[Real]),
        dt: Real,
        max_points: usize,
    ) -> Option<Self> {
        let points = distinct(path);
        let n = points.len();
        if n < 3 {
            return None;
        }
        let run = |k: usize, i: usize| {
            let spline = JerkSpline::through(&points[k..=i], vmax, amax, jmax)?;
            Some((grid_periods(spline.duration(), dt).max(1), spline))
        };
        // best[i]: (periods, stops, start of the last run) of the best chain to waypoint i.
        let mut best: Vec<Option<(usize, usize, usize)>> = vec![None; n];
        best[0] = Some((0, 0, 0));
        for i in 1..n {
            let firsts: Vec<usize> =
                if n > SPLIT_WAYPOINTS { vec![if i == n - 1 { 0 } else { i - 1 }] } else { (0..i).collect() };
            for k in firsts {
                let (Some((p, stops, _)), Some((m, _))) = (best[k], run(k, i)) else { continue };
                let candidate = (p + m, stops + usize::from(k > 0), k);
                if best[i].is_none_or(|b| (candidate.0, candidate.1) < (b.0, b.1)) {
                    best[i] = Some(candidate);
                }
            }
        }
        let mut cuts = vec![n - 1];
        while let Some(&i) = cuts.last()
            && i > 0
        {
            cuts.push(best[i]?.2);
        }
        cuts.reverse();
        if cuts.len() == n {
            return None; // a stop at every waypoint
        }
        let (mut runs, mut clock) = (Vec::with_capacity(cuts.len() - 1), 0usize);
        for w in cuts.windows(2) {
            let (m, spline) = run(w[0], w[1])?;
            let duration = m as Real * dt;
            let scale = (spline.duration() / duration).min(1.0);
            runs.push(Run { t0: clock as Real * dt, duration, scale, spline });
            clock += m;
        }
        if clock + 1 > max_points {
            return None;
        }
        Some(Self { runs, end: points[n - 1].clone(), dt, periods: clock })
    }

    /// The sample period (s).
    pub fn dt(&self) -> Real {
        self.dt
    }

    /// Number of periods in the duration.
    pub fn periods(&self) -> usize {
        self.periods
    }

    /// Duration (s): a whole number of periods.
    pub fn duration(&self) -> Real {
        self.periods as Real * self.dt
    }

    /// The last waypoint (rad).
    pub fn end(&self) -> &[Real] {
        &self.end
    }

    /// Start and end times (s) of every run (the motions between stops).
    pub fn motion_times(&self) -> Vec<(Real, Real)> {
        self.runs.iter().map(|r| (r.t0, r.t0 + r.duration)).collect()
    }

    /// Positions (rad), velocities (rad/s) and accelerations (rad/s²) at `t` (s); at rest at
    /// the goal from the duration on.
    pub fn sample(&self, t: Real) -> TrajectoryPoint {
        let idx = self.runs.partition_point(|r| r.t0 + r.duration <= t);
        let Some(run) = self.runs.get(idx) else {
            return TrajectoryPoint::at_rest(t, &self.end);
        };
        let r = run.scale;
        let mut p = run.spline.sample((t - run.t0) * r);
        p.time_from_start = t;
        p.velocities.iter_mut().for_each(|v| *v *= r);
        p.accelerations.iter_mut().for_each(|a| *a *= r * r);
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::timing::jerk_timing::JerkPath;

    #[test]
    fn a_straight_path_is_one_run_and_a_chain_is_never_slower_than_stopping() {
        let (v, a, j, dt) = ([2.0, 2.0], [8.0, 8.0], [40.0, 40.0], 0.004);
        let line = vec![vec![0.0, 0.0], vec![0.4, 0.2], vec![1.0, 0.5]];
        let chain = JerkChain::new(&line, (&v, &a, &j), dt, 100_000).expect("a chain");
        assert_eq!(chain.motion_times().len(), 1, "no stop on a straight line");
        let corner = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0], vec![1.3, 1.2]];
        let stopping = JerkPath::new(&corner, &v, &a, &j, dt, 100_000).expect("timed").periods();
        if let Some(chain) = JerkChain::new(&corner, (&v, &a, &j), dt, 100_000) {
            assert!(chain.periods() <= stopping, "{} periods, stopping {stopping}", chain.periods());
            assert!(chain.motion_times().len() < corner.len() - 1, "stops at every waypoint");
            let samples: Vec<_> = (0..=chain.periods()).map(|k| chain.sample(k as Real * dt)).collect();
            for w in samples.windows(2) {
                for ((a1, a0), limit) in w[1].accelerations.iter().zip(&w[0].accelerations).zip(&j) {
                    let jerk = (a1 - a0) / dt;
                    assert!(jerk.abs() <= limit * (1.0 + 1e-9), "jerk {jerk}");
                }
            }
        }
    }
}
