//! Initial-value integrators with event location, restart and a trajectory driver.
//!
//! This module knows nothing of sails or orbits: the independent variable is `t`, the
//! state `y`. Two steppers share one interface ([`Stepper`]):
//!
//! - [`Adams`]: variable-order (1–12), variable-step Adams–Bashforth–Moulton PECE with
//!   local extrapolation in divided-difference form, after Shampine & Gordon's DE/STEP/INTRP
//!   (Shampine & Gordon 1975, ch. 10; MATLAB `ode113`), with dense output at the method's
//!   order, event location on the interpolant, cheap restart, and STEP block 0's test for a
//!   tolerance below round-off ([`Roundoff`]).
//! - [`Dop853`]: `ode_solvers`' DOP853 behind the same interface, as a cross-check. It is
//!   handed the autonomised system (the independent variable carried as an extra state)
//!   because ode_solvers 0.6.2 evaluates stage 12 at `x` instead of `x + h`.
//!
//! Tolerances are `rtol` and a scalar `atol`, or a per-component [`Options::atol_vec`]:
//! the error of component `l` is measured against `atol_l + rtol·|y_l|`.
//!
//! Two ways to drive a stepper:
//!
//! - **The trajectory driver** [`solve_dense`] / [`solve_dense_with`] (new code should use
//!   it): integrates `t0 → t_end` once and returns a [`Trajectory`] that owns the dense
//!   output of every accepted step ([`DenseOutput`]; [`Trajectory::eval`],
//!   [`Trajectory::at`]), the [`EventRecord`]s, the work [`Stats`] of that solve and the
//!   [`Termination`]. Events are located by the driver on the dense output, sampled at
//!   least every [`OdeSystem::event_max_check`]; a handler decides per root whether to
//!   continue, stop, or apply a jump map to the state (or switch the system's mode) and
//!   restart ([`Action`]). Output at requested times is read back by interpolation, so
//!   output points cost no steps. [`drive`] adds a [`Plan`]: prescribed breakpoints the
//!   stepper lands on exactly (a switch of a piecewise-defined system, with a handler that
//!   may change the system and the state) and a mode that keeps only the last step's dense
//!   output. [`drive_observed`] replaces the fixed plan by an [`Observer`]: breakpoints
//!   decided at run time, a check of every accepted step (sampled output, progress, a stop
//!   request, a step flown again or a root the observer located itself) and the event
//!   handler. Every flight of the crate runs on it (the Earth-orbit engine through
//!   [`drive_observed`]).
//! - **The stepping loop**: call [`Stepper::advance`] (or [`Stepper::step`]) and decide
//!   what to do with the returned [`Stop`]: on a terminal event change the right-hand side
//!   (a bang-bang switch) and call [`Stepper::restart`], which clears the multistep
//!   history. `advance` lands exactly on its `t_end`, cutting the last step there.
//!
//! # Example
//! ```
//! use smartdust::ode::{solve_dense_with, Action, Adams, Direction, EventSpec, OdeSystem, Options};
//! /// A ball under unit gravity; it bounces (v → −0.8 v) when its height h falls to 0.
//! struct Ball;
//! impl OdeSystem for Ball {
//!     fn dim(&self) -> usize { 2 }
//!     fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) { dy[0] = y[1]; dy[1] = -1.0; }
//!     fn n_events(&self) -> usize { 1 }
//!     fn event(&self, _i: usize, _t: f64, y: &[f64]) -> f64 { y[0] }
//!     fn event_spec(&self, _i: usize) -> EventSpec {
//!         EventSpec { direction: Direction::Falling, terminal: false }
//!     }
//! }
//! let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
//! let tr = solve_dense_with(&mut st, &mut Ball, 0.0, &[1.0, 0.0], 4.0, |_, _, _, y| {
//!     y[1] *= -0.8;
//!     Action::Jump
//! })
//! .unwrap();
//! assert_eq!(tr.events.len(), 2); // at √2 and √2 + 1.6·√2
//! assert!((tr.events[0].t - 2f64.sqrt()).abs() < 1e-12);
//! let mut y = [0.0; 2];
//! tr.eval(1.0, &mut y).unwrap();
//! assert!((y[0] - 0.5).abs() < 1e-12);
//! ```

mod adams;
mod any;
mod dense;
mod dop853;
mod driver;
mod events;

pub use adams::Adams;
pub use any::AnyStepper;
pub use dense::DenseOutput;
pub use dop853::Dop853;
pub use driver::{
    drive, drive_observed, solve_dense, solve_dense_with, Action, EventRecord, Observer, Plan,
    StepView, Termination, Trajectory, Verdict,
};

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
    /// Which sign changes count.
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
    /// Largest interval in `t` between two samples of event function `i` (Orekit's
    /// `maxCheckInterval`): the [trajectory driver](solve_dense) samples `g_i` at least this
    /// often inside every step, so a sign change pair narrower than a step but wider than
    /// this interval is not missed. Must be `> 0`; `f64::INFINITY` (the default) means
    /// only the fixed sub-sampling of each step.
    fn event_max_check(&self, _i: usize) -> f64 {
        f64::INFINITY
    }
    /// Number of equal sub-intervals of each step on which the event functions are sampled
    /// (at least 1; the default 4). Fewer samples mean fewer interpolations and event
    /// evaluations per step. Lower it only when every event function supplies
    /// [`OdeSystem::event_rate`] and varies on the scale of the solution itself (which the
    /// step-size control then resolves): the cubic Hermite check on the rates at both step
    /// ends still separates two roots inside one step.
    fn event_subintervals(&self) -> usize {
        events::EVENT_SUBINTERVALS
    }
    /// Number of *watched* functions: event functions whose roots another party (the
    /// [trajectory driver](solve_dense), which hides its events from the stepper) locates,
    /// but at whose sign change between two accepted points a stepper that integrates ahead
    /// ([`Dop853`]) ends its run ahead, so it computes no steps past a root that may stop or
    /// restart the integration. The stepper does not locate their roots. 0 (the default):
    /// none; [`Adams`], which never integrates ahead, ignores them.
    fn n_watched(&self) -> usize {
        0
    }
    /// Value of watched function `i` at `(t, y)` (see [`OdeSystem::n_watched`]).
    fn watched(&self, _i: usize, _t: f64, _y: &[f64]) -> f64 {
        0.0
    }
    /// Which sign changes of watched function `i` end a run ahead.
    fn watched_direction(&self, _i: usize) -> Direction {
        Direction::Either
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
    /// Per-component absolute tolerance; when `Some`, it replaces [`Options::atol`]
    /// (weight of component `l`: `atol_vec[l] + rtol·|y_l|`). Its length must equal the
    /// system dimension (checked at [`Stepper::restart`]). `None` (the default) keeps the
    /// scalar `atol` for every component, bit for bit.
    pub atol_vec: Option<Vec<f64>>,
    /// What [`Adams`] does when the requested tolerance is below what double precision can
    /// deliver at the current solution (Shampine & Gordon's STEP block 0 test; see
    /// [`Roundoff`]). [`Dop853`] ignores it.
    pub roundoff: Roundoff,
    /// How [`Adams`] rebuilds its history at a restart of an integration that was already
    /// stepping ([`Restart`]). [`Dop853`] ignores it.
    pub restart: Restart,
}

/// How [`Adams`] starts again after a restart of an integration that was already stepping
/// (a first start always uses the start-up phase from order 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Restart {
    /// One DOP853 step rebuilds a difference table of order 8 (the default; see the
    /// [`Adams`] docs).
    #[default]
    RungeKutta,
    /// Shampine & Gordon's start-up phase from order 1, as at a first start (the
    /// behaviour before the Runge–Kutta restart; kept for comparison).
    Ramp,
}

/// Policy for a tolerance below round-off (Shampine & Gordon 1975, STEP block 0).
///
/// With weights `w_l = (atol_l + rtol·|y_l|)/32` (the Adams local target), the test is
/// `2u·‖y/w‖₂ > 1/2` with `u = 2⁻⁵³`: the solution cannot be represented to that
/// accuracy, and the step size would shrink toward round-off ("grinding"). The smallest
/// feasible tolerance is the requested one times `factor = 4u·‖y/w‖₂·(1 + 4u)`
/// (S&G's `eps = 2·round·(1 + 4u)`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Roundoff {
    /// Integrate with the requested tolerance anyway and record the event
    /// ([`Stepper::roundoff_limit`]). The default: existing results are unchanged.
    #[default]
    Report,
    /// As DE does: raise the tolerances (both `rtol` and `atol`) by `factor`, record the
    /// event and continue.
    Raise,
    /// Return [`OdeError::ToleranceBelowRoundoff`] carrying the smallest feasible `rtol`.
    Fail,
}

/// A tolerance found below round-off (see [`Roundoff`]): the largest factor seen.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RoundoffLimit {
    /// First `t` at which the test fired.
    pub t_first: f64,
    /// Number of step attempts at which it fired.
    pub count: usize,
    /// Largest factor by which the tolerances had to be raised (`> 1`).
    pub factor: f64,
    /// Requested `rtol` times `factor`: the smallest feasible relative tolerance.
    pub rtol_min: f64,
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
            atol_vec: None,
            roundoff: Roundoff::Report,
            restart: Restart::RungeKutta,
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
        if let Some(v) = &self.atol_vec {
            if let Some(&a) = v.iter().find(|a| !(a.is_finite() && **a > 0.0)) {
                return bad("atol_vec[_]", "> 0 and finite", a);
            }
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

    /// Checks that [`Options::atol_vec`] (if any) has one entry per state component.
    ///
    /// # Errors
    /// [`OdeError::BadOption`] with field `atol_vec.len()`.
    pub fn check_dim(&self, dim: usize) -> Result<(), OdeError> {
        match &self.atol_vec {
            Some(v) if v.len() != dim => Err(OdeError::BadOption {
                field: "atol_vec.len()",
                bound: "equal to the system dimension",
                value: v.len() as f64,
            }),
            _ => Ok(()),
        }
    }

    /// Absolute tolerance of component `l`: `atol_vec[l]`, or `atol`.
    #[inline]
    pub fn atol_of(&self, l: usize) -> f64 {
        match &self.atol_vec {
            Some(v) => v[l],
            None => self.atol,
        }
    }
}

/// Work counts of an integration, summed over every call since construction.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Evaluations of the right-hand side `f`.
    pub rhs_evals: usize,
    /// Steps accepted by the error test.
    pub accepted_steps: usize,
    /// Step attempts rejected by the error test.
    pub rejected_steps: usize,
    /// Event roots located.
    pub events_located: usize,
    /// Restarts (history cleared) after the first start.
    pub restarts: usize,
    /// Highest order of an accepted step (8 for DOP853).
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
    /// Index of the event function.
    pub index: usize,
    /// Location of the root.
    pub t: f64,
    /// State at the root.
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
    /// The requested tolerance is below round-off at `t` (only with [`Roundoff::Fail`]).
    #[error("tolerance rtol = {rtol:e} is below round-off at t = {t:e}: the smallest feasible rtol is {rtol_min:e}")]
    ToleranceBelowRoundoff { t: f64, rtol: f64, rtol_min: f64 },
    /// [`Trajectory::eval`] outside the integrated span.
    #[error("t = {t:e} is outside the integrated span [{t0:e}, {t1:e}]")]
    OutsideSpan { t: f64, t0: f64, t1: f64 },
    #[error("integrator failure at t = {t:e}: {what}")]
    Backend { t: f64, what: String },
}

/// The interface shared by [`Adams`] and [`Dop853`].
pub trait Stepper {
    /// Starts (or starts again) at `(t, y)`: history cleared, order reset. Counts a restart
    /// when it is not the first start. [`Adams`] keeps one number across a restart: the
    /// step size it had planned, which sizes the Runge–Kutta step that rebuilds its
    /// history (the solution after the restart is otherwise independent of what came
    /// before).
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

    /// Appends the dense output of the last accepted step `[t_prev, t]` to `out` (the
    /// data [`Stepper::interpolate`] uses, copied so it stays valid after later steps).
    fn push_dense(&self, out: &mut DenseOutput);

    /// The state at `t` inside the last step, as accurately as the stepper can: the
    /// interpolant for [`Adams`] (of the method's order), re-integration for [`Dop853`].
    /// Used to locate event roots.
    ///
    /// # Errors
    /// What a re-integration may return.
    fn state_in_step<S: OdeSystem>(
        &mut self,
        _sys: &S,
        t: f64,
        out: &mut [f64],
    ) -> Result<(), OdeError> {
        self.interpolate(t, out);
        Ok(())
    }

    /// Limits how many steps a stepper that integrates ahead of [`Stepper::step`] (as
    /// [`Dop853`] does) computes before handing them out, so that a terminal event or a
    /// jump found by the [driver](solve_dense) wastes at most that many. `None` restores the
    /// default (one run to `t_end`). A no-op for [`Adams`].
    fn limit_lookahead(&mut self, _steps: Option<usize>) {}

    /// Whether (and how far) the requested tolerance was found below round-off.
    fn roundoff_limit(&self) -> Option<RoundoffLimit> {
        None
    }

    /// `f(t, y)` at the point of the last [`Stepper::restart`], if the stepper evaluated
    /// and kept it ([`Adams`] does; read it before the next step). The
    /// [driver](solve_dense) uses it for the event rates at a (re)start instead of
    /// evaluating `f` again.
    fn start_derivative(&self) -> Option<&[f64]> {
        None
    }
}
