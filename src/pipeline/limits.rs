//! The request's per-joint `limits`, overriding the arm's velocity, acceleration and jerk
//! limits for one plan.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::PlanError;
use crate::kinematics::JointBounds;
use crate::math::Real;

/// Largest velocity (rad/s), acceleration (rad/s²) or jerk (rad/s³) limit accepted.
pub const MAX_RATE_LIMIT: Real = 1.0e6;

/// Per-joint limits for this request; each given vector replaces the arm's, one entry per
/// joint. With `max_jerk` (here or on the arm) the trajectory is jerk-limited.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct JointRateLimits {
    /// Speed limit per joint (rad/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_velocity: Option<Vec<Real>>,
    /// Acceleration limit per joint (rad/s²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_acceleration: Option<Vec<Real>>,
    /// Jerk limit per joint (rad/s³).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_jerk: Option<Vec<Real>>,
}

fn check(field: &str, values: &[Real], dof: usize) -> Result<(), PlanError> {
    if values.len() != dof {
        return Err(PlanError::invalid(field, format!("must have one entry per joint ({dof}), got {}", values.len())));
    }
    match values.iter().position(|v| !(v.is_finite() && *v > 0.0 && *v <= MAX_RATE_LIMIT)) {
        Some(i) => Err(PlanError::invalid(
            format!("{field}[{i}]"),
            format!("must be a positive finite number up to {MAX_RATE_LIMIT:e}, got {}", values[i]),
        )),
        None => Ok(()),
    }
}

impl JointRateLimits {
    /// Checks every given vector against the joint count of `bounds` and returns the bounds
    /// with them in place of their own.
    pub fn apply(&self, bounds: &JointBounds) -> Result<JointBounds, PlanError> {
        let mut bounds = bounds.clone();
        let dof = bounds.dof();
        if let Some(v) = &self.max_velocity {
            check("limits.max_velocity", v, dof)?;
            bounds.velocity.clone_from(v);
        }
        if let Some(a) = &self.max_acceleration {
            check("limits.max_acceleration", a, dof)?;
            bounds.acceleration.clone_from(a);
        }
        if let Some(j) = &self.max_jerk {
            check("limits.max_jerk", j, dof)?;
            bounds.jerk = Some(j.clone());
        }
        Ok(bounds)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_and_names_the_field_at_fault() {
        let arm = JointBounds::of_arm(&crate::kinematics::ArmSpec::paper());
        let limits = JointRateLimits { max_jerk: Some(vec![50.0; 6]), ..Default::default() };
        let out = limits.apply(&arm).expect("valid");
        assert_eq!(out.jerk, Some(vec![50.0; 6]));
        assert_eq!(out.velocity, arm.velocity);
        let bad = JointRateLimits { max_acceleration: Some(vec![1.0, 1.0, -1.0, 1.0, 1.0, 1.0]), ..Default::default() };
        let err = bad.apply(&arm).expect_err("negative");
        assert!(matches!(err, PlanError::InvalidRequest { ref field, .. } if field == "limits.max_acceleration[2]"));
        let short = JointRateLimits { max_jerk: Some(vec![1.0]), ..Default::default() };
        assert!(
            matches!(short.apply(&arm), Err(PlanError::InvalidRequest { ref field, .. }) if field == "limits.max_jerk")
        );
    }
}
