//! `eyrie plan FILE` (or `-` for stdin; `--request FILE` works too): plans one request (the body
//! of `POST /v1/plan`) and prints the plan result JSON, the same document the API returns.
//! With `--plots DIR` it also writes the figures `/v1/jobs/{id}/plots/*.svg` serves:
//! `convergence.svg`, `path.svg` and, when the plan has a trajectory, `joints.svg`. With
//! `--trajectory-csv FILE` it writes the trajectory as the CSV `/v1/jobs/{id}/trajectory.csv`
//! serves. Every failure is the API's error object on stderr, exit status 2.

use std::io::Read;
use std::process::ExitCode;

use super::error::CliError;
use crate::optimize::RunControl;
use crate::pipeline::{PlanError, PlanRequest, execute};

/// Arguments of `eyrie plan`.
#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// The plan request JSON (the body of `POST /v1/plan`): a file path, or `-` for stdin.
    #[arg(value_name = "REQUEST", required_unless_present = "request", conflicts_with = "request")]
    pub file: Option<String>,
    /// The same as the positional REQUEST: a file path, or `-` for stdin.
    #[arg(long, short = 'r', value_name = "REQUEST")]
    pub request: Option<String>,
    /// Also write the plan's figures (`convergence.svg`, `path.svg`, `joints.svg` when there is
    /// a trajectory) into this folder, created when missing.
    #[arg(long, value_name = "DIR")]
    pub plots: Option<std::path::PathBuf>,
    /// Also write the trajectory as CSV (`time`, then position, velocity and acceleration per
    /// joint, one row per sample) into this file.
    #[arg(long, value_name = "FILE")]
    pub trajectory_csv: Option<std::path::PathBuf>,
}

fn read_request(source: &str) -> Result<PlanRequest, PlanError> {
    let text = if source == "-" {
        let mut s = String::new();
        std::io::stdin().read_to_string(&mut s).map_err(|e| PlanError::invalid("request", format!("stdin: {e}")))?;
        s
    } else {
        std::fs::read_to_string(source).map_err(|e| PlanError::invalid("request", format!("{source}: {e}")))?
    };
    serde_json::from_str(&text).map_err(|e| PlanError::invalid("request", format!("not a valid plan request: {e}")))
}

/// Runs `eyrie plan`.
pub fn run(args: &PlanArgs) -> ExitCode {
    match output(args) {
        Ok(code) => code,
        Err(e) => e.report(),
    }
}

fn output(args: &PlanArgs) -> Result<ExitCode, CliError> {
    let source = args.file.as_deref().or(args.request.as_deref()).unwrap_or("-");
    let request = read_request(source)?;
    let result = execute(&request, &mut RunControl::none())?;
    if let Some(dir) = &args.plots {
        let arm = request.arm.as_ref().and_then(crate::kinematics::ArmInput::dh);
        let files = crate::plots::write_plan_plots(dir, &result, arm.as_ref())
            .map_err(|e| CliError::invalid("plots", e.to_string()))?;
        files.iter().for_each(|f| eprintln!("eyrie: wrote {}", f.display()));
    }
    if let Some(file) = &args.trajectory_csv {
        let Some(trajectory) = &result.trajectory else {
            return Err(CliError::invalid("trajectory_csv", "the plan has no trajectory, so no CSV was written"));
        };
        std::fs::write(file, crate::motion::delivery::export::to_csv(trajectory))
            .map_err(|e| CliError::invalid("trajectory_csv", format!("{}: {e}", file.display())))?;
        eprintln!("eyrie: wrote {}", file.display());
    }
    Ok(super::output::print_json(&result))
}
