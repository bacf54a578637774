//! `eyrie fk`: joint angles (rad) → flange and tool pose and every joint frame origin, as JSON.
//! Also holds the argument helpers the other kinematics verbs share (`--arm`, number lists).

use std::process::ExitCode;

use serde::Serialize;

use crate::kinematics::robot::fk::{flange_frame, joint_frames};
use crate::kinematics::{ArmSpec, tool_pose};
use crate::math::{Iso3, Real};

/// The `--arm FILE` option shared by `fk`, `ik` and `workspace`.
#[derive(Debug, clap::Args)]
pub struct ArmArg {
    /// Arm description (JSON `ArmSpec`); the paper's Table 1 arm when absent.
    #[arg(long, value_name = "FILE")]
    pub arm: Option<std::path::PathBuf>,
}

impl ArmArg {
    /// The arm, read and validated; the error names the file or the field.
    pub fn load(&self) -> Result<ArmSpec, String> {
        let Some(path) = &self.arm else { return Ok(ArmSpec::paper()) };
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let arm: ArmSpec =
            serde_json::from_str(&text).map_err(|e| format!("{}: not a valid arm: {e}", path.display()))?;
        arm.validate("arm").map_err(|e| e.to_string())?;
        Ok(arm)
    }
}

/// Parses `x,y,z,...` into exactly `n` finite numbers (`n = 0`: any count); errors name `flag`.
pub fn parse_numbers(flag: &str, text: &str, n: usize) -> Result<Vec<Real>, String> {
    let values: Vec<Real> = text
        .split(',')
        .map(|s| s.trim().parse::<Real>().map_err(|_| format!("--{flag}: '{}' is not a number", s.trim())))
        .collect::<Result<_, _>>()?;
    if n != 0 && values.len() != n {
        return Err(format!("--{flag}: expected {n} comma-separated numbers, got {}", values.len()));
    }
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err(format!("--{flag}: {bad} is not finite"));
    }
    Ok(values)
}

/// A pose as JSON: position (mm), quaternion `[x, y, z, w]` and rotation matrix rows.
#[derive(Debug, Serialize)]
pub struct PoseJson {
    /// Position (mm).
    pub position: [Real; 3],
    /// Unit quaternion `[x, y, z, w]`.
    pub quaternion: [Real; 4],
    /// Rotation matrix, row by row.
    pub rotation: [[Real; 3]; 3],
}

impl PoseJson {
    /// From an isometry.
    pub fn new(pose: &Iso3) -> Self {
        let q = pose.rotation;
        let m = q.to_rotation_matrix().into_inner();
        let row = |i: usize| [m[(i, 0)], m[(i, 1)], m[(i, 2)]];
        Self {
            position: pose.translation.vector.into(),
            quaternion: [q.i, q.j, q.k, q.w],
            rotation: [row(0), row(1), row(2)],
        }
    }
}

#[derive(Debug, Serialize)]
struct FkOutput {
    arm: String,
    joints: Vec<Real>,
    flange: PoseJson,
    tool: PoseJson,
    frame_origins: Vec<[Real; 3]>,
}

/// Arguments of `eyrie fk`.
#[derive(Debug, clap::Args)]
pub struct FkArgs {
    /// Joint angles (rad), comma-separated, one per joint, e.g. `0,0,0,0,0,0`.
    #[arg(long, allow_hyphen_values = true)]
    pub joints: String,
    #[command(flatten)]
    arm: ArmArg,
}

/// Runs `eyrie fk`.
pub fn run(args: &FkArgs) -> ExitCode {
    match output(args) {
        Ok(out) => super::output::print_json(&out),
        Err(message) => super::output::fail(&message),
    }
}

fn output(args: &FkArgs) -> Result<FkOutput, String> {
    let arm = args.arm.load()?;
    let q = parse_numbers("joints", &args.joints, arm.dof())?;
    arm.validate_joints("joints", &q).map_err(|e| e.to_string())?;
    Ok(FkOutput {
        arm: arm.name.clone(),
        flange: PoseJson::new(&flange_frame(&arm, &q).isometry()),
        tool: PoseJson::new(&tool_pose(&arm, &q)),
        frame_origins: joint_frames(&arm, &q).iter().map(|f| f.origin.into()).collect(),
        joints: q,
    })
}
