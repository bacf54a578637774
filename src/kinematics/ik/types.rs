//! What an inverse-kinematics call returns: solutions with branch labels, and the reason (with
//! numbers) when there are none.

use serde::{Deserialize, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

use crate::math::Real;

/// A closed-form branch of a UR-type arm. Each flag is 0 or 1; `index = 4·shoulder + 2·wrist +
/// elbow` (0-7) is how callers ask for a branch by name (`Endpoint.branch`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
pub struct Branch {
    /// Shoulder: 0 takes `θ1 = φ + π/2 + acos(d4/r)`, 1 takes `− acos` (paper eq. (8)).
    pub shoulder: u8,
    /// Wrist: 0 has `sin θ5 ≥ 0`, 1 has `sin θ5 < 0` (paper eq. (9)).
    pub wrist: u8,
    /// Elbow: 0 has `sin θ3 ≥ 0`, 1 has `sin θ3 < 0` (paper eq. (11)-(13)).
    pub elbow: u8,
    /// `4·shoulder + 2·wrist + elbow`.
    pub index: u8,
}

impl Branch {
    /// The branch with these flags (each 0 or 1).
    pub fn new(shoulder: u8, wrist: u8, elbow: u8) -> Self {
        Self { shoulder, wrist, elbow, index: 4 * shoulder + 2 * wrist + elbow }
    }

    /// The branch with this index (0-7); `None` above 7.
    pub fn from_index(index: u8) -> Option<Self> {
        (index < 8).then(|| Self::new(index >> 2, (index >> 1) & 1, index & 1))
    }
}

/// One joint configuration reaching the target pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct IkSolution {
    /// Joint angles (rad), within the joint limits.
    pub joints: Vec<Real>,
    /// The closed-form branch; absent for numerical solutions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub branch: Option<Branch>,
}

/// Why a pose has no solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
pub enum UnreachableCode {
    /// The target is farther than the arm reaches.
    OutOfReach,
    /// The target is closer to the shoulder than the folded elbow allows.
    TooClose,
    /// The wrist centre lies inside the cylinder of radius `d4` around joint 1's axis.
    WristInsideD4Cylinder,
    /// Solutions exist but none fits the joint limits.
    OutsideJointLimits,
    /// The numerical solver found no solution within its iteration and time budget.
    NoConvergence,
}

/// The reason a pose has no solution, with the numbers behind it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct Unreachable {
    /// Machine-readable reason.
    pub code: UnreachableCode,
    /// One sentence with the numbers (mm, rad).
    pub message: String,
    /// The same numbers, machine-readable (e.g. `distance_mm`, `reach_mm`).
    #[schema(value_type = Object)]
    pub details: Value,
}

impl Unreachable {
    /// Builds a reason.
    pub fn new(code: UnreachableCode, message: String, details: Value) -> Self {
        Self { code, message, details }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branch_index_round_trips() {
        for i in 0..8 {
            let b = Branch::from_index(i).expect("0-7");
            assert_eq!(b.index, i);
            assert_eq!(4 * b.shoulder + 2 * b.wrist + b.elbow, i);
        }
        assert!(Branch::from_index(8).is_none());
    }
}
