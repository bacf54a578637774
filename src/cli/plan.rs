//! `eyrie plan` (being built).

use std::process::ExitCode;

/// Arguments of `eyrie plan`.
#[derive(Debug, clap::Args)]
pub struct PlanArgs {}

/// Runs `eyrie plan`.
pub fn run(_args: &PlanArgs) -> ExitCode {
    super::fail("this verb is being built")
}
