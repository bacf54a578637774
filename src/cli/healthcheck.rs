//! `eyrie healthcheck` (being built).

use std::process::ExitCode;

/// Arguments of `eyrie healthcheck`.
#[derive(Debug, clap::Args)]
pub struct HealthcheckArgs {}

/// Runs `eyrie healthcheck`.
pub fn run(_args: &HealthcheckArgs) -> ExitCode {
    super::fail("this verb is being built")
}
