//! The driver with an observer: breakpoints decided at run time, a look at every accepted
//! step before its roots are handled, and steps flown again.
//!
//! [`drive`](super::drive) takes its breakpoints from a fixed [`Plan`](super::Plan);
//! a propagation whose next switch is known only when the previous one happens (the end
//! of an orbit-averaging segment, the next decision of a control hold) and which watches
//! its own steps (progress, a stop request, sampled output, a root the event scan could
//! not see) drives through an [`Observer`] instead. One loop, one event mechanism: the
//! event functions are located exactly as by [`drive`](super::drive) (see the module docs
//! of `driver`), and [`Observer::on_event`] plays the event handler's part.
//!
//! # The protocol, per accepted step `[t_a, t_b]`
//!
//! 1. The target of the step is the nearest of: the next *forced* point (see
//!    [`Verdict::Refly`]), the next breakpoint ([`Observer::next_break`], asked before
//!    every step), and `t_end`. The stepper lands on it exactly.
//! 2. The event roots in the step are located. Before the first of them is handed to
//!    [`Observer::on_event`] — or after the scan when there is none — [`Observer::check`]
//!    sees the step up to that root ([`StepView`]: the step's dense output, the root's
//!    index and state) and returns a [`Verdict`]: go on, stop after this step, fly the
//!    step again from `t_a` with forced points, or hand a root it located itself to
//!    `on_event` in place of the scan's.
//! 3. The roots are handled as by [`drive`](super::drive) ([`Action`]).
//! 4. A step that landed on a breakpoint calls [`Observer::on_break`] there (as
//!    [`drive`](super::drive)'s break handler: continue, stop, or change the state and
//!    the system and restart). A forced point is landed on without a restart.

use super::{Action, Driver, Handled, Hidden, Scanned, Termination, Trajectory, LOOKAHEAD_STEPS};
use crate::ode::dense::DenseOutput;
use crate::ode::{OdeError, OdeSystem, Stepper, Stop};

/// The part of an accepted step an [`Observer`] is shown before its roots are handled.
#[derive(Debug)]
pub struct StepView<'a> {
    /// Start of the step.
    pub ta: f64,
    /// The first located root of the step, or its end.
    pub upto: f64,
    /// The state at `upto`.
    pub y_upto: &'a [f64],
    /// Index of the event function whose root `upto` is (`None`: the step's end).
    pub root: Option<usize>,
    /// Dense output holding the step: [`DenseOutput::eval_last`] answers on all of
    /// `[ta, t_b]`.
    pub dense: &'a DenseOutput,
}

/// What an [`Observer`] decides about an accepted step ([`Observer::check`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Go on: hand the step's roots to [`Observer::on_event`].
    Accept,
    /// Go on, and end the integration at the end of this step unless one of its roots
    /// stops or restarts it ([`Termination::Observer`]).
    StopAfter,
    /// Discard the step and fly it again from its start (the stepper restarted there),
    /// landing without a restart on each of these points inside it (in the order of
    /// integration), so that a root the scan missed falls between two of them.
    Refly(Vec<f64>),
    /// Discard the step's located roots and hand [`Observer::on_event`] a root of event
    /// function `index` at `t` (inside the step) that the observer located itself.
    Root { index: usize, t: f64 },
}

/// A run-time plan and observer for [`drive_observed`] (see the module docs).
pub trait Observer<S> {
    /// The event handler: as the handler of [`solve_dense_with`](super::solve_dense_with).
    fn on_event(&mut self, sys: &mut S, index: usize, t: f64, y: &mut [f64]) -> Action;

    /// The next breakpoint after `t` (asked before every step; only a point strictly
    /// between `t` and `t_end` counts). `None` (the default): none.
    fn next_break(&mut self, _sys: &S, _t: f64) -> Option<f64> {
        None
    }

    /// At a breakpoint (reached exactly): as [`drive`](super::drive)'s break handler
    /// ([`Action::Jump`] restarts from `y` after the observer changed it and/or `sys`).
    /// The default continues.
    fn on_break(&mut self, _sys: &mut S, _t: f64, _y: &mut [f64]) -> Action {
        Action::Continue
    }

    /// Every accepted step, before its first root is handled. The default accepts.
    fn check(&mut self, _sys: &S, _step: &StepView<'_>) -> Verdict {
        Verdict::Accept
    }

    /// Cap on the accepted steps a stepper that integrates ahead computes before handing
    /// them out ([`Stepper::limit_lookahead`]), for a root that shows no sign change at
    /// the step ends (two roots inside one step). The default: the cap of
    /// [`drive`](super::drive), 32 steps. `None`: no cap — right when the step size is
    /// bounded so that every root shows at the step ends (the engine caps DOP853's step
    /// at its shadow-check interval), where a cap would only split the runs ahead.
    fn lookahead(&self) -> Option<usize> {
        Some(LOOKAHEAD_STEPS)
    }
}

/// Integrates `sys` from `(t0, y0)` toward `t_end` with `stepper`, breakpoints, step checks
/// and event handling by `obs` (see the module docs). `keep_dense` as in
/// [`Plan`](super::Plan). The stepper's counts ([`Stepper::stats`]) and the trajectory's
/// are those of [`drive`](super::drive); a step flown again counts its work twice.
///
/// # Errors
/// As [`drive`](super::drive), and [`OdeError::Backend`] for a forced point outside the
/// step it was given for.
pub fn drive_observed<St, S, O>(
    stepper: &mut St,
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    keep_dense: bool,
    obs: &mut O,
) -> Result<Trajectory, OdeError>
where
    St: Stepper,
    S: OdeSystem,
    O: Observer<S>,
{
    let n_ev = super::check_events(sys)?;
    if n_ev > 0 {
        stepper.limit_lookahead(obs.lookahead());
    }
    let r = Driver::new(stepper, sys, n_ev).run_observed(t0, y0, t_end, keep_dense, obs);
    if n_ev > 0 {
        stepper.limit_lookahead(None);
    }
    r
}

impl<St: Stepper, S: OdeSystem> Driver<'_, St, S> {
    fn run_observed<O: Observer<S>>(
        mut self,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        keep_dense: bool,
        obs: &mut O,
    ) -> Result<Trajectory, OdeError> {
        if !t_end.is_finite() {
            return Err(OdeError::Backend {
                t: t0,
                what: format!("t_end = {t_end} is not finite"),
            });
        }
        let dir = if t_end >= t0 { 1.0 } else { -1.0 };
        let mut before = self.st.stats();
        self.start(t0, y0)?;
        before.restarts = self.st.stats().restarts;
        let mut dense = DenseOutput::new(self.dim);
        dense.mark_start(y0);
        let (mut t_final, mut y_final) = (t0, y0.to_vec());
        let mut termination = Termination::Reached;
        let mut max_piece_order = 0;
        // Points of a re-flown step to land on without a restart, in order.
        let mut forced: Vec<f64> = Vec::new();
        let mut y_a = y0.to_vec();
        while t_final != t_end {
            forced.retain(|&x| dir * (x - t_final) > 0.0);
            let brk = obs
                .next_break(&*self.sys, t_final)
                .filter(|&b| dir * (b - t_final) > 0.0 && dir * (t_end - b) > 0.0);
            let natural = brk.unwrap_or(t_end);
            let target = match forced.first() {
                Some(&f) if dir * (f - natural) < 0.0 => f,
                _ => natural,
            };
            let ta = t_final;
            y_a.copy_from_slice(&y_final);
            let stop = self.st.step(&Hidden(&*self.sys), target)?;
            if !keep_dense {
                dense.clear();
            }
            self.st.push_dense(&mut dense);
            max_piece_order = max_piece_order.max(dense.last_order());
            match self.scan(&dense, obs)? {
                Scanned::Refly(points) => {
                    let tb = self.st.t();
                    if let Some(&p) = points
                        .iter()
                        .find(|&&p| !(dir * (p - ta) > 0.0 && dir * (tb - p) >= 0.0))
                    {
                        return Err(OdeError::Backend {
                            t: p,
                            what: format!("forced point outside its step [{ta:e}, {tb:e}]"),
                        });
                    }
                    dense.pop_last();
                    forced = points;
                    self.start(ta, &y_a)?;
                    dense.mark_start(&y_a);
                }
                Scanned::Handled(Handled {
                    t,
                    action,
                    index,
                    y,
                }) => {
                    dense.truncate_last(t);
                    t_final = t;
                    y_final.copy_from_slice(&y);
                    if action == Action::Stop {
                        termination = Termination::Event { index, t };
                        break;
                    }
                    self.start(t, &y)?;
                    dense.mark_start(&y);
                }
                Scanned::Clear { stop_after } => {
                    t_final = self.st.t();
                    y_final.copy_from_slice(self.st.y());
                    if stop == Stop::Reached {
                        t_final = target;
                    }
                    if stop_after {
                        termination = Termination::Observer { t: t_final };
                        break;
                    }
                    if stop != Stop::Reached {
                        continue;
                    }
                    if forced.first() == Some(&t_final) {
                        forced.remove(0);
                    }
                    if brk != Some(t_final) {
                        continue;
                    }
                    let mut y = y_final.clone();
                    match obs.on_break(self.sys, t_final, &mut y) {
                        Action::Continue => {}
                        Action::Stop => {
                            termination = Termination::Observer { t: t_final };
                            break;
                        }
                        Action::Jump => {
                            y_final.copy_from_slice(&y);
                            self.start(t_final, &y)?;
                            dense.mark_start(&y);
                        }
                    }
                }
            }
        }
        Ok(self.finish(
            t0,
            y0,
            before,
            (t_final, y_final),
            dense,
            termination,
            max_piece_order,
        ))
    }
}
