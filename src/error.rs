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
/// very small or very large ones (`1e-20`, not twenty zeros).
struct Shown(f64);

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
