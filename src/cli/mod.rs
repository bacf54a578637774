//! The command-line verbs, one file each, and their arguments ([`args`]).

pub mod args;
pub mod arm;
pub mod bench;
pub mod error;
pub mod fk;
pub mod healthcheck;
pub mod ik;
pub mod mbm;
pub mod output;
pub mod plan;
pub mod robot;
pub mod serve;
pub mod workspace;

use std::process::ExitCode;

pub use args::{Cli, Command};
pub use error::CliError;

/// Parses the command line and runs the verb; a usage error is the API's error object on
/// stderr with exit status 2, like every other failure.
pub fn main() -> ExitCode {
    use clap::Parser;
    match Cli::try_parse() {
        Ok(cli) => run(cli),
        Err(e) => error::usage(&e),
    }
}

/// Runs the verb and returns the process exit code.
pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Serve(args) => serve::run(args),
        Command::Healthcheck(args) => healthcheck::run(&args),
        Command::Fk(args) => fk::run(&args),
        Command::Ik(args) => ik::run(&args),
        Command::Workspace(args) => workspace::run(&args),
        Command::Plan(args) => plan::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Mbm(args) => mbm::run(&args),
        Command::Robot(args) => robot::run(&args),
    }
}
