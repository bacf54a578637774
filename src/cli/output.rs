//! What every verb writes: its result on stdout, or an error on stderr with exit code 2.

use std::process::ExitCode;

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
