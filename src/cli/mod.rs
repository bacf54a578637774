//! The command-line verbs, one file each, and their arguments ([`args`]).

pub mod args;
pub mod bench;
pub mod fk;
pub mod healthcheck;
pub mod ik;
pub mod mbm;
pub mod plan;
pub mod robot;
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
        Command::Robot(args) => robot::run(&args),
    }
}

/// Prints `value` as pretty JSON on stdout.
pub fn print_json<T: serde::Serialize>(value: &T) -> ExitCode {
    match serde_json::to_string_pretty(value) {
        Ok(s) => print_text(&s),
        Err(e) => fail(&format!("could not encode the result: {e}")),
    }
}

/// Writes `text` and a newline to stdout; a closed pipe (`eyrie fk | head`) is not an error.
pub fn print_text(text: &str) -> ExitCode {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => fail(&format!("could not write the result: {e}")),
    }
}

/// Prints an error on stderr and returns exit code 2.
pub fn fail(message: &str) -> ExitCode {
    eprintln!("eyrie: {message}");
    ExitCode::from(2)
}
