//! `eyrie workspace`: a seeded Monte Carlo sweep (reach from base and shoulder, bounding box) and
//! an optional verdict for one point, printed as the JSON `POST /v1/kinematics/workspace`
//! answers (`WorkspaceReport`).

use std::process::ExitCode;

use super::arm::ArmArg;
use super::error::CliError;
use super::fk::parse_numbers;
use crate::api::routes::kinematics::{WorkspaceRequest, workspace_arm};
use crate::kinematics::robot::arm_input::planning_arm;
use crate::kinematics::workspace::{DEFAULT_WORKSPACE_SAMPLES, WorkspaceReport, sweep};
use crate::limits::MAX_WORKSPACE_SAMPLES;

/// Arguments of `eyrie workspace` (the fields of the API's `WorkspaceRequest`).
#[derive(Debug, clap::Args)]
pub struct WorkspaceArgs {
    /// Configurations to sample.
    #[arg(long, default_value_t = DEFAULT_WORKSPACE_SAMPLES,
        help = format!("Configurations to sample, 1 to {MAX_WORKSPACE_SAMPLES}"))]
    pub samples: usize,
    /// Random seed of the sweep.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// A point (mm), `x,y,z`, to judge against the reach.
    #[arg(long, allow_hyphen_values = true)]
    pub point: Option<String>,
    /// The arm: a D-H arm (a built-in name or a JSON file), as the API's workspace takes.
    #[command(flatten)]
    pub arm: ArmArg,
}

/// Runs `eyrie workspace`.
pub fn run(args: &WorkspaceArgs) -> ExitCode {
    match output(args) {
        Ok(out) => super::output::print_json(&out),
        Err(e) => e.report(),
    }
}

fn output(args: &WorkspaceArgs) -> Result<WorkspaceReport, CliError> {
    let arm = planning_arm(args.arm.input()?.as_ref()).map_err(crate::pipeline::PlanError::from)?;
    let point = args.point.as_deref().map(|s| parse_numbers("point", s, 3).map(|p| [p[0], p[1], p[2]])).transpose()?;
    let request = WorkspaceRequest { arm: Some(arm), samples: Some(args.samples), seed: args.seed, point };
    let arm = workspace_arm(&request)?;
    sweep(&arm, args.samples, args.seed, point).map_err(|e| CliError::from(crate::pipeline::PlanError::from(e)))
}
