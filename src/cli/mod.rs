//! The command-line verbs, one file each, and their arguments ([`args`]).

pub mod args;
pub mod bench;
pub mod fk;
pub mod healthcheck;
pub mod ik;
pub mod mbm;
pub mod output;
pub mod plan;
pub mod serve;
pub mod workspace;

use std::process::ExitCode;

pub use args::{Cli, Command};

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
    }
}
