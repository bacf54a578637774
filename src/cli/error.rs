//! The CLI's one error dialect: the API's error object `{"error": {code, message, field?,
//! details?}}` as one line on stderr, and a non-zero exit status.

use std::process::ExitCode;

use crate::api::{ApiError, ErrorBody};
use crate::error_code::{ErrorCode, ErrorDetail};
use crate::pipeline::PlanError;

/// Exit status of a failed verb (a bad argument, or a request that cannot be met).
pub const EXIT_FAILED: u8 = 2;

/// A failed verb: the error object the API would answer, and the process's exit status.
#[derive(Debug, Clone, PartialEq)]
pub struct CliError {
    /// The `error` object printed on stderr.
    pub detail: ErrorDetail,
    /// The exit status (non-zero).
    pub exit: u8,
}

impl CliError {
    /// An `INVALID_REQUEST` naming `field` (the flag's request field, e.g. `joints` for
    /// `--joints`).
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::from(ErrorDetail::invalid(field, message))
    }

    /// A failure with `code` and `message` and no field.
    pub fn new(code: ErrorCode, message: impl Into<String>) -> Self {
        Self::from(ErrorDetail::new(code, message))
    }

    /// The same error with another exit status.
    pub fn with_exit(self, exit: u8) -> Self {
        Self { exit, ..self }
    }

    /// Prints the error object on stderr and returns the exit status.
    pub fn report(&self) -> ExitCode {
        let body = ErrorBody { error: self.detail.clone() };
        let line = serde_json::to_string(&body).unwrap_or_else(|_| {
            format!(r#"{{"error":{{"code":"{}","message":"unprintable error"}}}}"#, self.detail.code.as_str())
        });
        eprintln!("{line}");
        ExitCode::from(self.exit.max(1))
    }
}

impl From<ErrorDetail> for CliError {
    fn from(detail: ErrorDetail) -> Self {
        Self { detail, exit: EXIT_FAILED }
    }
}

impl From<ApiError> for CliError {
    fn from(e: ApiError) -> Self {
        Self::from(e.detail)
    }
}

impl From<PlanError> for CliError {
    fn from(e: PlanError) -> Self {
        Self::from(ApiError::from(e))
    }
}

/// The request field a flag stands for: `--deadline-ms` → `deadline_ms`, `<REQUEST>` →
/// `request`.
pub fn field_of_flag(flag: &str) -> String {
    let name = flag.split_whitespace().next().unwrap_or_default();
    name.trim_start_matches('-').trim_matches(|c| c == '<' || c == '>').to_lowercase().replace('-', "_")
}

/// A message `--flag: …` or `--flag must …` as an `INVALID_REQUEST` naming the flag's field;
/// any other message as one without a field.
pub fn from_flag_message(message: &str) -> CliError {
    if message.starts_with("--") {
        let flag: String = message.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '-').collect();
        return CliError::invalid(field_of_flag(&flag), message);
    }
    CliError::new(ErrorCode::InvalidRequest, message)
}

/// A command-line usage error from clap as the API's error object (`INVALID_REQUEST`, exit 2);
/// `--help` and `--version` print as usual and succeed.
pub fn usage(error: &clap::Error) -> ExitCode {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    match error.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let _ = error.print();
            return ExitCode::SUCCESS;
        }
        _ => {}
    }
    let text = error.render().to_string();
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or("invalid command line");
    let mut message = first.strip_prefix("error: ").unwrap_or(first).to_owned();
    if let Some(tip) = lines.find_map(|l| l.strip_prefix("tip: ")) {
        message = format!("{message} ({tip})");
    }
    if error.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        let usage = text.lines().find_map(|l| l.trim().strip_prefix("Usage: ")).unwrap_or("eyrie <COMMAND>");
        message = format!("a verb is needed: {usage} (see --help)");
    }
    let field = match error.get(ContextKind::InvalidArg) {
        Some(ContextValue::String(arg)) => Some(field_of_flag(arg)),
        Some(ContextValue::Strings(args)) => args.first().map(|a| field_of_flag(a)),
        _ => None,
    };
    let detail = ErrorDetail { field, ..ErrorDetail::new(ErrorCode::InvalidRequest, message) };
    CliError::from(detail).report()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_name_their_request_fields() {
        assert_eq!(field_of_flag("--deadline-ms <DEADLINE_MS>"), "deadline_ms");
        assert_eq!(field_of_flag("<REQUEST>"), "request");
        assert_eq!(field_of_flag("--joints"), "joints");
        let e = from_flag_message("--queue must be at least 1");
        assert_eq!(e.detail.field.as_deref(), Some("queue"));
        assert_eq!(from_flag_message("cannot start").detail.field, None);
    }
}
