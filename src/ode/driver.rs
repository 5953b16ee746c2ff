//! The trajectory driver: integrate `t0 → t_end` with either stepper, keep the dense output
//! of every accepted step, locate events on it and apply their actions (continue, stop, or
//! jump the state and restart).
//!
//! # Method
//!
//! The stepper integrates the system with its event functions hidden, so it never cuts a
//! step at an event; after each accepted step `[t_a, t_b]` the driver
//!
//! 1. stores the step's dense output ([`Stepper::push_dense`]);
//! 2. samples every event function `g_i` on it at `max(n, ⌈|t_b − t_a| / Δ_i⌉)` equal
//!    sub-intervals, `n` = [`OdeSystem::event_subintervals`] (4 unless the system says), `Δ_i` = [`OdeSystem::event_max_check`] (Orekit's `maxCheckInterval`),
//!    plus the interior extrema that a cubic Hermite model of `g_i` flags when the system
//!    supplies [`OdeSystem::event_rate`];
//! 3. locates each bracketed root by Illinois iteration on [`Stepper::state_in_step`] (the
//!    interpolant for Adams, re-integration for DOP853), reported at the bracket end past
//!    the crossing so `g` already has its new sign there;
//! 4. hands the roots, in the order of integration, to the event handler, which returns an
//!    [`Action`]. On [`Action::Jump`] the step is truncated at the root, the handler's
//!    modified state becomes the initial state of a restart (multistep history cleared),
//!    and roots within a few ulps of the restart point are masked, so the root just
//!    handled is never triggered again.
//!
//! Requested output points are then read from the [`Trajectory`] by interpolation
//! ([`Trajectory::at`]) instead of cutting a step at each (integrate past, interpolate
//! back, as DE and `ode113` do).

mod observe;
mod trajectory;

pub use observe::{drive_observed, Observer, StepView, Verdict};
pub use trajectory::{Action, EventRecord, Plan, Termination, Trajectory};

use super::dense::DenseOutput;
use super::events::{crossing, extremum_candidates, locate_root, mask_width, order_samples};
use super::{EventSpec, OdeError, OdeSystem, Stats, Stepper, Stop};

/// Accepted steps a stepper that integrates ahead ([`Dop853`](super::Dop853)) may compute
/// beyond an event before the driver sees it, when no sign change at the step ends shows
/// the event (two roots inside one step; a sign change ends the run ahead at once, see
/// [`Hidden`]).
const LOOKAHEAD_STEPS: usize = 32;
/// Cap on the events of one solve (a jump map that re-triggers forever is an error).
const MAX_EVENTS: usize = 10_000_000;

/// The system with its event functions hidden from the stepper (it never cuts a step or
/// locates a root for them), and shown to it as *watched* functions
/// ([`OdeSystem::n_watched`]): a stepper that integrates ahead ends its run at their first
/// sign change, so at most one step lies past the root the driver is about to handle
/// (two roots inside one step, invisible at the step ends, are bounded by
/// [`LOOKAHEAD_STEPS`]).
struct Hidden<'a, S>(&'a S);

impl<S: OdeSystem> OdeSystem for Hidden<'_, S> {
    #[inline]
    fn dim(&self) -> usize {
        self.0.dim()
    }
    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.0.rhs(t, y, dy)
    }
    fn n_watched(&self) -> usize {
        self.0.n_events()
    }
    fn watched(&self, i: usize, t: f64, y: &[f64]) -> f64 {
        self.0.event(i, t, y)
    }
    fn watched_direction(&self, i: usize) -> super::Direction {
        self.0.event_spec(i).direction
    }
}

/// A shared system seen through the mutable-system interface of [`solve_dense_with`].
struct Shared<'a, S>(&'a S);

impl<S: OdeSystem> OdeSystem for Shared<'_, S> {
    #[inline]
    fn dim(&self) -> usize {
        self.0.dim()
    }
    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.0.rhs(t, y, dy)
    }
    fn n_events(&self) -> usize {
        self.0.n_events()
    }
    fn event(&self, i: usize, t: f64, y: &[f64]) -> f64 {
        self.0.event(i, t, y)
    }
    fn event_rate(&self, i: usize, t: f64, y: &[f64], dy: &[f64]) -> Option<f64> {
        self.0.event_rate(i, t, y, dy)
    }
    fn event_spec(&self, i: usize) -> EventSpec {
        self.0.event_spec(i)
    }
    fn event_max_check(&self, i: usize) -> f64 {
        self.0.event_max_check(i)
    }
    fn event_subintervals(&self) -> usize {
        self.0.event_subintervals()
    }
}

/// Integrates `sys` from `(t0, y0)` to `t_end` (forward or backward) with `stepper` and
/// returns the [`Trajectory`]. Each event root is handled by its [`EventSpec::terminal`]
/// flag: terminal → [`Action::Stop`], otherwise [`Action::Continue`].
///
/// The stepper is restarted at `t0`; afterwards it stands at the end of the last step
/// taken (past a stopping root: read the final state from the trajectory). Its
/// `Options::max_steps` caps the step attempts between restarts.
///
/// # Errors
/// The stepper's [`OdeError`]s, with the time where it failed;
/// [`OdeError::BadOption`] for a non-positive or NaN [`OdeSystem::event_max_check`].
///
/// # Example
/// ```
/// use smartdust::ode::{solve_dense, Adams, OdeSystem, Options, Termination};
/// struct Decay;
/// impl OdeSystem for Decay {
///     fn dim(&self) -> usize { 1 }
///     fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) { dy[0] = -y[0]; }
/// }
/// let mut st = Adams::new(Options::with_tol(1e-10)).unwrap();
/// let tr = solve_dense(&mut st, &Decay, 0.0, &[1.0], 2.0).unwrap();
/// assert_eq!(tr.termination, Termination::Reached);
/// let mid = tr.at(&[0.5, 1.5]).unwrap();
/// assert!((mid[0][0] - (-0.5f64).exp()).abs() < 1e-9);
/// ```
pub fn solve_dense<St: Stepper, S: OdeSystem>(
    stepper: &mut St,
    sys: &S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
) -> Result<Trajectory, OdeError> {
    let mut shared = Shared(sys);
    solve_dense_with(stepper, &mut shared, t0, y0, t_end, |s, i, _, _| {
        if s.0.event_spec(i).terminal {
            Action::Stop
        } else {
            Action::Continue
        }
    })
}

/// [`solve_dense`] with an event handler `handler(sys, index, t, y)`, called at every
/// root in the order of integration with the state at the root in `y`. It may modify `y`
/// and `sys` (a jump map, a control-mode switch) and must then return [`Action::Jump`];
/// changes under [`Action::Continue`] or [`Action::Stop`] are discarded (`y`) or take
/// effect without a restart (`sys`; do not change the right-hand side that way).
///
/// # Errors
/// As [`solve_dense`], and [`OdeError::Backend`] after 10⁷ events (a jump map that
/// re-triggers without end).
pub fn solve_dense_with<St, S, H>(
    stepper: &mut St,
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    handler: H,
) -> Result<Trajectory, OdeError>
where
    St: Stepper,
    S: OdeSystem,
    H: FnMut(&mut S, usize, f64, &mut [f64]) -> Action,
{
    drive(
        stepper,
        sys,
        t0,
        y0,
        t_end,
        Plan::default(),
        handler,
        |_, _, _, _| Action::Continue,
    )
}

/// [`solve_dense_with`] along a [`Plan`]: at every breakpoint `k` (at `t_k`, reached
/// exactly) `on_break(sys, k, t_k, y)` is called with the state there; it may change `y`
/// and `sys` (a prescribed switch of the control, a saltation of sensitivities) and
/// returns [`Action::Jump`] to restart there from its `y` (the stepper's history cleared),
/// [`Action::Continue`] to go on without a restart (changes discarded), or
/// [`Action::Stop`] to end the integration there ([`Termination::Break`]). Breakpoints
/// are not event records.
///
/// # Errors
/// As [`solve_dense_with`]; [`OdeError::BadOption`] (field `breaks`) for a breakpoint
/// outside `[t0, t_end]`, out of order, or not finite.
#[allow(clippy::too_many_arguments)] // the integration, its plan and its two handlers
pub fn drive<St, S, H, B>(
    stepper: &mut St,
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    plan: Plan<'_>,
    handler: H,
    on_break: B,
) -> Result<Trajectory, OdeError>
where
    St: Stepper,
    S: OdeSystem,
    H: FnMut(&mut S, usize, f64, &mut [f64]) -> Action,
    B: FnMut(&mut S, usize, f64, &mut [f64]) -> Action,
{
    let dir = if t_end >= t0 { 1.0 } else { -1.0 };
    let mut prev = t0;
    for &b in plan.breaks {
        if !(b.is_finite() && dir * (b - prev) >= 0.0 && dir * (t_end - b) >= 0.0) {
            return Err(OdeError::BadOption {
                field: "breaks",
                bound: "finite, inside [t0, t_end] and in the order of integration",
                value: b,
            });
        }
        prev = b;
    }
    let n_ev = check_events(sys)?;
    if n_ev > 0 {
        stepper.limit_lookahead(Some(LOOKAHEAD_STEPS));
    }
    let r = Driver::new(stepper, sys, n_ev).run(t0, y0, t_end, plan, handler, on_break);
    if n_ev > 0 {
        stepper.limit_lookahead(None);
    }
    r
}

/// The number of event functions, after checking their [`OdeSystem::event_max_check`].
fn check_events<S: OdeSystem>(sys: &S) -> Result<usize, OdeError> {
    let n_ev = sys.n_events();
    for i in 0..n_ev {
        let d = sys.event_max_check(i);
        if d.is_nan() || d <= 0.0 {
            return Err(OdeError::BadOption {
                field: "event_max_check",
                bound: "> 0",
                value: d,
            });
        }
    }
    Ok(n_ev)
}

/// The event handler of [`drive`] as an [`Observer`] that accepts every step.
struct OnEvent<H>(H);

impl<S, H: FnMut(&mut S, usize, f64, &mut [f64]) -> Action> Observer<S> for OnEvent<H> {
    fn on_event(&mut self, sys: &mut S, index: usize, t: f64, y: &mut [f64]) -> Action {
        (self.0)(sys, index, t, y)
    }
}

/// What the event scan of one step found.
enum Scanned {
    /// No root stopped or restarted the integration; `stop_after`: the observer asked to
    /// end it at the end of the step.
    Clear { stop_after: bool },
    /// The first root the handler did not continue through.
    Handled(Handled),
    /// The observer asked to fly the step again with these forced points.
    Refly(Vec<f64>),
}

/// Running state of one solve.
struct Driver<'a, St, S> {
    st: &'a mut St,
    sys: &'a mut S,
    n_ev: usize,
    dim: usize,
    /// Event values and rates at the start of the current step.
    g_prev: Vec<f64>,
    g_next: Vec<f64>,
    gr_prev: Vec<f64>,
    /// Restart point whose roots are masked in the first step after it.
    mask_t: Option<f64>,
    sample_t: Vec<f64>,
    hits: Vec<(f64, usize)>,
    y_s: Vec<f64>,
    y_root: Vec<f64>,
    f: Vec<f64>,
    events: Vec<EventRecord>,
    extra_evals: usize,
}

/// The first root the handler did not continue through.
struct Handled {
    t: f64,
    action: Action,
    index: usize,
    y: Vec<f64>,
}

impl<'a, St: Stepper, S: OdeSystem> Driver<'a, St, S> {
    fn new(st: &'a mut St, sys: &'a mut S, n_ev: usize) -> Self {
        let dim = sys.dim();
        Self {
            st,
            sys,
            n_ev,
            dim,
            g_prev: vec![0.0; n_ev],
            g_next: vec![0.0; n_ev],
            gr_prev: vec![f64::NAN; n_ev],
            mask_t: None,
            sample_t: Vec::new(),
            hits: Vec::new(),
            y_s: vec![0.0; dim],
            y_root: vec![0.0; dim],
            f: vec![0.0; dim],
            events: Vec::new(),
            extra_evals: 0,
        }
    }

    /// (Re)starts the stepper at `(t, y)` and the event bookkeeping with it.
    fn start(&mut self, t: f64, y: &[f64]) -> Result<(), OdeError> {
        self.st.restart(&Hidden(&*self.sys), t, y)?;
        if self.n_ev == 0 {
            return Ok(());
        }
        for i in 0..self.n_ev {
            self.g_prev[i] = self.sys.event(i, t, y);
        }
        // Rates need f(t, y): one evaluation, only if the system supplies rates.
        let mut have_rates = false;
        for i in 0..self.n_ev {
            self.gr_prev[i] = f64::NAN;
            if !have_rates && self.sys.event_rate(i, t, y, &self.f).is_some() {
                // The stepper's own f(t, y) of this start when it keeps it (Adams), else
                // one evaluation.
                match self.st.start_derivative() {
                    Some(f) if f.len() == self.dim => self.f.copy_from_slice(f),
                    _ => {
                        self.sys.rhs(t, y, &mut self.f);
                        self.extra_evals += 1;
                    }
                }
                have_rates = true;
            }
            if have_rates {
                self.gr_prev[i] = self.sys.event_rate(i, t, y, &self.f).unwrap_or(f64::NAN);
            }
        }
        self.mask_t = Some(t);
        Ok(())
    }

    fn run<H, B>(
        mut self,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        plan: Plan<'_>,
        mut handler: H,
        mut on_break: B,
    ) -> Result<Trajectory, OdeError>
    where
        H: FnMut(&mut S, usize, f64, &mut [f64]) -> Action,
        B: FnMut(&mut S, usize, f64, &mut [f64]) -> Action,
    {
        if !t_end.is_finite() {
            return Err(OdeError::Backend {
                t: t0,
                what: format!("t_end = {t_end} is not finite"),
            });
        }
        let mut before = self.st.stats();
        self.start(t0, y0)?;
        // The initial restart is not a restart of this solve.
        before.restarts = self.st.stats().restarts;
        let mut dense = DenseOutput::new(self.dim);
        dense.mark_start(y0);
        let (mut t_final, mut y_final) = (t0, y0.to_vec());
        let mut termination = Termination::Reached;
        let mut next_break = 0;
        let mut max_piece_order = 0;
        'run: loop {
            // Breakpoints at the current point (reached exactly).
            while plan.breaks.get(next_break) == Some(&t_final) {
                let k = next_break;
                next_break += 1;
                let mut y = y_final.clone();
                match on_break(self.sys, k, t_final, &mut y) {
                    Action::Continue => {}
                    Action::Stop => {
                        termination = Termination::Break {
                            index: k,
                            t: t_final,
                        };
                        break 'run;
                    }
                    Action::Jump => {
                        y_final.copy_from_slice(&y);
                        self.start(t_final, &y)?;
                        dense.mark_start(&y);
                    }
                }
            }
            if t_final == t_end {
                break;
            }
            let target = plan.breaks.get(next_break).copied().unwrap_or(t_end);
            let stop = self.st.step(&Hidden(&*self.sys), target)?;
            if !plan.keep_dense {
                dense.clear();
            }
            self.st.push_dense(&mut dense);
            max_piece_order = max_piece_order.max(dense.last_order());
            let handled = if self.n_ev > 0 {
                match self.scan(&dense, &mut OnEvent(&mut handler))? {
                    Scanned::Handled(h) => Some(h),
                    Scanned::Clear { .. } | Scanned::Refly(_) => None,
                }
            } else {
                None
            };
            match handled {
                None => {
                    t_final = self.st.t();
                    y_final.copy_from_slice(self.st.y());
                    if stop == Stop::Reached {
                        t_final = target;
                    }
                }
                Some(h) => {
                    dense.truncate_last(h.t);
                    t_final = h.t;
                    y_final.copy_from_slice(&h.y);
                    if h.action == Action::Stop {
                        termination = Termination::Event {
                            index: h.index,
                            t: h.t,
                        };
                        break 'run;
                    }
                    self.start(h.t, &h.y)?;
                    dense.mark_start(&h.y);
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

    /// The [`Trajectory`] of a finished solve; `before`: the stepper's counts before it
    /// (restarts: after its first start).
    #[allow(clippy::too_many_arguments)] // the parts of a trajectory
    fn finish(
        self,
        t0: f64,
        y0: &[f64],
        before: Stats,
        (t_final, y_final): (f64, Vec<f64>),
        dense: DenseOutput,
        termination: Termination,
        max_piece_order: usize,
    ) -> Trajectory {
        let after = self.st.stats();
        let max_order = match max_piece_order {
            0 => 0,
            3 if after.max_order_used > 3 => after.max_order_used, // DOP853's Hermite pieces
            ki => ki - 1,
        };
        let stats = Stats {
            rhs_evals: after.rhs_evals - before.rhs_evals + self.extra_evals,
            accepted_steps: after.accepted_steps - before.accepted_steps,
            rejected_steps: after.rejected_steps - before.rejected_steps,
            events_located: self.events.len(),
            restarts: after.restarts - before.restarts,
            max_order_used: max_order,
        };
        Trajectory {
            t0,
            y0: y0.to_vec(),
            t_final,
            y_final,
            dense,
            events: self.events,
            stats,
            termination,
            roundoff: self.st.roundoff_limit(),
        }
    }

    /// Sample times of the last step `[ta, tb]` (see the module docs), in the order of
    /// integration, ending at `tb`.
    fn sample_times(&mut self, dense: &DenseOutput, ta: f64, tb: f64, y_b: &[f64]) {
        let h = tb - ta;
        let mut n_sub = self.sys.event_subintervals().max(1);
        for i in 0..self.n_ev {
            let d = self.sys.event_max_check(i);
            if d.is_finite() {
                let n = (h.abs() / d).ceil();
                if n > n_sub as f64 {
                    n_sub = n.min(1e9) as usize;
                }
            }
        }
        self.sample_t.clear();
        for s in 1..n_sub {
            self.sample_t.push(ta + h * (s as f64 / n_sub as f64));
        }
        self.sample_t.push(tb);
        // Extrema flagged by the Hermite model of g (rates at both ends).
        let f_b = dense.last_end_derivative().unwrap_or(&[]);
        let have_f = f_b.len() == self.dim;
        for i in 0..self.n_ev {
            let gr1 = if have_f {
                self.sys.event_rate(i, tb, y_b, f_b).unwrap_or(f64::NAN)
            } else {
                f64::NAN
            };
            let m0 = self.gr_prev[i] * h;
            self.gr_prev[i] = gr1;
            if !(m0.is_finite() && gr1.is_finite()) {
                continue;
            }
            let (g0, g1) = (self.g_prev[i], self.sys.event(i, tb, y_b));
            for sx in extremum_candidates(g0, m0, g1, gr1 * h)
                .into_iter()
                .flatten()
            {
                let te = ta + sx * h;
                dense.eval_last(te, &mut self.y_s);
                let ge = self.sys.event(i, te, &self.y_s);
                if ge * g0 <= 0.0 || ge * g1 <= 0.0 {
                    self.sample_t.push(te);
                }
            }
        }
        order_samples(&mut self.sample_t, h >= 0.0);
    }

    /// Event detection on the last accepted step; returns the first root the handler
    /// (`obs.on_event`) did not continue through (the step must then be truncated there),
    /// or what `obs.check` decided, which it is asked before the first root is handled (or
    /// after the scan when there is none).
    fn scan<O: Observer<S>>(
        &mut self,
        dense: &DenseOutput,
        obs: &mut O,
    ) -> Result<Scanned, OdeError> {
        let (ta0, tb0) = (self.st.t_prev(), self.st.t());
        let hstep = tb0 - ta0;
        let y_b = self.st.y().to_vec();
        if self.n_ev > 0 {
            self.sample_times(dense, ta0, tb0, &y_b);
        } else {
            // Nothing to locate: only the observer's check.
            self.sample_t.clear();
        }
        let mask = self.mask_t.take().map(|tm| (tm, mask_width(tm, hstep)));
        let forward = hstep >= 0.0;
        let mut ta = ta0;
        let sample_t = std::mem::take(&mut self.sample_t);
        let mut result = None;
        let mut checked = false;
        let mut stop_after = false;
        let mut overruled = None;
        'sub: for &tb in &sample_t {
            if tb == tb0 {
                self.y_s.copy_from_slice(&y_b);
            } else {
                dense.eval_last(tb, &mut self.y_s);
            }
            for i in 0..self.n_ev {
                self.g_next[i] = self.sys.event(i, tb, &self.y_s);
            }
            self.hits.clear();
            for i in 0..self.n_ev {
                let (ga, gb) = (self.g_prev[i], self.g_next[i]);
                let spec: EventSpec = self.sys.event_spec(i);
                if !crossing(spec.direction, ga, gb) {
                    continue;
                }
                let (st, sys, y_root) = (&mut *self.st, &*self.sys, &mut self.y_root);
                let tr = locate_root(
                    |t| {
                        st.state_in_step(&Hidden(sys), t, y_root)?;
                        Ok(sys.event(i, t, y_root))
                    },
                    ta,
                    ga,
                    tb,
                    gb,
                )?;
                if let Some((tm, width)) = mask {
                    if (tr - tm).abs() <= width {
                        continue;
                    }
                }
                self.hits.push((tr, i));
            }
            self.hits.sort_by(|a, b| {
                if forward {
                    a.0.total_cmp(&b.0)
                } else {
                    b.0.total_cmp(&a.0)
                }
            });
            for n in 0..self.hits.len() {
                let (tr, i) = self.hits[n];
                if tr == tb0 {
                    self.y_root.copy_from_slice(&y_b);
                } else {
                    self.st
                        .state_in_step(&Hidden(&*self.sys), tr, &mut self.y_root)?;
                }
                if !checked {
                    checked = true;
                    let view = StepView {
                        ta: ta0,
                        upto: tr,
                        y_upto: &self.y_root,
                        root: Some(i),
                        dense,
                    };
                    match obs.check(&*self.sys, &view) {
                        Verdict::Accept => {}
                        Verdict::StopAfter => stop_after = true,
                        verdict => {
                            overruled = Some(verdict);
                            break 'sub;
                        }
                    }
                }
                if self.events.len() >= MAX_EVENTS {
                    return Err(OdeError::Backend {
                        t: tr,
                        what: format!("more than {MAX_EVENTS} events in one solve"),
                    });
                }
                let mut y_new = self.y_root.clone();
                let action = obs.on_event(self.sys, i, tr, &mut y_new);
                self.events.push(EventRecord {
                    index: i,
                    t: tr,
                    y: self.y_root.clone(),
                    y_after: (action == Action::Jump).then(|| y_new.clone()),
                    action,
                });
                match action {
                    Action::Continue => {}
                    Action::Stop => {
                        result = Some(Handled {
                            t: tr,
                            action,
                            index: i,
                            y: self.y_root.clone(),
                        });
                        break 'sub;
                    }
                    Action::Jump => {
                        result = Some(Handled {
                            t: tr,
                            action,
                            index: i,
                            y: y_new,
                        });
                        break 'sub;
                    }
                }
            }
            std::mem::swap(&mut self.g_prev, &mut self.g_next);
            ta = tb;
        }
        self.sample_t = sample_t;
        if let Some(verdict) = overruled {
            return self.overrule(verdict, tb0, &y_b, obs);
        }
        if let Some(h) = result {
            return Ok(Scanned::Handled(h));
        }
        if !checked {
            let view = StepView {
                ta: ta0,
                upto: tb0,
                y_upto: &y_b,
                root: None,
                dense,
            };
            match obs.check(&*self.sys, &view) {
                Verdict::Accept => {}
                Verdict::StopAfter => stop_after = true,
                verdict => return self.overrule(verdict, tb0, &y_b, obs),
            }
        }
        Ok(Scanned::Clear { stop_after })
    }

    /// A [`Verdict::Refly`] or [`Verdict::Root`] of the observer on the last step (ending
    /// at `tb` in `y_b`): the root is handed to the handler as a located one.
    fn overrule<O: Observer<S>>(
        &mut self,
        verdict: Verdict,
        tb: f64,
        y_b: &[f64],
        obs: &mut O,
    ) -> Result<Scanned, OdeError> {
        let (index, t) = match verdict {
            Verdict::Refly(points) => return Ok(Scanned::Refly(points)),
            Verdict::Root { index, t } => (index, t),
            Verdict::Accept | Verdict::StopAfter => {
                return Ok(Scanned::Clear { stop_after: false })
            }
        };
        if t == tb {
            self.y_root.copy_from_slice(y_b);
        } else {
            self.st
                .state_in_step(&Hidden(&*self.sys), t, &mut self.y_root)?;
        }
        if self.events.len() >= MAX_EVENTS {
            return Err(OdeError::Backend {
                t,
                what: format!("more than {MAX_EVENTS} events in one solve"),
            });
        }
        let mut y_new = self.y_root.clone();
        let action = obs.on_event(self.sys, index, t, &mut y_new);
        self.events.push(EventRecord {
            index,
            t,
            y: self.y_root.clone(),
            y_after: (action == Action::Jump).then(|| y_new.clone()),
            action,
        });
        Ok(match action {
            Action::Continue => Scanned::Clear { stop_after: false },
            Action::Stop => Scanned::Handled(Handled {
                t,
                action,
                index,
                y: self.y_root.clone(),
            }),
            Action::Jump => Scanned::Handled(Handled {
                t,
                action,
                index,
                y: y_new,
            }),
        })
    }
}
