//! The common last stage of both modes: time a certified joint path, sample it, verify the
//! samples ([`super::verify`]) and report the tool path actually followed.

use super::collision::CollisionModel;
use super::timing::time_path;
use super::verify::verify_trajectory;
use crate::kinematics::ArmSpec;
use crate::limits::MAX_TRAJECTORY_POINTS;
use crate::math::Real;
use crate::motion::Trajectory;

/// A verified trajectory and the tool positions at its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Delivered {
    /// The trajectory, `min_clearance` filled in (mm).
    pub trajectory: Trajectory,
    /// Tool position at every sample (mm).
    pub tool_path: Vec<[Real; 3]>,
    /// The sample period used (s): `dt`, or longer when `MAX_TRAJECTORY_POINTS` required it.
    pub dt: Real,
}

/// Times `joints` (rad) under the arm's limits × the scaling factors, samples every `dt` (s) and
/// verifies the samples; the reason with numbers when any check fails.
pub fn deliver(
    arm: &ArmSpec,
    model: &CollisionModel,
    joints: &[Vec<Real>],
    velocity_scaling: Real,
    acceleration_scaling: Real,
    dt: Real,
) -> Result<Delivered, String> {
    let timed = time_path(joints, &arm.max_velocity, &arm.max_acceleration, velocity_scaling, acceleration_scaling)
        .map_err(|e| e.to_string())?;
    let (mut trajectory, dt) = timed.sampled(arm.joint_names(), dt, MAX_TRAJECTORY_POINTS);
    let (start, goal) = match (joints.first(), joints.last()) {
        (Some(s), Some(g)) => (s, g),
        _ => return Err("the joint path is empty".into()),
    };
    let min = verify_trajectory(&trajectory, arm, velocity_scaling, acceleration_scaling, model, start, goal)
        .map_err(|e| format!("trajectory verification failed: {e}"))?;
    trajectory.min_clearance = if min.is_finite() { min } else { Real::MAX };
    let mut pts = Vec::new();
    let tool_path = trajectory.points.iter().map(|p| model.tool_point(&p.positions, &mut pts).to_array()).collect();
    Ok(Delivered { trajectory, tool_path, dt })
}
