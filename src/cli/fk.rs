//! `eyrie fk`: joint angles (rad) → the tool pose and every joint frame, printed as the JSON
//! `POST /v1/kinematics/fk` answers for the same request. Also holds the number-list parser the
//! other kinematics verbs share.

use std::process::ExitCode;

use super::arm::ArmArg;
use super::error::CliError;
use crate::api::routes::kinematics::{FkResponse, fk_answer};
use crate::math::Real;

/// The API request field a number-list flag fills (`--seed-joints` → the IK request's `seed`).
fn field_of(flag: &str) -> String {
    match flag {
        "seed-joints" => "seed".to_owned(),
        "position" | "quaternion" | "rotation" => format!("pose.{flag}"),
        other => other.replace('-', "_"),
    }
}

/// Parses `x,y,z,...` into exactly `n` finite numbers (`n = 0`: any count); errors name the
/// flag `--{flag}` and the request field it fills.
pub fn parse_numbers(flag: &str, text: &str, n: usize) -> Result<Vec<Real>, CliError> {
    let field = field_of(flag);
    let values: Vec<Real> = text
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<Real>()
                .map_err(|_| CliError::invalid(&field, format!("--{flag}: '{}' is not a number", s.trim())))
        })
        .collect::<Result<_, _>>()?;
    if n != 0 && values.len() != n {
        return Err(CliError::invalid(
            &field,
            format!("--{flag}: expected {n} comma-separated numbers, got {}", values.len()),
        ));
    }
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err(CliError::invalid(&field, format!("--{flag}: {bad} is not finite")));
    }
    Ok(values)
}

/// Arguments of `eyrie fk` (the fields of the API's `FkRequest`).
#[derive(Debug, clap::Args)]
pub struct FkArgs {
    /// Joint angles (rad), comma-separated, one per joint, e.g. `0,0,0,0,0,0`.
    #[arg(long, allow_hyphen_values = true)]
    pub joints: String,
    /// The arm (`--arm`, `--srdf`, `--group`).
    #[command(flatten)]
    pub arm: ArmArg,
}

/// Runs `eyrie fk`.
pub fn run(args: &FkArgs) -> ExitCode {
    match output(args) {
        Ok(out) => super::output::print_json(&out),
        Err(e) => e.report(),
    }
}

fn output(args: &FkArgs) -> Result<FkResponse, CliError> {
    let arm = args.arm.input()?;
    let joints = parse_numbers("joints", &args.joints, 0)?;
    Ok(fk_answer(arm.as_ref(), &joints)?)
}
