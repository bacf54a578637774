//! `eyrie ik` (being built).

use std::process::ExitCode;

/// Arguments of `eyrie ik`.
#[derive(Debug, clap::Args)]
pub struct IkArgs {}

/// Runs `eyrie ik`.
pub fn run(_args: &IkArgs) -> ExitCode {
    super::fail("this verb is being built")
}
