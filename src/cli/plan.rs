//! `eyrie plan --request FILE` (or `-` for stdin): plans one request and prints the plan
//! result JSON, the same document the API returns. Errors go to stderr as
//! `{"error": {code, message, field, details}}` with exit code 2.

use std::io::Read;
use std::process::ExitCode;

use serde_json::json;

use crate::plan::{PlanError, PlanRequest, execute};
use crate::planning::RunControl;

/// Arguments of `eyrie plan`.
#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// The plan request JSON: a file path, or `-` for stdin.
    #[arg(long, short = 'r')]
    pub request: String,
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
    match read_request(&args.request).and_then(|r| execute(&r, &mut RunControl::none())) {
        Ok(result) => super::print_json(&result),
        Err(e) => fail(&e),
    }
}
