//! The last gate before a trajectory is returned: every sample within the joint, velocity and
//! acceleration limits (1e-9 relative tolerance), the endpoints reproduced within 1e-9 rad, at
//! rest at both ends, and the sampled motion re-certified collision-free between every pair of
//! consecutive samples (the straight joint motion a controller interpolates), by bisection over the samples
//! ([`crate::collision::polyline`]).

use crate::collision::certificate::{EdgeCheck, MotionBound};
use crate::collision::model::CollisionModel;
use crate::collision::polyline::certify_polyline;
use crate::kinematics::JointBounds;
use crate::math::Real;
use crate::motion::Trajectory;

/// Relative tolerance on every limit.
pub const LIMIT_TOLERANCE: Real = 1e-9;
/// Largest distance (rad) of the first and last samples from the requested start and goal.
pub const ENDPOINT_TOLERANCE: Real = 1e-9;

/// Why a trajectory was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VerifyError {
    /// A sample breaks a limit.
    #[error("sample {sample} (t = {time:.3} s), joint {joint}: {quantity} {value} outside the limit {limit}")]
    Limit {
        /// Sample index.
        sample: usize,
        /// Its time (s).
        time: Real,
        /// Joint index.
        joint: usize,
        /// `position`, `velocity` or `acceleration`.
        quantity: &'static str,
        /// The value (rad, rad/s, rad/s²).
        value: Real,
        /// The limit it breaks (same unit).
        limit: Real,
    },
    /// The trajectory does not start or end where asked, or not at rest.
    #[error("the {which} sample is {error} away from the requested {which} (rad or rad/s)")]
    Endpoint {
        /// `first` or `last`.
        which: &'static str,
        /// Largest deviation (rad, or rad/s for the velocity at rest).
        error: Real,
    },
    /// The motion between two samples is not certified collision-free.
    #[error("the motion between samples {sample} and {} is not certified collision-free ({check:?})", sample + 1)]
    Collision {
        /// Index of the first sample.
        sample: usize,
        /// What the certified check found.
        check: EdgeCheck,
    },
}

fn within(value: Real, lo: Real, hi: Real) -> bool {
    value >= lo - LIMIT_TOLERANCE * lo.abs().max(1.0) && value <= hi + LIMIT_TOLERANCE * hi.abs().max(1.0)
}

/// Checks `trajectory` of `arm` against its limits (velocity and acceleration scaled by the
/// request's factors), its requested `start` and `goal` (rad), and `model`'s obstacles.
/// Returns the smallest clearance at the samples the certificate measured (mm).
pub fn verify_trajectory(
    trajectory: &Trajectory,
    bounds: &JointBounds,
    velocity_scaling: Real,
    acceleration_scaling: Real,
    model: &CollisionModel,
    start: &[Real],
    goal: &[Real],
) -> Result<Real, VerifyError> {
    verify_limits(trajectory, bounds, (velocity_scaling, acceleration_scaling), (start, goal))?;
    let bound = MotionBound::for_model(model);
    certify_polyline(model, &bound, trajectory.points.iter().map(|p| p.positions))
        .map_err(|(sample, check)| VerifyError::Collision { sample, check })
}

/// [`verify_trajectory`] for the samples of a path certified edge by edge (whose smallest
/// certified clearance is `path_clearance`, mm): `lines[k]` names the straight piece of the
/// path sample `k` lies on ([`crate::motion::timing::TimedPath::sampled_on_lines`]), and a motion between
/// two samples on the same piece is a stretch of a certified edge, so only the other motions
/// (through the blends, across the corners) are certified here, run by run. Returns the
/// smallest of `path_clearance` and the clearances measured here (mm).
pub fn verify_trajectory_on_lines(
    trajectory: &Trajectory,
    bounds: &JointBounds,
    scaling: (Real, Real),
    model: &CollisionModel,
    (start, goal): (&[Real], &[Real]),
    (lines, path_clearance): (&[Option<usize>], Real),
) -> Result<Real, VerifyError> {
    verify_limits(trajectory, bounds, scaling, (start, goal))?;
    let points: Vec<&[Real]> = trajectory.points.iter().map(|p| p.positions).collect();
    if lines.len() != points.len() {
        return verify_trajectory(trajectory, bounds, scaling.0, scaling.1, model, start, goal);
    }
    let on_one_line = |k: usize| lines[k].is_some() && lines[k] == lines[k + 1];
    let bound = MotionBound::for_model(model);
    let mut min = path_clearance;
    let mut k = 0;
    while k + 1 < points.len() {
        if on_one_line(k) {
            k += 1;
            continue;
        }
        let first = k;
        while k + 1 < points.len() && !on_one_line(k) {
            k += 1;
        }
        let run = certify_polyline(model, &bound, points[first..=k].iter().copied())
            .map_err(|(sample, check)| VerifyError::Collision { sample: first + sample, check })?;
        min = min.min(run);
    }
    Ok(min)
}

/// The limits, endpoints and rest checks of [`verify_trajectory`], without the collision check.
fn verify_limits(
    trajectory: &Trajectory,
    bounds: &JointBounds,
    (velocity_scaling, acceleration_scaling): (Real, Real),
    (start, goal): (&[Real], &[Real]),
) -> Result<(), VerifyError> {
    for (sample, p) in trajectory.points.iter().enumerate() {
        for joint in 0..bounds.dof() {
            let lim = bounds.position[joint];
            let v = bounds.velocity[joint] * velocity_scaling;
            let a = bounds.acceleration[joint] * acceleration_scaling;
            let checks = [
                ("position", p.positions.get(joint), lim.min, lim.max, lim.max),
                ("velocity", p.velocities.get(joint), -v, v, v),
                ("acceleration", p.accelerations.get(joint), -a, a, a),
            ];
            for (quantity, value, lo, hi, limit) in checks {
                let value = value.copied().unwrap_or(Real::NAN);
                if !within(value, lo, hi) {
                    return Err(VerifyError::Limit { sample, time: p.time_from_start, joint, quantity, value, limit });
                }
            }
        }
    }
    let deviation = |a: &[Real], b: &[Real]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, Real::max);
    let (Some(first), Some(last)) = (trajectory.points.first(), trajectory.points.last()) else {
        return Err(VerifyError::Endpoint { which: "first", error: Real::INFINITY });
    };
    let rest = |v: &[Real]| v.iter().map(|x| x.abs()).fold(0.0, Real::max);
    for (which, p, want) in [("first", first, start), ("last", last, goal)] {
        let error = deviation(p.positions, want).max(rest(p.velocities));
        if error > ENDPOINT_TOLERANCE || p.positions.len() != want.len() {
            return Err(VerifyError::Endpoint { which, error });
        }
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::collision::certificate::certify_path;
    use crate::geometry::Sphere;
    use crate::kinematics::{ArmSpec, JointBounds};
    use crate::motion::timing::time_path_blended;
    use std::f64::consts::FRAC_1_SQRT_2;

    /// The paper arm with 1 mm links (a sphere near the tool meets only the tool's
    /// neighbourhood), a right-angle joint-space corner path through `at(0, 0)`, and `at`: the
    /// configuration moved by `(d0, d1)` rad on joints 2 and 3 from the corner.
    pub(crate) fn thin_arm_corner() -> (ArmSpec, Vec<Vec<Real>>, impl Fn(Real, Real) -> Vec<Real>) {
        let arm = ArmSpec { link_radius: 1.0, ..ArmSpec::paper() };
        let b = [0.0, -0.3, 0.6, 0.0, 1.0, 0.0];
        let at = move |d0: Real, d1: Real| -> Vec<Real> {
            let mut q = b.to_vec();
            q[1] += d0;
            q[2] += d1;
            q
        };
        let path = vec![at(-1.2, 0.0), at(0.0, 0.0), at(0.0, 1.2)];
        (arm, path, at)
    }

    /// A right-angle corner in joint space, blended 0.4 rad, and spheres of growing radius at
    /// the tool point of a configuration just inside the corner: once the blend cuts through a
    /// sphere the polyline still clears, the check on lines must refuse the blended samples as
    /// the full check does, and it must pass whatever the full check passes.
    #[test]
    fn the_check_on_lines_still_catches_a_blend_through_an_obstacle() {
        let (arm, path, at) = thin_arm_corner();
        // The arc's midpoint: 0.4 rad from the corner along the bisector, 0.28 rad from the edges.
        let inside = at(-0.4 * FRAC_1_SQRT_2, 0.4 * FRAC_1_SQRT_2);
        let tool = CollisionModel::new(&arm, &[], 0.0).tool_point(&inside, &mut Vec::new());
        let timed = time_path_blended(&path, &arm.max_velocity, &arm.max_acceleration, 1.0, 1.0, 0.4).expect("timed");
        let (trajectory, _, lines) = timed.sampled_on_lines(arm.joint_names(), 0.004, 100_000);
        assert!(lines.iter().any(Option::is_none), "the blend has no arc: the test checks nothing");
        let (start, goal) = (path[0].as_slice(), path[2].as_slice());
        let mut caught = 0;
        for k in 1..40 {
            let sphere = Sphere { center: [tool.x, tool.y, tool.z], radius: 5.0 * k as Real };
            let model = CollisionModel::new(&arm, &[sphere], 0.0);
            let Ok(clearance) = certify_path(&model, &MotionBound::for_model(&model), &path) else { break };
            let full = verify_trajectory(&trajectory, &JointBounds::of_arm(&arm), 1.0, 1.0, &model, start, goal);
            let on_lines = verify_trajectory_on_lines(
                &trajectory,
                &JointBounds::of_arm(&arm),
                (1.0, 1.0),
                &model,
                (start, goal),
                (&lines, clearance),
            );
            if full.is_ok() {
                assert!(on_lines.is_ok(), "radius {}: {on_lines:?}", sphere.radius);
            } else {
                assert!(
                    on_lines.is_err(),
                    "radius {}: the blend collides but the check on lines passed",
                    sphere.radius
                );
                caught += 1;
            }
        }
        assert!(caught > 0, "no sphere cut the blend but not the polyline: the test checks nothing");
    }
}
