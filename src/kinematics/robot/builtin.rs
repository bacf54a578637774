//! Built-in arm models by name: `paper` (Table 1) and Universal Robots' UR5, UR5e and UR10e from
//! their published D-H parameters (standard convention, mm), joint ranges and speeds.

use std::f64::consts::{FRAC_PI_2, PI};

use super::arm::{ArmSpec, DhConvention, DhJoint, JointLimit};
use crate::math::{Real, TAU};

/// The names [`builtin`] knows.
pub const BUILTIN_ARMS: [&str; 4] = ["paper", "ur5", "ur5e", "ur10e"];

/// Acceleration limit of the UR models (rad/s²): not published per joint; a conservative value.
pub const UR_ACCELERATION: Real = 5.0;

/// A UR arm from its `d1, a2, a3, d4, d5, d6` (mm), joint speeds (rad/s) and capsule radii (mm).
fn ur(name: &str, [d1, a2, a3, d4, d5, d6]: [Real; 6], speeds: [Real; 6], radii: [Real; 6]) -> ArmSpec {
    let rows = [
        (0.0, FRAC_PI_2, d1),
        (a2, 0.0, 0.0),
        (a3, 0.0, 0.0),
        (0.0, FRAC_PI_2, d4),
        (0.0, -FRAC_PI_2, d5),
        (0.0, 0.0, d6),
    ];
    ArmSpec {
        name: name.to_owned(),
        dh: rows.iter().map(|&(a, alpha, d)| DhJoint { a, alpha, d, theta_offset: 0.0 }).collect(),
        convention: DhConvention::Standard,
        joint_limits: vec![JointLimit { min: -TAU, max: TAU }; 6],
        max_velocity: speeds.to_vec(),
        max_acceleration: vec![UR_ACCELERATION; 6],
        link_radius: radii[0],
        tool: None,
        max_jerk: None,
        link_radii: Some(radii.to_vec()),
        tool_shapes: Vec::new(),
        payload_shapes: Vec::new(),
        joint_names: Some(
            [
                "shoulder_pan_joint",
                "shoulder_lift_joint",
                "elbow_joint",
                "wrist_1_joint",
                "wrist_2_joint",
                "wrist_3_joint",
            ]
            .map(str::to_owned)
            .to_vec(),
        ),
    }
}

/// The built-in arm called `name`, if any. Capsule radii approximate each link's housing
/// (about half its outer diameter), so that poses the real arm takes are not flagged.
pub fn builtin(name: &str) -> Option<ArmSpec> {
    let fast = PI; // 180 °/s
    let slow = 2.0 * PI / 3.0; // 120 °/s
    Some(match name {
        "paper" => ArmSpec::paper(),
        "ur5" => {
            ur("ur5", [89.159, -425.0, -392.25, 109.15, 94.65, 82.3], [fast; 6], [60.0, 55.0, 45.0, 40.0, 40.0, 35.0])
        }
        "ur5e" => {
            ur("ur5e", [162.5, -425.0, -392.2, 133.3, 99.7, 99.6], [fast; 6], [65.0, 55.0, 45.0, 40.0, 40.0, 35.0])
        }
        "ur10e" => ur(
            "ur10e",
            [180.7, -612.7, -571.55, 174.15, 119.85, 116.55],
            [slow, slow, fast, fast, fast, fast],
            [80.0, 70.0, 55.0, 50.0, 50.0, 40.0],
        ),
        _ => return None,
    })
}
