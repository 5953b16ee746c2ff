//! The JSON object a command prints on stdout when it fails with `--json`.

pub use crate::error::kind_of_exit_code;
use crate::error::{CaseError, Error};

/// `{"status": "error", "command", "kind", "error", "field", "exit_code"}`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ErrorReport {
    /// Always `"error"`.
    pub status: &'static str,
    pub command: String,
    /// `bad_input`, `not_converged`, `integrator_failure`, `file` or `unexpected`.
    pub kind: &'static str,
    /// The one-line message also printed on stderr.
    pub error: String,
    /// The input field (case key or command-line flag) at fault, when known.
    pub field: Option<String>,
    pub exit_code: u8,
}

impl ErrorReport {
    pub fn new(command: &str, exit_code: u8, error: String, field: Option<String>) -> Self {
        Self {
            status: "error",
            command: command.to_string(),
            kind: kind_of_exit_code(exit_code),
            error,
            field,
            exit_code,
        }
    }

    /// The report of a library error, with its exit code ([`Error::exit_code`]).
    pub fn from_error(command: &str, e: &Error) -> Self {
        Self::new(
            command,
            e.exit_code(),
            e.to_string(),
            e.field().map(str::to_string),
        )
    }

    /// The report of an input error (exit code 2).
    pub fn from_case_error(command: &str, e: &CaseError) -> Self {
        Self::new(command, 2, e.to_string(), e.field().map(str::to_string))
    }
}
