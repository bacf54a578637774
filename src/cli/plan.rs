//! `eyrie plan --request FILE` (or `-` for stdin): plans one request and prints the plan
//! result JSON, the same document the API returns. Errors go to stderr as
//! `{"error": {code, message, field, details}}` with exit code 2. With `--plots DIR` it also
//! writes the figures `/v1/jobs/{id}/plots/*.svg` serves: `convergence.svg`, `path.svg` and,
//! when the plan has a trajectory, `joints.svg` (a figure that cannot be written: `eyrie: …` on
//! stderr, exit code 2). With `--trajectory-csv FILE` it writes the trajectory as the CSV
//! `/v1/jobs/{id}/trajectory.csv` serves.

use std::io::Read;
use std::process::ExitCode;

use serde_json::json;

use crate::optimize::RunControl;
use crate::pipeline::{PlanError, PlanRequest, execute};

/// Arguments of `eyrie plan`.
#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// The plan request JSON: a file path, or `-` for stdin.
    #[arg(long, short = 'r')]
    pub request: String,
    /// Also write the plan's figures (`convergence.svg`, `path.svg`, `joints.svg` when there is
    /// a trajectory) into this folder, created when missing.
    #[arg(long, value_name = "DIR")]
    pub plots: Option<std::path::PathBuf>,
    /// Also write the trajectory as CSV (`time`, then position, velocity and acceleration per
    /// joint, one row per sample) into this file.
    #[arg(long, value_name = "FILE")]
    pub trajectory_csv: Option<std::path::PathBuf>,
}

/// Prints `error` as the API's error document on stderr and returns exit code 2.
fn fail(error: &PlanError) -> ExitCode {
    let doc = json!({ "error": {
        "code": error.code().as_str(),
        "message": error.to_string(),
        "field": error.field(),
        "details": error.details(),
    }});
    eprintln!("{doc}");
    ExitCode::from(2)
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
    let request = match read_request(&args.request) {
        Ok(request) => request,
        Err(e) => return fail(&e),
    };
    let result = match execute(&request, &mut RunControl::none()) {
        Ok(result) => result,
        Err(e) => return fail(&e),
    };
    if let Some(dir) = &args.plots {
        match crate::plots::write_plan_plots(
            dir,
            &result,
            request.arm.as_ref().and_then(crate::kinematics::ArmInput::dh).as_ref(),
        ) {
            Ok(files) => files.iter().for_each(|f| eprintln!("eyrie: wrote {}", f.display())),
            Err(e) => return super::output::fail(&e.to_string()),
        }
    }
    if let Some(file) = &args.trajectory_csv {
        let Some(trajectory) = &result.trajectory else {
            return super::output::fail("the plan has no trajectory, so no CSV was written");
        };
        if let Err(e) = std::fs::write(file, crate::motion::delivery::export::to_csv(trajectory)) {
            return super::output::fail(&format!("{}: {e}", file.display()));
        }
        eprintln!("eyrie: wrote {}", file.display());
    }
    super::output::print_json(&result)
}
