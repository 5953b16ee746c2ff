//! The crate's typed errors. Each variant carries the numbers a user needs to act on it.

use thiserror::Error;

use crate::ode::OdeError;
pub use crate::shoot::error::{NotConverged, ShootError};

/// A case (or command-line input) that cannot be used, naming the field and the bound.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum CaseError {
    #[error("cannot read case file {path}: {what}")]
    Io { path: String, what: String },
    #[error("case file {path}: {what}")]
    Parse { path: String, what: String },
    #[error("{field} = {} is out of bounds: must be {bound}", Shown(*value))]
    OutOfBounds {
        field: String,
        value: f64,
        bound: String,
    },
    #[error("{field}: {what}")]
    Invalid { field: String, what: String },
}

/// A value as a user would write it: positional for ordinary magnitudes, scientific for
/// very small or very large ones (`1e-20`, not twenty zeros). Use it for every number
/// written into a message.
pub struct Shown(pub f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a != 0.0 && a.is_finite() && !(1e-4..1e9).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

impl CaseError {
    pub fn bounds(field: impl Into<String>, value: f64, bound: impl Into<String>) -> Self {
        CaseError::OutOfBounds {
            field: field.into(),
            value,
            bound: bound.into(),
        }
    }
    pub fn invalid(field: impl Into<String>, what: impl Into<String>) -> Self {
        CaseError::Invalid {
            field: field.into(),
            what: what.into(),
        }
    }
}

/// Every failure of a smartdust computation.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum Error {
    #[error(transparent)]
    Case(#[from] CaseError),
    #[error("integration failed: {0}")]
    Ode(#[from] OdeError),
    /// A shooting step could not be carried out (exit 4).
    #[error(transparent)]
    Shoot(#[from] ShootError),
    /// A solve ran but did not converge (exit 3).
    #[error(transparent)]
    NotConverged(#[from] NotConverged),
    #[error("{0}")]
    Other(String),
}

impl CaseError {
    /// The field (case key or command-line flag) at fault, when there is one.
    pub fn field(&self) -> Option<&str> {
        match self {
            CaseError::OutOfBounds { field, .. } | CaseError::Invalid { field, .. } => Some(field),
            CaseError::Io { .. } | CaseError::Parse { .. } => None,
        }
    }
}

impl Error {
    /// The CLI's exit code for this error: 2 bad input, 3 not converged, 4 integrator or
    /// numerical failure, 1 anything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Case(_) => 2,
            Error::NotConverged(_) => 3,
            Error::Ode(_) | Error::Shoot(_) => 4,
            Error::Other(_) => 1,
        }
    }

    /// The input field at fault, when the error is an input error naming one.
    pub fn field(&self) -> Option<&str> {
        match self {
            Error::Case(c) => c.field(),
            _ => None,
        }
    }
}

/// The name of an exit code's class of failure (the `kind` of JSON error objects and of
/// failed sweep rows).
pub fn kind_of_exit_code(code: u8) -> &'static str {
    match code {
        2 => "bad_input",
        3 => "not_converged",
        4 => "integrator_failure",
        5 => "file",
        _ => "unexpected",
    }
}
