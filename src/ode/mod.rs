//! Initial-value integrators with event location and restart.
//!
//! This module knows nothing of sails: the independent variable is `t`, the state `y`.
//! Two steppers share one interface ([`Stepper`]):
//!
//! - [`Adams`]: variable-order (1–12), variable-step Adams–Bashforth–Moulton PECE with
//!   local extrapolation in divided-difference form, after Shampine & Gordon's DE/STEP/INTRP
//!   (Shampine & Gordon 1975, ch. 10; MATLAB `ode113`), with dense output at the method's
//!   order, event location on the interpolant and cheap restart.
//! - [`Dop853`]: `ode_solvers`' DOP853 behind the same interface, as a cross-check. It is
//!   handed the autonomised system (the independent variable carried as an extra state)
//!   because ode_solvers 0.6.2 evaluates stage 12 at `x` instead of `x + h`.
//!
//! A driving loop calls [`Stepper::advance`] (or [`Stepper::step`]) and decides what to do
//! with the returned [`Stop`]: on a terminal event it may change the right-hand side (a
//! bang-bang switch) and call [`Stepper::restart`], which clears the multistep history.

mod adams;
mod any;
mod dop853;
mod events;

pub use adams::Adams;
pub use any::AnyStepper;
pub use dop853::Dop853;

use thiserror::Error;

/// Which sign changes of an event function count as a root.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// `g` goes from negative to positive.
    Rising,
    /// `g` goes from positive to negative.
    Falling,
    /// Any sign change.
    Either,
}

/// How an event function is treated: which crossings count and whether it stops the
/// integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EventSpec {
    pub direction: Direction,
    /// A terminal event stops [`Stepper::advance`]; the stepper is left at the root.
    pub terminal: bool,
}

/// A first-order system `y' = f(t, y)` with optional scalar event functions `g_i(t, y)`.
///
/// `rhs` must not allocate: it is called on the integrator's hot path.
pub trait OdeSystem {
    /// Number of state components.
    fn dim(&self) -> usize;
    /// Writes `f(t, y)` into `dy` (length [`OdeSystem::dim`]).
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);
    /// Number of event functions.
    fn n_events(&self) -> usize {
        0
    }
    /// Value of event function `i` at `(t, y)`.
    fn event(&self, _i: usize, _t: f64, _y: &[f64]) -> f64 {
        0.0
    }
    /// Rate `dg_i/dt` along the solution at `(t, y)` with `dy = f(t, y)`, if the system
    /// can supply it. With it, [`Adams`] also finds two roots of `g_i` that lie closer
    /// together than its sampling inside a step: a cubic Hermite model of `g_i` over the
    /// step flags an interior extremum whose value may have crossed zero, and that extremum
    /// is checked on the interpolant. `None` (the default) disables this check.
    fn event_rate(&self, _i: usize, _t: f64, _y: &[f64], _dy: &[f64]) -> Option<f64> {
        None
    }
    /// Direction and terminal flag of event function `i`.
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Either,
            terminal: true,
        }
    }
}

/// Tolerances and limits of an integration.
#[derive(Debug, Clone)]
pub struct Options {
    /// Relative tolerance (weighted norm `atol + rtol·|y|`).
    pub rtol: f64,
    /// Absolute tolerance, one value for every component.
    pub atol: f64,
    /// Largest step magnitude (`f64::INFINITY` for none).
    pub h_max: f64,
    /// First step magnitude; `None` picks one from the derivative.
    pub h_init: Option<f64>,
    /// Cap on the number of steps (accepted + rejected) of one `advance` call.
    pub max_steps: usize,
    /// Highest order allowed (1..=12, Adams only).
    pub max_order: usize,
    /// Fixed step magnitude and fixed order, for convergence-order studies only
    /// (Adams only; error control is off).
    pub fixed: Option<(f64, usize)>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-12,
            atol: 1e-12,
            h_max: f64::INFINITY,
            h_init: None,
            max_steps: 200_000,
            max_order: 12,
            fixed: None,
        }
    }
}

impl Options {
    /// Same options with `rtol = atol = tol`.
    pub fn with_tol(tol: f64) -> Self {
        Self {
            rtol: tol,
            atol: tol,
            ..Self::default()
        }
    }

    /// Checks the tolerances and limits, naming the field and the bound.
    pub fn validate(&self) -> Result<(), OdeError> {
        let bad = |field: &'static str, bound: &'static str, value: f64| {
            Err(OdeError::BadOption {
                field,
                bound,
                value,
            })
        };
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return bad("rtol", "> 0 and finite", self.rtol);
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            return bad("atol", "> 0 and finite", self.atol);
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad("h_max", "> 0", self.h_max);
        }
        if !(1..=12).contains(&self.max_order) {
            return bad("max_order", "in 1..=12", self.max_order as f64);
        }
        if self.max_steps == 0 {
            return bad("max_steps", ">= 1", 0.0);
        }
        if let Some(h) = self.h_init {
            if !(h.is_finite() && h > 0.0) {
                return bad("h_init", "> 0 and finite", h);
            }
        }
        if let Some((h, k)) = self.fixed {
            if !(h.is_finite() && h > 0.0) {
                return bad("fixed.0 (step)", "> 0 and finite", h);
            }
            if !(1..=12).contains(&k) {
                return bad("fixed.1 (order)", "in 1..=12", k as f64);
            }
        }
        Ok(())
    }
}

/// Work counts of an integration, summed over every call since construction.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    pub rhs_evals: usize,
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub events_located: usize,
    pub restarts: usize,
    pub max_order_used: usize,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Self) {
        self.rhs_evals += o.rhs_evals;
        self.accepted_steps += o.accepted_steps;
        self.rejected_steps += o.rejected_steps;
        self.events_located += o.events_located;
        self.restarts += o.restarts;
        self.max_order_used = self.max_order_used.max(o.max_order_used);
    }
}

/// A located root of event function `index`.
#[derive(Debug, Clone, PartialEq)]
pub struct EventHit {
    pub index: usize,
    pub t: f64,
    pub y: Vec<f64>,
}

/// Why a stepper stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum Stop {
    /// `t_end` was reached exactly.
    Reached,
    /// A terminal event was located; the stepper now stands at the root.
    Event(EventHit),
    /// One internal step was taken ([`Stepper::step`] only).
    Step,
}

/// Typed integration failures; each carries where it happened.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum OdeError {
    #[error("step size too small at t = {t:e}: h = {h:e}")]
    StepTooSmall { t: f64, h: f64 },
    /// `h`: the step size last tried (NaN where ode_solvers' DOP853 does not tell).
    #[error("step cap of {max_steps} reached at t = {t:e} (h = {h:e})")]
    MaxSteps { t: f64, h: f64, max_steps: usize },
    /// `h`: the step size being tried (0 at a start or restart; NaN where ode_solvers'
    /// DOP853 does not tell).
    #[error("non-finite derivative at t = {t:e} (h = {h:e})")]
    NonFinite { t: f64, h: f64 },
    #[error("integrator option {field} = {value:e} is out of bounds: must be {bound}")]
    BadOption {
        field: &'static str,
        bound: &'static str,
        value: f64,
    },
    #[error("integrator failure at t = {t:e}: {what}")]
    Backend { t: f64, what: String },
}

/// The interface shared by [`Adams`] and [`Dop853`].
pub trait Stepper {
    /// Starts (or starts again) at `(t, y)`: history cleared, order reset. Counts a restart
    /// when it is not the first start.
    fn restart<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64]) -> Result<(), OdeError>;

    /// Takes one step toward `t_end` (never beyond it). Returns [`Stop::Reached`] when it
    /// lands on `t_end`, [`Stop::Event`] at the first terminal root inside the step, and
    /// [`Stop::Step`] otherwise. Non-terminal roots found in the step are appended to
    /// [`Stepper::event_log`].
    fn step<S: OdeSystem>(&mut self, sys: &S, t_end: f64) -> Result<Stop, OdeError>;

    /// Steps until `t_end` or a terminal event.
    fn advance<S: OdeSystem>(&mut self, sys: &S, t_end: f64) -> Result<Stop, OdeError> {
        loop {
            match self.step(sys, t_end)? {
                Stop::Step => continue,
                other => return Ok(other),
            }
        }
    }

    /// Current independent variable.
    fn t(&self) -> f64;
    /// Current state.
    fn y(&self) -> &[f64];
    /// Dense output: the state at `t` inside the last step `[t_prev, t]`, at the method's
    /// order. Outside that interval the result is an extrapolation.
    fn interpolate(&self, t: f64, out: &mut [f64]);
    /// Start of the last step taken.
    fn t_prev(&self) -> f64;
    /// Non-terminal roots located so far, in the order found.
    fn event_log(&self) -> &[EventHit];
    /// Clears the event log.
    fn clear_event_log(&mut self);
    /// Work counts.
    fn stats(&self) -> Stats;
}
