//! `eyrie serve` (being built).

use std::process::ExitCode;

/// Arguments of `eyrie serve`.
#[derive(Debug, clap::Args)]
pub struct ServeArgs {}

/// Runs `eyrie serve`.
#[allow(clippy::needless_pass_by_value)]
pub fn run(_args: ServeArgs) -> ExitCode {
    super::fail("this verb is being built")
}
