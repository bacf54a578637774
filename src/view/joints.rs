//! The joint profiles of a trajectory at the scene's frames, with their limits and the peaks
//! over every sample.

use super::{JointPeaks, JointSeries};
use crate::kinematics::JointBounds;
use crate::math::Real;
use crate::motion::Trajectory;

/// The jerk of joint `j` at sample `i` (rad/s³): the forward difference of the accelerations to
/// sample `i + 1`; 0 at the last sample.
fn jerk(t: &Trajectory, i: usize, j: usize) -> Real {
    match (t.points.get(i), t.points.get(i + 1)) {
        (Some(a), Some(b)) if b.time_from_start > a.time_from_start => {
            (b.accelerations[j] - a.accelerations[j]) / (b.time_from_start - a.time_from_start)
        }
        _ => 0.0,
    }
}

/// The series of `trajectory` at sample indices `frames`, with the robot's bounds scaled by
/// `velocity_scaling` and `acceleration_scaling`, and `jerk_limit` when it is jerk-limited.
pub fn series(
    trajectory: &Trajectory,
    frames: &[usize],
    bounds: &JointBounds,
    scaling: (Real, Real),
    jerk_limit: Option<&[Real]>,
) -> JointSeries {
    let dof = trajectory.joint_names.len();
    let at = |f: &dyn Fn(usize) -> Vec<Real>| frames.iter().map(|&i| f(i)).collect::<Vec<_>>();
    let p = &trajectory.points;
    let peak = |f: &dyn Fn(usize, usize) -> Real| {
        (0..dof).map(|j| (0..p.len()).map(|i| f(i, j).abs()).fold(0.0, Real::max)).collect::<Vec<_>>()
    };
    let at_sample = |i: usize, values: &dyn Fn(crate::motion::trajectory::Sample<'_>) -> Option<Real>| {
        p.get(i).and_then(values).unwrap_or(0.0)
    };
    JointSeries {
        names: trajectory.joint_names.clone(),
        position: at(&|i| p.get(i).map(|s| s.positions.to_vec()).unwrap_or_default()),
        velocity: at(&|i| p.get(i).map(|s| s.velocities.to_vec()).unwrap_or_default()),
        acceleration: at(&|i| p.get(i).map(|s| s.accelerations.to_vec()).unwrap_or_default()),
        jerk: at(&|i| (0..dof).map(|j| jerk(trajectory, i, j)).collect()),
        position_limits: bounds.position.iter().take(dof).copied().collect(),
        max_velocity: bounds.velocity.iter().take(dof).map(|v| v * scaling.0).collect(),
        max_acceleration: bounds.acceleration.iter().take(dof).map(|a| a * scaling.1).collect(),
        max_jerk: jerk_limit.map(<[Real]>::to_vec),
        peaks: JointPeaks {
            velocity: peak(&|i, j| at_sample(i, &|s| s.velocities.get(j).copied())),
            acceleration: peak(&|i, j| at_sample(i, &|s| s.accelerations.get(j).copied())),
            jerk: peak(&|i, j| jerk(trajectory, i, j)),
        },
    }
}

/// `n` indices spread evenly over `0..len`, first and last included (all of them when
/// `len <= n`).
pub fn even_indices(len: usize, n: usize) -> Vec<usize> {
    if len <= n {
        return (0..len).collect();
    }
    if n < 2 {
        return (0..n).collect();
    }
    (0..n).map(|k| ((k as u128 * (len - 1) as u128) / (n - 1) as u128) as usize).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn even_indices_keep_the_ends_and_stay_within_the_bound() {
        assert_eq!(even_indices(5, 10), vec![0, 1, 2, 3, 4]);
        assert_eq!(even_indices(11, 3), vec![0, 5, 10]);
        let many = even_indices(10_001, 400);
        assert_eq!((many.len(), many[0], many[399]), (400, 0, 10_000));
        assert!(many.windows(2).all(|w| w[0] < w[1]));
        assert!(even_indices(0, 400).is_empty());
    }
}
