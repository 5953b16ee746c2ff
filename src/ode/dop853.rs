//! `ode_solvers`' DOP853 behind the [`Stepper`] interface, as an independent cross-check.
//!
//! Two defects of `ode_solvers` 0.6.2 are worked around (see `STYLE.md`):
//!
//! - its DOP853 tableau has `c_12 = 0` instead of 1, so stage 12 is evaluated at `x`
//!   instead of `x + h`: the adapter hands it the *autonomised* system `(y, t)' = (f(t, y), 1)`
//!   and evaluates `f` at the carried `t`, which the stage weights advance correctly;
//! - its default dense output returns a wrong end point: the adapter uses
//!   `OutputType::Sparse` (one output per accepted step).
//!
//! The weighted RMS error norm of `ode_solvers` then runs over `n + 1` components, one of
//! which (the carried `t`) has zero error; the tolerances are scaled by `√(n/(n+1))` so the
//! norm is that of the `n` real components.

use std::cell::RefCell;

use nalgebra::DVector;
use ode_solvers::dop_shared::{IntegrationError, OutputType, System};

use super::dense::{hermite, DenseOutput};
use super::events::{crossing, locate_root, mask_width, EVENT_SUBINTERVALS};
use super::{EventHit, OdeError, OdeSystem, Options, Stats, Stepper, Stop};

/// Order of DOP853, reported as `Stats::max_order_used`.
const ORDER: usize = 8;

/// What the autonomised system records while `ode_solvers` runs.
struct Recorder {
    rhs_evals: usize,
    /// First `t` with a non-finite derivative.
    non_finite: Option<f64>,
    /// Derivative at every accepted point, `n` values each (main runs only).
    f_out: Vec<f64>,
    /// Event values at the last accepted point (main runs only).
    g_last: Vec<f64>,
    /// Watched-function values ([`OdeSystem::n_watched`]) at the last accepted point (main
    /// runs only).
    w_last: Vec<f64>,
    /// Accepted steps of this run, and the cap after which `solout` ends it early.
    accepted: usize,
    lookahead: Option<usize>,
    /// Unscaled state (vector `atol` only).
    y_tmp: Vec<f64>,
}

/// `(y, t)' = (f(t, y), 1)`, counting evaluations; in a main run `solout` records the
/// derivative at each accepted point and stops at the first terminal sign change.
struct Autonomised<'a, S> {
    sys: &'a S,
    n: usize,
    rec: &'a RefCell<Recorder>,
    main_run: bool,
    /// Vector `atol`: `ode_solvers` integrates `z_l = y_l / atol_l` with unit `atol`, so
    /// its scalar-`atol` norm is the per-component one of `y`.
    inv_atol: Option<&'a [f64]>,
}

impl<S: OdeSystem> System<f64, DVector<f64>> for Autonomised<'_, S> {
    fn system(&self, _x: f64, z: &DVector<f64>, dz: &mut DVector<f64>) {
        let n = self.n;
        let t = z[n];
        let mut r = self.rec.borrow_mut();
        match self.inv_atol {
            None => self
                .sys
                .rhs(t, &z.as_slice()[..n], &mut dz.as_mut_slice()[..n]),
            Some(c) => {
                let mut y = std::mem::take(&mut r.y_tmp);
                for l in 0..n {
                    y[l] = z[l] / c[l];
                }
                self.sys.rhs(t, &y, &mut dz.as_mut_slice()[..n]);
                for l in 0..n {
                    dz[l] *= c[l];
                }
                r.y_tmp = y;
            }
        }
        dz[n] = 1.0;
        r.rhs_evals += 1;
        if r.non_finite.is_none() && !dz.iter().all(|v| v.is_finite()) {
            r.non_finite = Some(t);
        }
    }

    fn solout(&mut self, x: f64, z: &DVector<f64>, dz: &DVector<f64>) -> bool {
        let mut r = self.rec.borrow_mut();
        if r.non_finite.is_some() {
            return true;
        }
        if !self.main_run {
            return false;
        }
        let n = self.n;
        let mut y = std::mem::take(&mut r.y_tmp);
        match self.inv_atol {
            None => {
                r.f_out.extend_from_slice(&dz.as_slice()[..n]);
                y.copy_from_slice(&z.as_slice()[..n]);
            }
            Some(c) => {
                for l in 0..n {
                    r.f_out.push(dz[l] / c[l]);
                    y[l] = z[l] / c[l];
                }
            }
        }
        let mut stop = false;
        for i in 0..r.g_last.len() {
            let g = self.sys.event(i, x, &y);
            let spec = self.sys.event_spec(i);
            if spec.terminal && crossing(spec.direction, r.g_last[i], g) {
                stop = true;
            }
            r.g_last[i] = g;
        }
        // A watched function changed sign: the driver will handle a root in this step;
        // steps beyond it would be computed in vain.
        for i in 0..r.w_last.len() {
            let g = self.sys.watched(i, x, &y);
            if crossing(self.sys.watched_direction(i), r.w_last[i], g) {
                stop = true;
            }
            r.w_last[i] = g;
        }
        r.y_tmp = y;
        r.accepted += 1;
        if r.lookahead.is_some_and(|m| r.accepted >= m) {
            stop = true;
        }
        stop
    }
}

/// DOP853 (Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., §II.10) from `ode_solvers`
/// with events, restart and work counts.
///
/// - A call that needs new steps runs `ode_solvers` from the current point toward `t_end`
///   (stopping early at the first sign change of a terminal event function or of a
///   watched function ([`OdeSystem::n_watched`]) between accepted points) and buffers its accepted points; [`Stepper::step`] then hands them
///   out one at a time. `Options::max_steps` caps the steps of one such run. Calling with a
///   different `t_end` discards the buffered steps and runs again from the current point.
/// - Events are sampled at the step ends and, on a cubic Hermite interpolant, at interior
///   points; when a sign change appears anywhere in a step, the interior samples are
///   recomputed exactly and each bracketed root is located by Illinois iteration, every
///   evaluation re-integrating from the start of the step (so roots are accurate to the
///   integration tolerance and `≈ 4 eps·|t|` in `t`).
/// - [`Stepper::interpolate`] is the cubic Hermite interpolant of the last step (order 3,
///   *not* the method's order: `ode_solvers` keeps its 7th-order dense output private and
///   the trait gives `interpolate` no access to the right-hand side to re-integrate).
/// - `Stats::rhs_evals` counts every evaluation, root location included; accepted and
///   rejected steps are those of the main runs. `Options::max_order` and `fixed` are ignored.
///
/// # Example
/// ```
/// use smartdust::ode::{Dop853, OdeSystem, Options, Stepper, Stop};
/// struct Cos;
/// impl OdeSystem for Cos {
///     fn dim(&self) -> usize { 1 }
///     fn rhs(&self, t: f64, _y: &[f64], dy: &mut [f64]) { dy[0] = t.cos(); }
/// }
/// let mut s = Dop853::new(Options::with_tol(1e-12)).unwrap();
/// s.restart(&Cos, 0.0, &[0.0]).unwrap();
/// assert_eq!(s.advance(&Cos, 10.0).unwrap(), Stop::Reached);
/// assert!((s.y()[0] - 10f64.sin()).abs() < 1e-10);
/// ```
#[derive(Debug, Clone)]
pub struct Dop853 {
    opts: Options,
    dim: usize,
    started: bool,
    needs_restart: bool,

    /// Reported point.
    t_cur: f64,
    y_cur: Vec<f64>,
    /// Last step `[t_prev, t_base]` with states and derivatives at both ends.
    t_prev: f64,
    y_prev: Vec<f64>,
    f_prev: Vec<f64>,
    t_base: f64,
    y_base: Vec<f64>,
    f_base: Vec<f64>,

    /// Accepted points computed ahead: times, states and derivatives (flattened).
    buf_t: Vec<f64>,
    buf_y: Vec<f64>,
    buf_f: Vec<f64>,
    buf_next: usize,
    /// `t_end` of the run that filled the buffer, and whether that run reached it.
    buf_t_end: f64,
    buf_reaches_end: bool,
    /// Size of the last accepted step (0 after a restart: automatic initial step).
    h_last: f64,

    g_prev: Vec<f64>,
    /// Event values at the `EVENT_SUBINTERVALS + 1` sample points of a step.
    g_samples: Vec<f64>,
    hits: Vec<(f64, usize)>,
    mask_t: Option<f64>,
    log: Vec<EventHit>,
    scratch: Vec<f64>,
    /// `1/atol_l` for a vector `atol` (see [`Autonomised`]).
    inv_atol: Option<Vec<f64>>,
    /// Cap on the accepted steps of one main run (see [`Stepper::limit_lookahead`]).
    lookahead: Option<usize>,
    stats: Stats,
}

impl Dop853 {
    /// Creates a DOP853 stepper; call [`Stepper::restart`] before stepping.
    ///
    /// # Errors
    /// [`OdeError::BadOption`] naming the field and its bound (see [`Options::validate`]).
    pub fn new(opts: Options) -> Result<Self, OdeError> {
        opts.validate()?;
        Ok(Self {
            opts,
            dim: 0,
            started: false,
            needs_restart: false,
            t_cur: 0.0,
            y_cur: Vec::new(),
            t_prev: 0.0,
            y_prev: Vec::new(),
            f_prev: Vec::new(),
            t_base: 0.0,
            y_base: Vec::new(),
            f_base: Vec::new(),
            buf_t: Vec::new(),
            buf_y: Vec::new(),
            buf_f: Vec::new(),
            buf_next: 0,
            buf_t_end: f64::NAN,
            buf_reaches_end: false,
            h_last: 0.0,
            g_prev: Vec::new(),
            g_samples: Vec::new(),
            hits: Vec::new(),
            mask_t: None,
            log: Vec::new(),
            scratch: Vec::new(),
            inv_atol: None,
            lookahead: None,
            stats: Stats::default(),
        })
    }

    /// Tolerances for the autonomised system (see the module docs).
    fn scaled_tols(&self) -> (f64, f64) {
        let n = self.dim.max(1) as f64;
        let s = (n / (n + 1.0)).sqrt();
        let atol = match (&self.inv_atol, &self.opts.atol_vec) {
            (Some(_), _) => 1.0,
            (None, Some(v)) => v.first().copied().unwrap_or(self.opts.atol),
            (None, None) => self.opts.atol,
        };
        (self.opts.rtol * s, atol * s)
    }

    /// The state `y` from `ode_solvers`' (possibly scaled) `z`.
    fn unscale(&self, z: &[f64], y: &mut [f64]) {
        match &self.inv_atol {
            None => y.copy_from_slice(&z[..self.dim]),
            Some(c) => {
                for l in 0..self.dim {
                    y[l] = z[l] / c[l];
                }
            }
        }
    }

    fn backend_error(e: IntegrationError, max_steps: usize) -> OdeError {
        match e {
            IntegrationError::MaxNumStepReached { x, .. } => OdeError::MaxSteps {
                t: x,
                h: f64::NAN,
                max_steps,
            },
            IntegrationError::StepSizeUnderflow { x } => OdeError::StepTooSmall {
                t: x,
                h: 10.0 * f64::EPSILON * x.abs(),
            },
            IntegrationError::StiffnessDetected { x } => OdeError::Backend {
                t: x,
                what: "ode_solvers reports stiffness".into(),
            },
        }
    }

    /// Runs `ode_solvers` from `(t0, y0)` to `t1`; returns the state at the last accepted
    /// point in `z_out` and the recorder.
    #[allow(clippy::too_many_arguments)]
    fn run<S: OdeSystem>(
        &mut self,
        sys: &S,
        t0: f64,
        y0: &[f64],
        t1: f64,
        h0: f64,
        n_max: usize,
        main_run: bool,
    ) -> Result<
        (
            ode_solvers::dop_shared::SolverResult<f64, DVector<f64>>,
            Recorder,
        ),
        OdeError,
    > {
        let n = self.dim;
        let rec = RefCell::new(Recorder {
            rhs_evals: 0,
            non_finite: None,
            f_out: Vec::new(),
            g_last: if main_run {
                self.g_prev.clone()
            } else {
                Vec::new()
            },
            w_last: if main_run {
                (0..sys.n_watched())
                    .map(|i| sys.watched(i, t0, y0))
                    .collect()
            } else {
                Vec::new()
            },
            accepted: 0,
            lookahead: if main_run { self.lookahead } else { None },
            y_tmp: vec![0.0; n],
        });
        let auto = Autonomised {
            sys,
            n,
            rec: &rec,
            main_run,
            inv_atol: self.inv_atol.as_deref(),
        };
        let mut z0 = DVector::zeros(n + 1);
        match &self.inv_atol {
            None => z0.as_mut_slice()[..n].copy_from_slice(y0),
            Some(c) => {
                for l in 0..n {
                    z0[l] = y0[l] * c[l];
                }
            }
        }
        z0[n] = t0;
        let span = t1 - t0;
        let h_max = self.opts.h_max.min(span.abs());
        let (rtol, atol) = self.scaled_tols();
        let mut solver = ode_solvers::Dop853::from_param(
            auto,
            t0,
            t1,
            0.0,
            z0,
            rtol,
            atol,
            0.9,
            0.0,
            0.333,
            6.0,
            h_max,
            h0.abs().min(h_max).copysign(span),
            u32::try_from(n_max).unwrap_or(u32::MAX),
            u32::MAX, // no stiffness detection: this is a non-stiff cross-check
            OutputType::Sparse,
        );
        let res = solver.integrate();
        let out: ode_solvers::dop_shared::SolverResult<f64, DVector<f64>> = solver.into();
        let rec = rec.into_inner();
        self.stats.rhs_evals += rec.rhs_evals;
        if let Some(t) = rec.non_finite {
            return Err(OdeError::NonFinite { t, h: f64::NAN });
        }
        match res {
            Ok(st) => {
                if main_run {
                    self.stats.accepted_steps += st.accepted_steps as usize;
                    self.stats.rejected_steps += st.rejected_steps as usize;
                }
                Ok((out, rec))
            }
            Err(e) => Err(Self::backend_error(e, n_max)),
        }
    }

    /// The state at `t` by re-integrating from the start of the last step.
    fn reintegrate<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: f64,
        out: &mut [f64],
    ) -> Result<(), OdeError> {
        if t == self.t_base {
            out.copy_from_slice(&self.y_base);
            return Ok(());
        }
        if t == self.t_prev {
            out.copy_from_slice(&self.y_prev);
            return Ok(());
        }
        let y0 = std::mem::take(&mut self.y_prev);
        let r = self.run(
            sys,
            self.t_prev,
            &y0,
            t,
            t - self.t_prev,
            self.opts.max_steps,
            false,
        );
        self.y_prev = y0;
        let (res, _) = r?;
        let (_, ys) = res.get();
        let z = ys.last().ok_or_else(|| OdeError::Backend {
            t,
            what: "ode_solvers returned no point".into(),
        })?;
        self.unscale(z.as_slice(), out);
        Ok(())
    }

    /// Fills the buffer with the accepted points of one run toward `t_end`.
    fn fill_buffer<S: OdeSystem>(&mut self, sys: &S, t_end: f64) -> Result<(), OdeError> {
        let n = self.dim;
        let h0 = if self.h_last != 0.0 {
            self.h_last
        } else {
            self.opts.h_init.unwrap_or(0.0)
        };
        let y0 = std::mem::take(&mut self.y_cur);
        let r = self.run(sys, self.t_cur, &y0, t_end, h0, self.opts.max_steps, true);
        self.y_cur = y0;
        let (res, rec) = r?;
        let (ts, ys) = res.get();
        let m = ts.len().saturating_sub(1);
        if rec.f_out.len() != m * n {
            return Err(OdeError::Backend {
                t: self.t_cur,
                what: "ode_solvers output and recorded derivatives disagree".into(),
            });
        }
        self.buf_t.clear();
        self.buf_y.clear();
        self.buf_t.extend_from_slice(&ts[1..]);
        self.buf_y.resize((ts.len() - 1) * n, 0.0);
        let mut buf_y = std::mem::take(&mut self.buf_y);
        for (j, z) in ys[1..].iter().enumerate() {
            self.unscale(z.as_slice(), &mut buf_y[j * n..(j + 1) * n]);
        }
        self.buf_y = buf_y;
        self.buf_f = rec.f_out;
        self.buf_next = 0;
        self.buf_t_end = t_end;
        let last = self.buf_t.last().copied().unwrap_or(self.t_cur);
        let tol = 64.0 * f64::EPSILON * t_end.abs().max((t_end - self.t_cur).abs());
        self.buf_reaches_end = (last - t_end).abs() <= tol;
        if self.buf_reaches_end {
            if let Some(l) = self.buf_t.last_mut() {
                *l = t_end;
            }
        }
        Ok(())
    }

    /// Cubic Hermite interpolant of the last step.
    fn hermite(&self, t: f64, out: &mut [f64]) {
        hermite(
            self.t_prev,
            &self.y_prev,
            &self.f_prev,
            self.t_base,
            &self.y_base,
            &self.f_base,
            t,
            &mut out[..self.dim],
        );
    }

    fn sample_time(&self, s: usize) -> f64 {
        match s {
            0 => self.t_prev,
            _ if s == EVENT_SUBINTERVALS => self.t_base,
            _ => self.t_prev + (self.t_base - self.t_prev) * (s as f64 / EVENT_SUBINTERVALS as f64),
        }
    }

    /// Events on the last step (see the type docs); returns the first terminal root.
    fn handle_events<S: OdeSystem>(&mut self, sys: &S) -> Result<Option<EventHit>, OdeError> {
        let n_ev = self.g_prev.len();
        if n_ev == 0 {
            return Ok(None);
        }
        let ns = EVENT_SUBINTERVALS;
        let hstep = self.t_base - self.t_prev;
        let mask = self.mask_t.take().map(|tm| (tm, mask_width(tm, hstep)));
        let mut y = std::mem::take(&mut self.scratch);
        // Samples: exact at the ends, Hermite inside.
        for s in 0..=ns {
            let t = self.sample_time(s);
            match s {
                0 => {
                    self.g_samples[..n_ev].copy_from_slice(&self.g_prev);
                    continue;
                }
                _ if s == ns => y.copy_from_slice(&self.y_base),
                _ => self.hermite(t, &mut y),
            }
            for i in 0..n_ev {
                self.g_samples[s * n_ev + i] = sys.event(i, t, &y);
            }
        }
        let any_change = (0..n_ev).any(|i| {
            (0..ns).any(|s| {
                crossing(
                    super::Direction::Either,
                    self.g_samples[s * n_ev + i],
                    self.g_samples[(s + 1) * n_ev + i],
                )
            })
        });
        let mut found = None;
        if any_change {
            // Exact interior samples.
            for s in 1..ns {
                let t = self.sample_time(s);
                if let Err(e) = self.reintegrate(sys, t, &mut y) {
                    self.scratch = y;
                    return Err(e);
                }
                for i in 0..n_ev {
                    self.g_samples[s * n_ev + i] = sys.event(i, t, &y);
                }
            }
            'sub: for s in 0..ns {
                let (ta, tb) = (self.sample_time(s), self.sample_time(s + 1));
                self.hits.clear();
                for i in 0..n_ev {
                    let (ga, gb) = (
                        self.g_samples[s * n_ev + i],
                        self.g_samples[(s + 1) * n_ev + i],
                    );
                    if !crossing(sys.event_spec(i).direction, ga, gb) {
                        continue;
                    }
                    let mut yr = std::mem::take(&mut y);
                    let r = locate_root(
                        |t| {
                            self.reintegrate(sys, t, &mut yr)?;
                            Ok(sys.event(i, t, &yr))
                        },
                        ta,
                        ga,
                        tb,
                        gb,
                    );
                    y = yr;
                    let tr = match r {
                        Ok(tr) => tr,
                        Err(e) => {
                            self.scratch = y;
                            return Err(e);
                        }
                    };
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
                for k in 0..self.hits.len() {
                    let (tr, i) = self.hits[k];
                    self.stats.events_located += 1;
                    if let Err(e) = self.reintegrate(sys, tr, &mut y) {
                        self.scratch = y;
                        return Err(e);
                    }
                    let hit = EventHit {
                        index: i,
                        t: tr,
                        y: y.clone(),
                    };
                    if sys.event_spec(i).terminal {
                        self.t_cur = tr;
                        self.y_cur.copy_from_slice(&y);
                        self.needs_restart = true;
                        found = Some(hit);
                        break 'sub;
                    }
                    self.log.push(hit);
                }
            }
        }
        self.g_prev
            .copy_from_slice(&self.g_samples[ns * n_ev..(ns + 1) * n_ev]);
        self.scratch = y;
        Ok(found)
    }

    fn start<S: OdeSystem>(&mut self, sys: &S, t: f64) -> Result<(), OdeError> {
        self.t_cur = t;
        self.t_prev = t;
        self.t_base = t;
        self.y_base.copy_from_slice(&self.y_cur);
        self.y_prev.copy_from_slice(&self.y_cur);
        sys.rhs(t, &self.y_cur, &mut self.f_base);
        self.stats.rhs_evals += 1;
        if !self.f_base.iter().all(|v| v.is_finite()) {
            self.needs_restart = true;
            return Err(OdeError::NonFinite { t, h: f64::NAN });
        }
        self.f_prev.copy_from_slice(&self.f_base);
        self.buf_t.clear();
        self.buf_next = 0;
        self.buf_t_end = f64::NAN;
        self.h_last = 0.0;
        for i in 0..self.g_prev.len() {
            self.g_prev[i] = sys.event(i, t, &self.y_cur);
        }
        self.mask_t = Some(t);
        self.needs_restart = false;
        self.stats.max_order_used = ORDER;
        Ok(())
    }
}

impl Stepper for Dop853 {
    /// Discards buffered steps and starts at `(t, y)` (one evaluation of `f` for the
    /// interpolant, plus the event functions).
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
        // Equal entries are the scalar tolerance: keep the scalar path, bit for bit.
        self.inv_atol = self
            .opts
            .atol_vec
            .as_ref()
            .filter(|v| v.iter().any(|a| *a != v[0]))
            .map(|v| v.iter().map(|a| 1.0 / a).collect());
        if !t.is_finite() || !y.iter().all(|v| v.is_finite()) {
            return Err(OdeError::NonFinite { t, h: f64::NAN });
        }
        if self.started {
            self.stats.restarts += 1;
        }
        if dim != self.dim || self.y_cur.len() != dim {
            self.dim = dim;
            for v in [
                &mut self.y_cur,
                &mut self.y_prev,
                &mut self.f_prev,
                &mut self.y_base,
                &mut self.f_base,
                &mut self.scratch,
            ] {
                *v = vec![0.0; dim];
            }
        }
        let n_ev = sys.n_events();
        self.g_prev = vec![0.0; n_ev];
        self.g_samples = vec![0.0; (EVENT_SUBINTERVALS + 1) * n_ev];
        self.started = true;
        self.y_cur.copy_from_slice(y);
        self.start(sys, t)
    }

    /// One accepted DOP853 step toward `t_end` (from the buffer; see the type docs).
    ///
    /// # Errors
    /// [`OdeError::StepTooSmall`], [`OdeError::MaxSteps`], [`OdeError::NonFinite`], and
    /// [`OdeError::Backend`] for other `ode_solvers` failures or a call before `restart`.
    fn step<S: OdeSystem>(&mut self, sys: &S, t_end: f64) -> Result<Stop, OdeError> {
        if !self.started {
            return Err(OdeError::Backend {
                t: t_end,
                what: "Dop853::step called before restart".into(),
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
            self.stats.restarts += 1;
            let t = self.t_cur;
            self.start(sys, t)?;
        }
        if t_end == self.t_cur {
            return Ok(Stop::Reached);
        }
        if self.buf_t_end != t_end || self.buf_next >= self.buf_t.len() {
            self.fill_buffer(sys, t_end)?;
        }
        let n = self.dim;
        let j = self.buf_next;
        if j >= self.buf_t.len() {
            return Err(OdeError::Backend {
                t: self.t_cur,
                what: "ode_solvers took no step".into(),
            });
        }
        self.buf_next += 1;
        std::mem::swap(&mut self.y_prev, &mut self.y_base);
        std::mem::swap(&mut self.f_prev, &mut self.f_base);
        self.t_prev = self.t_base;
        self.t_base = self.buf_t[j];
        self.y_base.copy_from_slice(&self.buf_y[j * n..(j + 1) * n]);
        self.f_base.copy_from_slice(&self.buf_f[j * n..(j + 1) * n]);
        self.t_cur = self.t_base;
        self.y_cur.copy_from_slice(&self.y_base);
        let h = self.t_base - self.t_prev;
        // The last step of a run is often shortened; do not let it shrink the next run's
        // first step.
        self.h_last = if self.h_last.abs() > h.abs() && self.buf_next == self.buf_t.len() {
            self.h_last
        } else {
            h
        };
        if let Some(hit) = self.handle_events(sys)? {
            self.buf_t.clear();
            self.buf_next = 0;
            return Ok(Stop::Event(hit));
        }
        let reached = self.buf_reaches_end && self.buf_next == self.buf_t.len();
        Ok(if reached { Stop::Reached } else { Stop::Step })
    }

    fn t(&self) -> f64 {
        self.t_cur
    }

    fn y(&self) -> &[f64] {
        &self.y_cur
    }

    /// Cubic Hermite interpolant of the last step (order 3; see the type docs).
    fn interpolate(&self, t: f64, out: &mut [f64]) {
        if self.started {
            self.hermite(t, out);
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

    /// The cubic Hermite interpolant of the last step (values and derivatives at its ends).
    fn push_dense(&self, out: &mut DenseOutput) {
        out.push_hermite(
            self.t_prev,
            &self.y_prev,
            &self.f_prev,
            self.t_base,
            &self.y_base,
            &self.f_base,
        );
    }

    /// Re-integration from the start of the last step (accurate to the tolerance).
    fn state_in_step<S: OdeSystem>(
        &mut self,
        sys: &S,
        t: f64,
        out: &mut [f64],
    ) -> Result<(), OdeError> {
        self.reintegrate(sys, t, out)
    }

    /// `f(t, y)` of the last (re)start (evaluated there for the interpolant; kept until the
    /// first step).
    fn start_derivative(&self) -> Option<&[f64]> {
        (self.started && self.t_prev == self.t_base && self.t_cur == self.t_base)
            .then_some(&self.f_base[..])
    }

    /// Caps the accepted steps of one `ode_solvers` run: the run ends early at an accepted
    /// point (no step is cut) and the next [`Stepper::step`] continues from there with the
    /// last step size.
    fn limit_lookahead(&mut self, steps: Option<usize>) {
        self.lookahead = steps.map(|m| m.max(1));
    }
}
