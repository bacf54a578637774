//! LIN motions: the tool on the straight line from a start pose to a goal pose, orientation by
//! slerp. The line is sampled by adaptive subdivision until the joint-space interpolation
//! between neighbouring IK solutions stays within [`TOLERANCE_MM`] / [`TOLERANCE_RAD`] of the
//! line at the midpoints (checked with FK); each pose is solved seeded from the previous joints,
//! on the start's closed-form branch (or numerically). The joint polyline is then certified
//! against the collision model, timed by [`deliver_with`] (jerk-limited under a jerk limit) with
//! the tool speed as an extra constraint, and every sample's FK is checked against the line.

use serde::Serialize;

use super::deliver::{Delivered, deliver_with};
use crate::collision::certificate::{MotionBound, certify_path};
use crate::collision::model::CollisionModel;
use crate::kinematics::{JointLimit, Robot, UnreachableCode};
use crate::math::{Iso3, Real, Vec3};

/// Largest distance (mm) of any sample's tool point from the line.
pub const TOLERANCE_MM: Real = 0.1;
/// Largest angle (rad) of any sample's tool orientation from the slerp.
pub const TOLERANCE_RAD: Real = 1e-4;
/// Share of the tolerances the subdivision may use at midpoints (the rest is for timing).
const SUBDIVISION_SHARE: Real = 0.4;
/// Blend size (rad) tried before the exact polyline timing: well inside the tolerance.
const LIN_BLEND: Real = 1e-5;
/// Smallest line-parameter step before the follower gives up (a singularity).
const MIN_STEP: Real = 1e-7;
/// Largest line-parameter step.
const MAX_STEP: Real = 1.0 / 16.0;
/// Retimings with a lower velocity scaling to meet `max_tool_speed`.
const SPEED_RETRIES: usize = 12;

/// Why the line cannot be followed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum LinReason {
    /// The joints would have to move without bound (a kinematic singularity or the reach's edge).
    Singularity,
    /// The line leaves the joint limits.
    JointLimit,
    /// The arm would hit an obstacle (or itself).
    Collision,
    /// Following the line would end on another IK branch than the goal's (or jump branches).
    BranchChange,
}

/// A line the arm cannot follow: why, how far it got (0-1) and the tool pose where it stopped.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinFailure {
    /// The reason.
    pub reason: LinReason,
    /// Fraction of the line achieved (0-1).
    pub fraction: Real,
    /// Tool position (mm) where it stopped.
    pub position: [Real; 3],
    /// Tool orientation `[x, y, z, w]` where it stopped.
    pub quaternion: [Real; 4],
    /// One sentence with the numbers.
    pub message: String,
}

/// The straight tool line: position lerp and orientation slerp over `t ∈ [0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Start pose (mm).
    pub start: Iso3,
    /// Goal pose (mm).
    pub goal: Iso3,
}

impl Line {
    /// The pose at parameter `t`.
    pub fn at(&self, t: Real) -> Iso3 {
        let (a, b) = (self.start.translation.vector, self.goal.translation.vector);
        let rot = self.start.rotation.slerp(&self.goal.rotation, t);
        Iso3::from_parts((a + (b - a) * t).into(), rot)
    }

    /// Length (mm).
    pub fn length(&self) -> Real {
        (self.goal.translation.vector - self.start.translation.vector).norm()
    }

    /// Distance (mm) and angle (rad) of `pose` from the line, at the parameter nearest `pose`.
    pub fn deviation(&self, pose: &Iso3) -> (Real, Real) {
        let (a, b) = (self.start.translation.vector, self.goal.translation.vector);
        let d = b - a;
        let p = pose.translation.vector;
        let t = if d.norm() > 1e-9 {
            ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0)
        } else {
            let total = self.start.rotation.angle_to(&self.goal.rotation);
            if total > 1e-12 { (self.start.rotation.angle_to(&pose.rotation) / total).clamp(0.0, 1.0) } else { 0.0 }
        };
        let target = self.at(t);
        ((p - target.translation.vector).norm(), target.rotation.angle_to(&pose.rotation))
    }

    fn failure(&self, reason: LinReason, t: Real, message: String) -> LinFailure {
        let pose = self.at(t);
        let v = pose.translation.vector;
        let c = pose.rotation.coords;
        LinFailure { reason, fraction: t, position: [v.x, v.y, v.z], quaternion: [c.x, c.y, c.z, c.w], message }
    }
}

/// Each joint of `q` moved by whole turns to lie nearest `seed`, when that stays in the limits.
fn unwrap_near(limits: &[JointLimit], q: &[Real], seed: &[Real]) -> Vec<Real> {
    use std::f64::consts::TAU;
    q.iter()
        .zip(seed)
        .zip(limits)
        .map(|((&x, &s), lim)| {
            let y = x + ((s - x) / TAU).round() * TAU;
            if (lim.min..=lim.max).contains(&y) { y } else { x }
        })
        .collect()
}

/// Follows `line` from joints `start` (rad, at the line's start pose) to its end: the line
/// parameters of the samples and the joints there, or why not.
pub fn follow_line(kin: &Robot, line: &Line, start: &[Real]) -> Result<(Vec<Real>, Vec<Vec<Real>>), LinFailure> {
    let branch =
        kin.solve(&line.start, Some(start)).ok().and_then(|r| r.best().and_then(|s| s.branch)).map(|b| b.index);
    let (tol_mm, tol_rad) = (TOLERANCE_MM * SUBDIVISION_SHARE, TOLERANCE_RAD * SUBDIVISION_SHARE);
    let mut joints = vec![start.to_vec()];
    let mut ts = vec![0.0];
    let (mut t, mut h) = (0.0, MAX_STEP);
    while t < 1.0 {
        let tb = (t + h).min(1.0);
        let seed = joints.last().map_or(start, Vec::as_slice).to_vec();
        let q = match solve_pose(kin, line, tb, &seed, branch) {
            Ok(q) => q,
            Err(e) => {
                h *= 0.5;
                if h < MIN_STEP {
                    return Err(line.failure(e.reason, t, e.message));
                }
                continue;
            }
        };
        let mid: Vec<Real> = seed.iter().zip(&q).map(|(a, b)| 0.5 * (a + b)).collect();
        let (dp, dr) = line.deviation(&kin.tool_pose(&mid));
        let jump = seed.iter().zip(&q).map(|(a, b)| (a - b).abs()).fold(0.0, Real::max);
        if dp <= tol_mm && dr <= tol_rad && jump < 0.25 {
            joints.push(q);
            ts.push(tb);
            t = tb;
            h = (h * 2.0).min(MAX_STEP);
        } else {
            h *= 0.5;
            if h < MIN_STEP {
                let msg = format!(
                    "the joints would move {jump:.3} rad for a step of {h:.1e} of the line at {:.1} % (a singularity)",
                    100.0 * t
                );
                return Err(line.failure(LinReason::Singularity, t, msg));
            }
        }
    }
    Ok((ts, joints))
}

/// The IK solution at `line.at(t)` nearest `seed`, on closed-form `branch` when there is one.
fn solve_pose(kin: &Robot, line: &Line, t: Real, seed: &[Real], branch: Option<u8>) -> Result<Vec<Real>, LinFailure> {
    let pose = line.at(t);
    let pct = 100.0 * t;
    let result = kin
        .solve(&pose, Some(seed))
        .map_err(|e| line.failure(LinReason::Singularity, t, format!("IK failed at {pct:.1} % of the line: {e}")))?;
    let chosen = match branch {
        Some(b) => result.branch(b),
        None => result.best(),
    };
    if let Some(s) = chosen {
        return Ok(unwrap_near(kin.joint_limits(), &s.joints, seed));
    }
    let limits = result.unreachable.as_ref().is_some_and(|u| u.code == UnreachableCode::OutsideJointLimits);
    let in_free_arm = || {
        kin.solve_unlimited(&pose, Some(seed)).ok().is_some_and(|r| match branch {
            Some(b) => r.branch(b).is_some(),
            None => r.best().is_some(),
        })
    };
    if limits || in_free_arm() {
        return Err(line.failure(
            LinReason::JointLimit,
            t,
            format!("the line leaves the joint limits at {pct:.1} % of it"),
        ));
    }
    if branch.is_some() && !result.solutions.is_empty() {
        // Closed-form branches only merge or vanish at singular configurations.
        return Err(line.failure(
            LinReason::Singularity,
            t,
            format!(
                "the start's IK branch {} ends (merges at a singularity) at {pct:.1} % of the line",
                branch.unwrap_or(0)
            ),
        ));
    }
    let why = result.unreachable.map_or_else(String::new, |u| u.message);
    Err(line.failure(LinReason::Singularity, t, format!("no IK solution at {pct:.1} % of the line: {why}")))
}

/// Timing settings of a LIN motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinSettings {
    /// Fraction of `max_velocity`, in (0, 1].
    pub velocity_scaling: Real,
    /// Fraction of `max_acceleration`, in (0, 1].
    pub acceleration_scaling: Real,
    /// Sample period (s).
    pub dt: Real,
    /// Largest tool speed (mm/s).
    pub max_tool_speed: Option<Real>,
}

/// Largest tool speed (mm/s) between neighbouring samples, by finite differences.
fn peak_tool_speed(kin: &Robot, delivered: &Delivered) -> Real {
    let p: Vec<Vec3> =
        delivered.trajectory.points.iter().map(|s| kin.tool_pose(s.positions).translation.vector).collect();
    p.windows(2).map(|w| (w[1] - w[0]).norm() / delivered.dt).fold(0.0, Real::max)
}

/// The line parameter (0-1) of the first sample off the line, with its deviation, if any.
fn off_line(kin: &Robot, line: &Line, delivered: &Delivered) -> Option<(Real, Real)> {
    let n = delivered.trajectory.points.len().max(2) - 1;
    delivered.trajectory.points.iter().enumerate().find_map(|(k, s)| {
        let (dp, dr) = line.deviation(&kin.tool_pose(s.positions));
        (dp > TOLERANCE_MM || dr > TOLERANCE_RAD).then_some((k as Real / n as Real, dp))
    })
}

/// Plans the LIN motion along `line` from joints `start` (rad) with `kin`, timed within its
/// bounds: the verified trajectory, or why not.
pub fn plan_lin(
    kin: &Robot,
    model: &CollisionModel,
    line: &Line,
    start: &[Real],
    settings: &LinSettings,
) -> Result<(Vec<Vec<Real>>, Delivered), LinFailure> {
    let (ts, joints) = follow_line(kin, line, start)?;
    if let Err((edge, check)) = certify_path(model, &MotionBound::for_model(model), &joints) {
        let t = ts[edge];
        return Err(line.failure(
            LinReason::Collision,
            t,
            format!("the arm would collide near {:.1} % of the line: {check:?}", 100.0 * t),
        ));
    }
    let mut vs = settings.velocity_scaling;
    let timing_failure = |m: String| line.failure(LinReason::Singularity, 0.0, m);
    for _ in 0..SPEED_RETRIES {
        let scaling = (vs, settings.acceleration_scaling, settings.dt);
        let delivered = match deliver_with(kin.bounds(), model, &joints, scaling, &[LIN_BLEND]) {
            Ok(d) if off_line(kin, line, &d).is_none() => d,
            _ => deliver_with(kin.bounds(), model, &joints, scaling, &[]).map_err(timing_failure)?,
        };
        if let Some((t, dp)) = off_line(kin, line, &delivered) {
            return Err(line.failure(
                LinReason::Singularity,
                t,
                format!("a sample lies {dp:.4} mm off the line at {:.1} % of it", 100.0 * t),
            ));
        }
        let peak = peak_tool_speed(kin, &delivered);
        match settings.max_tool_speed {
            Some(limit) if peak > limit => vs *= 0.97 * limit / peak,
            _ => return Ok((joints, delivered)),
        }
    }
    Err(timing_failure(format!("no timing kept the tool under {:?} mm/s", settings.max_tool_speed)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::ArmSpec;

    #[test]
    fn line_deviation_is_zero_on_the_line_and_grows_off_it() {
        let arm = ArmSpec::paper();
        let a = crate::kinematics::tool_pose(&arm, &[0.3, -1.0, 1.2, 0.4, 0.9, -0.5]);
        let b = crate::kinematics::tool_pose(&arm, &[0.6, -0.8, 1.0, 0.2, 1.1, -0.2]);
        let line = Line { start: a, goal: b };
        let (dp, dr) = line.deviation(&line.at(0.37));
        assert!(dp < 1e-9 && dr < 1e-9);
        let mut off = line.at(0.5);
        off.translation.vector.z += 1.0;
        let d = line.goal.translation.vector - line.start.translation.vector;
        let expected = (1.0 - (d.z / d.norm()).powi(2)).sqrt();
        assert!((line.deviation(&off).0 - expected).abs() < 1e-6);
    }
}
