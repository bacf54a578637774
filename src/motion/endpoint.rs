//! Arm-mode endpoints: a joint vector as given, or a tool pose through IK, preferring the branch
//! the caller names (`Endpoint.branch`), then a collision-free solution nearest the seed.

use serde_json::json;

use super::MotionError;
use crate::collision::model::CollisionModel;
use crate::kinematics::{Robot, UnreachableCode};
use crate::math::{Iso3, Real, UnitQuat, Vec3};
use crate::vocabulary::Endpoint;

/// Tool orientation used for a position-only pose when no joint endpoint gives one: tool z
/// pointing down (180° about x), `[x, y, z, w]`.
pub const DEFAULT_QUATERNION: [Real; 4] = [1.0, 0.0, 0.0, 0.0];

/// The unit quaternion of `[x, y, z, w]`.
pub fn quaternion(q: [Real; 4]) -> UnitQuat {
    let [x, y, z, w] = q;
    UnitQuat::new_normalize(nalgebra::Quaternion::new(w, x, y, z))
}

/// The joint vector (rad) of endpoint `which` (`start` or `goal`). A pose is solved by IK with
/// `seed` (rad) ordering the solutions and `orientation` used when the pose has none.
pub fn resolve_joints(
    kin: &Robot,
    model: &CollisionModel,
    endpoint: &Endpoint,
    which: &'static str,
    seed: Option<&[Real]>,
    orientation: Option<UnitQuat>,
) -> Result<Vec<Real>, MotionError> {
    if let Some(q) = &endpoint.joints {
        kin.validate_joints(&format!("{which}.joints"), q)?;
        return Ok(q.clone());
    }
    let position = endpoint.position.ok_or_else(|| MotionError::invalid(which, "needs `joints` or `position`"))?;
    let rotation =
        endpoint.quaternion.map(quaternion).or(orientation).unwrap_or_else(|| quaternion(DEFAULT_QUATERNION));
    let target = Iso3::from_parts(Vec3::from(position).into(), rotation);
    let result = kin.solve(&target, seed)?;
    if result.solutions.is_empty() {
        let why = result.unreachable;
        let (message, details) = why.as_ref().map_or_else(
            || ("no IK solution".to_owned(), json!({ "position": position })),
            |u| (u.message.clone(), u.details.clone()),
        );
        return Err(match (why.map(|u| u.code), which) {
            (Some(UnreachableCode::OutOfReach | UnreachableCode::TooClose), _) => {
                MotionError::Unreachable { endpoint: which, message, details }
            }
            _ => MotionError::NoIkSolution { endpoint: which, message, details },
        });
    }
    let free = |q: &[Real]| model.closest_contact(q).is_none_or(|c| c.distance() > 0.0);
    let preferred = endpoint.branch.and_then(|b| result.branch(b)).filter(|s| free(&s.joints));
    let chosen = preferred.or_else(|| result.solutions.iter().find(|s| free(&s.joints))).or(result.solutions.first());
    chosen.map(|s| s.joints.clone()).ok_or_else(|| MotionError::Internal("IK returned no solution".into()))
}

/// The tool orientation of joint vector `q` (rad).
pub fn orientation_of(kin: &Robot, q: &[Real]) -> UnitQuat {
    kin.tool_pose(q).rotation
}
