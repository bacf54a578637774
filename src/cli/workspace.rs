//! `eyrie workspace`: a seeded Monte Carlo sweep (reach from base and shoulder, bounding box) and
//! an optional verdict for one point, as JSON (`WorkspaceReport`).

use std::process::ExitCode;

use super::fk::{ArmArg, parse_numbers};
use crate::kinematics::workspace::{DEFAULT_WORKSPACE_SAMPLES, WorkspaceReport, sweep};

/// Arguments of `eyrie workspace`.
#[derive(Debug, clap::Args)]
pub struct WorkspaceArgs {
    /// Configurations to sample (at most `limits::MAX_WORKSPACE_SAMPLES`).
    #[arg(long, default_value_t = DEFAULT_WORKSPACE_SAMPLES)]
    pub samples: usize,
    /// RNG seed of the sweep.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// A point (mm), `x,y,z`, to judge against the reach.
    #[arg(long, allow_hyphen_values = true)]
    pub point: Option<String>,
    #[command(flatten)]
    arm: ArmArg,
}

/// Runs `eyrie workspace`.
pub fn run(args: &WorkspaceArgs) -> ExitCode {
    match output(args) {
        Ok(out) => super::output::print_json(&out),
        Err(message) => super::output::fail(&message),
    }
}

fn output(args: &WorkspaceArgs) -> Result<WorkspaceReport, String> {
    let arm = args.arm.load()?;
    let point = args.point.as_deref().map(|s| parse_numbers("point", s, 3).map(|p| [p[0], p[1], p[2]])).transpose()?;
    sweep(&arm, args.samples, args.seed, point).map_err(|e| format!("--{e}"))
}
