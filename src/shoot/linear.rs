//! Cold start without a prescribed switching structure: the linearised problem and its dual.
//!
//! The thrust of a smart dust is a perturbation of order 1e-3 of gravity, so the terminal
//! constraints (14) are very nearly linear in the thrust history. Around a reference
//! trajectory flown with a constant thrust `A_ref`,
//!
//! `ψ(A(·)) ≈ ψ_ref + ∫₀^{2π} v(ν) (A(ν) − A_ref) dν`,  `v_i(ν) = p_i(ν)·∂f/∂A`,
//!
//! where `p_i` solves the adjoint (costate) equation backward from `p_i(2π) = ∇ψ_i`. With
//! this model the optimal-control problems become linear programs in `τ(ν) ∈ [0, 1]`, whose
//! optimality conditions say: `τ = 1` exactly where `μ·w(ν)` exceeds the threshold of the
//! problem, with the costates `λ(ν) = Σ μ_i p_i(ν)`. We solve for the three multipliers
//! `μ` (plus `a_pmin` for min/max a_pmin) by Newton's method on quadrature over a fine grid,
//! with the bang-bang law smoothed as `τ = ½(1 + tanh(g/ε))` and ε driven to zero. No
//! structure is assumed: zero, one, two or more on-arcs come out of the sign pattern of
//! `μ·w − threshold`. The result seeds the exact, event-located nonlinear shooting.

#![allow(clippy::needless_range_loop)] // quadrature kernels read best with explicit indices

use nalgebra::{DMatrix, DVector};

use super::ShootError;
use crate::error::Error;
use crate::model::Dynamics;
use crate::ocp::pmp::{costate_rhs, df_damag, state_rhs};
use crate::ocp::ProblemKind;
use crate::ode::{drive, Action, OdeSystem, Plan, Stats, Stepper, Termination};

/// State plus three adjoint vectors along a constant-thrust reference.
struct AdjointSweep {
    dynamics: Dynamics,
    om: f64,
    amag: f64,
}

impl OdeSystem for AdjointSweep {
    fn dim(&self) -> usize {
        16
    }
    fn rhs(&self, nu: f64, y: &[f64], dy: &mut [f64]) {
        let x = [y[0], y[1], y[2], y[3]];
        dy[..4].copy_from_slice(&state_rhs(self.dynamics, nu, &x, self.amag, self.om));
        for i in 0..3 {
            let o = 4 + 4 * i;
            let p = [y[o], y[o + 1], y[o + 2], y[o + 3]];
            dy[o..o + 4].copy_from_slice(&costate_rhs(
                self.dynamics,
                nu,
                &x,
                &p,
                self.amag,
                self.om,
            ));
        }
    }
}

/// The state alone along the constant-thrust reference (the forward pass of
/// [`sensitivity`]: the adjoints start at the end).
struct Reference<'a>(&'a AdjointSweep);

impl OdeSystem for Reference<'_> {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, nu: f64, y: &[f64], dy: &mut [f64]) {
        let s = self.0;
        let x = [y[0], y[1], y[2], y[3]];
        dy.copy_from_slice(&state_rhs(s.dynamics, nu, &x, s.amag, s.om));
    }
}

/// The reference sensitivities on a uniform grid of `ν`.
#[derive(Debug, Clone)]
pub struct Sensitivity {
    /// Grid `ν_j = 2π j / (N − 1)`.
    pub nu: Vec<f64>,
    /// `v_i(ν_j) = p_i·∂f/∂A`, row per grid point.
    pub v: Vec<[f64; 3]>,
    /// Reference state `x(ν_j)`.
    pub x: Vec<[f64; 4]>,
    /// Adjoints `p_i(ν_j)`, `i = 0..3`.
    pub p: Vec<[[f64; 4]; 3]>,
    /// `ψ` of the reference flight: `[a − 1, e − e0, ω − Ω⊕ t]` at `2π`.
    pub psi_ref: [f64; 3],
    /// Reference thrust magnitude.
    pub a_ref: f64,
    /// `p_i(0)`: costates at `ν = 0` of the three adjoint solutions.
    pub p0: [[f64; 4]; 3],
    pub stats: Stats,
}

/// Flies the constant-thrust reference forward (the state alone: 4 equations, not 16 of
/// which 12 stay zero), then the state and the three adjoints backward, sampling `v` on
/// `n_grid` points with dense output. With the Adams integrator the forward pass is the
/// same flight either way, bit for bit (its error norms are max norms, to which the zero
/// adjoints add nothing); DOP853's RMS norm weights the state by the dimension, so its
/// steps differ.
#[allow(clippy::too_many_arguments)]
pub fn sensitivity<S: Stepper>(
    stepper: &mut S,
    dynamics: Dynamics,
    e0: f64,
    om: f64,
    a_ref: f64,
    n_grid: usize,
) -> Result<Sensitivity, Error> {
    use std::f64::consts::TAU;
    let mut sys = AdjointSweep {
        dynamics,
        om,
        amag: a_ref,
    };
    let y0 = [1.0, e0, 0.0, 0.0];
    let mut reference = Reference(&sys);
    let none = |_: &mut Reference, _: usize, _: f64, _: &mut [f64]| Action::Continue;
    let fwd = Plan {
        breaks: &[],
        keep_dense: false,
    };
    let tr = drive(stepper, &mut reference, 0.0, &y0, TAU, fwd, none, none)?;
    expect_reached(tr.termination)?;
    let xf = [tr.y_final[0], tr.y_final[1], tr.y_final[2], tr.y_final[3]];
    let psi_ref = [xf[0] - 1.0, xf[1] - e0, xf[2] - om * xf[3]];
    // Backward: p_i(2π) = ∇ψ_i.
    let mut yf = [0.0; 16];
    yf[..4].copy_from_slice(&xf);
    yf[4] = 1.0; // ψ1 = a − 1
    yf[9] = 1.0; // ψ2 = e − e0
    yf[14] = 1.0; // ψ3 = ω − Ω⊕ t
    yf[15] = -om;
    let none = |_: &mut AdjointSweep, _: usize, _: f64, _: &mut [f64]| Action::Continue;
    let back = drive(
        stepper,
        &mut sys,
        TAU,
        &yf,
        0.0,
        Plan::default(),
        none,
        none,
    )?;
    expect_reached(back.termination)?;
    let nu: Vec<f64> = (0..n_grid)
        .map(|j| TAU * j as f64 / (n_grid - 1) as f64)
        .collect();
    let mut v = vec![[0.0; 3]; n_grid];
    let mut xs = vec![[0.0; 4]; n_grid];
    let mut ps = vec![[[0.0; 4]; 3]; n_grid];
    let mut buf = [0.0; 16];
    // Read back from the dense output of the backward sweep (2π itself is its start).
    for (j, &t) in nu.iter().enumerate() {
        if j + 1 == n_grid {
            buf = yf;
        } else {
            back.eval(t.clamp(0.0, TAU), &mut buf)?;
        }
        let x = [buf[0], buf[1], buf[2], buf[3]];
        let d = df_damag(dynamics, t, &x, a_ref, om);
        xs[j] = x;
        for i in 0..3 {
            let o = 4 + 4 * i;
            v[j][i] = (0..4).map(|k| buf[o + k] * d[k]).sum();
            ps[j][i] = [buf[o], buf[o + 1], buf[o + 2], buf[o + 3]];
        }
    }
    let y = &back.y_final;
    let mut p0 = [[0.0; 4]; 3];
    for (i, p) in p0.iter_mut().enumerate() {
        p.copy_from_slice(&y[4 + 4 * i..8 + 4 * i]);
    }
    Ok(Sensitivity {
        nu,
        v,
        x: xs,
        p: ps,
        psi_ref,
        a_ref,
        p0,
        stats: stepper.stats(),
    })
}

fn expect_reached(t: Termination) -> Result<(), Error> {
    match t {
        Termination::Reached => Ok(()),
        _ => Err(ShootError::UnexpectedStop {
            nu_deg: f64::NAN,
            what: "the reference flight did not reach 2π",
        }
        .into()),
    }
}

/// Solution of the linearised problem.
#[derive(Debug, Clone)]
pub struct LinearGuess {
    /// Multipliers `μ` of the three terminal constraints.
    pub mu: [f64; 3],
    /// `a_pmin` (given for min on-time, solved for min/max a_pmin), L/T².
    pub a_pmin: f64,
    /// Initial costates `λ(0) = Σ μ_i p_i(0)`.
    pub lambda0: [f64; 4],
    /// Residual norm of the linearised conditions at the final ε.
    pub residual: f64,
    pub newton_iterations: usize,
    /// Newton steps at some ε whose line search found no decrease (the iteration went on
    /// at the next ε from where it was).
    pub line_search_failures: usize,
}

impl LinearGuess {
    /// Residual of the linearised conditions below which the guess counts as solved.
    pub const TOL: f64 = 1e-10;

    /// Whether the linearised conditions were solved at the final ε.
    pub fn converged(&self) -> bool {
        self.residual <= Self::TOL
    }
}

/// `|x|` from which `tanh(x)` rounds to exactly `±1` in double precision.
const TANH_SATURATES: f64 = 22.0;

/// Solves the linearised problem `kind` by smoothed Newton continuation in ε.
/// `a_pmin` is the fixed value for min on-time and the first guess otherwise.
pub fn solve_linear(
    sens: &Sensitivity,
    kind: ProblemKind,
    n: f64,
    a_pmin: f64,
) -> Result<LinearGuess, Error> {
    let m = sens.nu.len();
    let h = sens.nu[1] - sens.nu[0];
    // Trapezoid weights.
    let wq: Vec<f64> = (0..m)
        .map(|j| if j == 0 || j == m - 1 { 0.5 * h } else { h })
        .collect();
    let with_a = kind != ProblemKind::MinOnTime;
    let dim = if with_a { 4 } else { 3 };
    // Unknowns u = [μ1, μ2, μ3, (a)], unscaled: the SVD step with its relative cut is
    // insensitive to the scaling of the unknowns, and the smoothing width ε is set on the
    // indicator g = gcoef·μ·v − threshold, which is dimensionless.
    let sign = match kind {
        ProblemKind::MaxAPmin => -1.0,
        _ => 1.0,
    };
    // g(ν) = indicator whose sign picks τ; dg/dμ_i = gcoef * v_i.
    let gcoef = |a: f64| match kind {
        ProblemKind::MinOnTime => a * (n - 1.0),
        _ => sign,
    };
    let thresh = if kind == ProblemKind::MinOnTime {
        1.0
    } else {
        0.0
    };
    // The residual and its Jacobian at `u` (a line-search trial computes both: accepted,
    // it is the next Newton point).
    let residual_and_jac = |u: &[f64], eps: f64| -> (DVector<f64>, DMatrix<f64>) {
        let mu = [u[0], u[1], u[2]];
        let a = if with_a { u[3] } else { a_pmin };
        let gc = gcoef(a);
        // Fixed-size accumulators (no bounds-checked matrix indexing in the quadrature
        // loop); the sums are formed in the same order as before.
        let mut f = [0.0; 4];
        let mut jac = [[0.0; 4]; 4];
        f[..3].copy_from_slice(&sens.psi_ref);
        if with_a {
            f[3] = -2.0;
        }
        for j in 0..m {
            let v = &sens.v[j];
            let mv = mu[0] * v[0] + mu[1] * v[1] + mu[2] * v[2];
            let g = gc * mv - thresh;
            let x = g / eps;
            // tanh(x) is exactly ±1 in f64 for |x| ≥ 22 (1 − tanh 22 ≈ 1.6e−19 is far
            // below half an ulp of 1): skip the libm call, bit for bit the same result.
            let th = if x.abs() >= TANH_SATURATES {
                x.signum()
            } else {
                x.tanh()
            };
            let tau = 0.5 * (1.0 + th);
            let dtau_dg = 0.5 * (1.0 - th * th) / eps;
            let amag = a * (1.0 + tau * (n - 1.0));
            let w = wq[j];
            // Where τ is saturated, dτ/dg is exactly 0 and so is every term of the μ
            // columns that holds it (all finite): adding them leaves the sums unchanged,
            // bit for bit, so they are skipped.
            let mu_terms = dtau_dg != 0.0;
            for k in 0..3 {
                f[k] += w * v[k] * (amag - sens.a_ref);
                if mu_terms {
                    for i in 0..3 {
                        jac[k][i] += w * v[k] * a * (n - 1.0) * dtau_dg * gc * v[i];
                    }
                }
                if with_a {
                    jac[k][3] += w * v[k] * (1.0 + tau * (n - 1.0));
                }
            }
            if with_a {
                f[3] += w * mv * (1.0 + tau * (n - 1.0));
                for i in 0..3 {
                    jac[3][i] += if mu_terms {
                        w * (v[i] * (1.0 + tau * (n - 1.0)) + mv * (n - 1.0) * dtau_dg * gc * v[i])
                    } else {
                        w * (v[i] * (1.0 + tau * (n - 1.0)))
                    };
                }
            }
        }
        (
            DVector::from_fn(dim, |k, _| f[k]),
            DMatrix::from_fn(dim, dim, |k, i| jac[k][i]),
        )
    };
    // Residual scale: ψ is dimensionless; the normalisation row is O(1).
    let mut u = vec![0.0; dim];
    if with_a {
        u[3] = a_pmin;
    }
    let g_scale = if kind == ProblemKind::MinOnTime {
        1.0
    } else {
        0.3
    };
    let mut eps = g_scale;
    let mut iters = 0;
    let mut res = f64::INFINITY;
    let mut line_search_failures = 0;
    let eps_min = 2e-4 * g_scale;
    loop {
        // Newton at this ε. A trial point is evaluated with its Jacobian, so an accepted
        // one needs no second pass at the next iteration (the residual is the same
        // arithmetic with or without it).
        let mut at_u: Option<(DVector<f64>, DMatrix<f64>)> = None;
        for _ in 0..30 {
            let (f, jac) = at_u.take().unwrap_or_else(|| residual_and_jac(&u, eps));
            let fnorm = f.norm();
            res = fnorm;
            if fnorm < 1e-13 {
                break;
            }
            let svd = jac.clone().svd(true, true);
            let step = svd
                .solve(&(-&f), 1e-12 * svd.singular_values.max())
                .map_err(|_| ShootError::Singular {
                    what: "linearised cold start",
                })?;
            // Backtracking on |F|.
            let mut t = 1.0;
            let mut accepted = false;
            for _ in 0..30 {
                let trial: Vec<f64> = u.iter().zip(step.iter()).map(|(a, b)| a + t * b).collect();
                let (ft, jt) = residual_and_jac(&trial, eps);
                if ft.norm() < (1.0 - 1e-4 * t) * fnorm {
                    u = trial;
                    at_u = Some((ft, jt));
                    accepted = true;
                    break;
                }
                t *= 0.5;
            }
            iters += 1;
            if !accepted {
                line_search_failures += 1;
                break;
            }
        }
        if eps <= eps_min {
            break;
        }
        eps = (eps * 0.25).max(eps_min);
    }
    let mu = [u[0], u[1], u[2]];
    let a = if with_a { u[3] } else { a_pmin };
    let mut lambda0 = [0.0; 4];
    for (i, p) in sens.p0.iter().enumerate() {
        for k in 0..4 {
            lambda0[k] += mu[i] * p[k];
        }
    }
    Ok(LinearGuess {
        mu,
        a_pmin: a,
        lambda0,
        residual: res,
        newton_iterations: iters,
        line_search_failures,
    })
}
