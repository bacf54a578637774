//! Time parameterisation of a joint polyline under per-joint velocity and acceleration limits,
//! `v_j = max_velocity_j · velocity_scaling`, `a_j = max_acceleration_j · acceleration_scaling`.
//!
//! **Blended, near time-optimal ([`time_path_blended`]).** TOTG-style (Kunz & Stilman 2012):
//! the polyline's corners are replaced by circular blends at most `max_deviation` rad from them
//! ([`crate::motion::timing::blend`]), and the speed along the blended path is the phase-plane time-optimal
//! profile under the box bounds ([`crate::motion::timing::phase`], TOPP-RA-style reachability on a fine grid).
//! The motion keeps moving through corners, so it is faster than stopping at each of them; it
//! leaves the certified polyline by up to `max_deviation`, so [`crate::motion::delivery::deliver`] re-verifies
//! it and falls back to the exact polyline timing when the check fails.
//!
//! **Exact polyline, stop at corners ([`time_path`]).** Each straight joint motion
//! `q_a → q_b` is timed as one synchronised trapezoid in its own path parameter `s ∈ [0, 1]`,
//! `q = q_a + s Δq`: the speed limit is `ṡ ≤ V = min_j v_j / |Δq_j|` and the acceleration limit
//! `|s̈| ≤ A = min_j a_j / |Δq_j|`. Accelerate at `A`, cruise at `V` (when it is reached),
//! decelerate at `A`, coming to rest at every waypoint. Velocity is continuous (zero at the
//! waypoints), acceleration is piecewise constant and bounded, and the motion stays exactly on
//! the certified polyline. Any timing that follows a polyline exactly must stop at each corner
//! (its tangent jumps there), and between corners the bang-coast-bang profile is the
//! minimum-time rest-to-rest motion, so this is the time-optimal timing *of the given path*
//! (TOTG with zero blend radius); it is the fallback.

pub mod blend;
pub mod error;
pub mod grid;
pub mod jerk_blend;
pub mod jerk_chain;
pub mod jerk_timing;
pub mod phase;
pub mod scurve;
pub mod spline;

use crate::math::Real;
use crate::motion::timing::blend::{BlendedPath, Jet};
use crate::motion::timing::jerk_chain::JerkChain;
use crate::motion::timing::jerk_timing::JerkPath;
use crate::motion::timing::phase::Profile;
use crate::motion::trajectory::Samples;
use crate::motion::{Trajectory, TrajectoryPoint};
use error::TimingError;
use grid::grid_periods;

/// One timed straight joint motion.
#[derive(Debug, Clone, PartialEq)]
struct Piece {
    start: Vec<Real>,
    delta: Vec<Real>,
    t0: Real,
    /// Acceleration phase length (s).
    ta: Real,
    /// Cruise phase length (s).
    tc: Real,
    /// Path acceleration `A` (1/s²).
    acc: Real,
}

impl Piece {
    fn duration(&self) -> Real {
        2.0 * self.ta + self.tc
    }

    /// `(s, ṡ, s̈)` at local time `t` (s), the acceleration of the phase starting at `t`.
    fn profile(&self, t: Real) -> (Real, Real, Real) {
        let (a, ta, tc) = (self.acc, self.ta, self.tc);
        let v = a * ta;
        if t < ta {
            (0.5 * a * t * t, a * t, a)
        } else if t < ta + tc {
            (0.5 * a * ta * ta + v * (t - ta), v, 0.0)
        } else {
            let r = (self.duration() - t).max(0.0);
            (1.0 - 0.5 * a * r * r, a * r, if r > 0.0 { -a } else { 0.0 })
        }
    }
}

/// Which timing a [`TimedPath`] holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimingMethod {
    /// Exact polyline, at rest at every waypoint ([`time_path`]).
    Polyline,
    /// Circular blends at most `max_deviation` (rad) from the corners ([`time_path_blended`]).
    Blended {
        /// Largest distance of a blend from its corner (rad, joint-space Euclidean).
        max_deviation: Real,
    },
    /// Jerk-limited S-curves, at rest at every waypoint, on the `dt` grid ([`time_path_jerk`]).
    JerkLimited,
    /// Jerk-limited, through the inner waypoints: S-curves along C² splines through them,
    /// stopping only where that is faster, on the `dt` grid ([`time_path_jerk_blended`]).
    JerkBlended,
}

#[derive(Debug, Clone, PartialEq)]
enum Kind {
    Polyline(Vec<Piece>),
    Blended { path: Box<BlendedPath>, profile: Box<Profile>, max_deviation: Real },
    Jerk(Box<JerkPath>),
    JerkBlended(Box<JerkChain>),
}

/// A time-parameterised joint path, evaluated analytically.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    kind: Kind,
    end: Vec<Real>,
    duration: Real,
}

/// Scaled limits `(v, a)` (rad/s, rad/s²), checked positive and finite.
fn scaled_limits(
    max_velocity: &[Real],
    max_acceleration: &[Real],
    velocity_scaling: Real,
    acceleration_scaling: Real,
) -> Result<(Vec<Real>, Vec<Real>), TimingError> {
    let vmax: Vec<Real> = max_velocity.iter().map(|v| v * velocity_scaling).collect();
    let amax: Vec<Real> = max_acceleration.iter().map(|a| a * acceleration_scaling).collect();
    for (joint, (&velocity, &acceleration)) in vmax.iter().zip(&amax).enumerate() {
        if !(velocity > 0.0 && acceleration > 0.0 && velocity.is_finite() && acceleration.is_finite()) {
            return Err(TimingError::BadLimit { joint, velocity, acceleration });
        }
    }
    Ok((vmax, amax))
}

/// Times `path` (rad) along circular blends at most `max_deviation` (rad) from its corners, with
/// the phase-plane time-optimal speed profile under the scaled limits (see the module doc).
/// Returns the exact polyline timing ([`time_path`]) instead when that is at least as fast (no
/// corner could be blended, or the path is a single segment).
pub fn time_path_blended(
    path: &[Vec<Real>],
    max_velocity: &[Real],
    max_acceleration: &[Real],
    velocity_scaling: Real,
    acceleration_scaling: Real,
    max_deviation: Real,
) -> Result<TimedPath, TimingError> {
    let polyline = time_path(path, max_velocity, max_acceleration, velocity_scaling, acceleration_scaling)?;
    let blended = BlendedPath::new(path, max_deviation);
    let scaling = (velocity_scaling, acceleration_scaling);
    Ok(time_blended(&polyline, blended, max_velocity, max_acceleration, scaling, max_deviation)?.unwrap_or(polyline))
}

/// The blended timing of `blended` (the path `polyline` times exactly, blended at most
/// `max_deviation` rad from its corners) under the limits scaled by `(velocity, acceleration)`
/// scalings; `None` when `polyline` is at least as fast (no corner could be blended, or the path
/// is a single segment). For a caller that builds the blends once and reuses the polyline
/// timing across several deviations.
pub fn time_blended(
    polyline: &TimedPath,
    blended: BlendedPath,
    max_velocity: &[Real],
    max_acceleration: &[Real],
    (velocity_scaling, acceleration_scaling): (Real, Real),
    max_deviation: Real,
) -> Result<Option<TimedPath>, TimingError> {
    if blended.arcs() == 0 && blended.pieces().iter().all(|p| p.stop_at_end) {
        return Ok(None);
    }
    let (vmax, amax) = scaled_limits(max_velocity, max_acceleration, velocity_scaling, acceleration_scaling)?;
    let profile = Profile::solve(&blended, &vmax, &amax)?;
    if profile.duration() >= polyline.duration {
        return Ok(None);
    }
    Ok(Some(TimedPath {
        duration: profile.duration(),
        end: polyline.end.clone(),
        kind: Kind::Blended { path: Box::new(blended), profile: Box::new(profile), max_deviation },
    }))
}

/// Times `path` (rad) with jerk-limited S-curves along C² splines through its waypoints,
/// passing the inner ones without stopping except where stopping is faster
/// ([`crate::motion::timing::jerk_chain`], [`crate::motion::timing::jerk_blend`]), on a `dt` (s) grid of at most `max_points`
/// samples; limits scaled as in [`time_path_jerk`]. `None` when the path has fewer than three
/// distinct waypoints (a straight move is timed by [`time_path_jerk`] alone), when stopping at
/// every waypoint is the fastest, or when more samples would be needed.
pub fn time_path_jerk_blended(
    path: &[Vec<Real>],
    (max_velocity, max_acceleration, max_jerk): (&[Real], &[Real], &[Real]),
    (velocity_scaling, acceleration_scaling): (Real, Real),
    dt: Real,
    max_points: usize,
) -> Result<Option<TimedPath>, TimingError> {
    let (vmax, amax) = scaled_limits(max_velocity, max_acceleration, velocity_scaling, acceleration_scaling)?;
    let jmax: Vec<Real> = max_jerk.iter().map(|j| j * acceleration_scaling).collect();
    for (joint, &jerk) in jmax.iter().enumerate() {
        if !(jerk > 0.0 && jerk.is_finite()) {
            return Err(TimingError::BadJerk { joint, jerk });
        }
    }
    let Some(chain) = JerkChain::new(path, (&vmax, &amax, &jmax), dt, max_points) else { return Ok(None) };
    Ok(Some(TimedPath {
        duration: chain.duration(),
        end: chain.end().to_vec(),
        kind: Kind::JerkBlended(Box::new(chain)),
    }))
}

/// Times `path` (rad) with jerk-limited S-curves, at rest at every waypoint, on a `dt` (s)
/// grid of at most `max_points` samples ([`crate::motion::timing::jerk_timing`]). Velocity and acceleration
/// limits are scaled by their factors, the jerk limit by `acceleration_scaling`.
#[allow(clippy::too_many_arguments)]
pub fn time_path_jerk(
    path: &[Vec<Real>],
    max_velocity: &[Real],
    max_acceleration: &[Real],
    max_jerk: &[Real],
    velocity_scaling: Real,
    acceleration_scaling: Real,
    dt: Real,
    max_points: usize,
) -> Result<TimedPath, TimingError> {
    let end = path.last().ok_or(TimingError::Empty)?.clone();
    let (vmax, amax) = scaled_limits(max_velocity, max_acceleration, velocity_scaling, acceleration_scaling)?;
    let jmax: Vec<Real> = max_jerk.iter().map(|j| j * acceleration_scaling).collect();
    let jerk = JerkPath::new(path, &vmax, &amax, &jmax, dt, max_points)?;
    Ok(TimedPath { duration: jerk.duration(), end, kind: Kind::Jerk(Box::new(jerk)) })
}

/// Times `path` (rad, start and goal included) under `max_velocity`·`velocity_scaling` and
/// `max_acceleration`·`acceleration_scaling` (rad/s, rad/s²), rest to rest at each waypoint.
pub fn time_path(
    path: &[Vec<Real>],
    max_velocity: &[Real],
    max_acceleration: &[Real],
    velocity_scaling: Real,
    acceleration_scaling: Real,
) -> Result<TimedPath, TimingError> {
    let end = path.last().ok_or(TimingError::Empty)?.clone();
    let (vmax, amax) = scaled_limits(max_velocity, max_acceleration, velocity_scaling, acceleration_scaling)?;
    let mut pieces = Vec::with_capacity(path.len().saturating_sub(1));
    let mut t0 = 0.0;
    for w in path.windows(2) {
        let delta: Vec<Real> = w[0].iter().zip(&w[1]).map(|(a, b)| b - a).collect();
        // Path-parameter limits: the tightest joint decides.
        let speed = vmax.iter().zip(&delta).map(|(v, d)| v / d.abs()).fold(Real::INFINITY, Real::min);
        let acc = amax.iter().zip(&delta).map(|(a, d)| a / d.abs()).fold(Real::INFINITY, Real::min);
        if !speed.is_finite() || !acc.is_finite() {
            continue; // a zero-length motion takes no time
        }
        let (ta, tc) = if speed * speed / acc >= 1.0 {
            ((1.0 / acc).sqrt(), 0.0)
        } else {
            (speed / acc, 1.0 / speed - speed / acc)
        };
        let piece = Piece { start: w[0].clone(), delta, t0, ta, tc, acc };
        t0 += piece.duration();
        pieces.push(piece);
    }
    if !t0.is_finite() {
        // Limits so small that the duration overflows: no sampling could hold it.
        let (velocity, acceleration) = (vmax.first().copied().unwrap_or(0.0), amax.first().copied().unwrap_or(0.0));
        return Err(TimingError::BadLimit { joint: 0, velocity, acceleration });
    }
    Ok(TimedPath { kind: Kind::Polyline(pieces), end, duration: t0 })
}

impl TimedPath {
    /// Total duration (s).
    pub fn duration(&self) -> Real {
        self.duration
    }

    /// Which timing this is.
    pub fn method(&self) -> TimingMethod {
        match self.kind {
            Kind::Polyline(_) => TimingMethod::Polyline,
            Kind::Blended { max_deviation, .. } => TimingMethod::Blended { max_deviation },
            Kind::Jerk(_) => TimingMethod::JerkLimited,
            Kind::JerkBlended(_) => TimingMethod::JerkBlended,
        }
    }

    fn at_rest(&self, t: Real) -> TrajectoryPoint {
        TrajectoryPoint::at_rest(t, &self.end)
    }

    /// Positions (rad), velocities (rad/s) and accelerations (rad/s²) at time `t` (s).
    pub fn sample(&self, t: Real) -> TrajectoryPoint {
        if t >= self.duration {
            return self.at_rest(t);
        }
        match &self.kind {
            Kind::Polyline(pieces) => {
                let idx = pieces.partition_point(|p| p.t0 + p.duration() <= t);
                let Some(p) = pieces.get(idx) else {
                    return self.at_rest(t);
                };
                let (s, ds, dds) = p.profile(t - p.t0);
                TrajectoryPoint {
                    time_from_start: t,
                    positions: p.start.iter().zip(&p.delta).map(|(a, d)| a + s * d).collect(),
                    velocities: p.delta.iter().map(|d| ds * d).collect(),
                    accelerations: p.delta.iter().map(|d| dds * d).collect(),
                }
            }
            Kind::Blended { path, profile, .. } => {
                let (piece, sigma, ds, dds) = profile.state(t);
                let Some(piece) = path.pieces().get(piece) else {
                    return self.at_rest(t);
                };
                let mut jet = Jet::default();
                piece.eval(sigma, &mut jet);
                TrajectoryPoint {
                    time_from_start: t,
                    velocities: jet.dq.iter().map(|d| d * ds).collect(),
                    accelerations: jet.dq.iter().zip(&jet.ddq).map(|(d, dd)| d * dds + dd * ds * ds).collect(),
                    positions: jet.q,
                }
            }
            Kind::Jerk(jerk) => jerk.sample(t),
            Kind::JerkBlended(chain) => chain.sample(t),
        }
    }

    /// Start and end times (s) of the motions between stops, for a jerk-limited timing (whose
    /// stops are on the grid); `None` otherwise.
    pub fn motion_times(&self) -> Option<Vec<(Real, Real)>> {
        match &self.kind {
            Kind::Jerk(jerk) => Some(jerk.motion_times()),
            Kind::JerkBlended(chain) => Some(chain.motion_times()),
            _ => None,
        }
    }

    /// Samples at exactly `k·dt`, the last one included: the duration is rounded up to a whole
    /// number `N` of periods by the uniform time scaling `t ↦ t T/(N dt)` (velocities × `r`,
    /// accelerations × `r²`, `r ≤ 1`, so every limit still holds). At most `max_points`
    /// samples (`dt` grows to fit, and the period used is returned). The last sample is the
    /// goal exactly, at rest. Returns the trajectory and its period (s).
    pub fn sampled(&self, joint_names: Vec<String>, dt: Real, max_points: usize) -> (Trajectory, Real) {
        let (trajectory, dt, _) = self.sampled_on_lines(joint_names, dt, max_points);
        (trajectory, dt)
    }

    /// The straight piece the sample at time `t` (s) lies on: for the exact polyline every
    /// piece is one of the path's edges; for a blended path its lines (not its arcs); `None` for
    /// an arc and for the jerk-limited timings (whose splines leave the polyline).
    fn line_at(&self, t: Real) -> Option<usize> {
        match &self.kind {
            Kind::Polyline(pieces) => {
                let idx = pieces.partition_point(|p| p.t0 + p.duration() <= t);
                Some(idx.min(pieces.len().checked_sub(1)?))
            }
            Kind::Blended { path, profile, .. } => {
                let pieces = path.pieces();
                let piece = if t >= self.duration { pieces.len().checked_sub(1)? } else { profile.state(t).0 };
                pieces.get(piece).filter(|p| p.is_line()).map(|_| piece)
            }
            Kind::Jerk(_) | Kind::JerkBlended(_) => None,
        }
    }

    /// [`Self::sampled`], with per sample the straight piece it lies on ([`Self::line_at`]):
    /// two consecutive samples on the same piece bound a stretch of one of the path's edges.
    pub fn sampled_on_lines(
        &self,
        joint_names: Vec<String>,
        dt: Real,
        max_points: usize,
    ) -> (Trajectory, Real, Vec<Option<usize>>) {
        let max_points = max_points.max(2);
        let (mut dt, mut n) = match &self.kind {
            Kind::Jerk(jerk) => (jerk.dt(), jerk.periods()),
            Kind::JerkBlended(chain) => (chain.dt(), chain.periods()),
            _ => (dt, grid_periods(self.duration, dt)),
        };
        // Saturating: a huge duration must not overflow the sample count.
        if n.saturating_add(1) > max_points {
            dt = self.duration / (max_points - 1) as Real;
            n = max_points - 1;
        }
        let n = n.max(1);
        let clock = n as Real * dt;
        let r = if clock > 0.0 { (self.duration / clock).min(1.0) } else { 1.0 };
        let lines = (0..=n).map(|k| self.line_at(k as Real * dt * r)).collect();
        let mut points = Samples::with_capacity(self.end.len(), n + 1);
        for k in 0..=n {
            let t = k as Real * dt;
            let mut p = points.push_zero(t);
            p.set(&self.sample(t * r));
            *p.time_from_start = t;
            p.velocities.iter_mut().for_each(|v| *v *= r);
            p.accelerations.iter_mut().for_each(|a| *a *= r * r);
        }
        // At rest at both ends: the acceleration of a profile without a jerk limit jumps at
        // `t = 0`; the sample reports the state before the start, as the last one does after the end.
        if let Some(first) = points.get_mut(0) {
            first.accelerations.iter_mut().for_each(|a| *a = 0.0);
        }
        if let Some(last) = points.get_mut(n) {
            last.positions.iter_mut().zip(&self.end).for_each(|(q, e)| *q = *e);
            last.velocities.iter_mut().for_each(|v| *v = 0.0);
            last.accelerations.iter_mut().for_each(|a| *a = 0.0);
        }
        let trajectory = Trajectory { joint_names, points, duration: clock, min_clearance: None };
        (trajectory, dt, lines)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_joint_triangle_and_trapezoid_match_hand_values() {
        // 1 rad at 3 rad/s, 10 rad/s²: v²/a = 0.9 < 1 → trapezoid, T = 1/3 + 3/10 = 0.6333 s.
        let t = time_path(&[vec![0.0], vec![1.0]], &[3.0], &[10.0], 1.0, 1.0).expect("timed");
        assert!((t.duration() - (1.0 / 3.0 + 0.3)).abs() < 1e-12);
        // 0.4 rad: v²/a = 0.9 / 0.4 > 1 → triangle, T = 2·sqrt(0.4 / 10) = 0.4 s.
        let t = time_path(&[vec![0.0], vec![0.4]], &[3.0], &[10.0], 1.0, 1.0).expect("timed");
        assert!((t.duration() - 0.4).abs() < 1e-12);
        // Halving the velocity scaling: 1 rad at 1.5 rad/s → T = 1/1.5 + 0.15.
        let t = time_path(&[vec![0.0], vec![1.0]], &[3.0], &[10.0], 0.5, 1.0).expect("timed");
        assert!((t.duration() - (1.0 / 1.5 + 0.15)).abs() < 1e-12);
    }

    #[test]
    fn samples_start_and_end_at_rest_and_hit_the_goal() {
        let path = vec![vec![0.0, 0.0], vec![1.0, -0.5], vec![0.2, 0.3]];
        let t = time_path(&path, &[3.0, 2.0], &[10.0, 5.0], 1.0, 1.0).expect("timed");
        let (traj, dt) = t.sampled(vec!["a".into(), "b".into()], 0.01, 100_000);
        assert_eq!(dt, 0.01);
        let first = traj.points.first().expect("points");
        let last = traj.points.last().expect("points");
        assert_eq!(first.positions, path[0]);
        assert_eq!(last.positions, path[2]);
        assert!(first.velocities.iter().chain(last.velocities).all(|v| *v == 0.0));
        assert_eq!(last.time_from_start, traj.duration);
        assert!(traj.duration >= t.duration() && traj.duration < t.duration() + 0.01);
        assert!(traj.points.iter().enumerate().all(|(k, p)| p.time_from_start == k as Real * 0.01));
    }
}
