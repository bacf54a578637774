//! `eyrie ik`: a tool pose → every joint solution, as JSON (`IkResult`). An unreachable pose is
//! an answer (exit 0, `unreachable` set); a malformed argument is an error (exit 2).

use std::process::ExitCode;

use super::fk::{ArmArg, parse_numbers};
use crate::kinematics::ik::numeric::NumericOptions;
use crate::kinematics::ik::{IkMethod, solve_with};
use crate::math::{Iso3, Mat3, Real, UnitQuat, Vec3};

/// Arguments of `eyrie ik`.
#[derive(Debug, clap::Args)]
pub struct IkArgs {
    /// Tool position (mm), `x,y,z`.
    #[arg(long, allow_hyphen_values = true)]
    pub position: String,
    /// Tool orientation as a unit quaternion `x,y,z,w`.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "rotation")]
    pub quaternion: Option<String>,
    /// Tool orientation as a rotation matrix, 9 numbers row by row.
    #[arg(long, allow_hyphen_values = true)]
    pub rotation: Option<String>,
    /// Seed configuration (rad), one per joint: orders solutions, fixes θ6 at the wrist
    /// singularity, starts the numerical search.
    #[arg(long, allow_hyphen_values = true)]
    pub seed: Option<String>,
    /// `auto` (closed form for UR-type arms), `analytic` or `numeric`.
    #[arg(long, default_value = "auto")]
    pub method: String,
    /// Seed of the numerical solver's random restarts.
    #[arg(long, default_value_t = 0)]
    pub rng_seed: u64,
    #[command(flatten)]
    arm: ArmArg,
}

/// Runs `eyrie ik`.
pub fn run(args: &IkArgs) -> ExitCode {
    match output(args) {
        Ok(out) => super::output::print_json(&out),
        Err(message) => super::output::fail(&message),
    }
}

fn output(args: &IkArgs) -> Result<crate::kinematics::IkResult, String> {
    let arm = args.arm.load()?;
    let p = parse_numbers("position", &args.position, 3)?;
    let rotation = orientation(args)?;
    let target = Iso3::from_parts(Vec3::new(p[0], p[1], p[2]).into(), rotation);
    let seed = args.seed.as_deref().map(|s| parse_numbers("seed", s, arm.dof())).transpose()?;
    let method: IkMethod = serde_json::from_value(serde_json::Value::String(args.method.clone()))
        .map_err(|_| format!("--method: '{}' is not one of auto, analytic, numeric", args.method))?;
    let options = NumericOptions { rng_seed: args.rng_seed, ..NumericOptions::default() };
    solve_with(&arm, &target, seed.as_deref(), method, &options).map_err(|e| e.to_string())
}

fn orientation(args: &IkArgs) -> Result<UnitQuat, String> {
    if let Some(text) = &args.quaternion {
        let q = parse_numbers("quaternion", text, 4)?;
        let norm = q.iter().map(|c| c * c).sum::<Real>().sqrt();
        if (norm - 1.0).abs() > 1e-6 {
            return Err(format!("--quaternion: must be normalised (|q| = 1 within 1e-6), got |q| = {norm}"));
        }
        return Ok(UnitQuat::new_normalize(nalgebra::Quaternion::new(q[3], q[0], q[1], q[2])));
    }
    let Some(text) = &args.rotation else {
        return Err("give the orientation with --quaternion x,y,z,w or --rotation r11,...,r33".to_owned());
    };
    let r = parse_numbers("rotation", text, 9)?;
    let m = Mat3::from_row_slice(&r);
    let off = (m.transpose() * m - Mat3::identity()).abs().max();
    if off > 1e-6 || m.determinant() < 0.0 {
        return Err(format!("--rotation: not a rotation matrix (|RᵀR − I| = {off:.2e}, det = {:.6})", m.determinant()));
    }
    Ok(UnitQuat::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m)))
}
