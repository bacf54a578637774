//! `eyrie workspace` (being built).

use std::process::ExitCode;

/// Arguments of `eyrie workspace`.
#[derive(Debug, clap::Args)]
pub struct WorkspaceArgs {}

/// Runs `eyrie workspace`.
pub fn run(_args: &WorkspaceArgs) -> ExitCode {
    super::fail("this verb is being built")
}
