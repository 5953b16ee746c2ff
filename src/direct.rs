//! Direct shooting for the attitude-steered sail's minimum characteristic acceleration.
//!
//! An independent check, with no costates, of what the steered ideal sail gains over the
//! Sun-pointing one on a GeoSail orbit: find the least `a_c` and the cone-angle law
//! `α(ν)` that keep the apse line on the Sun–Earth line for one revolution,
//!
//! ```text
//! min a_c   s.t.   ψ = [a(2π) − 1, e(2π) − e0, ω(2π) − Ω⊕ t(2π)] = 0      (seed 002 eq 14)
//! ```
//!
//! from `x(0) = [1, e0, 0, 0]` (eq 12), with the state rates of
//! [`crate::ocp::steered_generated`] (eqs 1–4 with the ideal-sail thrust
//! `a = a_c cos²α n̂`, canonical units `μ = 1`, `a0 = 1`).
//!
//! # Transcription
//!
//! * **Control.** `α(ν) = (π/2) tanh s(ν)` with `s(ν) = Σ_{j<N} c_j T_j(ν/π − 1)`, a
//!   Chebyshev series on `[0, 2π]`. The `tanh` keeps `|α| < π/2` (no thrust towards the
//!   Sun) without inequality constraints and lets `α` approach feathering smoothly.
//!   Chebyshev rather than Fourier because nothing makes `α` periodic: the Sun line
//!   advances by `Ω⊕ t_f ≈ 4°` in one revolution and no condition ties `α(2π)` to `α(0)`,
//!   so a Fourier series would converge only algebraically (Gibbs at the ends) while the
//!   Chebyshev series of a smooth `s` converges spectrally.
//! * **Unknowns** `z = (c_0 … c_{N−1}, q)`, `a_c = q a_ref` with `a_ref` the Sun-pointing
//!   estimate of eq (39), so that every unknown is of order one.
//! * **Shooting.** Each evaluation integrates the state over `ν ∈ [0, 2π]` with our
//!   [`Adams`] integrator, `α` evaluated from the series inside the right-hand side.
//!   The constraint Jacobian `∂ψ/∂z` comes from the variational equations
//!   `S' = f_x S + f_z` integrated with the state (`f_x` = generated `jac_x`,
//!   `∂f/∂α` = generated `dh_dalpha` with unit costates, `∂f/∂a_c` = `df_dac`), so it is
//!   exact to the integration tolerance rather than to a difference step (it is checked
//!   against central differences in `tests/direct`).
//! * **Solver.** SQP (Nocedal & Wright, *Numerical Optimization*, 2nd ed., §18.3–18.4):
//!   per iteration the equality-constrained QP `min gᵀd + ½dᵀBd s.t. ψ + J d = 0` is
//!   solved through its KKT system; `B` is a damped (Powell) BFGS approximation of the
//!   Hessian of the Lagrangian `L = q − μᵀψ`; the step is globalised by a backtracking
//!   line search on the ℓ1 merit function `q + ρ‖ψ‖₁` (ρ above the largest multiplier)
//!   with a second-order correction against the Maratos effect. Converged when
//!   `‖ψ‖₂ ≤ tol_psi` (state-only flight) and `‖∇q − Jᵀμ‖∞ ≤ tol_kkt`.
//!
//! With `N = 0` (no basis, `α ≡ 0`) only `a_c` is free and only the `ω` constraint is
//! imposed (the `a` and `e` constraints are then met by the symmetry of the problem
//! about apogee): the solve is Newton's method for the Sun-pointing `a*` of eq (21).

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::{DMatrix, DVector};

use crate::analytic::g_exact;
use crate::error::{CaseError, Error};
use crate::model::Dynamics;
use crate::ocp::steered_generated::{exact, paper};
use crate::ode::{drive, Action, Adams, OdeSystem, Options, Plan, Termination};

/// Largest number of Chebyshev coefficients (the right-hand side works on the stack).
pub const MAX_BASIS: usize = 48;

/// Largest backtracking halvings of one line search.
const MAX_HALVINGS: usize = 30;
/// Armijo constant of the merit line search.
const ARMIJO: f64 = 1e-4;
/// Merit increases up to this (relative) are treated as rounding (16 ulps).
const MERIT_ROUNDING: f64 = 16.0 * f64::EPSILON;

type RhsFn = fn(f64, &[f64; 4], f64, f64, f64, f64) -> [f64; 4];
type JacFn = fn(f64, &[f64; 4], f64, f64, f64, f64) -> [[f64; 4]; 4];
type LamFn = fn(f64, &[f64; 4], &[f64; 4], f64, f64, f64, f64) -> f64;

/// A start for [`min_ac_direct`]: Chebyshev coefficients (padded with zeros or truncated
/// to the basis size) and `a_c` in L/T², e.g. from a smaller basis.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectStart {
    pub coefficients: Vec<f64>,
    pub a_c: f64,
}

/// How a direct solve is carried out.
#[derive(Debug, Clone)]
pub struct DirectOptions {
    /// Integrator tolerances (`rtol = atol = 1e-11` by default).
    pub ode: Options,
    /// Converged when `‖ψ‖₂` (a, e dimensionless, ω rad) is at most this.
    pub tol_psi: f64,
    /// Converged when the KKT stationarity residual `‖∇q − Jᵀμ‖∞` is at most this.
    pub tol_kkt: f64,
    /// Cap on SQP iterations.
    pub max_iterations: usize,
    /// Points of the reported `α(ν)` profile, uniform in `ν ∈ [0, 2π]` (≥ 2).
    pub n_samples: usize,
    /// Start here instead of from `α ≡ 0`, `a_c` of eq (39).
    pub warm_start: Option<DirectStart>,
}

impl Default for DirectOptions {
    fn default() -> Self {
        Self {
            ode: Options::with_tol(1e-11),
            tol_psi: 1e-10,
            tol_kkt: 1e-7,
            max_iterations: 200,
            n_samples: 73,
            warm_start: None,
        }
    }
}

impl DirectOptions {
    /// Checks every field, naming it and its bound.
    pub fn validate(&self) -> Result<(), Error> {
        self.ode.validate()?;
        let positive = |field: &str, v: f64| -> Result<(), Error> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(CaseError::bounds(field, v, "> 0 and finite").into())
            }
        };
        positive("tol_psi", self.tol_psi)?;
        positive("tol_kkt", self.tol_kkt)?;
        if self.max_iterations == 0 {
            return Err(CaseError::bounds("max_iterations", 0.0, ">= 1").into());
        }
        if self.n_samples < 2 {
            return Err(CaseError::bounds("n_samples", self.n_samples as f64, ">= 2").into());
        }
        if let Some(w) = &self.warm_start {
            positive("warm_start.a_c", w.a_c)?;
            if w.coefficients.iter().any(|c| !c.is_finite()) {
                return Err(CaseError::invalid("warm_start.coefficients", "must be finite").into());
            }
        }
        Ok(())
    }
}

/// What a direct solve gives, with the numbers needed to trust it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DirectResult {
    /// Minimal characteristic acceleration, L/T² (canonical units).
    pub a_c: f64,
    /// Chebyshev coefficients `c_j` of `s(ν)`, `α = (π/2) tanh s`.
    pub coefficients: Vec<f64>,
    /// `(ν, α)` in degrees at `n_samples` uniform points of `[0, 360]`.
    pub alpha_nodes_deg: Vec<(f64, f64)>,
    /// Final state `[a, e, ω, t]` of a state-only flight of the law.
    pub x_f: [f64; 4],
    /// Terminal residuals `[a − 1, e − e0, ω − Ω⊕ t]` (ω in rad) of that flight.
    pub psi: [f64; 3],
    /// `‖ψ‖₂` over the imposed constraints (only `ω` when the basis is empty).
    pub psi_norm: f64,
    /// KKT stationarity residual `‖∇q − Jᵀμ‖∞` in the scaled unknowns.
    pub kkt_norm: f64,
    /// Multipliers `μ = ∂q/∂ψ` of the imposed constraints, `q = a_c / a_ref`.
    pub multipliers: Vec<f64>,
    /// The scale `a_ref` (eq 39), L/T².
    pub a_ref: f64,
    pub iterations: usize,
    /// One-revolution integrations (state-only and with sensitivities).
    pub integrations: usize,
    pub rhs_evals: usize,
    pub converged: bool,
}

/// Cone angle `α(ν) = (π/2) tanh(Σ c_j T_j(ν/π − 1))`, rad, of the direct transcription.
///
/// ```
/// use smartdust::direct::cone_angle;
/// assert_eq!(cone_angle(&[], 1.0), 0.0);
/// let a = cone_angle(&[0.0, 1.0], std::f64::consts::TAU); // T_1(1) = 1
/// assert!((a - std::f64::consts::FRAC_PI_2 * 1f64.tanh()).abs() < 1e-15);
/// ```
pub fn cone_angle(coefficients: &[f64], nu: f64) -> f64 {
    let mut t = [0.0; MAX_BASIS];
    let n = coefficients.len().min(MAX_BASIS);
    chebyshev(nu, &mut t[..n]);
    let s: f64 = (0..n).map(|j| coefficients[j] * t[j]).sum();
    FRAC_PI_2 * s.tanh()
}

/// `T_j(ν/π − 1)` for `j < out.len()`.
#[inline]
fn chebyshev(nu: f64, out: &mut [f64]) {
    let x = (nu / PI - 1.0).clamp(-1.0, 1.0);
    let n = out.len();
    if n > 0 {
        out[0] = 1.0;
    }
    if n > 1 {
        out[1] = x;
    }
    for j in 2..n {
        out[j] = 2.0 * x * out[j - 1] - out[j - 2];
    }
}

/// The state equations under the series law, optionally with the variational equations
/// for `S = ∂x/∂z` (column-major after the state: `y[4 + 4j + i] = ∂x_i/∂z_j`).
struct SailSystem<'a> {
    rhs: RhsFn,
    jac: JacFn,
    dac: RhsFn,
    dalpha: LamFn,
    om: f64,
    a_c: f64,
    a_ref: f64,
    coefficients: &'a [f64],
    sensitivities: bool,
}

const UNIT: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

impl OdeSystem for SailSystem<'_> {
    fn dim(&self) -> usize {
        if self.sensitivities {
            4 + 4 * (self.coefficients.len() + 1)
        } else {
            4
        }
    }

    fn rhs(&self, nu: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.coefficients.len();
        let mut t = [0.0; MAX_BASIS];
        chebyshev(nu, &mut t[..n]);
        let s: f64 = (0..n).map(|j| self.coefficients[j] * t[j]).sum();
        let th = s.tanh();
        let alpha = FRAC_PI_2 * th;
        let x = [y[0], y[1], y[2], y[3]];
        let f = (self.rhs)(nu, &x, self.a_c, alpha, 1.0, self.om);
        dy[..4].copy_from_slice(&f);
        if !self.sensitivities {
            return;
        }
        let jac = (self.jac)(nu, &x, self.a_c, alpha, 1.0, self.om);
        let dalpha_ds = FRAC_PI_2 * (1.0 - th * th);
        let mut f_s = [0.0; 4];
        for (i, fi) in f_s.iter_mut().enumerate() {
            *fi = (self.dalpha)(nu, &x, &UNIT[i], self.a_c, alpha, 1.0, self.om) * dalpha_ds;
        }
        let f_ac = (self.dac)(nu, &x, self.a_c, alpha, 1.0, self.om);
        for j in 0..=n {
            let col = &y[4 + 4 * j..8 + 4 * j];
            let (forcing, w) = if j < n {
                (&f_s, t[j])
            } else {
                (&f_ac, self.a_ref)
            };
            for i in 0..4 {
                let mut v = forcing[i] * w;
                for k in 0..4 {
                    v += jac[i][k] * col[k];
                }
                dy[4 + 4 * j + i] = v;
            }
        }
    }
}

/// One revolution: the final state and, with sensitivities, `∂x_f/∂z` (4 × m).
struct Flown {
    x_f: [f64; 4],
    s_f: Option<DMatrix<f64>>,
}

/// The transcribed problem and its work counters.
struct Transcription {
    rhs: RhsFn,
    jac: JacFn,
    dac: RhsFn,
    dalpha: LamFn,
    e0: f64,
    om: f64,
    a_ref: f64,
    n_basis: usize,
    ode: Options,
    integrations: usize,
    rhs_evals: usize,
}

impl Transcription {
    fn new(dynamics: Dynamics, e0: f64, om: f64, n_basis: usize, ode: Options) -> Self {
        let (rhs, jac, dac, dalpha): (RhsFn, JacFn, RhsFn, LamFn) = match dynamics {
            Dynamics::Paper => (
                paper::state_rhs,
                paper::jac_x,
                paper::df_dac,
                paper::dh_dalpha,
            ),
            Dynamics::Exact => (
                exact::state_rhs,
                exact::jac_x,
                exact::df_dac,
                exact::dh_dalpha,
            ),
        };
        Self {
            rhs,
            jac,
            dac,
            dalpha,
            e0,
            om,
            a_ref: a_ref(e0, om),
            n_basis,
            ode,
            integrations: 0,
            rhs_evals: 0,
        }
    }

    /// Imposed constraints: all three, or only `ω` when `α ≡ 0`.
    fn n_constraints(&self) -> usize {
        if self.n_basis == 0 {
            1
        } else {
            3
        }
    }

    fn fly(&mut self, z: &[f64], sensitivities: bool) -> Result<Flown, Error> {
        let n = self.n_basis;
        let mut sys = SailSystem {
            rhs: self.rhs,
            jac: self.jac,
            dac: self.dac,
            dalpha: self.dalpha,
            om: self.om,
            a_c: z[n] * self.a_ref,
            a_ref: self.a_ref,
            coefficients: &z[..n],
            sensitivities,
        };
        let mut y0 = vec![0.0; sys.dim()];
        y0[..4].copy_from_slice(&[1.0, self.e0, 0.0, 0.0]);
        let mut st = Adams::new(self.ode.clone())?;
        let plan = Plan {
            breaks: &[],
            keep_dense: false,
        };
        let none = |_: &mut SailSystem, _: usize, _: f64, _: &mut [f64]| Action::Continue;
        let tr = drive(&mut st, &mut sys, 0.0, &y0, TAU, plan, none, none)?;
        self.integrations += 1;
        self.rhs_evals += tr.stats.rhs_evals;
        if tr.termination != Termination::Reached {
            return Err(Error::Other(format!(
                "direct: integration stopped at ν = {} before 2π ({:?})",
                tr.t_final, tr.termination
            )));
        }
        let y = &tr.y_final;
        let x_f = [y[0], y[1], y[2], y[3]];
        let s_f = sensitivities.then(|| DMatrix::from_fn(4, n + 1, |i, j| y[4 + 4 * j + i]));
        Ok(Flown { x_f, s_f })
    }

    /// All three residuals of eq (14).
    fn residual3(&self, x: &[f64; 4]) -> [f64; 3] {
        [x[0] - 1.0, x[1] - self.e0, x[2] - self.om * x[3]]
    }

    /// The imposed residuals.
    fn psi(&self, x: &[f64; 4]) -> DVector<f64> {
        let r = self.residual3(x);
        if self.n_basis == 0 {
            DVector::from_vec(vec![r[2]])
        } else {
            DVector::from_vec(r.to_vec())
        }
    }

    /// `∂ψ/∂z` of the imposed residuals from `∂x_f/∂z`.
    fn jacobian(&self, s: &DMatrix<f64>) -> DMatrix<f64> {
        let m = s.ncols();
        let omega_row = DMatrix::from_fn(1, m, |_, j| s[(2, j)] - self.om * s[(3, j)]);
        if self.n_basis == 0 {
            omega_row
        } else {
            DMatrix::from_fn(
                3,
                m,
                |i, j| if i < 2 { s[(i, j)] } else { omega_row[(0, j)] },
            )
        }
    }

    /// `ψ` from a state-only flight.
    fn psi_at(&mut self, z: &[f64]) -> Result<DVector<f64>, Error> {
        let f = self.fly(z, false)?;
        Ok(self.psi(&f.x_f))
    }

    /// `J` from a flight with sensitivities.
    fn jacobian_at(&mut self, z: &[f64]) -> Result<DMatrix<f64>, Error> {
        let f = self.fly(z, true)?;
        let s = f
            .s_f
            .ok_or_else(|| Error::Other("direct: sensitivities missing".into()))?;
        Ok(self.jacobian(&s))
    }
}

/// The scale of `a_c`: the Sun-pointing estimate of `a*` from eq (39), L/T².
fn a_ref(e0: f64, om: f64) -> f64 {
    TAU * om * e0 / (g_exact(e0) * (1.0 - e0 * e0).powi(2))
}

/// Flies the series law `coefficients` at characteristic acceleration `a_c` (L/T²) for
/// one revolution from `[1, e0, 0, 0]` with the variational equations: returns the final
/// state `x_f = [a, e, ω, t]` and `∂x_f/∂z` (4 × (N + 1)) for `z = (c_0 … c_{N−1}, a_c)`
/// (the last column per unit of `a_c` in L/T²).
///
/// # Errors
///
/// [`Error::Case`] for more than [`MAX_BASIS`] coefficients, [`Error::Ode`] if the
/// integration fails.
pub fn terminal_sensitivity(
    dynamics: Dynamics,
    e0: f64,
    om: f64,
    coefficients: &[f64],
    a_c: f64,
    ode: &Options,
) -> Result<([f64; 4], DMatrix<f64>), Error> {
    let n = coefficients.len();
    if n > MAX_BASIS {
        return Err(
            CaseError::bounds("coefficients.len()", n as f64, format!("<= {MAX_BASIS}")).into(),
        );
    }
    let mut tr = Transcription::new(dynamics, e0, om, n, ode.clone());
    let mut z = coefficients.to_vec();
    z.push(a_c / tr.a_ref);
    let f = tr.fly(&z, true)?;
    let mut s = f
        .s_f
        .ok_or_else(|| Error::Other("direct: sensitivities missing".into()))?;
    let a_ref = tr.a_ref;
    s.column_mut(n).scale_mut(1.0 / a_ref);
    Ok((f.x_f, s))
}

/// Least-squares multipliers `μ = argmin ‖g − Jᵀμ‖` (used at the start).
fn ls_multipliers(j: &DMatrix<f64>, g: &DVector<f64>) -> Option<DVector<f64>> {
    (j * j.transpose()).lu().solve(&(j * g))
}

/// Solves the QP's KKT system `[B −Jᵀ; J 0][d; μ] = [−g; −ψ]`.
fn qp_step(
    b: &DMatrix<f64>,
    j: &DMatrix<f64>,
    g: &DVector<f64>,
    psi: &DVector<f64>,
) -> Option<(DVector<f64>, DVector<f64>)> {
    let (m, p) = (b.nrows(), j.nrows());
    let mut k = DMatrix::zeros(m + p, m + p);
    k.view_mut((0, 0), (m, m)).copy_from(b);
    k.view_mut((0, m), (m, p)).copy_from(&(-j.transpose()));
    k.view_mut((m, 0), (p, m)).copy_from(j);
    let mut rhs = DVector::zeros(m + p);
    rhs.rows_mut(0, m).copy_from(&(-g));
    rhs.rows_mut(m, p).copy_from(&(-psi));
    let sol = k.lu().solve(&rhs)?;
    Some((sol.rows(0, m).into_owned(), sol.rows(m, p).into_owned()))
}

/// Damped (Powell) BFGS update of `b` with step `s` and gradient change `y`
/// (Nocedal & Wright, Procedure 18.2).
fn damped_bfgs(b: &mut DMatrix<f64>, s: &DVector<f64>, y: &DVector<f64>) {
    let bs = &*b * s;
    let sbs = s.dot(&bs);
    if sbs <= 0.0 || !sbs.is_finite() {
        return;
    }
    let sy = s.dot(y);
    let theta = if sy >= 0.2 * sbs {
        1.0
    } else {
        0.8 * sbs / (sbs - sy)
    };
    let r = y * theta + &bs * (1.0 - theta);
    let sr = s.dot(&r);
    if sr <= 0.0 || !sr.is_finite() {
        return;
    }
    *b += &r * r.transpose() / sr - &bs * bs.transpose() / sbs;
}

/// Minimal characteristic acceleration of the attitude-steered ideal sail by direct
/// shooting with an `n_basis`-term Chebyshev cone-angle law (see the module docs).
///
/// `e0` is the design eccentricity, `om` = Ω⊕ in rad per canonical time unit (both from
/// [`crate::propagate::Scaled`]). `n_basis = 0` forces `α ≡ 0` and gives the
/// Sun-pointing `a*` of eq (21); otherwise `3 ≤ n_basis ≤ MAX_BASIS`, so that the
/// `N + 1` unknowns outnumber the three constraints.
///
/// # Errors
///
/// [`Error::Case`] for options out of bounds (naming the field), [`Error::Ode`] if an
/// integration fails, [`Error::Other`] if a KKT system is singular. Not reaching the
/// tolerances is not an error: the result says `converged: false`.
///
/// ```
/// use smartdust::direct::{min_ac_direct, DirectOptions};
/// use smartdust::model::Dynamics;
/// let r = min_ac_direct(Dynamics::Paper, 6.0 / 17.0, 1.125925e-2, 8, &DirectOptions::default())?;
/// assert!(r.converged && r.psi_norm <= 1e-10);
/// # Ok::<(), smartdust::error::Error>(())
/// ```
pub fn min_ac_direct(
    dynamics: Dynamics,
    e0: f64,
    om: f64,
    n_basis: usize,
    opts: &DirectOptions,
) -> Result<DirectResult, Error> {
    opts.validate()?;
    if !(e0.is_finite() && e0 > 0.0 && e0 < 1.0) {
        return Err(CaseError::bounds("e0", e0, "in (0, 1)").into());
    }
    if !(om.is_finite() && om > 0.0) {
        return Err(CaseError::bounds("om", om, "> 0 and finite").into());
    }
    if (1..=2).contains(&n_basis) || n_basis > MAX_BASIS {
        return Err(CaseError::bounds(
            "n_basis",
            n_basis as f64,
            format!("0 (α ≡ 0) or in 3..={MAX_BASIS} (more unknowns than the 3 constraints)"),
        )
        .into());
    }
    let mut tr = Transcription::new(dynamics, e0, om, n_basis, opts.ode.clone());
    let a_ref = tr.a_ref;
    let m = n_basis + 1;
    let mut z = DVector::zeros(m);
    z[n_basis] = 1.0;
    if let Some(w) = &opts.warm_start {
        for (j, c) in w.coefficients.iter().take(n_basis).enumerate() {
            z[j] = *c;
        }
        z[n_basis] = w.a_c / a_ref;
    }
    let mut g = DVector::zeros(m);
    g[n_basis] = 1.0;

    let mut psi = tr.psi_at(z.as_slice())?;
    let mut jm = tr.jacobian_at(z.as_slice())?;
    let mut mu = ls_multipliers(&jm, &g).ok_or_else(|| {
        Error::Other("direct: constraint Jacobian rank-deficient at start".into())
    })?;
    let mut b = DMatrix::<f64>::identity(m, m);
    let mut first_update = true;
    let mut rho = 0.0_f64;
    let mut iterations = 0;
    let kkt = |jm: &DMatrix<f64>, mu: &DVector<f64>| (&g - jm.transpose() * mu).amax();
    let mut kkt_norm = kkt(&jm, &mu);
    let mut converged = psi.norm() <= opts.tol_psi && kkt_norm <= opts.tol_kkt;
    while !converged && iterations < opts.max_iterations {
        iterations += 1;
        let (d, mu_qp) = qp_step(&b, &jm, &g, &psi).ok_or_else(|| {
            Error::Other(format!(
                "direct: singular KKT system at SQP iteration {iterations}"
            ))
        })?;
        rho = rho.max(1.5 * mu_qp.amax() + 1e-3);
        let merit = |q: f64, p: &DVector<f64>| q + rho * p.lp_norm(1);
        let phi0 = merit(z[n_basis], &psi);
        // Merit changes at the rounding level of φ are not resolved: without this
        // allowance the search stalls once `q` has converged to the last bits while the
        // stationarity residual is still above `tol_kkt`.
        let phi0 = phi0 + MERIT_ROUNDING * (1.0 + phi0.abs());
        let slope = g.dot(&d) - rho * psi.lp_norm(1);
        // Full step, then the second-order correction, then backtracking.
        let mut accepted = None;
        let z1 = &z + &d;
        let psi1 = tr.psi_at(z1.as_slice())?;
        if merit(z1[n_basis], &psi1) <= phi0 + ARMIJO * slope {
            accepted = Some((z1, psi1));
        } else {
            let corr = (&jm * jm.transpose()).lu().solve(&psi1);
            if let Some(c) = corr {
                let zc = &z1 - jm.transpose() * c;
                let psic = tr.psi_at(zc.as_slice())?;
                if merit(zc[n_basis], &psic) <= phi0 + ARMIJO * slope {
                    accepted = Some((zc, psic));
                }
            }
            if accepted.is_none() {
                let mut step = 0.5;
                for _ in 0..MAX_HALVINGS {
                    let zt = &z + &d * step;
                    let psit = tr.psi_at(zt.as_slice())?;
                    if merit(zt[n_basis], &psit) <= phi0 + ARMIJO * step * slope {
                        accepted = Some((zt, psit));
                        break;
                    }
                    step *= 0.5;
                }
            }
        }
        let Some((z_new, psi_new)) = accepted else {
            // The merit cannot be decreased at the integration's resolution.
            break;
        };
        let j_new = tr.jacobian_at(z_new.as_slice())?;
        let s = &z_new - &z;
        let y = (jm.transpose() - j_new.transpose()) * &mu_qp;
        if first_update {
            let sy = s.dot(&y);
            if sy > 0.0 {
                b = DMatrix::identity(m, m) * (y.dot(&y) / sy);
            }
            first_update = false;
        }
        damped_bfgs(&mut b, &s, &y);
        z = z_new;
        psi = psi_new;
        jm = j_new;
        mu = mu_qp;
        kkt_norm = kkt(&jm, &mu);
        converged = psi.norm() <= opts.tol_psi && kkt_norm <= opts.tol_kkt;
    }

    let coefficients = z.as_slice()[..n_basis].to_vec();
    let final_flight = tr.fly(z.as_slice(), false)?;
    let psi3 = tr.residual3(&final_flight.x_f);
    let psi_norm = tr.psi(&final_flight.x_f).norm();
    let alpha_nodes_deg = (0..opts.n_samples)
        .map(|k| {
            let nu = TAU * k as f64 / (opts.n_samples - 1) as f64;
            (nu.to_degrees(), cone_angle(&coefficients, nu).to_degrees())
        })
        .collect();
    Ok(DirectResult {
        a_c: z[n_basis] * a_ref,
        coefficients,
        alpha_nodes_deg,
        x_f: final_flight.x_f,
        psi: psi3,
        psi_norm,
        kkt_norm,
        multipliers: mu.as_slice().to_vec(),
        a_ref,
        iterations,
        integrations: tr.integrations,
        rhs_evals: tr.rhs_evals,
        converged: converged && psi_norm <= opts.tol_psi && tr.n_constraints() == mu.len(),
    })
}
