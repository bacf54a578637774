//! The `eyrie` binary: parse the command line and run the verb.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    eyrie::cli::run(eyrie::cli::Cli::parse())
}
