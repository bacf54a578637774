//! The request's `arm`: a D-H [`ArmSpec`], a URDF robot ([`UrdfArm`]), or the name of a built-in
//! or registered arm. Names are resolved by the caller (built-ins here, registered arms by the
//! service's arm store).

use std::collections::BTreeMap;

use base64::Engine;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

use super::arm::ArmSpec;
use super::builtin::builtin;
use super::stl::MAX_STL_BYTES;
use crate::kinematics::KinematicsError;
use crate::kinematics::robot::from_urdf::{UrdfInput, build};
use crate::kinematics::robot::model::RobotModel;
use crate::math::Real;

/// Most mesh files one URDF arm may bring.
pub const MAX_MESH_FILES: usize = 64;

/// A robot as URDF (metres, as ROS writes it; Eyrie converts to mm), with optional SRDF.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct UrdfArm {
    /// The URDF text, `<robot>…</robot>`, at most 1 MiB. Its root link is the world frame.
    pub urdf: String,
    /// The SRDF text: planning groups and the link pairs whose collisions are disabled.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub srdf: Option<String>,
    /// The SRDF group whose `<chain>` is the planning chain.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub group: Option<String>,
    /// Without `group`: the planning chain runs from the root link to this link (default: the
    /// only leaf reached through a movable joint).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_link: Option<String>,
    /// Mesh files (STL binary or ASCII, COLLADA `.dae`, Wavefront `.obj`, by extension) by file
    /// name exactly as in the URDF (or without its `package://`), base64-encoded; at most 64
    /// files of 8 MiB each, 200,000 triangles per file and 400,000 in all. Each mesh is used as
    /// its convex hull, or as `convex_parts` convex pieces.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub meshes: BTreeMap<String, String>,
    /// Acceleration limit per chain joint (rad/s², m/s² for prismatic joints); 10 rad/s² and
    /// 1 m/s² when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_acceleration: Option<Vec<Real>>,
    /// Jerk limit per chain joint (rad/s³, m/s³ for prismatic joints), when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_jerk: Option<Vec<Real>>,
    /// Convex pieces per mesh, 1 to 16: 1 (the default) uses each mesh's convex hull; more
    /// decomposes each mesh (VHACD, 32 voxels a side) into at most that many convex parts, for
    /// links one hull covers too coarsely (an open gripper, a hollow link); 512 parts in all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 1, maximum = 16)]
    pub convex_parts: Option<usize>,
}

impl UrdfArm {
    /// Decodes the meshes and builds the robot model.
    pub fn build(&self) -> Result<RobotModel, KinematicsError> {
        if self.meshes.len() > MAX_MESH_FILES {
            return Err(KinematicsError::field(
                "arm.meshes",
                format!("at most {MAX_MESH_FILES} files, got {}", self.meshes.len()),
            ));
        }
        let mut meshes = BTreeMap::new();
        for (name, text) in &self.meshes {
            let field = format!("arm.meshes[\"{name}\"]");
            if text.len() > MAX_STL_BYTES / 3 * 4 + 4 {
                return Err(KinematicsError::field(field, format!("larger than {MAX_STL_BYTES} bytes")));
            }
            let bytes = base64::engine::general_purpose::STANDARD
                .decode(text.trim())
                .map_err(|e| KinematicsError::field(field, format!("is not base64: {e}")))?;
            meshes.insert(name.clone(), bytes);
        }
        build(&UrdfInput {
            urdf: &self.urdf,
            srdf: self.srdf.as_deref(),
            group: self.group.as_deref(),
            tip_link: self.tip_link.as_deref(),
            meshes,
            max_acceleration: self.max_acceleration.as_deref(),
            max_jerk: self.max_jerk.as_deref(),
            convex_parts: self.convex_parts,
            ..UrdfInput::default()
        })
    }

    /// The model with the joints off the chain at `held` (a scene's `robot_state.joint_state`:
    /// names and positions in rad or m), reusing the link shapes of `built` (this input's
    /// model).
    pub fn build_held(&self, held: &[(String, Real)], built: &RobotModel) -> Result<RobotModel, KinematicsError> {
        build(&UrdfInput {
            urdf: &self.urdf,
            srdf: self.srdf.as_deref(),
            group: self.group.as_deref(),
            tip_link: self.tip_link.as_deref(),
            max_acceleration: self.max_acceleration.as_deref(),
            max_jerk: self.max_jerk.as_deref(),
            convex_parts: self.convex_parts,
            held,
            shapes_of: Some(built),
            ..UrdfInput::default()
        })
    }
}

/// The `arm` of a request: a name (`paper`, `ur5`, `ur5e`, `ur10e`, or a registered arm), a URDF
/// robot, or a D-H arm.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(untagged)]
pub enum ArmInput {
    /// A built-in arm (`paper`, `ur5`, `ur5e`, `ur10e`) or one registered with `PUT /v1/arms/{name}`.
    Name(String),
    /// A URDF robot.
    Urdf(UrdfArm),
    /// A D-H arm.
    Dh(ArmSpec),
}

impl<'de> Deserialize<'de> for ArmInput {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_json::Value::deserialize(d)?;
        match &value {
            serde_json::Value::String(name) => Ok(Self::Name(name.clone())),
            serde_json::Value::Object(map) if map.contains_key("urdf") => serde_path_to_error::deserialize(value)
                .map(Self::Urdf)
                .map_err(|e| D::Error::custom(format!("{}: {}", e.path(), e.inner()))),
            serde_json::Value::Object(_) => serde_path_to_error::deserialize(value)
                .map(Self::Dh)
                .map_err(|e| D::Error::custom(format!("{}: {}", e.path(), e.inner()))),
            _ => Err(D::Error::custom("arm must be a name, a D-H arm object or a {\"urdf\": ...} object")),
        }
    }
}

impl From<ArmSpec> for ArmInput {
    fn from(arm: ArmSpec) -> Self {
        Self::Dh(arm)
    }
}

impl ArmInput {
    /// The D-H arm this names or holds (built-in names only), `None` for a URDF or unknown name.
    pub fn dh(&self) -> Option<ArmSpec> {
        match self {
            Self::Dh(arm) => Some(arm.clone()),
            Self::Name(name) => builtin(name),
            Self::Urdf(_) => None,
        }
    }

    /// Validates and builds the robot model (a D-H arm's capsules, or the URDF's geometry).
    /// A name must be a built-in here; registered names are replaced by the caller first.
    pub fn robot(&self) -> Result<RobotModel, KinematicsError> {
        match self {
            Self::Urdf(u) => u.build(),
            Self::Dh(arm) => {
                arm.validate("arm")?;
                Ok(RobotModel::from_dh(arm))
            }
            Self::Name(name) => builtin(name).map(|arm| RobotModel::from_dh(&arm)).ok_or_else(|| unknown(name)),
        }
    }
}

/// The error for a name that is neither built in nor registered.
pub fn unknown(name: &str) -> KinematicsError {
    KinematicsError::field(
        "arm",
        format!(
            "no arm called \"{name}\" (built in: {}; or register one with PUT /v1/arms/{{name}})",
            super::builtin::BUILTIN_ARMS.join(", ")
        ),
    )
}

/// The D-H arm: the paper's when absent, a built-in by name, or the given D-H arm (validated).
/// A URDF robot is refused here (callers that take URDF arms use [`crate::kinematics::Robot::resolve`]).
pub fn planning_arm(arm: Option<&ArmInput>) -> Result<ArmSpec, KinematicsError> {
    match arm {
        None => Ok(ArmSpec::paper()),
        Some(ArmInput::Dh(arm)) => {
            arm.validate("arm")?;
            Ok(arm.clone())
        }
        Some(ArmInput::Name(name)) => builtin(name).ok_or_else(|| unknown(name)),
        Some(ArmInput::Urdf(_)) => Err(KinematicsError::field(
            "arm",
            "a D-H arm is needed here; URDF arms work with /v1/plan (arm mode), /v1/collision, \
             /v1/kinematics/fk, /v1/kinematics/ik and /v1/arms",
        )),
    }
}
