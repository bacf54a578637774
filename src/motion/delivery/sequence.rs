//! One continuous trajectory through a sequence of rest-to-rest segment trajectories, blending
//! past the goals that ask for it by superposition (as robot controllers blend):
//! where segment `i` blends into `i + 1` over a window of `m` periods, the next segment starts
//! `m` periods before this one ends and the two displacements add,
//! `q(t) = q_i(t) + q_{i+1}(t − t_{i+1}) − g_i`, so velocity, acceleration and jerk add too.
//!
//! When both segments were timed rest to rest with half the acceleration (and jerk) limits
//! ([`BLEND_SCALE`]), the sum of the decelerating and the accelerating segment stays within
//! the full limits; at the full limits the sum may break them, and the window shrinks (the
//! caller composes both and keeps the better). Acceleration stays continuous (each segment's is, and
//! is zero at its ends under a jerk limit), and every sample stays on the `k·dt` grid (windows
//! are whole periods). A window starts as the longest in which both segments stay within half
//! the radius of the goal's tool position, and shrinks (to a stop, when nothing else works)
//! until the composed samples keep the tool within the radius, keep moving, keep every limit
//! and pass [`verify_trajectory`] (limits and the continuous collision certificate) and
//! [`verify_clock`] (clock, rest at the ends, jerk).
//!
//! **Deadline.** Every attempt starts by checking the caller's deadline, and the composer
//! answers [`ComposeError::Deadline`] once it has passed.

use std::time::Instant;

use super::verify::{LIMIT_TOLERANCE, VerifyError, verify_trajectory};
use super::verify_clock::{ClockError, verify_clock};
use crate::collision::certificate::{EdgeCheck, MotionBound, Scratch, certify_edge};
use crate::collision::model::CollisionModel;
use crate::kinematics::JointBounds;
use crate::math::Real;
use crate::motion::Trajectory;
use crate::motion::trajectory::Samples;

/// Factor on the acceleration scaling of segments next to a blend.
pub const BLEND_SCALE: Real = 0.5;
/// Window shrink attempts before giving up.
const ATTEMPTS: usize = 60;
/// Joint speed (rad/s, Euclidean) below which a sample counts as stopped.
const MOVING: Real = 1e-9;

/// A sequence's segment: its rest-to-rest trajectory and the blend radius (mm) at its end.
#[derive(Debug, Clone, Copy)]
pub struct Part<'a> {
    /// Samples at `k·dt` from 0, at rest at both ends.
    pub trajectory: &'a Trajectory,
    /// Blend radius at the segment's goal (mm); 0 stops there.
    pub blend_radius: Real,
}

/// The composed trajectory and where each segment lies in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Composition {
    /// The trajectory, verified, `min_clearance` filled in (mm).
    pub trajectory: Trajectory,
    /// Tool position at every sample (mm).
    pub tool_path: Vec<[Real; 3]>,
    /// Sample index at which each segment starts.
    pub starts: Vec<usize>,
    /// Sample index at which each segment ends.
    pub ends: Vec<usize>,
    /// Blend window (periods) at the end of each segment; 0 for a stop.
    pub overlaps: Vec<usize>,
    /// Closest and farthest distance (mm) of the tool from a blended goal during its window.
    pub blend_distances: Vec<Option<(Real, Real)>>,
}

/// Why a sequence could not be composed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ComposeError {
    /// The deadline passed before a composition passed the checks.
    #[error("the deadline passed while the sequence was composed")]
    Deadline,
    /// No composition passed the checks: the reason, with numbers.
    #[error("{0}")]
    Failed(String),
}

/// Limits and clock of the whole sequence.
#[derive(Debug, Clone, Copy)]
pub struct SequenceLimits<'a> {
    /// Velocity scaling, in (0, 1].
    pub velocity_scaling: Real,
    /// Acceleration (and jerk) scaling, in (0, 1].
    pub acceleration_scaling: Real,
    /// Sample period (s) of every part.
    pub dt: Real,
    /// Scaled jerk limits (rad/s³), when jerk-limited.
    pub jerk: Option<&'a [Real]>,
}

fn periods(t: &Trajectory) -> usize {
    t.points.len().saturating_sub(1)
}

fn distance(a: &[Real; 3], b: &[Real; 3]) -> Real {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<Real>().sqrt()
}

/// Trailing (`from_end`) or leading samples of `tool` within `radius` of `goal`, less one.
fn within_count(tool: &[[Real; 3]], goal: &[Real; 3], radius: Real, from_end: bool) -> usize {
    let near = |p: &&[Real; 3]| distance(p, goal) <= radius;
    let n = if from_end { tool.iter().rev().take_while(near).count() } else { tool.iter().take_while(near).count() };
    n.saturating_sub(1)
}

/// The sample offsets of every part for windows `overlaps`.
fn offsets(parts: &[Part<'_>], overlaps: &[usize]) -> Vec<usize> {
    let mut out = vec![0];
    for (p, m) in parts.iter().zip(overlaps) {
        let last = *out.last().unwrap_or(&0);
        out.push(last + periods(p.trajectory) - m);
    }
    out
}

/// The superposed samples for windows `overlaps`.
fn build(parts: &[Part<'_>], overlaps: &[usize], dt: Real, joint_names: &[String]) -> Trajectory {
    let starts = offsets(parts, overlaps);
    let last = parts.len() - 1;
    let total = starts[last] + periods(parts[last].trajectory);
    let mut points = Samples::with_capacity(parts[0].trajectory.points.dof(), total + 1);
    for k in 0..=total {
        let i = starts[..=last].partition_point(|&o| o <= k) - 1;
        let mut p = points.push_zero(k as Real * dt);
        if let Some(own) = parts[i].trajectory.points.get(k - starts[i]) {
            p.copy_from(own);
        }
        *p.time_from_start = k as Real * dt;
        if i > 0 && k < starts[i - 1] + periods(parts[i - 1].trajectory) {
            let prev = &parts[i - 1].trajectory.points;
            if let (Some(q), Some(end)) = (prev.get(k - starts[i - 1]), prev.last()) {
                for j in 0..p.positions.len() {
                    p.positions[j] += q.positions[j] - end.positions[j];
                    p.velocities[j] += q.velocities[j];
                    p.accelerations[j] += q.accelerations[j];
                }
            }
        }
    }
    Trajectory { joint_names: joint_names.to_vec(), points, duration: total as Real * dt, min_clearance: None }
}

fn within(value: Real, limit: Real) -> bool {
    value.abs() <= limit * (1.0 + LIMIT_TOLERANCE)
}

/// Whether sample window `k0..=k1` keeps every limit (positions, velocities, accelerations, and
/// jerk between its samples), keeps moving, keeps the tool within `radius` of `goal`, and is
/// certified collision-free from the sample before it to the one after it; the closest and
/// farthest tool distances (mm) when it does.
fn window_ok(
    (bounds, model): (&JointBounds, &CollisionModel),
    limits: &SequenceLimits<'_>,
    points: &Samples,
    tool: &[[Real; 3]],
    (k0, k1): (usize, usize),
    (goal, radius): (&[Real; 3], Real),
) -> Option<(Real, Real)> {
    let (mut near, mut far) = (Real::INFINITY, 0.0 as Real);
    for (k, at) in tool.iter().enumerate().take(k1 + 1).skip(k0) {
        let p = points.get(k)?;
        let d = distance(at, goal);
        (near, far) = (near.min(d), far.max(d));
        let speed = p.velocities.iter().map(|v| v * v).sum::<Real>().sqrt();
        if d > radius || speed <= MOVING {
            return None;
        }
        for j in 0..bounds.dof() {
            let lim = bounds.position[j];
            let q = p.positions[j];
            let v = bounds.velocity[j] * limits.velocity_scaling;
            let a = bounds.acceleration[j] * limits.acceleration_scaling;
            if q < lim.min || q > lim.max || !within(p.velocities[j], v) || !within(p.accelerations[j], a) {
                return None;
            }
            if let Some(jerk) = limits.jerk
                && k > 0
                && let Some(before) = points.get(k - 1)
                && !within((p.accelerations[j] - before.accelerations[j]) / limits.dt, jerk[j])
            {
                return None;
            }
        }
    }
    let (bound, mut scratch) = (MotionBound::for_model(model), Scratch::default());
    for k in k0.saturating_sub(1)..(k1 + 1).min(points.len().saturating_sub(1)) {
        let (a, b) = (points.get(k)?.positions, points.get(k + 1)?.positions);
        if !matches!(certify_edge(model, &bound, a, b, &mut scratch), EdgeCheck::Free { .. }) {
            return None;
        }
    }
    Some((near, far))
}

/// The window (index) holding sample `k` or `k + 1`, if any.
fn window_of(starts: &[usize], ends: &[usize], overlaps: &[usize], k: usize) -> Option<usize> {
    (0..overlaps.len()).find(|&i| overlaps[i] > 0 && k + 1 >= starts[i + 1] && k <= ends[i])
}

fn shrink(m: usize) -> usize {
    if m < 3 { 0 } else { m * 2 / 3 }
}

/// Composes `parts` (consecutive segments, each ending where the next starts, all sampled at
/// `limits.dt`) into one verified trajectory; see the module doc. Stops with
/// [`ComposeError::Deadline`] once `deadline` has passed.
pub fn compose(
    bounds: &JointBounds,
    model: &CollisionModel,
    parts: &[Part<'_>],
    limits: &SequenceLimits<'_>,
    deadline: Option<Instant>,
) -> Result<Composition, ComposeError> {
    let failed = |m: String| ComposeError::Failed(format!("sequence verification failed: {m}"));
    let Some(first) = parts.first() else { return Err(ComposeError::Failed("the sequence is empty".into())) };
    let mut pts = Vec::new();
    let mut tool_of = |t: &Trajectory| -> Vec<[Real; 3]> {
        t.points.iter().map(|p| model.tool_point(p.positions, &mut pts).to_array()).collect()
    };
    let tools: Vec<Vec<[Real; 3]>> = parts.iter().map(|p| tool_of(p.trajectory)).collect();
    let goals: Vec<[Real; 3]> = tools.iter().map(|t| *t.last().unwrap_or(&[0.0; 3])).collect();
    let last = parts.len() - 1;
    let mut overlaps: Vec<usize> = (0..parts.len())
        .map(|i| {
            let r = parts[i].blend_radius;
            if i == last || r <= 0.0 {
                return 0;
            }
            let a = within_count(&tools[i], &goals[i], 0.5 * r, true).min(periods(parts[i].trajectory) / 2);
            let b = within_count(&tools[i + 1], &goals[i], 0.5 * r, false).min(periods(parts[i + 1].trajectory) / 2);
            a.min(b)
        })
        .collect();
    let names = &first.trajectory.joint_names;
    let (vs, acc) = (limits.velocity_scaling, limits.acceleration_scaling);
    for _ in 0..ATTEMPTS {
        if deadline.is_some_and(|d| Instant::now() >= d) {
            return Err(ComposeError::Deadline);
        }
        let mut trajectory = build(parts, &overlaps, limits.dt, names);
        let tool_path: Vec<[Real; 3]> = tool_of(&trajectory);
        let starts = offsets(parts, &overlaps);
        let ends: Vec<usize> = parts.iter().zip(&starts).map(|(p, s)| s + periods(p.trajectory)).collect();
        let mut shrunk = false;
        let mut blend_distances = vec![None; parts.len()];
        for i in 0..last {
            if overlaps[i] == 0 {
                continue;
            }
            let window = (starts[i + 1], ends[i]);
            let goal = (&goals[i], parts[i].blend_radius);
            match window_ok((bounds, model), limits, &trajectory.points, &tool_path, window, goal) {
                Some(d) => blend_distances[i] = Some(d),
                None => {
                    overlaps[i] = shrink(overlaps[i]);
                    shrunk = true;
                }
            }
        }
        if shrunk {
            continue;
        }
        let (Some(start), Some(goal)) = (first.trajectory.points.first(), parts[last].trajectory.points.last()) else {
            return Err(failed("a part has no samples".into()));
        };
        let (start, goal) = (start.positions, goal.positions);
        let failed_at = match verify_trajectory(&trajectory, bounds, vs, acc, model, start, goal) {
            Ok(min) => match verify_clock(&trajectory, limits.dt, limits.jerk) {
                Ok(()) => {
                    trajectory.min_clearance = min.is_finite().then_some(min);
                    return Ok(Composition { trajectory, tool_path, starts, ends, overlaps, blend_distances });
                }
                Err(e @ ClockError::Jerk { sample, .. }) => (sample, e.to_string()),
                Err(e) => return Err(failed(e.to_string())),
            },
            Err(e @ (VerifyError::Limit { sample, .. } | VerifyError::Collision { sample, .. })) => {
                (sample, e.to_string())
            }
            Err(e) => return Err(failed(e.to_string())),
        };
        match window_of(&starts, &ends, &overlaps, failed_at.0) {
            Some(i) => overlaps[i] = shrink(overlaps[i]),
            None => return Err(failed(failed_at.1)),
        }
    }
    Err(failed("no blend window passed the checks".into()))
}
