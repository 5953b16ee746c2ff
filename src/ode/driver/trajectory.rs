//! The driver's public types: the event handler's [`Action`], the [`EventRecord`]s, the
//! [`Termination`], the [`Plan`] and the [`Trajectory`] a solve returns.

use crate::ode::dense::DenseOutput;
use crate::ode::{OdeError, RoundoffLimit, Stats};
/// What the driver does after an event root.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Action {
    /// Record the root and go on (the state and the system are unchanged).
    Continue,
    /// Record the root and end the integration there.
    Stop,
    /// The handler changed the state in place (a jump map, e.g. costate jumps) and/or the
    /// system (e.g. a control mode): truncate the step at the root and restart the stepper
    /// there from the handler's state, with its history cleared.
    Jump,
}

/// One located event root and what was done with it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EventRecord {
    /// Index of the event function.
    pub index: usize,
    /// Location of the root (the bracket end past the crossing).
    pub t: f64,
    /// State at the root, before any jump.
    pub y: Vec<f64>,
    /// State after the jump (`Some` only for [`Action::Jump`]).
    pub y_after: Option<Vec<f64>>,
    /// The handler's decision.
    pub action: Action,
}

impl EventRecord {
    /// Whether a jump (state change and restart) was applied at this root.
    pub fn jumped(&self) -> bool {
        self.action == Action::Jump
    }
}

/// Why a [`Trajectory`] ends where it does.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Termination {
    /// `t_end` was reached.
    Reached,
    /// Event function `index` returned [`Action::Stop`] at `t` (the last record of
    /// [`Trajectory::events`]).
    Event { index: usize, t: f64 },
    /// The break handler of [`drive`](super::drive) returned [`Action::Stop`] at breakpoint `index`
    /// (at `t`).
    Break { index: usize, t: f64 },
    /// The [`Observer`](super::Observer) of [`drive_observed`](super::drive_observed) ended the integration at `t` (a
    /// [`Verdict::StopAfter`](super::Verdict::StopAfter), or [`Action::Stop`] at a breakpoint).
    Observer { t: f64 },
}

/// How [`drive`](super::drive) runs an integration beyond [`solve_dense_with`](super::solve_dense_with): prescribed breakpoints
/// and whether the whole dense output is kept.
#[derive(Debug, Clone, Copy)]
pub struct Plan<'a> {
    /// Prescribed breakpoints, in the order of integration, inside `[t0, t_end]`: the
    /// stepper lands on each exactly (the step is cut there, as a switch of a
    /// piecewise-defined system needs), and the break handler may change the system and the
    /// state, after which the stepper restarts there with its history cleared. A
    /// breakpoint equal to `t0`, or repeated, is handled without a step.
    pub breaks: &'a [f64],
    /// Keep the dense output of every step (`false`: only the last step is kept, which is
    /// all event location needs, and [`Trajectory::eval`] then answers only on that step;
    /// a flight whose interior nobody reads saves the copies).
    pub keep_dense: bool,
}

impl Default for Plan<'_> {
    fn default() -> Self {
        Self {
            breaks: &[],
            keep_dense: true,
        }
    }
}

/// The result of [`solve_dense`](super::solve_dense): dense output over the whole span, event records, work
/// counts and the reason it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Initial time.
    pub t0: f64,
    /// Initial state.
    pub y0: Vec<f64>,
    /// Final time: `t_end`, or the root of a stopping event.
    pub t_final: f64,
    /// Final state (the state the stepper accepted at `t_end`, or the state at the root).
    pub y_final: Vec<f64>,
    /// One polynomial piece per accepted step (see [`DenseOutput`]).
    pub dense: DenseOutput,
    /// Every located root, in the order of integration.
    pub events: Vec<EventRecord>,
    /// Work of this solve alone: the stepper's counts over the solve (evaluations of any
    /// look-ahead included), `events_located` = roots located, `restarts` = restarts after
    /// jumps, `max_order_used` = highest order of an accepted step of this solve; plus the
    /// driver's own evaluations (one `f` per (re)start when an event supplies rates).
    pub stats: Stats,
    /// Why it ended.
    pub termination: Termination,
    /// The stepper's round-off report (see [`Roundoff`](crate::ode::Roundoff)), if it fired.
    pub roundoff: Option<RoundoffLimit>,
}

impl Trajectory {
    /// State dimension.
    pub fn dim(&self) -> usize {
        self.y0.len()
    }

    /// Writes the state at `t` into `out`: the stepper's dense output of the step holding
    /// `t` (at a jump, the state after it), `y0` and `y_final` exactly at the ends.
    ///
    /// # Errors
    /// [`OdeError::OutsideSpan`] when `t` is not in `[t0, t_final]` (either order).
    pub fn eval(&self, t: f64, out: &mut [f64]) -> Result<(), OdeError> {
        if t == self.t_final {
            out.copy_from_slice(&self.y_final);
            return Ok(());
        }
        if t == self.t0 && self.dense.is_empty() {
            out.copy_from_slice(&self.y0);
            return Ok(());
        }
        let (lo, hi) = if self.t0 <= self.t_final {
            (self.t0, self.t_final)
        } else {
            (self.t_final, self.t0)
        };
        if (lo..=hi).contains(&t) && self.dense.eval(t, out) {
            Ok(())
        } else {
            Err(OdeError::OutsideSpan {
                t,
                t0: self.t0,
                t1: self.t_final,
            })
        }
    }

    /// The states at the times `ts` (any order), one `Vec` each.
    ///
    /// # Errors
    /// [`OdeError::OutsideSpan`] at the first time outside the span.
    pub fn at(&self, ts: &[f64]) -> Result<Vec<Vec<f64>>, OdeError> {
        ts.iter()
            .map(|&t| {
                let mut y = vec![0.0; self.dim()];
                self.eval(t, &mut y).map(|()| y)
            })
            .collect()
    }
}
