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
//! Arrays of coefficients are indexed from 1, as in the recurrences; slot 0 is unused.

use super::dense::{adams_intrp, DenseOutput};
use super::events::{
    crossing, extremum_candidates, locate_root, mask_width, order_samples, EVENT_SUBINTERVALS,
};
use super::{
    EventHit, OdeError, OdeSystem, Options, Roundoff, RoundoffLimit, Stats, Stepper, Stop,
};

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
    /// Event rates `dg/dt` at `t_base` (NaN when the system supplies none).
    gr_prev: Vec<f64>,
    /// Sample times inside the current step (sub-interval ends plus flagged extrema).
    sample_t: Vec<f64>,
    /// Roots found in one sub-interval: `(t, index)`.
    hits: Vec<(f64, usize)>,
    /// Restart point whose roots are masked during the first step after a restart.
    mask_t: Option<f64>,
    log: Vec<EventHit>,

    /// Factor applied to the tolerances by [`Roundoff::Raise`] (1 otherwise).
    tol_scale: f64,
    /// Round-off test record (STEP block 0).
    roundoff: Option<RoundoffLimit>,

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

/// `|γ*_i|` for `i = 0..NC`: `γ*_0 = 1`, `Σ_{j=0..i} γ*_j/(i+1−j) = 0` (S&G eq. 5.9).
fn adams_moulton_error_constants() -> [f64; NC] {
    let mut gs = [0.0; NC];
    gs[0] = 1.0;
    for i in 1..NC {
        let s: f64 = (0..i).map(|j| gs[j] / (i + 1 - j) as f64).sum();
        gs[i] = -s;
    }
    gs.map(f64::abs)
}

/// Weighted max norm `max_l |term(l)|` (the terms are already divided by the weights).
fn wnorm(dim: usize, mut term: impl FnMut(usize) -> f64) -> f64 {
    (0..dim).map(|l| term(l).abs()).fold(0.0, f64::max)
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
            gr_prev: Vec::new(),
            sample_t: Vec::new(),
            hits: Vec::new(),
            mask_t: None,
            log: Vec::new(),
            tol_scale: 1.0,
            roundoff: None,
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

    /// Error weights `(atol_l + rtol·|y_n|)·LOCAL_TOL_FRACTION` of the next step (times
    /// the factor of [`Roundoff::Raise`], if it fired).
    fn set_weights(&mut self) {
        let rtol = self.opts.rtol;
        match &self.opts.atol_vec {
            None => {
                let atol = self.opts.atol;
                for (w, y) in self.wt.iter_mut().zip(&self.y_base) {
                    *w = (atol + rtol * y.abs()) * LOCAL_TOL_FRACTION;
                }
            }
            Some(av) => {
                for ((w, y), a) in self.wt.iter_mut().zip(&self.y_base).zip(av) {
                    *w = (a + rtol * y.abs()) * LOCAL_TOL_FRACTION;
                }
            }
        }
        if self.tol_scale != 1.0 {
            let f = self.tol_scale;
            self.wt.iter_mut().for_each(|w| *w *= f);
        }
    }

    /// STEP block 0's round-off test on the current weights: `2u·‖y_n/w‖₂ > 1/2` means
    /// the tolerance is below what double precision can deliver at `y_n`. Records it and
    /// applies the [`Roundoff`] policy.
    fn check_roundoff(&mut self) -> Result<(), OdeError> {
        const U: f64 = 0.5 * EPS;
        let sum: f64 = self
            .y_base
            .iter()
            .zip(&self.wt)
            .map(|(y, w)| (y / w) * (y / w))
            .sum();
        let round = 2.0 * U * sum.sqrt();
        if round <= 0.5 {
            return Ok(());
        }
        let factor = 2.0 * round * (1.0 + 4.0 * U);
        let total = factor * self.tol_scale;
        let rtol_min = self.opts.rtol * total;
        let rec = self.roundoff.get_or_insert(RoundoffLimit {
            t_first: self.t_base,
            count: 0,
            factor: total,
            rtol_min,
        });
        rec.count += 1;
        if total > rec.factor {
            rec.factor = total;
            rec.rtol_min = rtol_min;
        }
        match self.opts.roundoff {
            Roundoff::Report => Ok(()),
            Roundoff::Raise => {
                self.tol_scale = total;
                self.set_weights();
                Ok(())
            }
            Roundoff::Fail => Err(OdeError::ToleranceBelowRoundoff {
                t: self.t_base,
                rtol: self.opts.rtol,
                rtol_min,
            }),
        }
    }

    fn col(&self, j: usize) -> std::ops::Range<usize> {
        (j - 1) * self.dim..j * self.dim
    }

    /// Clears the history and starts at `(t, y)`, which must already be in `y_base`.
    fn start_at_base<S: OdeSystem>(&mut self, sys: &S, t: f64) -> Result<(), OdeError> {
        let dim = self.dim;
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

    /// First step size after a restart (S&G STEP block 0, or `h_init`, or the fixed step
    /// divided by `2^FIXED_STARTUP_DOUBLINGS`).
    fn initial_step(&self, t_end: f64) -> f64 {
        let span = (t_end - self.t_base).abs();
        let absh = if let Some((h, _)) = self.opts.fixed {
            h * 2f64.powi(-FIXED_STARTUP_DOUBLINGS)
        } else if let Some(h0) = self.opts.h_init {
            h0
        } else {
            let dim = self.dim;
            let sum = wnorm(dim, |l| self.phi[l] / self.wt[l]);
            let mut absh = span.min(self.opts.h_max);
            if 16.0 * sum * absh * absh > 1.0 {
                absh = 0.25 / sum.sqrt();
            }
            absh
        };
        absh.min(self.opts.h_max)
            .max(4.0 * EPS * self.t_base.abs())
            .max(f64::MIN_POSITIVE)
    }

    /// STEP block 1: `ψ, α, β, σ` and the integration coefficients `g` for order `k`, step `h`.
    fn coefficients(&mut self) {
        let (k, h) = (self.k, self.h);
        if h != self.hold {
            self.ns = 0;
        }
        if self.ns <= self.kold {
            self.ns += 1;
        }
        let ns = self.ns;
        if k < ns {
            return; // constant step: the coefficients of orders ≤ k are unchanged.
        }
        self.beta[ns] = 1.0;
        self.alpha[ns] = 1.0 / ns as f64;
        let mut temp1 = h * ns as f64;
        self.sig[ns + 1] = 1.0;
        for i in ns + 1..=k {
            let temp2 = self.psi[i - 1];
            self.psi[i - 1] = temp1;
            self.beta[i] = self.beta[i - 1] * self.psi[i - 1] / temp2;
            temp1 = temp2 + h;
            self.alpha[i] = h / temp1;
            self.sig[i + 1] = i as f64 * self.alpha[i] * self.sig[i];
        }
        self.psi[k] = temp1;

        // Integration coefficients g_i (S&G eq. 5.20): v holds the "diagonal" of the
        // triangular array, w the working column.
        if ns <= 1 {
            for iq in 1..=k {
                self.v[iq] = 1.0 / (iq * (iq + 1)) as f64;
                self.w[iq] = self.v[iq];
            }
        } else {
            if k > self.kold {
                self.v[k] = 1.0 / (k * (k + 1)) as f64;
                for j in 1..ns.saturating_sub(1) {
                    let i = k - j;
                    self.v[i] -= self.alpha[j + 1] * self.v[i + 1];
                }
            }
            let temp5 = self.alpha[ns];
            for iq in 1..=k + 1 - ns {
                self.v[iq] -= temp5 * self.v[iq + 1];
                self.w[iq] = self.v[iq];
            }
            self.g[ns + 1] = self.w[1];
        }
        for i in ns + 2..=k + 1 {
            let temp6 = self.alpha[i - 1];
            for iq in 1..=k + 2 - i {
                self.w[iq] -= temp6 * self.w[iq + 1];
            }
            self.g[i] = self.w[1];
        }
    }

    /// STEP block 2, first half: `φ → φ*`, predicted differences and `p`.
    fn predict(&mut self) {
        let (k, dim, h) = (self.k, self.dim, self.h);
        for i in self.ns + 1..=k {
            let b = self.beta[i];
            let c = self.col(i);
            self.phi[c].iter_mut().for_each(|v| *v *= b);
        }
        let (c1, c2) = (self.col(k + 1), self.col(k + 2));
        self.phi.copy_within(c1.clone(), c2.start);
        self.phi[c1].iter_mut().for_each(|v| *v = 0.0);
        self.p.iter_mut().for_each(|v| *v = 0.0);
        for i in (1..=k).rev() {
            let gi = self.g[i];
            let (lo, hi) = self.phi.split_at_mut(i * dim);
            let phi_i = &mut lo[(i - 1) * dim..];
            let phi_ip1 = &hi[..dim];
            for l in 0..dim {
                self.p[l] += gi * phi_i[l];
                phi_i[l] += phi_ip1[l];
            }
        }
        for l in 0..dim {
            let tau = h * self.p[l] - self.comp_corr[l];
            self.p[l] = self.y_base[l] + tau;
            self.comp_pred[l] = (self.p[l] - self.y_base[l]) - tau;
        }
    }

    /// STEP block 2, second half: error estimates at orders `k−2, k−1, k` (with `yp` the
    /// derivative at the prediction).
    fn estimate(&self) -> Estimate {
        let (k, dim) = (self.k, self.dim);
        let absh = self.h.abs();
        let (mut erkm2, mut erkm1, mut erk) = (0.0f64, 0.0f64, 0.0f64);
        let phi1 = &self.phi[self.col(1)];
        for (l, (&yp, &ph1)) in self.yp.iter().zip(phi1).enumerate() {
            let inv = 1.0 / self.wt[l];
            let d = yp - ph1;
            if k >= 3 {
                erkm2 = erkm2.max(((self.phi[(k - 2) * dim + l] + d) * inv).abs());
            }
            if k >= 2 {
                erkm1 = erkm1.max(((self.phi[(k - 1) * dim + l] + d) * inv).abs());
            }
            erk = erk.max((d * inv).abs());
        }
        if k >= 3 {
            erkm2 *= absh * self.sig[k - 1] * self.gamma_star[k - 2];
        }
        if k >= 2 {
            erkm1 *= absh * self.sig[k] * self.gamma_star[k - 1];
        }
        let temp5 = absh * erk;
        let err = temp5 * (self.g[k] - self.g[k + 1]);
        let erk = temp5 * self.sig[k + 1] * self.gamma_star[k];
        let mut knew = k;
        if k >= 3 {
            if erkm1.max(erkm2) <= erk {
                knew = k - 1;
            }
        } else if k == 2 && erkm1 <= 0.5 * erk {
            knew = 1;
        }
        Estimate {
            err,
            erk,
            erkm1,
            knew,
        }
    }

    /// STEP block 3: undo the prediction, shrink the step, lower the order after
    /// repeated failures.
    fn reject(&mut self, est: &Estimate, fails: usize) -> Result<(), OdeError> {
        let (k, dim) = (self.k, self.dim);
        self.phase1 = false;
        for i in 1..=k {
            let inv = 1.0 / self.beta[i];
            let (lo, hi) = self.phi.split_at_mut(i * dim);
            let phi_i = &mut lo[(i - 1) * dim..];
            for (a, b) in phi_i.iter_mut().zip(&hi[..dim]) {
                *a = inv * (*a - *b);
            }
        }
        // φ_{k+1} was saved in column k+2 by the prediction.
        let (c1, c2) = (self.col(k + 1), self.col(k + 2));
        self.phi.copy_within(c2, c1.start);
        for i in 2..=k {
            self.psi[i - 1] = self.psi[i] - self.h;
        }
        let mut factor = 0.5;
        let mut knew = est.knew;
        if fails >= 3 {
            knew = 1;
            if fails > 3 && 0.5 < 0.25 * est.erk {
                factor = (0.5 / est.erk).sqrt();
            }
        }
        self.h *= factor;
        self.k = knew;
        self.ns = 0;
        if self.h.is_nan() || self.h == 0.0 || self.h.abs() < 4.0 * EPS * self.t_base.abs() {
            return Err(OdeError::StepTooSmall {
                t: self.t_base,
                h: self.h,
            });
        }
        Ok(())
    }

    /// STEP block 4, first half: correct, evaluate, update the differences. `p` becomes the
    /// new state and `yp` its derivative.
    fn correct_and_evaluate<S: OdeSystem>(&mut self, sys: &S, t_new: f64) -> Result<(), OdeError> {
        let (k, dim) = (self.k, self.dim);
        let temp1 = self.h * self.g[k + 1];
        for l in 0..dim {
            let rho = temp1 * (self.yp[l] - self.phi[l]) - self.comp_pred[l];
            let y = self.p[l] + rho;
            self.comp_corr[l] = (y - self.p[l]) - rho;
            self.p[l] = y;
        }
        sys.rhs(t_new, &self.p, &mut self.yp);
        self.stats.rhs_evals += 1;
        if !self.yp.iter().all(|v| v.is_finite()) {
            return Err(OdeError::NonFinite {
                t: t_new,
                h: self.h,
            });
        }
        let (kp1, kp2) = ((k) * dim, (k + 1) * dim);
        for l in 0..dim {
            self.phi[kp1 + l] = self.yp[l] - self.phi[l];
            self.phi[kp2 + l] = self.phi[kp1 + l] - self.phi[kp2 + l];
        }
        for i in 1..=k {
            let base = (i - 1) * dim;
            for l in 0..dim {
                self.phi[base + l] += self.phi[kp1 + l];
            }
        }
        Ok(())
    }

    /// STEP block 4, second half: order and step size for the next step.
    fn select_order_and_step(&mut self, est: &Estimate) {
        let k = self.k;
        let absh = self.h.abs();
        if let Some((h_fixed, k_fixed)) = self.opts.fixed {
            if k < k_fixed {
                self.k = k + 1;
            }
            self.h = self.h.signum() * (FIXED_STEP_GROWTH * absh).min(h_fixed);
            return;
        }
        let dim = self.dim;
        let mut erk = est.erk;
        if est.knew + 1 == k || k == self.k_max {
            self.phase1 = false;
        }
        enum Choice {
            Raise,
            Lower,
            Keep,
        }
        let mut erkp1 = 0.0;
        let choice = if self.phase1 {
            Choice::Raise
        } else if est.knew + 1 == k {
            Choice::Lower
        } else if k + 1 > self.ns {
            Choice::Keep
        } else {
            erkp1 = absh
                * self.gamma_star[k + 1]
                * wnorm(dim, |l| self.phi[(k + 1) * dim + l] / self.wt[l]);
            if k == 1 {
                if erkp1 < 0.5 * erk && k < self.k_max {
                    Choice::Raise
                } else {
                    Choice::Keep
                }
            } else if est.erkm1 <= erk.min(erkp1) {
                Choice::Lower
            } else if erkp1 >= erk || k == self.k_max {
                Choice::Keep
            } else {
                Choice::Raise
            }
        };
        match choice {
            Choice::Raise => {
                self.k = k + 1;
                erk = erkp1;
            }
            Choice::Lower => {
                self.k = k - 1;
                erk = est.erkm1;
            }
            Choice::Keep => {}
        }
        let k = self.k;
        let mut hnew = 2.0 * self.h;
        if !self.phase1 && 0.5 < erk * 2f64.powi(k as i32 + 1) {
            hnew = self.h;
            if 0.5 < erk {
                let r = (0.5 / erk).powf(1.0 / (k + 1) as f64);
                hnew =
                    self.h.signum() * (absh * r.clamp(0.5, 0.9)).max(4.0 * EPS * self.t_base.abs());
            }
        }
        self.h = hnew;
    }

    /// Dense output on the last step (S&G INTRP) into `out`.
    fn intrp(&self, t: f64, out: &mut [f64]) {
        adams_intrp(
            self.dim,
            self.t_base,
            &self.y_base,
            &self.psi,
            &self.phi,
            self.kold + 1,
            t,
            out,
        );
    }

    /// Event detection on the step just accepted, `[t_prev, t_base]`: the event functions
    /// are sampled at `EVENT_SUBINTERVALS − 1` interior points of the interpolant and at the
    /// end; every bracketed root is located on the interpolant and roots are handled in `t`
    /// order. Non-terminal roots go to the log; the first terminal root is returned with the
    /// stepper positioned there.
    fn handle_events<S: OdeSystem>(&mut self, sys: &S) -> Option<EventHit> {
        let n_ev = self.g_prev.len();
        if n_ev == 0 {
            return None;
        }
        let (t0, t1) = (self.t_prev, self.t_base);
        let hstep = t1 - t0;
        let mask = self.mask_t.take().map(|tm| (tm, mask_width(tm, hstep)));
        let mut sample = std::mem::take(&mut self.y_scratch);
        let mut y_root = std::mem::take(&mut self.y_root);
        let mut ta = t0;
        let mut found = None;
        self.flag_extrema(sys, &mut sample);
        let n_samples = self.sample_t.len();
        'sub: for s in 0..n_samples {
            let tb = self.sample_t[s];
            if s + 1 == n_samples {
                sample.copy_from_slice(&self.y_base);
            } else {
                self.intrp(tb, &mut sample);
            }
            for i in 0..n_ev {
                self.g_next[i] = sys.event(i, tb, &sample);
            }
            self.hits.clear();
            for i in 0..n_ev {
                let (ga, gb) = (self.g_prev[i], self.g_next[i]);
                if !crossing(sys.event_spec(i).direction, ga, gb) {
                    continue;
                }
                let this = &*self;
                let g_on_interpolant = |t: f64| {
                    this.intrp(t, &mut y_root);
                    Ok::<f64, std::convert::Infallible>(sys.event(i, t, &y_root))
                };
                let Ok(tr) = locate_root(g_on_interpolant, ta, ga, tb, gb);
                if let Some((tm, width)) = mask {
                    if (tr - tm).abs() <= width {
                        continue;
                    }
                }
                self.hits.push((tr, i));
            }
            let forward = hstep >= 0.0;
            self.hits.sort_by(|a, b| {
                if forward {
                    a.0.total_cmp(&b.0)
                } else {
                    b.0.total_cmp(&a.0)
                }
            });
            for n in 0..self.hits.len() {
                let (tr, i) = self.hits[n];
                self.stats.events_located += 1;
                if tr == t1 {
                    y_root.copy_from_slice(&self.y_base);
                } else {
                    self.intrp(tr, &mut y_root);
                }
                let hit = EventHit {
                    index: i,
                    t: tr,
                    y: y_root.clone(),
                };
                if sys.event_spec(i).terminal {
                    self.t_cur = tr;
                    self.y_cur.copy_from_slice(&y_root);
                    self.needs_restart = true;
                    found = Some(hit);
                    break 'sub;
                }
                self.log.push(hit);
            }
            std::mem::swap(&mut self.g_prev, &mut self.g_next);
            ta = tb;
        }
        self.y_scratch = sample;
        self.y_root = y_root;
        found
    }

    /// Fills `sample_t` with the sub-interval ends of the last step, plus the interior
    /// extrema of event functions whose cubic Hermite model (values and rates at both step
    /// ends) says they may touch or cross zero between two samples of equal sign. Also
    /// advances `gr_prev` to the step end.
    fn flag_extrema<S: OdeSystem>(&mut self, sys: &S, buf: &mut [f64]) {
        let (t0, t1) = (self.t_prev, self.t_base);
        let h = t1 - t0;
        self.sample_t.clear();
        for s in 1..=EVENT_SUBINTERVALS {
            self.sample_t.push(if s == EVENT_SUBINTERVALS {
                t1
            } else {
                t0 + h * (s as f64 / EVENT_SUBINTERVALS as f64)
            });
        }
        for i in 0..self.g_prev.len() {
            let gr1 = sys
                .event_rate(i, t1, &self.y_base, &self.yp)
                .unwrap_or(f64::NAN);
            let (g0, m0) = (self.g_prev[i], self.gr_prev[i] * h);
            self.gr_prev[i] = gr1;
            if !(m0.is_finite() && gr1.is_finite()) {
                continue;
            }
            let g1 = sys.event(i, t1, &self.y_base);
            let m1 = gr1 * h;
            for sx in extremum_candidates(g0, m0, g1, m1).into_iter().flatten() {
                let te = t0 + sx * h;
                self.intrp(te, buf);
                let ge = sys.event(i, te, buf);
                if ge * g0 <= 0.0 || ge * g1 <= 0.0 {
                    self.sample_t.push(te);
                }
            }
        }
        order_samples(&mut self.sample_t, h >= 0.0);
    }

    /// One accepted step toward `t_end` (with as many rejected attempts as needed).
    /// Returns whether the step landed on `t_end`.
    fn accepted_step<S: OdeSystem>(&mut self, sys: &S, t_end: f64) -> Result<bool, OdeError> {
        let dir = if t_end > self.t_base { 1.0 } else { -1.0 };
        if self.h_unset {
            self.set_weights();
            self.h = dir * self.initial_step(t_end);
            self.h_unset = false;
        }
        self.set_weights();
        if self.opts.fixed.is_none() {
            self.check_roundoff()?;
        }
        let stretch = if self.opts.fixed.is_some() {
            1.0
        } else {
            LAST_STEP_STRETCH
        };
        let mut fails = 0;
        loop {
            self.attempts += 1;
            if self.attempts > self.opts.max_steps {
                return Err(OdeError::MaxSteps {
                    t: self.t_base,
                    h: self.h,
                    max_steps: self.opts.max_steps,
                });
            }
            let planned = self.h.abs().min(self.opts.h_max);
            let remaining = (t_end - self.t_base).abs();
            let last = remaining <= planned * stretch;
            self.h = if last {
                t_end - self.t_base
            } else {
                dir * planned
            };
            let t_new = if last { t_end } else { self.t_base + self.h };

            self.coefficients();
            self.predict();
            sys.rhs(t_new, &self.p, &mut self.yp);
            self.stats.rhs_evals += 1;
            if !self.yp.iter().all(|v| v.is_finite()) {
                return Err(OdeError::NonFinite {
                    t: t_new,
                    h: self.h,
                });
            }
            let est = self.estimate();
            if self.opts.fixed.is_none() && (est.err.is_nan() || est.err > 1.0) {
                fails += 1;
                self.stats.rejected_steps += 1;
                self.reject(&est, fails)?;
                continue;
            }

            // Accepted.
            self.kold = self.k;
            self.hold = self.h;
            self.correct_and_evaluate(sys, t_new)?;
            self.t_prev = self.t_base;
            self.t_base = t_new;
            std::mem::swap(&mut self.y_base, &mut self.p);
            self.t_cur = t_new;
            self.y_cur.copy_from_slice(&self.y_base);
            self.stats.accepted_steps += 1;
            self.stats.max_order_used = self.stats.max_order_used.max(self.kold);
            self.select_order_and_step(&est);
            if last && self.opts.fixed.is_none() {
                // Resume after a shortened last step with the step size planned before it.
                self.h = dir * self.h.abs().max(planned);
            }
            return Ok(last);
        }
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
}
