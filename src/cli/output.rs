//! What every verb writes: its result on stdout; failures go through [`super::CliError`].

use std::process::ExitCode;

use super::CliError;
use crate::error_code::ErrorCode;

/// Prints `value` as pretty JSON on stdout.
pub fn print_json<T: serde::Serialize>(value: &T) -> ExitCode {
    match serde_json::to_string_pretty(value) {
        Ok(s) => print_text(&s),
        Err(e) => CliError::new(ErrorCode::Internal, format!("could not encode the result: {e}")).report(),
    }
}

/// Writes `text` and a newline to stdout; a closed pipe (`eyrie fk | head`) is not an error.
pub fn print_text(text: &str) -> ExitCode {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => CliError::new(ErrorCode::Internal, format!("could not write the result: {e}")).report(),
    }
}
