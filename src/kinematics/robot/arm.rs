//! The arm description: D-H table, joint limits, speed limits, link radius and tool.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::tool_shapes::{self, ToolPart};
use crate::geometry::Obstacle;
use crate::kinematics::KinematicsError;
use crate::limits::MAX_LENGTH_MM;
use crate::math::{Iso3, Real, TAU, UnitQuat, Vec3};

/// Most joints an arm may have.
pub const MAX_JOINTS: usize = 12;
pub use crate::kinematics::robot::names::MAX_JOINT_NAME;

/// One row of the D-H table (mm, rad). Eq. (1) of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DhJoint {
    /// Link length `a` (mm).
    pub a: Real,
    /// Link twist `alpha` (rad).
    pub alpha: Real,
    /// Link offset `d` (mm).
    pub d: Real,
    /// Constant added to the joint angle (rad).
    #[serde(default)]
    pub theta_offset: Real,
}

/// Which D-H convention the table uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum DhConvention {
    /// `Rz(θ) Tz(d) Tx(a) Rx(α)`, as in the paper's eq. (1).
    #[default]
    Standard,
    /// Craig's `Rx(α) Tx(a) Rz(θ) Tz(d)`, with row i holding `a_{i-1}`, `alpha_{i-1}`.
    Modified,
}

/// Position limits of one joint (rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct JointLimit {
    /// Lowest angle (rad).
    pub min: Real,
    /// Highest angle (rad).
    pub max: Real,
}

/// A fixed flange-to-tool transform: the paper's Table 1 row 7.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ToolTransform {
    /// Tool origin in the flange frame (mm).
    pub position: [Real; 3],
    /// Tool orientation in the flange frame, unit quaternion `[x, y, z, w]`.
    pub quaternion: [Real; 4],
}

impl ToolTransform {
    /// The transform as an isometry. Call only on a validated tool.
    pub fn isometry(&self) -> Iso3 {
        let [x, y, z, w] = self.quaternion;
        let q = UnitQuat::new_normalize(nalgebra::Quaternion::new(w, x, y, z));
        Iso3::from_parts(Vec3::from(self.position).into(), q)
    }
}

/// A serial arm of revolute joints. Lengths in mm, angles in rad, times in s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(example = json!(ArmSpec::paper()))]
pub struct ArmSpec {
    /// A label for logs and responses.
    #[serde(default = "default_name")]
    pub name: String,
    /// One D-H row per joint, 1 to 12 rows.
    pub dh: Vec<DhJoint>,
    /// The D-H convention of `dh`.
    #[serde(default)]
    pub convention: DhConvention,
    /// Position limits per joint (rad).
    pub joint_limits: Vec<JointLimit>,
    /// Speed limit per joint (rad/s).
    pub max_velocity: Vec<Real>,
    /// Acceleration limit per joint (rad/s²).
    pub max_acceleration: Vec<Real>,
    /// Radius of the link capsules used in collision checks (mm).
    #[serde(default = "default_link_radius")]
    pub link_radius: Real,
    /// Fixed flange-to-tool transform; identity when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tool: Option<ToolTransform>,
    /// Jerk limit per joint (rad/s³); when set, trajectories are jerk-limited.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_jerk: Option<Vec<Real>>,
    /// Capsule radius per link (mm), one per joint: the capsules moved by joint i use entry i
    /// (the tool's capsule the last); `link_radius` for every link when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link_radii: Option<Vec<Real>>,
    /// Joint names, one per joint (the trajectory's `joint_names`); `joint_1` … by default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_names: Option<Vec<String>>,
    /// Shapes fixed to the flange (a gripper), posed in the flange frame (mm): sphere, box,
    /// cylinder or capsule, at most 16; part of every collision check, named `tool_shapes[i]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tool_shapes: Vec<Obstacle>,
    /// Shapes attached to the tool frame (a payload; `tool` applied after the flange), posed in
    /// that frame (mm), as `tool_shapes`; named `payload_shapes[i]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub payload_shapes: Vec<Obstacle>,
}

fn default_name() -> String {
    "custom".to_owned()
}

fn default_link_radius() -> Real {
    30.0
}

impl Default for ArmSpec {
    fn default() -> Self {
        Self::paper()
    }
}

impl ArmSpec {
    /// The paper's Table 1 arm, read as standard D-H (UR-type geometry), with limits of ±2π,
    /// 3 rad/s and 10 rad/s² on every joint, and 30 mm link capsules.
    pub fn paper() -> Self {
        use std::f64::consts::FRAC_PI_2;
        let rows = [
            (0.0, FRAC_PI_2, 144.0, 0.0),
            (264.0, 0.0, 0.0, FRAC_PI_2),
            (236.0, 0.0, 0.0, 0.0),
            (0.0, FRAC_PI_2, 106.0, -FRAC_PI_2),
            (0.0, -FRAC_PI_2, 114.0, 0.0),
            (0.0, 0.0, 68.0, 0.0),
        ];
        let dh = rows.iter().map(|&(a, alpha, d, theta_offset)| DhJoint { a, alpha, d, theta_offset }).collect();
        Self {
            name: "paper-table-1".to_owned(),
            dh,
            convention: DhConvention::Standard,
            joint_limits: vec![JointLimit { min: -TAU, max: TAU }; 6],
            max_velocity: vec![3.0; 6],
            max_acceleration: vec![10.0; 6],
            link_radius: 30.0,
            tool: None,
            max_jerk: None,
            link_radii: None,
            joint_names: None,
            tool_shapes: Vec::new(),
            payload_shapes: Vec::new(),
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.dh.len()
    }

    /// Joint names: `joint_names`, else `joint_1` … `joint_n`.
    pub fn joint_names(&self) -> Vec<String> {
        match &self.joint_names {
            Some(names) => names.clone(),
            None => (1..=self.dof()).map(|i| format!("joint_{i}")).collect(),
        }
    }

    /// Capsule radius (mm) of the link moved by joint `i` (0-based).
    pub fn capsule_radius(&self, i: usize) -> Real {
        self.link_radii.as_ref().and_then(|r| r.get(i).copied()).unwrap_or(self.link_radius)
    }

    /// True when the arm carries tool geometry (`tool_shapes` or `payload_shapes`).
    pub fn has_tool_geometry(&self) -> bool {
        !self.tool_shapes.is_empty() || !self.payload_shapes.is_empty()
    }

    /// The tool transform, identity when none is set.
    pub fn tool_isometry(&self) -> Iso3 {
        self.tool.map_or_else(Iso3::identity, |t| t.isometry())
    }

    /// Checks every field; `prefix` is the JSON path of the arm in the request (e.g. `arm`).
    pub fn validate(&self, prefix: &str) -> Result<(), KinematicsError> {
        let n = self.dh.len();
        if n == 0 || n > MAX_JOINTS {
            return Err(KinematicsError::field(
                format!("{prefix}.dh"),
                format!("must have 1 to {MAX_JOINTS} joints, got {n}"),
            ));
        }
        for (i, j) in self.dh.iter().enumerate() {
            length(&format!("{prefix}.dh[{i}].a"), j.a)?;
            length(&format!("{prefix}.dh[{i}].d"), j.d)?;
            angle(&format!("{prefix}.dh[{i}].alpha"), j.alpha)?;
            angle(&format!("{prefix}.dh[{i}].theta_offset"), j.theta_offset)?;
        }
        same_len(&format!("{prefix}.joint_limits"), self.joint_limits.len(), n)?;
        for (i, l) in self.joint_limits.iter().enumerate() {
            angle(&format!("{prefix}.joint_limits[{i}].min"), l.min)?;
            angle(&format!("{prefix}.joint_limits[{i}].max"), l.max)?;
            if l.min >= l.max {
                return Err(KinematicsError::field(
                    format!("{prefix}.joint_limits[{i}]"),
                    format!("min ({}) must be below max ({})", l.min, l.max),
                ));
            }
        }
        let jerk = self.max_jerk.as_ref();
        let rates = [("max_velocity", Some(&self.max_velocity)), ("max_acceleration", Some(&self.max_acceleration))];
        for (field, values) in rates.into_iter().chain([("max_jerk", jerk)]).filter_map(|(f, v)| v.map(|v| (f, v))) {
            same_len(&format!("{prefix}.{field}"), values.len(), n)?;
            for (i, &v) in values.iter().enumerate() {
                if !v.is_finite() || v <= 0.0 || v > 1.0e6 {
                    return Err(KinematicsError::field(
                        format!("{prefix}.{field}[{i}]"),
                        format!("must be a positive finite number up to 1e6, got {v}"),
                    ));
                }
            }
        }
        if let Some(names) = &self.joint_names {
            same_len(&format!("{prefix}.joint_names"), names.len(), n)?;
            for (i, name) in names.iter().enumerate() {
                let field = format!("{prefix}.joint_names[{i}]");
                if let Err(why) = super::names::check_joint_name(name) {
                    return Err(KinematicsError::field(field, why));
                }
                if names[..i].contains(name) {
                    return Err(KinematicsError::field(
                        field,
                        format!("`{name}` is already the name of another joint"),
                    ));
                }
            }
        }
        if !self.link_radius.is_finite() || self.link_radius < 0.0 || self.link_radius > MAX_LENGTH_MM {
            return Err(KinematicsError::field(
                format!("{prefix}.link_radius"),
                format!("must be between 0 and {MAX_LENGTH_MM} mm, got {}", self.link_radius),
            ));
        }
        if let Some(radii) = &self.link_radii {
            same_len(&format!("{prefix}.link_radii"), radii.len(), n)?;
            for (i, &r) in radii.iter().enumerate() {
                if !r.is_finite() || !(0.0..=MAX_LENGTH_MM).contains(&r) {
                    return Err(KinematicsError::field(
                        format!("{prefix}.link_radii[{i}]"),
                        format!("must be between 0 and {MAX_LENGTH_MM} mm, got {r}"),
                    ));
                }
            }
        }
        if let Some(tool) = &self.tool {
            for (k, &p) in tool.position.iter().enumerate() {
                length(&format!("{prefix}.tool.position[{k}]"), p)?;
            }
            let norm = tool.quaternion.iter().map(|c| c * c).sum::<Real>().sqrt();
            if !norm.is_finite() || norm < 1e-12 {
                return Err(KinematicsError::field(
                    format!("{prefix}.tool.quaternion"),
                    "must be a finite, non-zero quaternion [x, y, z, w]",
                ));
            }
            if (norm - 1.0).abs() > 1e-6 {
                return Err(KinematicsError::field(
                    format!("{prefix}.tool.quaternion"),
                    format!("must be normalised (|q| = 1 within 1e-6), got |q| = {norm}"),
                ));
            }
        }
        tool_shapes::build(prefix, ToolPart::Gripper, &self.tool_shapes)?;
        tool_shapes::build(prefix, ToolPart::Payload, &self.payload_shapes)?;
        Ok(())
    }

    /// Checks a joint vector: right length, finite, within the limits.
    pub fn validate_joints(&self, field: &str, q: &[Real]) -> Result<(), KinematicsError> {
        same_len(field, q.len(), self.dof())?;
        check_joint_values(field, q, &self.joint_limits)
    }
}

/// Checks that every joint value of `q` (rad) is finite and within its limit; `field` is the
/// JSON path of `q`. The caller has checked that `q` has one value per limit.
pub(crate) fn check_joint_values(field: &str, q: &[Real], limits: &[JointLimit]) -> Result<(), KinematicsError> {
    for (i, (&v, l)) in q.iter().zip(limits).enumerate() {
        if !v.is_finite() {
            return Err(KinematicsError::field(format!("{field}[{i}]"), "must be a finite number"));
        }
        if v < l.min || v > l.max {
            return Err(KinematicsError::field(
                format!("{field}[{i}]"),
                format!("{v} rad is outside the joint limits [{}, {}]", l.min, l.max),
            ));
        }
    }
    Ok(())
}

fn length(field: &str, v: Real) -> Result<(), KinematicsError> {
    if v.is_finite() && v.abs() <= MAX_LENGTH_MM {
        Ok(())
    } else {
        Err(KinematicsError::field(field, format!("must be a finite length within ±{MAX_LENGTH_MM} mm, got {v}")))
    }
}

fn angle(field: &str, v: Real) -> Result<(), KinematicsError> {
    if v.is_finite() && v.abs() <= 4.0 * TAU {
        Ok(())
    } else {
        Err(KinematicsError::field(field, format!("must be a finite angle within ±8π rad, got {v}")))
    }
}

fn same_len(field: &str, got: usize, want: usize) -> Result<(), KinematicsError> {
    if got == want {
        Ok(())
    } else {
        Err(KinematicsError::field(field, format!("must have one entry per joint ({want}), got {got}")))
    }
}
