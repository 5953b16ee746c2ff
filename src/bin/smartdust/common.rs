//! What every command shares: the failure type with its exit code, number parsing, JSON
//! printing and figure placement.

use std::path::{Path, PathBuf};

use smartdust::error::{CaseError, Error};

/// A failure of a command, with its exit code (see `main.rs`).
pub struct Failure {
    pub code: u8,
    pub message: String,
    /// The input field at fault, when known (goes into the JSON error object).
    pub field: Option<String>,
    /// The command already printed its JSON result (e.g. a not-converged solution), so
    /// no JSON error object follows it.
    pub reported: bool,
}

impl Failure {
    pub fn new(code: u8, message: impl Into<String>) -> Self {
        Self {
            code,
            message: message.into(),
            field: None,
            reported: false,
        }
    }

    /// A result whose JSON was already printed, failing with `code`.
    pub fn reported(code: u8, message: impl Into<String>) -> Self {
        Self {
            reported: true,
            ..Self::new(code, message)
        }
    }

    /// A file that could not be created or written (exit 5).
    pub fn file(what: &str, path: &Path, e: impl std::fmt::Display) -> Self {
        Self::new(5, format!("cannot {what} {}: {e}", path.display()))
    }
}

impl From<CaseError> for Failure {
    fn from(e: CaseError) -> Self {
        Failure {
            field: e.field().map(str::to_string),
            ..Failure::new(2, e.to_string())
        }
    }
}

impl From<smartdust::sweep::SweepError> for Failure {
    fn from(e: smartdust::sweep::SweepError) -> Self {
        Failure::new(e.exit_code(), e.to_string())
    }
}

impl From<smartdust::region::SweepFailure> for Failure {
    fn from(e: smartdust::region::SweepFailure) -> Self {
        match e {
            smartdust::region::SweepFailure::Solve(e) => e.into(),
            smartdust::region::SweepFailure::Sweep(e) => e.into(),
        }
    }
}

impl From<smartdust::plot::PlotError> for Failure {
    fn from(e: smartdust::plot::PlotError) -> Self {
        Failure::new(5, e.to_string())
    }
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure {
            field: e.field().map(str::to_string),
            ..Failure::new(e.exit_code(), e.to_string())
        }
    }
}

impl From<serde_json::Error> for Failure {
    fn from(e: serde_json::Error) -> Self {
        Failure::new(1, format!("cannot represent the result as JSON: {e}"))
    }
}

/// Prints a report as one JSON object on stdout.
pub fn print_json<T: serde::Serialize>(report: &T) -> Result<(), Failure> {
    println!("{}", smartdust::report::to_json(report)?);
    Ok(())
}

/// Parses one number of a comma-separated flag, naming the flag in the error.
pub fn parse_f64(field: &str, s: &str) -> Result<f64, CaseError> {
    s.trim()
        .parse::<f64>()
        .map_err(|_| CaseError::invalid(field, format!("{s:?} is not a number")))
}

/// Writes the figures of `draw` into `target`'s directory: the one named `main` becomes
/// `target`, the others get `target`'s stem as a prefix.
pub fn place_figures(
    target: &Path,
    main: &str,
    draw: impl FnOnce(&Path) -> Result<Vec<PathBuf>, smartdust::plot::PlotError>,
) -> Result<Vec<PathBuf>, Failure> {
    let dir = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map(|p| p.to_path_buf())
        .unwrap_or_else(|| PathBuf::from("."));
    std::fs::create_dir_all(&dir).map_err(|e| Failure::file("create", &dir, e))?;
    let stem = target
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "figure".into());
    let tmp = dir.join(format!(".{stem}.figures.tmp"));
    std::fs::create_dir_all(&tmp).map_err(|e| Failure::file("create", &tmp, e))?;
    let written = draw(&tmp)?;
    let mut out = Vec::new();
    for w in written {
        let name = w
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let dest = if name == main {
            target.to_path_buf()
        } else {
            dir.join(format!("{stem}_{name}"))
        };
        std::fs::rename(&w, &dest).map_err(|e| Failure::file("write", &dest, e))?;
        out.push(dest);
    }
    let _ = std::fs::remove_dir(&tmp);
    Ok(out)
}
