//! `eyrie ik`: a tool pose → every joint solution, printed as the JSON `POST /v1/kinematics/ik`
//! answers for the same request (`IkResult`). A pose out of reach is the API's
//! `NO_IK_SOLUTION` error, on stderr with a non-zero exit status.

use std::process::ExitCode;

use super::arm::ArmArg;
use super::error::CliError;
use super::fk::parse_numbers;
use crate::api::routes::kinematics::{IkAsk, PoseInput, ik_answer};
use crate::kinematics::IkResult;
use crate::kinematics::ik::numeric::NumericOptions;
use crate::kinematics::ik::{IkMethod, IkVariants};

/// Arguments of `eyrie ik` (the fields of the API's `IkRequest`, plus the random seed).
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
    /// Joint angles (rad), one per joint, that order the solutions (nearest first), fix θ6 at
    /// the wrist singularity and start the numeric search: the API's IK `seed` field.
    #[arg(long, allow_hyphen_values = true, value_name = "JOINTS")]
    pub seed_joints: Option<String>,
    /// `auto` (closed form for UR-type arms), `analytic` or `numeric`.
    #[arg(long, default_value = "auto")]
    pub method: String,
    /// `nearest`: per branch, the `±2π` variant nearest the seed joints; `all`: every variant
    /// inside the joint limits, nearest first (at most 512).
    #[arg(long, default_value = "nearest")]
    pub variants: String,
    /// Random seed of the numeric search's restarts (the API uses 0).
    #[arg(long, alias = "rng-seed", default_value_t = 0, value_parser = parse_random_seed)]
    pub seed: u64,
    /// The arm (`--arm`, `--srdf`, `--group`).
    #[command(flatten)]
    pub arm: ArmArg,
}

/// `--seed` is the random seed, as in every verb; joint angles there get a pointer to
/// `--seed-joints`.
fn parse_random_seed(text: &str) -> Result<u64, String> {
    text.trim().parse::<u64>().map_err(|_| {
        if text.contains(',') {
            "--seed is the random seed (an integer); give seed joint angles with --seed-joints".to_owned()
        } else {
            format!("'{text}' is not a random seed (an integer from 0 to {})", u64::MAX)
        }
    })
}

/// Runs `eyrie ik`.
pub fn run(args: &IkArgs) -> ExitCode {
    match output(args) {
        Ok(out) => super::output::print_json(&out),
        Err(e) => e.report(),
    }
}

/// A name of a serde enum (`auto`, `all`, …) parsed as the API parses it.
fn parse_choice<T: serde::de::DeserializeOwned>(flag: &str, text: &str, known: &str) -> Result<T, CliError> {
    serde_json::from_value(serde_json::Value::String(text.to_owned()))
        .map_err(|_| CliError::invalid(flag, format!("--{flag}: '{text}' is not one of {known}")))
}

fn output(args: &IkArgs) -> Result<IkResult, CliError> {
    let arm = args.arm.input()?;
    let p = parse_numbers("position", &args.position, 3)?;
    let quaternion = args.quaternion.as_deref().map(|q| parse_numbers("quaternion", q, 4)).transpose()?;
    let rotation = args.rotation.as_deref().map(|r| parse_numbers("rotation", r, 9)).transpose()?;
    let pose = PoseInput {
        position: [p[0], p[1], p[2]],
        quaternion: quaternion.map(|q| [q[0], q[1], q[2], q[3]]),
        rotation: rotation.map(|r| [[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]]),
    };
    let target = pose.isometry()?;
    let ask = IkAsk {
        seed: args.seed_joints.as_deref().map(|s| parse_numbers("seed-joints", s, 0)).transpose()?,
        method: parse_choice::<IkMethod>("method", &args.method, "auto, analytic, numeric")?,
        variants: parse_choice::<IkVariants>("variants", &args.variants, "nearest, all")?,
    };
    let numeric = NumericOptions { rng_seed: args.seed, ..NumericOptions::default() };
    Ok(ik_answer(arm.as_ref(), &target, &ask, &numeric)?)
}
