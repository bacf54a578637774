//! `eyrie bench` (being built).

use std::process::ExitCode;

/// Arguments of `eyrie bench`.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {}

/// Runs `eyrie bench`.
pub fn run(_args: &BenchArgs) -> ExitCode {
    super::fail("this verb is being built")
}
