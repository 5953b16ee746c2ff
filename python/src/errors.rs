//! Rust errors → the Python exceptions of `smartdust._errors`, one per CLI exit code.
//!
//! The classes are defined in Python (`python/smartdust/_errors.py`) so that each can
//! inherit from both `SmartdustError` and the matching built-in (`ValueError`, …); here
//! they are looked up once and raised with the Rust error's one-line message.

use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;

use smartdust::error::{CaseError, Error};
use smartdust::sweep::SweepError;

/// A failure computed without the GIL, turned into a Python exception when it is held.
#[derive(Debug)]
pub enum Failure {
    /// Exit code 2: the message names the field and the bound.
    BadInput {
        message: String,
        field: Option<String>,
    },
    /// Exit code 3.
    NotConverged {
        message: String,
        reason: String,
        residual_norm: f64,
    },
    /// Exit code 4.
    Integrator(String),
    /// Exit code 5.
    Output(String),
    /// Exit code 1.
    Other(String),
}

impl From<CaseError> for Failure {
    fn from(e: CaseError) -> Self {
        Failure::BadInput {
            message: one_line(&e.to_string()),
            field: e.field().map(str::to_string),
        }
    }
}

impl From<Error> for Failure {
    /// By the CLI's exit code for the error, so that each Python exception stands for
    /// one exit code.
    fn from(e: Error) -> Self {
        let message = one_line(&e.to_string());
        match e {
            Error::Case(c) => c.into(),
            Error::NotConverged(n) => Failure::NotConverged {
                message,
                reason: n.reason,
                residual_norm: n.residual_norm,
            },
            other => match other.exit_code() {
                4 => Failure::Integrator(message),
                _ => Failure::Other(message),
            },
        }
    }
}

impl From<SweepError> for Failure {
    /// Exit code 2 (a bad shard, files of another sweep) is `BadInput`, 5 `OutputError`.
    fn from(e: SweepError) -> Self {
        let message = one_line(&e.to_string());
        match e.exit_code() {
            2 => Failure::BadInput {
                field: matches!(e, SweepError::BadShard { .. }).then(|| "shard".into()),
                message,
            },
            _ => Failure::Output(message),
        }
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

/// The CLI prints errors on one line (`error: ...`); so do we.
fn one_line(s: &str) -> String {
    s.replace('\n', " ")
}

static BAD_INPUT: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static NOT_CONVERGED: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static INTEGRATOR_FAILURE: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static OUTPUT_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static SMARTDUST_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

fn class<'py>(
    py: Python<'py>,
    cell: &'static PyOnceLock<Py<PyType>>,
    name: &str,
) -> PyResult<Bound<'py, PyType>> {
    Ok(cell.import(py, "smartdust._errors", name)?.clone())
}

impl Failure {
    /// The Python exception; `solution` is attached to a `NotConverged` as `.solution`.
    pub fn into_pyerr(self, py: Python<'_>, solution: Option<Py<PyAny>>) -> PyErr {
        match self.build(py, solution) {
            Ok(e) | Err(e) => e,
        }
    }

    fn build(self, py: Python<'_>, solution: Option<Py<PyAny>>) -> PyResult<PyErr> {
        let (ty, message) = match &self {
            Failure::BadInput { message, .. } => (class(py, &BAD_INPUT, "BadInput")?, message),
            Failure::NotConverged { message, .. } => {
                (class(py, &NOT_CONVERGED, "NotConverged")?, message)
            }
            Failure::Integrator(m) => (class(py, &INTEGRATOR_FAILURE, "IntegratorFailure")?, m),
            Failure::Output(m) => (class(py, &OUTPUT_ERROR, "OutputError")?, m),
            Failure::Other(m) => (class(py, &SMARTDUST_ERROR, "SmartdustError")?, m),
        };
        let exc = ty.call1((message.clone(),))?;
        match self {
            Failure::BadInput { field, .. } => exc.setattr("field", field)?,
            Failure::NotConverged {
                reason,
                residual_norm,
                ..
            } => {
                exc.setattr("reason", reason)?;
                exc.setattr("residual_norm", residual_norm)?;
                exc.setattr("solution", solution)?;
            }
            _ => {}
        }
        Ok(PyErr::from_value(exc))
    }
}

/// `?`-friendly conversion for code that holds the GIL.
pub trait IntoPyResult<T> {
    fn py_err(self, py: Python<'_>) -> PyResult<T>;
}

impl<T, E: Into<Failure>> IntoPyResult<T> for Result<T, E> {
    fn py_err(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| e.into().into_pyerr(py, None))
    }
}
