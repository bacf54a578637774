//! Point mode's follow step: IK at closely spaced points along the planned tool path, holding
//! the start orientation (or slerping to the goal's), keeping the branch continuous, within
//! the joint limits and checking the whole arm against the spheres. When the arm cannot follow,
//! the reason comes back as a [`Warning`] with the numbers; the point path stands regardless.

use serde_json::json;

use super::deliver::{Delivered, deliver};
use crate::collision::certificate::{MotionBound, certify_path};
use crate::collision::model::CollisionModel;
use crate::geometry::Sphere;
use crate::kinematics::{ArmSpec, ReachModel, Robot};
use crate::math::{Iso3, Real, Vec3};
use crate::motion::endpoint::{DEFAULT_QUATERNION, orientation_of, quaternion};
use crate::vocabulary::{Endpoint, Warning};

/// Largest spacing (mm) of the IK points along the tool path.
pub const FOLLOW_STEP_MM: Real = 5.0;
/// Largest change of any joint (rad) between neighbouring IK points before it counts as a jump.
pub const MAX_JOINT_JUMP: Real = 0.5;
/// Joint-space tolerance (rad) of the polyline simplification before timing.
pub const SIMPLIFY_TOLERANCE: Real = 0.01;

/// Timing settings of the follow step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowSettings {
    /// Fraction of `max_velocity`, in (0, 1].
    pub velocity_scaling: Real,
    /// Fraction of `max_acceleration`, in (0, 1].
    pub acceleration_scaling: Real,
    /// Sample period (s).
    pub dt: Real,
    /// Distance to keep from the spheres (mm).
    pub clearance: Real,
}

/// The arm's motion along a point path.
#[derive(Debug, Clone, PartialEq)]
pub struct FollowedMotion {
    /// Joint configurations (rad) at the IK points, after simplification.
    pub joints: Vec<Vec<Real>>,
    /// The verified trajectory and the tool path it follows.
    pub delivered: Delivered,
}

fn warning(code: &str, message: String, details: serde_json::Value) -> Warning {
    Warning { code: code.to_owned(), message, details }
}

/// Follows the tool polyline `points` (mm) from `start` to `goal` with `arm` among `obstacles`.
pub fn follow_point_path(
    arm: &ArmSpec,
    points: &[[Real; 3]],
    start: &Endpoint,
    goal: &Endpoint,
    obstacles: &[Sphere],
    settings: &FollowSettings,
) -> Result<FollowedMotion, Warning> {
    let model = CollisionModel::new(arm, obstacles, settings.clearance);
    follow_point_path_among(&Robot::dh(arm.clone()), points, start, goal, &model, settings)
}

/// As [`follow_point_path`], with the collision model given (spheres and any other solids)
/// and the robot `kin` (a D-H arm or a URDF chain), timed within its bounds.
pub fn follow_point_path_among(
    kin: &Robot,
    points: &[[Real; 3]],
    start: &Endpoint,
    goal: &Endpoint,
    model: &CollisionModel,
    settings: &FollowSettings,
) -> Result<FollowedMotion, Warning> {
    let (Some(&first), Some(&last)) = (points.first(), points.last()) else {
        return Err(warning("NO_TRAJECTORY", "the path is empty".into(), json!(null)));
    };
    // The reach model is the D-H arm's; a URDF arm's reach shows in its IK.
    if let Some(dh) = kin.dh_arm() {
        let reach = ReachModel::new(dh);
        for (code, p) in [("START_UNREACHABLE", first), ("GOAL_UNREACHABLE", last)] {
            let verdict = reach.check(p);
            if !verdict.within_reach {
                let details = serde_json::to_value(&verdict).unwrap_or(json!(null));
                return Err(warning(code, verdict.message, details));
            }
        }
    }
    let start_rot = start
        .quaternion
        .map(quaternion)
        .or_else(|| start.joints.as_deref().map(|q| orientation_of(kin, q)))
        .unwrap_or_else(|| quaternion(DEFAULT_QUATERNION));
    let goal_rot = goal.quaternion.map(quaternion).or_else(|| goal.joints.as_deref().map(|q| orientation_of(kin, q)));
    let dense = densify(points);
    let total = dense.last().map_or(0.0, |d| d.1);
    let mut joints: Vec<Vec<Real>> = Vec::with_capacity(dense.len());
    for (i, &(p, s)) in dense.iter().enumerate() {
        let rot = match goal_rot {
            Some(g) if total > 0.0 => start_rot.slerp(&g, s / total),
            _ => start_rot,
        };
        if i == 0
            && let Some(q) = &start.joints
        {
            joints.push(q.clone());
            continue;
        }
        let target = Iso3::from_parts(Vec3::from(p).into(), rot);
        let seed = joints.last().map(Vec::as_slice);
        let result = kin.solve(&target, seed).map_err(|e| {
            warning("NO_IK_ON_PATH", format!("IK failed at {s:.1} mm along the path: {e}"), json!({ "point": p }))
        })?;
        let free = |q: &[Real]| model.closest_contact(q).is_none_or(|c| c.distance() > 0.0);
        let chosen = match (i, start.branch) {
            (0, Some(b)) => result.branch(b).or(result.best()),
            (0, None) => result.solutions.iter().find(|s| free(&s.joints)).or(result.best()),
            _ => result.best(),
        };
        let Some(sol) = chosen else {
            let (why, details) = result.unreachable.map_or((String::new(), json!(null)), |u| (u.message, u.details));
            return Err(warning(
                "NO_IK_ON_PATH",
                format!("no IK solution at {s:.1} mm of {total:.1} mm along the path, point {p:?}: {why}"),
                json!({ "point": p, "along_mm": s, "path_mm": total, "reason": details }),
            ));
        };
        if let Some(prev) = joints.last() {
            let (joint, jump) = prev
                .iter()
                .zip(&sol.joints)
                .map(|(a, b)| (b - a).abs())
                .enumerate()
                .fold((0, 0.0), |m, (j, d)| if d > m.1 { (j, d) } else { m });
            if jump > MAX_JOINT_JUMP {
                return Err(warning(
                    "BRANCH_DISCONTINUITY",
                    format!(
                        "joint {joint} would jump {jump:.3} rad at {s:.1} mm along the path (limit {MAX_JOINT_JUMP} rad)"
                    ),
                    json!({ "joint": joint, "jump_rad": jump, "along_mm": s, "point": p }),
                ));
            }
        }
        joints.push(sol.joints.clone());
    }
    let bound = MotionBound::for_model(model);
    if let Err((edge, check)) = certify_path(model, &bound, &joints) {
        let contact = model.closest_contact(&joints[edge + 1]);
        return Err(warning(
            "LINK_COLLISION",
            format!(
                "the arm cannot follow the path: between {:.1} and {:.1} mm along it {check:?}",
                dense[edge].1,
                dense[edge + 1].1
            ),
            json!({ "along_mm": dense[edge].1, "contact": format!("{contact:?}"), "check": format!("{check:?}") }),
        ));
    }
    let simplified = simplify(&joints, SIMPLIFY_TOLERANCE);
    let joints = if certify_path(model, &bound, &simplified).is_ok() { simplified } else { joints };
    let delivered =
        deliver(kin.bounds(), model, &joints, settings.velocity_scaling, settings.acceleration_scaling, settings.dt)
            .map_err(|m| warning("TRAJECTORY_REJECTED", m, json!(null)))?;
    Ok(FollowedMotion { joints, delivered })
}

/// Points every `FOLLOW_STEP_MM` or closer along `points`, with their distance along the path.
fn densify(points: &[[Real; 3]]) -> Vec<([Real; 3], Real)> {
    let mut out = vec![(points[0], 0.0)];
    let mut along = 0.0;
    for w in points.windows(2) {
        let (a, b) = (Vec3::from(w[0]), Vec3::from(w[1]));
        let len = (b - a).norm();
        let steps = ((len / FOLLOW_STEP_MM).ceil() as usize).max(1);
        for k in 1..=steps {
            let t = k as Real / steps as Real;
            out.push(((a + (b - a) * t).into(), along + t * len));
        }
        along += len;
    }
    out
}

/// Ramer–Douglas–Peucker in joint space: drops points within `tol` (rad, max norm) of the chord.
pub fn simplify(path: &[Vec<Real>], tol: Real) -> Vec<Vec<Real>> {
    if path.len() < 3 {
        return path.to_vec();
    }
    let mut keep = vec![false; path.len()];
    keep[0] = true;
    keep[path.len() - 1] = true;
    let mut stack = vec![(0, path.len() - 1)];
    while let Some((i, j)) = stack.pop() {
        let (mut worst, mut at) = (0.0, i);
        for k in i + 1..j {
            let t = (k - i) as Real / (j - i) as Real;
            let d = path[k]
                .iter()
                .zip(&path[i])
                .zip(&path[j])
                .map(|((q, a), b)| (q - (a + t * (b - a))).abs())
                .fold(0.0, Real::max);
            if d > worst {
                (worst, at) = (d, k);
            }
        }
        if worst > tol {
            keep[at] = true;
            stack.push((i, at));
            stack.push((at, j));
        }
    }
    path.iter().zip(&keep).filter(|(_, k)| **k).map(|(q, _)| q.clone()).collect()
}
