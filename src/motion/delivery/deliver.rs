//! The common last stage of both modes: time a certified joint path, sample it, verify the
//! samples ([`super::verify`]) and report the tool path actually followed.
//!
//! **Timing cascade.** The blended, near time-optimal timing ([`crate::motion::timing::time_path_blended`]) is tried
//! first with each blend size of [`BLEND_DEVIATIONS`]; a blended motion leaves the certified
//! polyline, so it is returned only when its samples pass [`verify_trajectory`] (limits and the
//! certified collision re-check between samples). When every blended attempt fails, the exact
//! polyline timing ([`time_path`], at rest at every waypoint) is used and verified in turn.
//!
//! **Under a jerk limit** (the arm's `max_jerk`), a path with inner waypoints is first timed
//! through them: jerk-limited S-curves along C² splines through the waypoints, stopping only
//! at the waypoints where that is faster ([`time_path_jerk_blended`]; a LIN motion's dense
//! subdivision is one spline without any stop). The splines leave the certified polyline, so
//! the motion is returned only when it is faster than stopping at every waypoint and its
//! samples pass [`verify_trajectory`] and [`verify_clock`]. Otherwise (and for a straight move,
//! and when no blend size is given) the jerk-limited S-curves that stop at every waypoint
//! ([`time_path_jerk`]) are used: they stay on the polyline.
//! Every delivery is also checked for the controller's clock and the jerk
//! ([`verify_clock`]).
//!
//! **A certified path** ([`deliver_certified`], arm mode): the samples that lie on one of the
//! path's straight pieces bound stretches of edges already certified, so only the motions
//! through the blends and across the corners are certified again; a blend size whose arcs
//! touch an obstacle at a probe ([`an_arc_collides`]) is not timed at all.

use super::verify::{verify_trajectory, verify_trajectory_on_lines};
use super::verify_clock::verify_clock;
use crate::collision::model::CollisionModel;
use crate::kinematics::JointBounds;
use crate::limits::MAX_TRAJECTORY_POINTS;
use crate::math::Real;
use crate::motion::Trajectory;
use crate::motion::timing::blend::{BlendedPath, DEFAULT_MAX_DEVIATION};
use crate::motion::timing::{TimedPath, TimingMethod, time_blended, time_path, time_path_jerk, time_path_jerk_blended};

/// Blend sizes (rad) tried in turn before the exact polyline timing.
pub const BLEND_DEVIATIONS: [Real; 2] = [DEFAULT_MAX_DEVIATION, DEFAULT_MAX_DEVIATION / 5.0];

/// Points probed on each blend arc before a blended timing of a certified path is tried.
pub const ARC_PROBES: usize = 7;

/// True when a probe of a blend arc of `blended` is in collision ([`ARC_PROBES`] per arc, the
/// middle first). The blended trajectory's samples lie on its arcs, so its verification would
/// almost surely fail: the timing and the verification are skipped for a smaller blend. This
/// only saves time; a returned trajectory is always the verification's.
fn an_arc_collides(model: &CollisionModel, blended: &BlendedPath) -> bool {
    let (mut jet, mut pts) = (crate::motion::timing::blend::Jet::default(), Vec::new());
    blended.pieces().iter().filter(|p| !p.is_line()).any(|arc| {
        (1..=ARC_PROBES).any(|k| {
            arc.eval(arc.length * crate::collision::precheck::bit_reversed_fraction(k), &mut jet);
            !model.is_free(&jet.q, &mut pts)
        })
    })
}

/// A verified trajectory and the tool positions at its samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Delivered {
    /// The trajectory, `min_clearance` filled in (mm).
    pub trajectory: Trajectory,
    /// Tool position at every sample (mm).
    pub tool_path: Vec<[Real; 3]>,
    /// The sample period used (s): `dt`, or longer when `MAX_TRAJECTORY_POINTS` required it.
    pub dt: Real,
    /// The timing that passed verification.
    pub timing: TimingMethod,
    /// Start and end times (s) of the motions between stops, for a jerk-limited timing.
    pub motion_times: Option<Vec<(Real, Real)>>,
}

/// The scaling factors and sample period (s) of one delivery.
struct Settings {
    velocity_scaling: Real,
    acceleration_scaling: Real,
    dt: Real,
    /// The path's smallest certified clearance (mm) when every edge of it is certified free.
    certified: Option<Real>,
}

/// Samples `timed`, verifies the samples and computes the tool path.
fn finish(
    bounds: &JointBounds,
    model: &CollisionModel,
    timed: &TimedPath,
    (start, goal): (&[Real], &[Real]),
    settings: &Settings,
) -> Result<Delivered, String> {
    let (mut trajectory, dt, lines) = timed.sampled_on_lines(bounds.names.clone(), settings.dt, MAX_TRAJECTORY_POINTS);
    let (vs, acc) = (settings.velocity_scaling, settings.acceleration_scaling);
    let verified = match settings.certified {
        Some(clearance) => {
            verify_trajectory_on_lines(&trajectory, bounds, (vs, acc), model, (start, goal), (&lines, clearance))
        }
        None => verify_trajectory(&trajectory, bounds, vs, acc, model, start, goal),
    };
    let min = verified.map_err(|e| format!("trajectory verification failed: {e}"))?;
    let jerk: Option<Vec<Real>> =
        bounds.jerk.as_ref().map(|j| j.iter().map(|x| x * settings.acceleration_scaling).collect());
    verify_clock(&trajectory, dt, jerk.as_deref()).map_err(|e| format!("trajectory verification failed: {e}"))?;
    trajectory.min_clearance = min.is_finite().then_some(min);
    let mut pts = Vec::new();
    let tool_path = trajectory.points.iter().map(|p| model.tool_point(p.positions, &mut pts).to_array()).collect();
    Ok(Delivered { trajectory, tool_path, dt, timing: timed.method(), motion_times: timed.motion_times() })
}

/// Times `joints` (rad) under the arm's limits × the scaling factors, samples every `dt` (s) and
/// verifies the samples (blended first, exact polyline as the fallback; see the module doc);
/// the reason with numbers when the fallback fails too.
pub fn deliver(
    bounds: &JointBounds,
    model: &CollisionModel,
    joints: &[Vec<Real>],
    velocity_scaling: Real,
    acceleration_scaling: Real,
    dt: Real,
) -> Result<Delivered, String> {
    deliver_with(bounds, model, joints, (velocity_scaling, acceleration_scaling, dt), &BLEND_DEVIATIONS)
}

/// As [`deliver`], with the blend sizes (rad) tried given; `(velocity_scaling,
/// acceleration_scaling, dt)` as there. An empty list times the exact polyline only (under a
/// jerk limit, any non-empty list tries the spline through the waypoints first).
pub fn deliver_with(
    bounds: &JointBounds,
    model: &CollisionModel,
    joints: &[Vec<Real>],
    scaling: (Real, Real, Real),
    deviations: &[Real],
) -> Result<Delivered, String> {
    deliver_inner(bounds, model, joints, scaling, deviations, None)
}

/// [`deliver`] for a path certified free edge by edge, whose smallest certified clearance is
/// `path_clearance` (mm): the samples on the path's own edges are covered by their edges'
/// certificates, so only the motions through the blends and across the corners are certified
/// again ([`verify_trajectory_on_lines`]). `(velocity_scaling, acceleration_scaling, dt)` as
/// there.
pub fn deliver_certified(
    bounds: &JointBounds,
    model: &CollisionModel,
    joints: &[Vec<Real>],
    path_clearance: Real,
    scaling: (Real, Real, Real),
) -> Result<Delivered, String> {
    deliver_inner(bounds, model, joints, scaling, &BLEND_DEVIATIONS, Some(path_clearance))
}

fn deliver_inner(
    bounds: &JointBounds,
    model: &CollisionModel,
    joints: &[Vec<Real>],
    (velocity_scaling, acceleration_scaling, dt): (Real, Real, Real),
    deviations: &[Real],
    certified: Option<Real>,
) -> Result<Delivered, String> {
    let (start, goal) = match (joints.first(), joints.last()) {
        (Some(s), Some(g)) => (s.as_slice(), g.as_slice()),
        _ => return Err("the joint path is empty".into()),
    };
    let settings = Settings { velocity_scaling, acceleration_scaling, dt, certified };
    let (v, a) = (&bounds.velocity, &bounds.acceleration);
    if let Some(j) = &bounds.jerk {
        let stopping =
            time_path_jerk(joints, v, a, j, velocity_scaling, acceleration_scaling, dt, MAX_TRAJECTORY_POINTS)
                .map_err(|e| e.to_string())?;
        if !deviations.is_empty()
            && let Ok(Some(timed)) = time_path_jerk_blended(
                joints,
                (v, a, j),
                (velocity_scaling, acceleration_scaling),
                dt,
                MAX_TRAJECTORY_POINTS,
            )
            && timed.duration() < stopping.duration()
            && let Ok(delivered) = finish(bounds, model, &timed, (start, goal), &settings)
        {
            return Ok(delivered);
        }
        return finish(bounds, model, &stopping, (start, goal), &settings);
    }
    // The polyline timing and each deviation's blends are built once: the blends are checked
    // for collision and then timed, the polyline is the fallback and every blend's yardstick.
    let polyline = time_path(joints, v, a, velocity_scaling, acceleration_scaling).map_err(|e| e.to_string())?;
    for &max_deviation in deviations {
        let blended = BlendedPath::new(joints, max_deviation);
        if certified.is_some() && an_arc_collides(model, &blended) {
            continue;
        }
        let scalings = (velocity_scaling, acceleration_scaling);
        let Ok(faster) = time_blended(&polyline, blended, v, a, scalings, max_deviation) else {
            continue;
        };
        let Some(timed) = faster else {
            break; // no corner to blend, or blending is no faster: the fallback below
        };
        if let Ok(delivered) = finish(bounds, model, &timed, (start, goal), &settings) {
            return Ok(delivered);
        }
    }
    finish(bounds, model, &polyline, (start, goal), &settings)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::certificate::{MotionBound, certify_path};
    use crate::geometry::Sphere;
    use crate::kinematics::JointBounds;
    use crate::motion::delivery::verify::tests::thin_arm_corner;
    use crate::motion::delivery::verify::verify_trajectory;

    #[test]
    fn a_blend_whose_arc_collides_is_skipped_and_the_delivery_still_verified() {
        let (arm, path, _) = thin_arm_corner();
        let blended = BlendedPath::new(&path, DEFAULT_MAX_DEVIATION);
        let arc = blended.pieces().iter().find(|p| !p.is_line()).expect("the corner is blended");
        let mut jet = crate::motion::timing::blend::Jet::default();
        arc.eval(0.5 * arc.length, &mut jet);
        let tool = CollisionModel::new(&arm, &[], 0.0).tool_point(&jet.q, &mut Vec::new());
        let mut skipped = 0;
        for k in 1..60 {
            let sphere = Sphere { center: [tool.x, tool.y, tool.z], radius: 2.0 * k as Real };
            let model = CollisionModel::new(&arm, &[sphere], 0.0);
            let Ok(clearance) = certify_path(&model, &MotionBound::for_model(&model), &path) else { break };
            if an_arc_collides(&model, &blended) {
                skipped += 1;
            }
            let delivered = deliver_certified(&JointBounds::of_arm(&arm), &model, &path, clearance, (1.0, 1.0, 0.01))
                .expect("delivered");
            let (start, goal) = (path[0].as_slice(), path[2].as_slice());
            verify_trajectory(&delivered.trajectory, &JointBounds::of_arm(&arm), 1.0, 1.0, &model, start, goal)
                .unwrap_or_else(|e| panic!("radius {}: {e}", sphere.radius));
        }
        assert!(skipped > 0, "no sphere touched the arc but not the polyline: the test checks nothing");
    }
}
