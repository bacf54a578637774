//! `eyrie fk` (being built).

use std::process::ExitCode;

/// Arguments of `eyrie fk`.
#[derive(Debug, clap::Args)]
pub struct FkArgs {}

/// Runs `eyrie fk`.
pub fn run(_args: &FkArgs) -> ExitCode {
    super::fail("this verb is being built")
}
