//! Indirect shooting for the SPSD problems (seed 002, eqs 13–26). The only module that
//! uses argmin.
//!
//! 1. [`admissible_interval`]: `a*` (eq 21) from constant-`τ` flights by the secant method,
//!    and the interval `[a*/n, a*]` of eq (23).
//! 2. [`linear`]: a cold start with no prescribed structure, from the dual of the
//!    linearised problem.
//! 3. Exact bang-bang shooting: the switching function is an integrator event, every switch
//!    is integrated to exactly and the multistep history restarted there; the residuals of
//!    eqs (14) and (20) are driven to zero by a minimum-norm Gauss–Newton method
//!    ([`newton::MinNormGaussNewton`]) with finite-difference Jacobians across the located
//!    switches.

pub mod linear;
pub mod newton;
pub mod steered;
pub mod switch_time;

use std::cell::{Cell, RefCell};
use std::time::Instant;

use argmin::core::{Error as ArgminError, Jacobian, Operator};
use nalgebra::{DMatrix, DVector};

use crate::case::{Case, IntegratorKind, ProblemKind, SolverSettings};
use crate::error::{CaseError, Error};
use crate::model::Dynamics;
use crate::ocp::pmp::{Control, PmpSystem, DIM};
use crate::ode::{AnyStepper, Options, Stats, Stepper, Stop};
use crate::propagate::{self, Flight, Scaled, SwitchingLaw};
use crate::thrust::Spsd;

/// How a solve is carried out.
#[derive(Debug, Clone)]
pub struct SolveOptions {
    pub integrator: IntegratorKind,
    pub ode: Options,
    /// Converged when the scaled residual norm is at most this.
    pub tol_residual: f64,
    pub max_iterations: u64,
    /// Relative singular-value cut for the numerical rank.
    pub rank_rtol: f64,
    /// Grid points of the linearised cold start.
    pub n_grid: usize,
    /// Forward-difference step on the scaled unknowns.
    pub fd_step: f64,
    /// Cap on the number of switches in one revolution (chattering guard).
    pub max_switches: usize,
    /// Start the shooting from these costates (continuation) instead of the cold start.
    pub warm_start: Option<WarmStart>,
    /// `a*` in L/T² if already known for this orbit (it does not depend on `n`).
    pub a_star_hint: Option<f64>,
}

/// Initial costates and `a_pmin` (L/T²) from a neighbouring solution.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct WarmStart {
    pub lambda0: [f64; 4],
    pub a_pmin: f64,
}

impl SolveOptions {
    pub fn from_settings(s: &SolverSettings) -> Self {
        Self {
            integrator: s.integrator,
            ode: propagate::ode_options(s),
            tol_residual: 1e-10,
            max_iterations: s.max_iterations,
            rank_rtol: 1e-7,
            n_grid: 721,
            fd_step: 1e-7,
            max_switches: 40,
            warm_start: None,
            a_star_hint: None,
        }
    }
    fn stepper(&self) -> Result<AnyStepper, Error> {
        Ok(AnyStepper::new(
            self.integrator == IntegratorKind::Dop853,
            self.ode.clone(),
        )?)
    }
}

/// Work counts of a solve.
#[derive(Debug, Clone, Copy, Default, serde::Serialize)]
pub struct SolveStats {
    pub rhs_evals: usize,
    /// Trajectory integrations (each one revolution).
    pub integrations: usize,
    pub iterations: u64,
    pub linear_newton_iterations: usize,
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub events_located: usize,
    pub restarts: usize,
    pub wall_ms: f64,
}

impl SolveStats {
    /// Adds the counts of another solve phase (not its iterations or wall time).
    fn absorb(&mut self, o: &SolveStats) {
        self.rhs_evals += o.rhs_evals;
        self.integrations += o.integrations;
        self.accepted_steps += o.accepted_steps;
        self.rejected_steps += o.rejected_steps;
        self.events_located += o.events_located;
        self.restarts += o.restarts;
    }

    fn add(&mut self, s: Stats) {
        self.rhs_evals += s.rhs_evals;
        self.accepted_steps += s.accepted_steps;
        self.rejected_steps += s.rejected_steps;
        self.events_located += s.events_located;
        self.restarts += s.restarts;
        self.integrations += 1;
    }
}

/// The admissible interval of eq (23) for one `n`.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct Admissible {
    /// `a*` (eq 21) in L/T²: the constant thrust that achieves the precession.
    pub a_star: f64,
    /// `|ψ|` of the constant-thrust flight at `a*` (the a and e constraints are met by
    /// the symmetry of the problem, not by the secant iteration).
    pub residual_norm: f64,
    pub secant_iterations: usize,
}

/// `a*` by the secant method on `ω(2π) − Ω⊕ t(2π)` of constant-thrust flights.
pub fn a_star(
    scaled: &Scaled,
    opts: &SolveOptions,
    stats: &mut SolveStats,
) -> Result<Admissible, Error> {
    let law = SwitchingLaw {
        tau0: 0,
        switches_rad: vec![],
    };
    let fly = |a: f64, stats: &mut SolveStats| -> Result<Flight, Error> {
        let mut st = opts.stepper()?;
        let f = propagate::fly(&mut st, scaled, Spsd { n: 1.0, a_pmin: a }, &law)?;
        stats.add(f.stats);
        Ok(f)
    };
    let psi = |f: &Flight| f.x_f[2] - scaled.om * f.x_f[3];
    // ω(2π) − Ω⊕ t(2π) is nearly linear in a: the secant starts from a = 0 (ω stays 0,
    // t = 2π) and from the analytic estimate of eq (39) in canonical units.
    let e0 = scaled.e0;
    let a39 = std::f64::consts::TAU * scaled.om * e0
        / (crate::analytic::g_exact(e0) * (1.0 - e0 * e0).powi(2));
    let (mut a0, mut f0) = (0.0, -scaled.om * std::f64::consts::TAU);
    let mut a1 = a39;
    let mut fl = fly(a1, stats)?;
    let mut f1 = psi(&fl);
    let mut it = 1;
    while it < 12 {
        let a2 = a1 - f1 * (a1 - a0) / (f1 - f0);
        if !a2.is_finite() {
            break;
        }
        (a0, f0) = (a1, f1);
        a1 = a2;
        fl = fly(a1, stats)?;
        f1 = psi(&fl);
        it += 1;
        // Converged when the update is at the level of the integration error.
        if (a1 - a0).abs() <= 1e-11 * a1.abs() || f1.abs() < 1e-14 {
            break;
        }
    }
    Ok(Admissible {
        a_star: a1,
        residual_norm: fl.residual_norm,
        secant_iterations: it,
    })
}

/// Outcome of a solve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Converged,
    NotConverged(String),
}

impl Status {
    pub fn label(&self) -> String {
        match self {
            Status::Converged => "converged".into(),
            Status::NotConverged(why) => format!("not converged: {why}"),
        }
    }
}

/// A solved (or failed) switching law with everything a user needs to trust it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Solution {
    pub status: Status,
    pub problem: ProblemKind,
    pub dynamics: Dynamics,
    pub n: f64,
    /// `a_pmin` in L/T² (the optimum for min/max a_pmin).
    pub a_pmin: f64,
    pub a_pmin_mm_s2: f64,
    /// Initial costates `[λ_a, λ_e, λ_ω, λ_t]` at `ν = 0` (canonical units).
    pub lambda0: [f64; 4],
    pub law: SwitchingLawOut,
    /// Performance index: `−a_pmin` (mm/s²) or `J_ac = −∫τ dν` (rad).
    pub j: f64,
    /// Scaled shooting residual (eq 14, eq 20).
    pub residual: Vec<f64>,
    pub residual_norm: f64,
    /// Numerical rank of the shooting Jacobian at the last iteration, and its size.
    pub jacobian_rank: usize,
    pub jacobian_size: usize,
    pub singular_values: Vec<f64>,
    /// The law flown again with the state equations alone.
    pub flight: Flight,
    /// `[a*/n, a*]` in mm/s² (eq 23) when it was computed.
    pub admissible_mm_s2: Option<[f64; 2]>,
    /// `a*` in L/T² for this orbit.
    pub a_star: f64,
    /// How the solution was obtained (formulation, start, fallbacks used), for people.
    pub method: String,
    /// The fallback of [`solve_with`] that answered, if the first attempt did not.
    pub fallback: Option<Fallback>,
    pub stats: SolveStats,
}

/// The fallbacks of [`solve_with`] for a `min_on_time` solve whose first attempt failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Fallback {
    /// Continued from a slightly larger `a_pmin` ([`solve_with`]).
    FromAbove,
    /// Switch-time shooting near an end of the interval ([`switch_time`]).
    SwitchTime,
}

/// The switching law in the units users read.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SwitchingLawOut {
    pub tau0: u8,
    pub switches_rad: Vec<f64>,
}

impl Solution {
    /// Costates and `a_pmin` to warm-start a neighbouring solve.
    pub fn warm_start(&self) -> WarmStart {
        WarmStart {
            lambda0: self.lambda0,
            a_pmin: self.a_pmin,
        }
    }
}

impl SwitchingLawOut {
    pub fn law(&self) -> SwitchingLaw {
        SwitchingLaw {
            tau0: self.tau0,
            switches_rad: self.switches_rad.clone(),
        }
    }
}

/// A bang-bang flight of the state–costate system.
#[derive(Debug, Clone)]
struct BangFlight {
    y_f: [f64; DIM],
    tau0: u8,
    switches: Vec<f64>,
}

/// One point of a sampled solution (for plots and tables).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Sample {
    pub nu_deg: f64,
    pub tau: f64,
    pub a_over_a0: f64,
    pub e_over_e0: f64,
    pub omega_deg: f64,
    pub delta_deg: f64,
    pub omega_minus_delta_deg: f64,
    /// Switching function `S_W` (eq 19); τ = 1 where it exceeds `threshold`
    /// (for max a_pmin, where it is below).
    pub s_w: f64,
    pub threshold: f64,
}

/// Flies the bang-bang state–costate system from `λ(0) = lam0`, switching at the located
/// roots of the switching function. With `samples = Some((grid, out))`, the solution is
/// sampled on the increasing `ν` grid (rad) with dense output.
fn fly_bang(
    mut sys: PmpSystem,
    scaled: &Scaled,
    opts: &SolveOptions,
    lam0: [f64; 4],
    mut samples: Option<(&[f64], &mut Vec<Sample>)>,
) -> (Result<BangFlight, Error>, Option<Stats>) {
    if sys.a_pmin.is_nan() || sys.a_pmin <= 0.0 || !lam0.iter().all(|l| l.is_finite()) {
        let why = format!("unphysical iterate a_pmin = {:e}", sys.a_pmin);
        return (Err(Error::Other(why)), None);
    }
    let mut y0 = [0.0; DIM];
    y0[..4].copy_from_slice(&scaled.x0());
    y0[4..8].copy_from_slice(&lam0);
    y0[8] = 1.0; // λ_ap(ν0) = 1, eq (20)
    let tau0 = u8::from(sys.switch_indicator(0.0, &y0) > 0.0);
    sys.control = Control::Bang(tau0);
    let mut st = match opts.stepper() {
        Ok(s) => s,
        Err(e) => return (Err(e), None),
    };
    if let Err(e) = st.restart(&sys, 0.0, &y0) {
        return (Err(e.into()), None);
    }
    let mut switches = Vec::new();
    let mut tau = tau0;
    let mut next_sample = 0;
    let mut buf = [0.0; DIM];
    let threshold = if sys.problem == ProblemKind::MinOnTime {
        1.0
    } else {
        0.0
    };
    let mut take_samples = |st: &AnyStepper, sys: &PmpSystem, upto: f64| {
        if let Some((grid, out)) = samples.as_mut() {
            while next_sample < grid.len() && grid[next_sample] <= upto {
                let nu = grid[next_sample];
                st.interpolate(nu, &mut buf);
                let delta = scaled.om * buf[3];
                out.push(Sample {
                    nu_deg: nu.to_degrees(),
                    tau: sys.tau(nu, &buf),
                    a_over_a0: buf[0],
                    e_over_e0: buf[1] / scaled.e0,
                    omega_deg: buf[2].to_degrees(),
                    delta_deg: delta.to_degrees(),
                    omega_minus_delta_deg: (buf[2] - delta).to_degrees(),
                    s_w: sys.switching_function(nu, &buf),
                    threshold,
                });
                next_sample += 1;
            }
        }
    };
    let result = loop {
        match st.step(&sys, std::f64::consts::TAU) {
            Ok(Stop::Reached) => {
                take_samples(&st, &sys, f64::INFINITY);
                break Ok(());
            }
            Ok(Stop::Event(hit)) => {
                take_samples(&st, &sys, hit.t);
                switches.push(hit.t);
                if switches.len() > opts.max_switches {
                    break Err(Error::Other(format!(
                        "more than {} switches in one revolution (chattering)",
                        opts.max_switches
                    )));
                }
                tau = 1 - tau;
                sys.control = Control::Bang(tau);
                if let Err(e) = st.restart(&sys, hit.t, &hit.y) {
                    break Err(e.into());
                }
            }
            Ok(Stop::Step) => {
                let t = st.t();
                take_samples(&st, &sys, t);
            }
            Err(e) => break Err(e.into()),
        }
    };
    let stats = st.stats();
    let out = result.map(|()| {
        let mut y_f = [0.0; DIM];
        y_f.copy_from_slice(st.y());
        BangFlight {
            y_f,
            tau0,
            switches,
        }
    });
    (out, Some(stats))
}

/// Samples a solved law on `n_points` values of `ν` over `[0, 2π]`, including the
/// switching function: the Figs 7–9 of seed 002.
pub fn sample(case: &Case, sol: &Solution, n_points: usize) -> Result<Vec<Sample>, Error> {
    let scaled = Scaled::from_case(case);
    let opts = SolveOptions::from_settings(&case.solver);
    let sys = PmpSystem {
        dynamics: scaled.dynamics,
        problem: sol.problem,
        om: scaled.om,
        n: sol.n,
        a_pmin: sol.a_pmin,
        control: Control::Bang(0),
    };
    let m = n_points.max(2);
    let grid: Vec<f64> = (0..m)
        .map(|j| std::f64::consts::TAU * j as f64 / (m - 1) as f64)
        .collect();
    let mut out = Vec::with_capacity(m);
    let (r, _) = fly_bang(sys, &scaled, &opts, sol.lambda0, Some((&grid, &mut out)));
    r?;
    Ok(out)
}

/// `(u, r(u), switch count)` of one evaluation.
type CachedEval = (DVector<f64>, DVector<f64>, usize);

/// The shooting operator: unknowns (scaled) → residuals (scaled).
struct ShootOp<'a> {
    base: PmpSystem,
    scaled: &'a Scaled,
    opts: &'a SolveOptions,
    /// Scale of each unknown: `z = u ⊙ scale`.
    scale: Vec<f64>,
    /// Scale of the costate transversality residual.
    lambda_scale: f64,
    stats: RefCell<SolveStats>,
    last_rank_size: Cell<usize>,
    /// The last `(u, r(u), switch count)` evaluated, so the Jacobian does not fly its base
    /// point again.
    last: RefCell<Option<CachedEval>>,
    /// Switch count of the most recent flight.
    last_switches: Cell<usize>,
    /// Central instead of forward differences (after a stalled line search).
    central: Cell<bool>,
}

impl newton::Structured for ShootOp<'_> {
    fn last_structure(&self) -> usize {
        self.last_switches.get()
    }
    fn refine_jacobian(&self) -> bool {
        !self.central.replace(true)
    }
}

impl ShootOp<'_> {
    fn with_a(&self) -> bool {
        self.base.problem != ProblemKind::MinOnTime
    }

    fn unpack(&self, u: &DVector<f64>) -> ([f64; 4], f64) {
        let z: Vec<f64> = u.iter().zip(&self.scale).map(|(a, b)| a * b).collect();
        let a = if self.with_a() {
            z[4]
        } else {
            self.base.a_pmin
        };
        ([z[0], z[1], z[2], z[3]], a)
    }

    fn fly(&self, lam0: [f64; 4], a_pmin: f64) -> Result<BangFlight, Error> {
        let mut sys = self.base;
        sys.a_pmin = a_pmin;
        let (result, st) = fly_bang(sys, self.scaled, self.opts, lam0, None);
        if let Some(st) = st {
            self.stats.borrow_mut().add(st);
        }
        result
    }

    fn residual_of(&self, f: &BangFlight) -> DVector<f64> {
        let y = &f.y_f;
        let mut r = terminal_conditions(self.scaled, y, self.lambda_scale);
        if self.with_a() {
            r.push(y[8] + 1.0); // λ_ap(ν_f) = −1, eq (20)
        }
        DVector::from_vec(r)
    }
}

impl Operator for ShootOp<'_> {
    type Param = DVector<f64>;
    type Output = DVector<f64>;
    fn apply(&self, u: &DVector<f64>) -> Result<DVector<f64>, ArgminError> {
        if let Some((lu, lr, ls)) = self.last.borrow().as_ref() {
            if lu == u {
                self.last_switches.set(*ls);
                return Ok(lr.clone());
            }
        }
        let (lam0, a) = self.unpack(u);
        let f = self.fly(lam0, a)?;
        let r = self.residual_of(&f);
        self.last_switches.set(f.switches.len());
        *self.last.borrow_mut() = Some((u.clone(), r.clone(), f.switches.len()));
        Ok(r)
    }
}

impl Jacobian for ShootOp<'_> {
    type Param = DVector<f64>;
    type Jacobian = DMatrix<f64>;
    fn jacobian(&self, u: &DVector<f64>) -> Result<DMatrix<f64>, ArgminError> {
        let r0 = self.apply(u)?;
        let n = u.len();
        // Perturbed flights must not replace the cached base point.
        let base = self.last.borrow().clone();
        let jac = newton::fd_jacobian(
            |v| self.apply(v),
            u,
            &r0,
            self.opts.fd_step,
            self.central.get(),
        )?;
        *self.last.borrow_mut() = base;
        self.last_rank_size.set(n);
        Ok(jac)
    }
}

/// Solves the case's optimal-control problem.
pub fn solve(case: &Case) -> Result<Solution, Error> {
    solve_with(case, &SolveOptions::from_settings(&case.solver))
}

/// [`solve`] with explicit options.
///
/// Costate shooting first; a `min_on_time` solve that fails within
/// [`switch_time::END_ZONE`] of an end of `[a*/n, a*]`, where the optimal arcs (or gaps)
/// become too thin for it, is retried by [`switch_time`] shooting. [`Solution::method`]
/// says which answered.
pub fn solve_with(case: &Case, opts: &SolveOptions) -> Result<Solution, Error> {
    let first = solve_costate(case, opts)?;
    if first.status == Status::Converged || first.problem != ProblemKind::MinOnTime {
        return Ok(first);
    }
    let spsd = case.spsd_equivalent().ok_or_else(|| {
        CaseError::invalid("thrust.model", "steered_sail has no bang-bang solver")
    })?;
    // A fallback that fails outright leaves the first answer (and its status) standing.
    let retry = match switch_time::solve_near_end(&spsd, opts, &first) {
        Ok(Some(s)) => Some(s),
        _ => solve_from_above(&spsd, opts, &first).ok().flatten(),
    };
    Ok(match retry {
        Some(s) if s.status == Status::Converged || s.residual_norm < first.residual_norm => s,
        _ => first,
    })
}

/// Retries a failed `min_on_time` solve inside `[a*/n, a*]` by continuation from a larger
/// `a_pmin`. Cold starts fail mostly where the switching structure changes, typically
/// where the two on-arcs are about to merge at apogee; a little higher up the gap between
/// them is wider, the cold start converges, and warm-started steps back down follow the
/// gap as it closes (the direction in which shooting can follow a structure change: a gap
/// that closes, not one that must be born). `None` when no start above converges.
fn solve_from_above(
    case: &Case,
    opts: &SolveOptions,
    failed: &Solution,
) -> Result<Option<Solution>, Error> {
    let (lo, hi) = (failed.a_star / failed.n, failed.a_star);
    let frac = (failed.a_pmin - lo) / (hi - lo);
    let units = Scaled::from_case(case).units;
    let mut base = opts.clone();
    base.a_star_hint = Some(failed.a_star);
    let mut stats = failed.stats;
    let at = |f: f64| {
        let mut c = case.clone();
        c.thrust.a_pmin_mm_s2 = Some(units.accel_to_mm_s2(lo + f * (hi - lo)));
        c
    };
    for up in [0.01, 0.03, 0.1] {
        let start = frac + up;
        if start > 1.0 - switch_time::END_ZONE {
            break;
        }
        base.warm_start = None;
        let mut s = solve_costate(&at(start), &base)?;
        stats.absorb(&s.stats);
        stats.iterations += s.stats.iterations;
        // Steps of at most 1 % of the interval back down to the target.
        let steps = (up / 0.01).round().max(1.0) as usize;
        for k in 1..=steps {
            if s.status != Status::Converged {
                break;
            }
            base.warm_start = Some(s.warm_start());
            let f = start - up * k as f64 / steps as f64;
            let c = if k == steps { case.clone() } else { at(f) };
            s = solve_costate(&c, &base)?;
            stats.absorb(&s.stats);
            stats.iterations += s.stats.iterations;
        }
        if s.status == Status::Converged {
            stats.wall_ms = failed.stats.wall_ms + s.stats.wall_ms;
            s.fallback = Some(Fallback::FromAbove);
            s.method = format!(
                "costate shooting continued in {steps} warm-started steps from the cold solution at {:.4} of the interval (the cold start at {frac:.4} failed: {})",
                start,
                failed.status.label()
            );
            s.stats = stats;
            return Ok(Some(s));
        }
    }
    Ok(None)
}

/// The terminal conditions every SPSD problem shares, from the final state–costate vector
/// `y`: eq (14) (scaled `ψ`) and the transversality `λ_t(ν_f) = −Ω⊕ λ_ω(ν_f)` of eq (20),
/// divided by the costate scale.
fn terminal_conditions(scaled: &Scaled, y: &[f64; DIM], lambda_scale: f64) -> Vec<f64> {
    let psi = scaled.terminal_residual(y);
    vec![
        psi[0],
        psi[1],
        psi[2],
        (y[7] + scaled.om * y[6]) / lambda_scale,
    ]
}

/// `x` with `digits` significant digits in positional notation.
fn significant(x: f64, digits: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let after = (digits - 1 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.after$}")
}

/// Costate shooting alone (see [`solve_with`]).
fn solve_costate(case: &Case, opts: &SolveOptions) -> Result<Solution, Error> {
    let start = Instant::now();
    let case = &case.spsd_equivalent().ok_or_else(|| {
        CaseError::invalid(
            "thrust.model",
            "steered_sail is solved by shoot::steered::solve_min_ac, not the bang-bang solver",
        )
    })?;
    let scaled = Scaled::from_case(case);
    let units = scaled.units;
    let n = case.thrust.n;
    let kind = case.problem;
    let mut stats = SolveStats::default();
    let a_star_v = match opts.a_star_hint {
        Some(a) => a,
        None => a_star(&scaled, opts, &mut stats)?.a_star,
    };
    let interval = [
        units.accel_to_mm_s2(a_star_v / n),
        units.accel_to_mm_s2(a_star_v),
    ];
    let a_case = case.thrust.a_pmin_mm_s2.map(|a| units.accel_from_mm_s2(a));
    let (a_fixed, a_ref) = match kind {
        ProblemKind::MinOnTime => {
            let a = a_case.ok_or_else(|| {
                CaseError::invalid("thrust.a_pmin_mm_s2", "missing: required for min_on_time")
            })?;
            // The value as given (not round-tripped through canonical units).
            let mm = case.thrust.a_pmin_mm_s2.unwrap_or(f64::NAN);
            if !(interval[0]..=interval[1]).contains(&mm) {
                return Err(CaseError::bounds(
                    "thrust.a_pmin_mm_s2",
                    mm,
                    format!(
                        "inside the admissible interval [a*/n, a*] = [{}, {}] mm/s² of eq (23) for n = {n} on this orbit",
                        significant(interval[0], 9),
                        significant(interval[1], 9)
                    ),
                )
                .into());
            }
            (a, a_star_v)
        }
        ProblemKind::MinAPmin | ProblemKind::MinAC => (a_star_v / n, a_star_v),
        ProblemKind::MaxAPmin => (a_star_v, a_star_v),
    };
    let guess = match opts.warm_start {
        Some(w) => WarmStart {
            lambda0: w.lambda0,
            a_pmin: if kind == ProblemKind::MinOnTime {
                a_fixed
            } else {
                w.a_pmin
            },
        },
        None => {
            // Cold start: linearise about the constant thrust a* (which meets ψ₃ already).
            let mut st = opts.stepper()?;
            let sens = linear::sensitivity(
                &mut st,
                scaled.dynamics,
                scaled.e0,
                scaled.om,
                a_ref,
                opts.n_grid,
            )?;
            stats.add(sens.stats);
            let g = linear::solve_linear(&sens, kind, n, a_fixed)?;
            stats.linear_newton_iterations = g.newton_iterations;
            WarmStart {
                lambda0: g.lambda0,
                // For min/max a_pmin the case's value, if it gives one, is the first guess
                // of the unknown (the linearised start's own is a*/n or a*).
                a_pmin: match (kind, a_case) {
                    (ProblemKind::MinAPmin | ProblemKind::MaxAPmin, Some(a)) => a,
                    _ => g.a_pmin,
                },
            }
        }
    };
    let lambda_scale = guess
        .lambda0
        .iter()
        .fold(0.0_f64, |m, l| m.max(l.abs()))
        .max(1.0);
    let mut scale = vec![lambda_scale; 4];
    let with_a = kind != ProblemKind::MinOnTime;
    if with_a {
        scale.push(guess.a_pmin.abs().max(1e-12));
    }
    let op = ShootOp {
        base: PmpSystem {
            dynamics: scaled.dynamics,
            problem: kind,
            om: scaled.om,
            n,
            a_pmin: a_fixed,
            control: Control::Bang(0),
        },
        scaled: &scaled,
        opts,
        scale: scale.clone(),
        lambda_scale,
        stats: RefCell::new(SolveStats::default()),
        last_rank_size: Cell::new(0),
        last: RefCell::new(None),
        last_switches: Cell::new(0),
        central: Cell::new(false),
    };
    let mut u0: Vec<f64> = guess.lambda0.iter().map(|l| l / lambda_scale).collect();
    if with_a {
        u0.push(1.0);
    }
    let run = newton::run(
        op,
        DVector::from_vec(u0),
        opts.tol_residual,
        opts.rank_rtol,
        opts.max_iterations,
    )?;
    let op = run.op;
    let (lam0, a_pmin) = op.unpack(&run.best);
    let bang = op.fly(lam0, a_pmin)?;
    let residual = op.residual_of(&bang);
    let residual_norm = residual.norm();
    stats.absorb(&op.stats.borrow());
    stats.iterations = run.iterations;
    let status = newton::status(
        residual_norm,
        opts.tol_residual,
        run.termination.as_ref(),
        run.iterations,
    );
    // Fly the law again with the state alone for max|ω − δ| and t_f.
    let law = SwitchingLaw {
        tau0: bang.tau0,
        switches_rad: bang.switches.clone(),
    };
    let mut st = opts.stepper()?;
    let flight = propagate::fly(&mut st, &scaled, Spsd { n, a_pmin }, &law)?;
    stats.add(flight.stats);
    let a_mm = units.accel_to_mm_s2(a_pmin);
    let j = match kind {
        ProblemKind::MinOnTime => 0.0 - law.on_fraction() * std::f64::consts::TAU,
        _ => -a_mm,
    };
    stats.wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let solver_state = run.solver;
    Ok(Solution {
        status,
        problem: kind,
        dynamics: scaled.dynamics,
        n,
        a_pmin,
        a_pmin_mm_s2: a_mm,
        lambda0: lam0,
        law: SwitchingLawOut {
            tau0: bang.tau0,
            switches_rad: bang.switches,
        },
        j,
        residual: residual.iter().copied().collect(),
        residual_norm,
        jacobian_rank: solver_state.rank,
        jacobian_size: op.last_rank_size.get(),
        singular_values: solver_state.singular_values.clone(),
        flight,
        admissible_mm_s2: Some(interval),
        a_star: a_star_v,
        fallback: None,
        method: format!(
            "costate shooting from the {} start",
            if opts.warm_start.is_some() {
                "warm"
            } else {
                "linearised cold"
            }
        ),
        stats,
    })
}
