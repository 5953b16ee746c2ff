//! Typed failures of a shooting solve.
//!
//! Two kinds, because a user acts on them differently:
//!
//! - [`ShootError`]: a flight or a linear-algebra step could not be carried out at all
//!   (an unphysical iterate, chattering, an integration that stopped where it must not, a
//!   singular system). The CLI exits 4 (integrator/numerical failure).
//! - [`NotConverged`]: every step could be carried out, but the residual did not reach the
//!   tolerance. It carries the reason and the residual norm reached. The CLI exits 3.
//!
//! A solve that ends without convergence still returns its best [`super::Solution`] with
//! [`super::Status::NotConverged`]; [`NotConverged`] is what a caller gets when it needs a
//! converged answer to go on ([`super::Solution::converged`]).

use thiserror::Error;

/// A shooting step that could not be carried out.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum ShootError {
    /// An iterate outside the physical domain (a non-positive acceleration, a non-finite
    /// costate): the flight is not attempted.
    #[error("unphysical iterate: {what} = {value:e}")]
    Unphysical { what: &'static str, value: f64 },
    /// More control switches in one revolution than allowed (a chattering control).
    #[error("more than {max} switches in one revolution (chattering)")]
    Chattering { max: usize },
    /// Prescribed switch angles that are not strictly increasing inside `(0, 2π)`.
    #[error("switch angles not strictly increasing inside (0, 360) deg (at index {index})")]
    SwitchOrder { index: usize },
    /// The integration stopped for a reason the flight does not allow (an event where
    /// none is expected, a target not reached).
    #[error("integration stopped unexpectedly at ν = {nu_deg:.6} deg: {what}")]
    UnexpectedStop { nu_deg: f64, what: &'static str },
    /// A linear system of the solver is singular or not finite.
    #[error("{what}: singular or non-finite linear system")]
    Singular { what: &'static str },
    /// The solver framework (argmin) failed outside any flight.
    #[error("shooting solver: {0}")]
    Solver(String),
    /// A shooting problem produced something of the wrong size or a non-finite value.
    #[error("shooting problem {what}: expected {expected}, got {found}")]
    Shape {
        what: &'static str,
        expected: usize,
        found: usize,
    },
}

/// A solve that ran but did not reach its tolerance.
#[derive(Debug, Clone, Error, PartialEq)]
#[error("not converged: {reason} (residual norm {residual_norm:.3e})")]
pub struct NotConverged {
    /// Why the solver stopped (line search, iteration limit, a failed check).
    pub reason: String,
    /// Residual norm of the best iterate.
    pub residual_norm: f64,
}
