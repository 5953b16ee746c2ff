//! Variable-order, variable-step Adams–Bashforth–Moulton PECE integrator.
//!
//! # Method
//!
//! The formulation is Shampine & Gordon's modified divided differences (Shampine & Gordon,
//! *Computer Solution of Ordinary Differential Equations: the Initial Value Problem*,
//! Freeman 1975, ch. 5 and the codes DE/STEP/INTRP of ch. 10; the same scheme is behind
//! MATLAB's `ode113`). With `x_{n+1} = x_n + h`, `ψ_i(n+1) = x_{n+1} − x_{n+1−i}` and the
//! modified divided differences `φ_i(n)` of `f`, one step of order `k` is
//!
//! - coefficients `α_i = h/ψ_i`, `β_i(n+1) = β_{i−1}(n+1)·ψ_{i−1}(n+1)/ψ_{i−1}(n)`,
//!   `σ_{i+1} = i·α_i·σ_i`, and the integration coefficients `g_{i}` from the triangular
//!   recurrence in `v`/`w` (S&G eq. 5.20);
//! - predict (Adams–Bashforth, order `k`): `φ*_i = β_i φ_i`,
//!   `p = y_n + h Σ_{i=1..k} g_i φ*_i`;
//! - evaluate `f(x_{n+1}, p)`;
//! - correct with local extrapolation (Adams–Moulton, order `k + 1`):
//!   `y_{n+1} = p + h g_{k+1} (f(x_{n+1}, p) − φ_1(n+1)^{(k)})`;
//! - evaluate `f(x_{n+1}, y_{n+1})` and update the differences.
//!
//! The step is accepted when the error estimate of the order-`k` formula,
//! `h (g_k − g_{k+1}) ‖f^p − φ^{(k)}_1‖`, is at most one in the weighted max norm with
//! weights `(atol + rtol·|y_n|)/32`. The factor 1/32 (`LOCAL_TOL_FRACTION`) calibrates
//! the per-step control so that long integrations meet the requested tolerance in the
//! global sense on orbit problems: without it, 10 revolutions of a Kepler orbit at
//! `rtol = atol = 1e-12` drift by 1.4e-8 in position, with it by 3.3e-10, for 35 % more
//! evaluations (order 12 makes a tighter local target cheap). Because of the local extrapolation, a step "of order `k`" has local
//! error `O(h^{k+2})` and global error `O(h^{k+1})`, so `max_order = 12` gives orders up
//! to 13 as in `ode113`. The estimates at orders `k−2, k−1, k+1` select the order; the
//! start-up phase raises the order by one and doubles the step until an estimate says
//! otherwise (S&G ch. 10, STEP blocks 0–4). The predictor and corrector sums use
//! compensated (Kahan-style) summation throughout.
//!
//! Dense output is INTRP: the interpolating polynomial of the last step, of the order of
//! the step just taken, evaluated from `φ` and `ψ`.
//!
//! A restart of an integration that was already stepping (after a switch of the
//! right-hand side, a state jump, a change of direction) clears the history as before,
//! but its first step is one DOP853 step that rebuilds a difference table of order 8
//! ([`start`]); only a first start (no step size known yet), `h_init`, fixed-step mode,
//! `max_order < 8` or [`Restart::Ramp`](super::Restart::Ramp) use the start-up phase from
//! order 1.
//!
//! Arrays of coefficients are indexed from 1, as in the recurrences; slot 0 is unused.

mod events;
mod start;
mod step;

use super::dense::DenseOutput;
use super::{EventHit, OdeError, OdeSystem, Options, RoundoffLimit, Stats, Stepper, Stop};
use step::adams_moulton_error_constants;

const EPS: f64 = f64::EPSILON;
/// Highest order `k` of the predictor (the corrector has order `k + 1`).
const K_MAX: usize = 12;
/// Length of the 1-based coefficient arrays (indices up to `K_MAX + 1`).
const NC: usize = K_MAX + 2;
/// Number of difference columns `φ_1 … φ_{K_MAX+2}`.
const N_PHI: usize = K_MAX + 2;
/// In fixed-step mode the start-up steps grow geometrically from `h/2^FIXED_STARTUP_DOUBLINGS`
/// to `h` by the factor [`FIXED_STEP_GROWTH`] (the order rising by one per step), so the
/// start-up error is negligible and scales with `h` like the rest.
const FIXED_STARTUP_DOUBLINGS: i32 = 10;
/// Step growth per start-up step in fixed-step mode: `2^(1/4)`. Doubling at every step, as
/// the variable-step start-up does, makes the high-order extrapolation over such unevenly
/// spaced history ill-conditioned (it is harmless there, where the error test rejects
/// it), and measured orders above 6 fall apart.
const FIXED_STEP_GROWTH: f64 = 1.090_507_732_665_257_7;
/// The local error is controlled to this fraction of the requested tolerance (see the
/// type-level docs): per-step control lets the global error of long integrations grow with
/// the number of steps, and at high order a tighter local target costs few extra steps.
const LOCAL_TOL_FRACTION: f64 = 1.0 / 32.0;
/// A remaining interval up to this factor times the planned step is taken in one step.
const LAST_STEP_STRETCH: f64 = 1.01;

/// Variable-order (1–12), variable-step Adams–Bashforth–Moulton PECE integrator with local
/// extrapolation, dense output, event location and cheap restart.
///
/// See the [module documentation](self) for the method. `Options::max_steps` caps the
/// number of step attempts (accepted + rejected) of one [`Stepper::advance`] call; a
/// sequence of bare [`Stepper::step`] calls is counted since the last `advance` call or
/// restart, whichever is later.
///
/// Event directions refer to the direction of integration: backward in `t`, `Rising`
/// means `g` goes from negative to positive as `t` decreases.
///
/// The stepper never steps beyond `t_end`: the last step is shortened to land on it
/// exactly (the step after that resumes with the unshortened step size).
///
/// # Example
/// ```
/// use smartdust::ode::{Adams, OdeSystem, Options, Stepper, Stop};
/// struct Decay;
/// impl OdeSystem for Decay {
///     fn dim(&self) -> usize { 1 }
///     fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) { dy[0] = -y[0]; }
/// }
/// let mut s = Adams::new(Options::with_tol(1e-10)).unwrap();
/// s.restart(&Decay, 0.0, &[1.0]).unwrap();
/// assert_eq!(s.advance(&Decay, 2.0).unwrap(), Stop::Reached);
/// assert!((s.y()[0] - (-2.0f64).exp()).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct Adams {
    opts: Options,
    k_max: usize,
    /// `|γ*_i|`, the Adams–Moulton error constants (S&G's `gstr`), i = 0..=K_MAX+1.
    gamma_star: [f64; NC],
    dim: usize,
    started: bool,
    /// Set after a terminal event or a failure: the next `step` restarts at `(t_cur, y_cur)`.
    needs_restart: bool,

    /// End of the last accepted step: base point of the difference table and interpolant.
    t_base: f64,
    y_base: Vec<f64>,
    /// Start of the last accepted step.
    t_prev: f64,
    /// Reported point: equals the base, except at a terminal root inside the last step.
    t_cur: f64,
    y_cur: Vec<f64>,

    /// Difference table, column `j` (1-based) at `phi[(j-1)*dim..j*dim]`.
    phi: Vec<f64>,
    /// Rounding error carried from the corrector sum (S&G's `φ_15`).
    comp_corr: Vec<f64>,
    /// Rounding error of the predictor sum (S&G's `φ_16`).
    comp_pred: Vec<f64>,
    /// Predicted, then corrected, state of the step being attempted.
    p: Vec<f64>,
    /// Derivative at the predicted, then corrected, state.
    yp: Vec<f64>,
    /// Error weights `atol + rtol·|y_n|` of the current step.
    wt: Vec<f64>,
    /// Interpolation scratch for event sampling and root location.
    y_scratch: Vec<f64>,
    y_root: Vec<f64>,

    psi: [f64; NC],
    alpha: [f64; NC],
    beta: [f64; NC],
    sig: [f64; NC],
    v: [f64; NC],
    w: [f64; NC],
    g: [f64; NC],

    /// Order of the next step.
    k: usize,
    /// Order of the last accepted step (0 right after a restart).
    kold: usize,
    /// Number of steps taken with the current step size (capped at `kold + 1`).
    ns: usize,
    /// Signed size of the next step.
    h: f64,
    /// Size of the last accepted step.
    hold: f64,
    /// Start-up phase: raise the order and double the step every step.
    phase1: bool,
    /// The first step size after a restart is chosen at the next `step` (needs `t_end`).
    h_unset: bool,
    /// Step attempts since the last `advance` call or restart.
    attempts: usize,

    /// Event values at `t_base` (or at the restart point).
    g_prev: Vec<f64>,
    g_next: Vec<f64>,
    /// Event values at the end of the last accepted step.
    g_end: Vec<f64>,
    /// Event rates `dg/dt` at `t_base` (NaN when the system supplies none).
    gr_prev: Vec<f64>,
    /// Sample times inside the current step (sub-interval ends plus flagged extrema).
    sample_t: Vec<f64>,
    /// Roots found in one sub-interval: `(t, index)`.
    hits: Vec<(f64, usize)>,
    /// Restart point whose roots are masked during the first step after a restart.
    mask_t: Option<f64>,
    log: Vec<EventHit>,

    /// Factor applied to the tolerances by [`Roundoff::Raise`](super::Roundoff::Raise) (1 otherwise).
    tol_scale: f64,
    /// Round-off test record (STEP block 0).
    roundoff: Option<RoundoffLimit>,
    /// The Runge–Kutta start of a restart ([`start`]).
    rk: start::RkStart,

    stats: Stats,
}

/// Outcome of the error estimate of one attempt.
struct Estimate {
    /// Error of the order-`k` formula (accept when `≤ 1`).
    err: f64,
    erk: f64,
    erkm1: f64,
    /// Order suggested by the estimates at orders `k−2`, `k−1`.
    knew: usize,
}

impl Adams {
    /// Creates an Adams stepper; call [`Stepper::restart`] before stepping.
    ///
    /// # Errors
    /// [`OdeError::BadOption`] naming the field and its bound (see [`Options::validate`]).
    pub fn new(opts: Options) -> Result<Self, OdeError> {
        opts.validate()?;
        let k_max = opts.fixed.map_or(opts.max_order, |(_, k)| k);
        let mut s = Self {
            k_max,
            gamma_star: adams_moulton_error_constants(),
            opts,
            dim: 0,
            started: false,
            needs_restart: false,
            t_base: 0.0,
            y_base: Vec::new(),
            t_prev: 0.0,
            t_cur: 0.0,
            y_cur: Vec::new(),
            phi: Vec::new(),
            comp_corr: Vec::new(),
            comp_pred: Vec::new(),
            p: Vec::new(),
            yp: Vec::new(),
            wt: Vec::new(),
            y_scratch: Vec::new(),
            y_root: Vec::new(),
            psi: [0.0; NC],
            alpha: [0.0; NC],
            beta: [0.0; NC],
            sig: [0.0; NC],
            v: [0.0; NC],
            w: [0.0; NC],
            g: [0.0; NC],
            k: 1,
            kold: 0,
            ns: 0,
            h: 0.0,
            hold: 0.0,
            phase1: true,
            h_unset: true,
            attempts: 0,
            g_prev: Vec::new(),
            g_next: Vec::new(),
            g_end: Vec::new(),
            gr_prev: Vec::new(),
            sample_t: Vec::new(),
            hits: Vec::new(),
            mask_t: None,
            log: Vec::new(),
            tol_scale: 1.0,
            roundoff: None,
            rk: start::RkStart::default(),
            stats: Stats::default(),
        };
        s.g[1] = 1.0;
        s.g[2] = 0.5;
        s.sig[1] = 1.0;
        Ok(s)
    }

    /// Order `k` of the next step's predictor (the corrector has order `k + 1`); 1 after a
    /// restart.
    pub fn order(&self) -> usize {
        self.k
    }

    /// Signed size of the next step (0 before the first step after a restart).
    pub fn step_size(&self) -> f64 {
        if self.h_unset {
            0.0
        } else {
            self.h
        }
    }

    fn col(&self, j: usize) -> std::ops::Range<usize> {
        (j - 1) * self.dim..j * self.dim
    }

    /// Clears the history and starts at `(t, y)`, which must already be in `y_base`.
    fn start_at_base<S: OdeSystem>(&mut self, sys: &S, t: f64) -> Result<(), OdeError> {
        let dim = self.dim;
        // The step size planned before this restart (none at a first start) scales the
        // Runge–Kutta step that rebuilds the history.
        let planned = (!self.h_unset).then_some(self.h.abs());
        let allowed = self.opts.restart == super::Restart::RungeKutta
            && self.opts.fixed.is_none()
            && self.opts.h_init.is_none()
            && self.k_max + 1 >= start::RK_START_NODES;
        self.rk.arm(planned, allowed);
        self.t_base = t;
        self.t_prev = t;
        self.t_cur = t;
        self.y_cur.copy_from_slice(&self.y_base);
        sys.rhs(t, &self.y_base, &mut self.yp);
        self.stats.rhs_evals += 1;
        if !self.yp.iter().all(|v| v.is_finite()) {
            self.needs_restart = true;
            return Err(OdeError::NonFinite { t, h: 0.0 });
        }
        self.phi.iter_mut().for_each(|v| *v = 0.0);
        self.phi[..dim].copy_from_slice(&self.yp);
        self.comp_corr.iter_mut().for_each(|v| *v = 0.0);
        self.comp_pred.iter_mut().for_each(|v| *v = 0.0);
        self.k = 1;
        self.kold = 0;
        self.ns = 0;
        self.hold = 0.0;
        self.phase1 = true;
        self.h_unset = true;
        self.attempts = 0;
        self.stats.max_order_used = self.stats.max_order_used.max(1);
        for i in 0..self.g_prev.len() {
            self.g_prev[i] = sys.event(i, t, &self.y_base);
            self.gr_prev[i] = sys
                .event_rate(i, t, &self.y_base, &self.phi[..dim])
                .unwrap_or(f64::NAN);
        }
        self.mask_t = Some(t);
        self.needs_restart = false;
        Ok(())
    }

    /// Restart at the reported point `(t_cur, y_cur)` (after a terminal event, a failure
    /// or a change of direction).
    fn restart_at_current<S: OdeSystem>(&mut self, sys: &S) -> Result<(), OdeError> {
        self.stats.restarts += 1;
        let t = self.t_cur;
        self.y_base.copy_from_slice(&self.y_cur);
        self.start_at_base(sys, t)
    }
}

impl Stepper for Adams {
    /// Clears the history and evaluates `f(t, y)` once (and the event functions).
    ///
    /// # Errors
    /// [`OdeError::NonFinite`] if `t`, `y` or `f(t, y)` is not finite; [`OdeError::Backend`]
    /// if `y.len() != sys.dim()`.
    fn restart<S: OdeSystem>(&mut self, sys: &S, t: f64, y: &[f64]) -> Result<(), OdeError> {
        let dim = sys.dim();
        if y.len() != dim {
            return Err(OdeError::Backend {
                t,
                what: format!("state has length {}, system dimension is {dim}", y.len()),
            });
        }
        self.opts.check_dim(dim)?;
        if !t.is_finite() || !y.iter().all(|v| v.is_finite()) {
            return Err(OdeError::NonFinite { t, h: 0.0 });
        }
        if self.started {
            self.stats.restarts += 1;
        }
        if dim != self.dim || self.phi.len() != N_PHI * dim {
            self.dim = dim;
            self.y_base = vec![0.0; dim];
            self.y_cur = vec![0.0; dim];
            self.phi = vec![0.0; N_PHI * dim];
            self.comp_corr = vec![0.0; dim];
            self.comp_pred = vec![0.0; dim];
            self.p = vec![0.0; dim];
            self.yp = vec![0.0; dim];
            self.wt = vec![0.0; dim];
            self.y_scratch = vec![0.0; dim];
            self.y_root = vec![0.0; dim];
        }
        let n_ev = sys.n_events();
        if self.g_prev.len() != n_ev {
            self.g_prev = vec![0.0; n_ev];
            self.g_next = vec![0.0; n_ev];
            self.g_end = vec![0.0; n_ev];
            self.gr_prev = vec![f64::NAN; n_ev];
            self.hits = Vec::with_capacity(n_ev);
        }
        self.started = true;
        self.y_base.copy_from_slice(y);
        self.start_at_base(sys, t)
    }

    /// One step toward `t_end`, never beyond it.
    ///
    /// After a terminal event (or an error) the stepper restarts by itself at the reported
    /// point; a change of direction also restarts. Both count in [`Stats::restarts`].
    ///
    /// # Errors
    /// [`OdeError::StepTooSmall`], [`OdeError::MaxSteps`], [`OdeError::NonFinite`];
    /// [`OdeError::Backend`] if called before [`Stepper::restart`] or with a non-finite
    /// `t_end`. After an error the stepper stands at the last accepted point.
    fn step<S: OdeSystem>(&mut self, sys: &S, t_end: f64) -> Result<Stop, OdeError> {
        if !self.started {
            return Err(OdeError::Backend {
                t: t_end,
                what: "Adams::step called before restart".into(),
            });
        }
        if !t_end.is_finite() {
            return Err(OdeError::Backend {
                t: self.t_cur,
                what: format!("t_end = {t_end} is not finite"),
            });
        }
        if sys.dim() != self.dim || sys.n_events() != self.g_prev.len() {
            return Err(OdeError::Backend {
                t: self.t_cur,
                what: "system dimensions changed without restart".into(),
            });
        }
        if self.needs_restart {
            self.restart_at_current(sys)?;
        }
        if t_end == self.t_cur {
            return Ok(Stop::Reached);
        }
        let forward = t_end > self.t_cur;
        if !self.h_unset && (self.h > 0.0) != forward {
            self.restart_at_current(sys)?;
        }
        let reached = match self.accepted_step(sys, t_end) {
            Ok(r) => r,
            Err(e) => {
                // The difference table may be half-updated: start afresh next time.
                if !matches!(e, OdeError::MaxSteps { .. }) {
                    self.needs_restart = true;
                }
                self.attempts = 0;
                return Err(e);
            }
        };
        if let Some(hit) = self.handle_events(sys) {
            return Ok(Stop::Event(hit));
        }
        Ok(if reached { Stop::Reached } else { Stop::Step })
    }

    /// Steps until `t_end` or a terminal event; `Options::max_steps` caps the attempts of
    /// this call.
    fn advance<S: OdeSystem>(&mut self, sys: &S, t_end: f64) -> Result<Stop, OdeError> {
        self.attempts = 0;
        loop {
            match self.step(sys, t_end)? {
                Stop::Step => continue,
                other => return Ok(other),
            }
        }
    }

    fn t(&self) -> f64 {
        self.t_cur
    }

    fn y(&self) -> &[f64] {
        &self.y_cur
    }

    /// INTRP on the last step, at the order of that step (Euler extrapolation right after
    /// a restart).
    fn interpolate(&self, t: f64, out: &mut [f64]) {
        if self.started {
            self.intrp(t, out);
        }
    }

    fn t_prev(&self) -> f64 {
        self.t_prev
    }

    fn event_log(&self) -> &[EventHit] {
        &self.log
    }

    fn clear_event_log(&mut self) {
        self.log.clear();
    }

    fn stats(&self) -> Stats {
        self.stats
    }

    /// The INTRP data of the last step (base point, `ψ`, `φ_1 … φ_{k+1}`).
    fn push_dense(&self, out: &mut DenseOutput) {
        let ki = self.kold + 1;
        out.push_adams(
            self.t_prev,
            self.t_base,
            self.t_base,
            ki,
            &self.y_base,
            &self.psi,
            &self.phi,
        );
    }

    fn roundoff_limit(&self) -> Option<RoundoffLimit> {
        self.roundoff
    }

    /// `f(t, y)` of the last (re)start (kept in `yp` until the first step).
    fn start_derivative(&self) -> Option<&[f64]> {
        (self.started && self.t_prev == self.t_base && self.t_cur == self.t_base)
            .then_some(&self.yp[..])
    }
}
