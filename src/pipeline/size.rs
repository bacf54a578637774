//! What a request can make big through its trajectory, checked before planning: the scaled joint
//! limits must not be vanishingly small, and the fewest samples any motion between the
//! endpoints needs (a lower bound on its duration from the joint distance, divided by `dt`) must
//! fit in [`MAX_TRAJECTORY_POINTS`].

use super::validated::Validated;
use super::{Mode, PlanError, PlanRequest};
use crate::kinematics::JointBounds;
use crate::limits::{MAX_TRAJECTORY_POINTS, MIN_JOINT_ACCELERATION, MIN_JOINT_VELOCITY};
use crate::math::Real;

/// Refuses a scaled velocity below [`MIN_JOINT_VELOCITY`] rad/s or a scaled acceleration below
/// [`MIN_JOINT_ACCELERATION`] rad/s², naming the arm's entry when it alone is too small, else the
/// scaling factor.
pub fn check_limits(request: &PlanRequest, bounds: &JointBounds) -> Result<(), PlanError> {
    let sets = [
        ("max_velocity", &bounds.velocity, "velocity_scaling", request.velocity_scaling, MIN_JOINT_VELOCITY, "rad/s"),
        (
            "max_acceleration",
            &bounds.acceleration,
            "acceleration_scaling",
            request.acceleration_scaling,
            MIN_JOINT_ACCELERATION,
            "rad/s²",
        ),
    ];
    for (arm_field, values, scaling_field, scaling, min, unit) in sets {
        for (j, &v) in values.iter().enumerate() {
            if v < min {
                return Err(PlanError::invalid(
                    format!("arm.{arm_field}[{j}]"),
                    format!("{v:e} {unit} is below the minimum {min} {unit}"),
                ));
            }
            if v * scaling < min {
                return Err(PlanError::invalid(
                    scaling_field,
                    format!(
                        "joint {j}: {arm_field} × {scaling_field} = {:e} {unit} is below the minimum {min} {unit}",
                        v * scaling
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// Shortest rest-to-rest time (s) to move one joint by `distance` rad under speed `v` (rad/s)
/// and acceleration `a` (rad/s²): bang-bang, or bang-coast-bang when `v` is reached.
pub fn min_joint_time(distance: Real, v: Real, a: Real) -> Real {
    let d = distance.abs();
    if d * a >= v * v { d / v + v / a } else { 2.0 * (d / a).sqrt() }
}

/// Shortest rest-to-rest time (s) to move one joint by `distance` rad under jerk `j` (rad/s³)
/// alone: the four-phase jerk bang-bang covers `j T³ / 32`, so `T = (32 d / j)^(1/3)`. With
/// velocity and acceleration limits as well the motion only takes longer.
pub fn min_jerk_time(distance: Real, j: Real) -> Real {
    (32.0 * distance.abs() / j).cbrt()
}

/// A lower bound on the duration (s) of any motion from joints `start` to `goal` at rest at
/// both ends: every joint must cover at least its own distance, under its velocity and
/// acceleration limits and, when the trajectory is jerk-limited, its jerk limit (scaled as the
/// timing scales it, by `acceleration_scaling`).
pub fn min_duration(request: &PlanRequest, bounds: &JointBounds, start: &[Real], goal: &[Real]) -> Real {
    let (vs, acc) = (request.velocity_scaling, request.acceleration_scaling);
    let jerk = |k: usize| bounds.jerk.as_ref().and_then(|j| j.get(k)).map(|j| j * acc);
    start
        .iter()
        .zip(goal)
        .zip(bounds.velocity.iter().zip(&bounds.acceleration))
        .enumerate()
        .map(|(k, ((s, g), (v, a)))| {
            let time = min_joint_time(g - s, v * vs, a * acc);
            jerk(k).map_or(time, |j| time.max(min_jerk_time(g - s, j)))
        })
        .fold(0.0, Real::max)
}

/// The fewest trajectory samples a motion of at least `duration` s sampled every `dt` s has.
pub fn min_samples(duration: Real, dt: Real) -> Real {
    (duration / dt).floor() + 1.0
}

/// How a refusal of [`check_samples`] begins, so that callers can count size refusals.
const TOO_MANY_SAMPLES: &str = "the motion takes at least";

/// Refuses a request whose motion between joints `start` and `goal` would need more than
/// [`MAX_TRAJECTORY_POINTS`] samples, naming `dt` (the field the client can change).
pub fn check_samples(
    request: &PlanRequest,
    bounds: &JointBounds,
    start: &[Real],
    goal: &[Real],
) -> Result<(), PlanError> {
    let duration = min_duration(request, bounds, start, goal);
    let samples = min_samples(duration, request.dt);
    if samples.is_finite() && samples <= MAX_TRAJECTORY_POINTS as Real {
        return Ok(());
    }
    Err(PlanError::invalid(
        "dt",
        format!(
            "{TOO_MANY_SAMPLES} {duration:.3} s under the scaled limits, which is {samples:.0} samples of \
             {} s; at most {MAX_TRAJECTORY_POINTS} are allowed (raise `dt` or the scalings)",
            request.dt
        ),
    ))
}

/// True when `e` is a refusal of [`check_samples`] (the answer would be too large).
pub fn is_too_many_samples(e: &PlanError) -> bool {
    matches!(e, PlanError::InvalidRequest { message, .. } if message.starts_with(TOO_MANY_SAMPLES))
}

/// The fewest trajectory samples the answer to a validated request has, known before planning:
/// in arm mode with joint endpoints, [`min_samples`] of [`min_duration`]; otherwise 0 (a pose
/// endpoint's joints are only known after IK).
pub fn min_answer_samples(request: &PlanRequest, valid: &Validated) -> Real {
    match (valid.mode, &valid.start.joints, &valid.goal.joints) {
        (Mode::Arm, Some(s), Some(g)) => min_samples(min_duration(request, valid.robot.bounds(), s, g), request.dt),
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::ArmSpec;

    #[test]
    fn min_joint_time_matches_the_trapezoid_and_triangle_formulas() {
        // Triangle: d = 0.4, a = 10 → 2 √(0.04) = 0.4 s (v = 3 never reached: 3² / 10 = 0.9 > 0.4).
        assert!((min_joint_time(0.4, 3.0, 10.0) - 0.4).abs() < 1e-12);
        // Trapezoid: d = 1, v = 3, a = 10 → 1/3 + 0.3 s.
        assert!((min_joint_time(-1.0, 3.0, 10.0) - (1.0 / 3.0 + 0.3)).abs() < 1e-12);
        assert_eq!(min_joint_time(0.0, 3.0, 10.0), 0.0);
    }

    #[test]
    fn the_jerk_bound_is_the_four_phase_bang_bang() {
        // j = 1 rad/s³ for T = 4 s: four phases of 1 s cover j T³ / 32 = 2 rad.
        assert!((min_jerk_time(2.0, 1.0) - 4.0).abs() < 1e-12);
        let jerky = ArmSpec { max_jerk: Some(vec![1e-3; 6]), ..ArmSpec::default() };
        let (start, goal) = (vec![0.0; 6], vec![1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let request = PlanRequest { dt: 0.001, ..PlanRequest::default() };
        // (32 / 1e-3)^(1/3) ≈ 31.7 s: 31,748 samples of 1 ms, where velocity and acceleration
        // alone would allow about 0.7 s.
        let t = min_duration(&request, &JointBounds::of_arm(&jerky), &start, &goal);
        assert!((t - 32_000f64.cbrt()).abs() < 1e-9, "{t}");
        assert!(min_duration(&request, &JointBounds::of_arm(&ArmSpec::default()), &start, &goal) < 1.0);
    }

    #[test]
    fn samples_beyond_the_cap_name_dt_and_tiny_scalings_name_the_scaling() {
        let arm = ArmSpec::default();
        let (start, goal) = (vec![0.0; 6], vec![1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let mut request = PlanRequest { velocity_scaling: 1e-3, dt: 0.001, ..PlanRequest::default() };
        // 1 rad at 3e-3 rad/s takes over 333 s: 333,000 samples of 1 ms.
        let e = check_samples(&request, &JointBounds::of_arm(&arm), &start, &goal).expect_err("too many samples");
        assert_eq!(e.field(), Some("dt"));
        request.dt = 0.01;
        assert!(check_samples(&request, &JointBounds::of_arm(&arm), &start, &goal).is_ok(), "33,400 samples fit");
        request.velocity_scaling = 1e-300;
        let e = check_limits(&request, &JointBounds::of_arm(&arm)).expect_err("tiny scaling");
        assert_eq!(e.field(), Some("velocity_scaling"));
        let tiny = ArmSpec { max_acceleration: vec![1e-51; 6], ..ArmSpec::default() };
        let e = check_limits(&PlanRequest::default(), &JointBounds::of_arm(&tiny)).expect_err("tiny arm limit");
        assert_eq!(e.field(), Some("arm.max_acceleration[0]"));
    }
}
