//! Minimum characteristic acceleration of the attitude-steered ideal sail (the classical
//! GeoSail): the same terminal constraints (14) as the smart dust, with the cone angle `α`
//! a continuous control chosen by maximising `H` — McInnes' locally optimal law applied to
//! the primer vector `(∂H/∂a_r, ∂H/∂a_t)` of the costates ([`crate::thrust::steered`]).
//!
//! Unknowns `[λ_a, λ_e, λ_ω, λ_t](0)` and `a_c`; residuals eq (14), `λ_t(2π) = −Ω⊕ λ_ω(2π)`
//! and `λ_ac(2π) = −1` with `λ_ac(0) = 1` (as eq 20 for `a_pmin`). The costate equations
//! are `−∂H/∂x` at fixed `α` (valid at the optimal `α` because `∂H/∂α = 0` there).
//!
//! Cold start: the linearised problem about the Sun-pointing sail at `a*` (the same adjoint
//! sweep as [`super::linear`]): with `λ = Σ μ_i p_i`, the primer is `Σ μ_i P_i(ν)`, the
//! optimal `α(ν)` follows from it, and four equations (three linearised constraints and the
//! `λ_ac` normalisation) fix `μ` and `a_c`; Newton's method with a finite-difference
//! Jacobian on grid quadrature solves them.

use std::time::Instant;

use nalgebra::{DMatrix, DVector};

use nalgebra::SVector;
use num_dual::{Dual2SVec64, DualNum};

use super::problem::{solve_problem, JacobianKind, ShootingProblem, Shot};
use super::variational::{self, Flow};
use super::{linear, ShootError, SolveOptions, SolveStats, Status};
use crate::error::Error;
use crate::model::Dynamics;
use crate::ocp::steered_generated::{exact, paper};
use crate::ode::{drive, Action, AnyStepper, OdeSystem, Plan, Stepper};
use crate::propagate::Scaled;
use crate::thrust::steered::{
    locally_optimal_cone_angle, optimal_alpha, optimal_alpha_counted, primer_angle_from_sun_line,
    sail_components, sun_line_angle,
};

/// State–costate system of the steered sail: `y = [x(4), λ(4), λ_ac]`.
#[derive(Debug, Clone, Copy)]
pub struct SteeredSystem {
    pub dynamics: Dynamics,
    pub om: f64,
    /// Characteristic acceleration, L/T².
    pub ac: f64,
}

impl SteeredSystem {
    /// Whether the inner Newton iteration of [`optimal_alpha`] converged at `(ν, y)`.
    pub fn alpha_converged(&self, nu: f64, y: &[f64]) -> bool {
        let x = [y[0], y[1], y[2], y[3]];
        let lam = [y[4], y[5], y[6], y[7]];
        optimal_alpha_counted(self.dynamics, nu, &x, &lam, self.ac, 1.0, self.om).converged
    }

    /// The optimal cone angle at `(ν, y)`.
    pub fn alpha(&self, nu: f64, y: &[f64]) -> f64 {
        let x = [y[0], y[1], y[2], y[3]];
        let lam = [y[4], y[5], y[6], y[7]];
        optimal_alpha(self.dynamics, nu, &x, &lam, self.ac, 1.0, self.om)
    }
}

impl SteeredSystem {
    /// The right-hand side at the cone angle `al` (the optimal one in a flight).
    fn rhs_at(&self, nu: f64, y: &[f64], al: f64, dy: &mut [f64]) {
        let x = [y[0], y[1], y[2], y[3]];
        let lam = [y[4], y[5], y[6], y[7]];
        let (f, g, h) = match self.dynamics {
            Dynamics::Paper => (
                paper::state_rhs(nu, &x, self.ac, al, 1.0, self.om),
                paper::costate_rhs(nu, &x, &lam, self.ac, al, 1.0, self.om),
                paper::h1(nu, &x, &lam, self.ac, al, 1.0, self.om),
            ),
            Dynamics::Exact => (
                exact::state_rhs(nu, &x, self.ac, al, 1.0, self.om),
                exact::costate_rhs(nu, &x, &lam, self.ac, al, 1.0, self.om),
                exact::h1(nu, &x, &lam, self.ac, al, 1.0, self.om),
            ),
        };
        dy[..4].copy_from_slice(&f);
        dy[4..8].copy_from_slice(&g);
        dy[8] = -h;
    }
}

impl OdeSystem for SteeredSystem {
    fn dim(&self) -> usize {
        9
    }
    fn rhs(&self, nu: f64, y: &[f64], dy: &mut [f64]) {
        self.rhs_at(nu, y, self.alpha(nu, y), dy);
    }
}

/// `H = λ·f(x, a_c, α)` of the steered sail, generic so that num-dual differentiates it:
/// `z = [x (4), λ (4), a_c, α]`. The same Hamiltonian as the generated one (a test checks
/// the two agree), built from the generic Gauss equations and sail thrust.
pub fn hamiltonian_generic<D: DualNum<f64> + Copy>(
    dynamics: Dynamics,
    nu: f64,
    z: &[D; 10],
    om: f64,
) -> D {
    let x = [z[0], z[1], z[2], z[3]];
    let (ar, at) = sail_components(nu, z[2], z[3], z[8], z[9], om);
    let f = crate::model::rates_rt(dynamics, nu, x, ar, at, 1.0);
    f[0] * z[4] + f[1] * z[5] + f[2] * z[6] + f[3] * z[7]
}

/// The steered sail's state–costate system for the variational equations: the optimal
/// cone angle `α(ν, y, a_c)` is defined implicitly by `H_α = 0`, so the Jacobian of the
/// right-hand side `G(y, a_c, α(y, a_c))` is `G_y + G_α α_y` with, by the implicit-function
/// theorem, `α_y = −H_αy / H_αα` (and the same for `a_c`). All second derivatives of `H`
/// come from one num-dual Hessian in `[x, λ, a_c, α]`. Parameter `p = [a_c]`.
struct SteeredFlow {
    sys: SteeredSystem,
    /// Whether `G_α α_y` is included (always in a solve; a test drops it to show that it
    /// matters).
    implicit: bool,
}

impl Flow for SteeredFlow {
    fn dim(&self) -> usize {
        9
    }
    fn n_params(&self) -> usize {
        1
    }
    fn set_segment(&mut self, _k: usize) {}
    fn rhs_jacobian(&self, t: f64, y: &[f64], f: &mut [f64], jy: &mut [f64], jp: &mut [f64]) {
        let sys = &self.sys;
        let al = sys.alpha(t, y);
        sys.rhs_at(t, y, al, f);
        let z = SVector::<f64, 10>::from_fn(|i, _| match i {
            0..=7 => y[i],
            8 => sys.ac,
            _ => al,
        });
        let (_, _, h) = num_dual::hessian(
            |v: SVector<Dual2SVec64<10>, 10>| {
                let z: [Dual2SVec64<10>; 10] = std::array::from_fn(|i| v[i]);
                hamiltonian_generic(sys.dynamics, t, &z, sys.om)
            },
            &z,
        );
        // Rows of ∂G/∂[x, λ, a_c, α]: f = H_λ, λ' = −H_x, λ_ac' = −H_ac.
        let row = |r: usize, c: usize| match r {
            0..=3 => h[(4 + r, c)],
            4..=7 => -h[(r - 4, c)],
            _ => -h[(8, c)],
        };
        let haa = h[(9, 9)];
        // dα/d[x, λ, a_c] (zero where H_αα vanishes: no interior maximum to follow).
        let dalpha = |c: usize| {
            if self.implicit && haa != 0.0 {
                -h[(9, c)] / haa
            } else {
                0.0
            }
        };
        for r in 0..9 {
            let g_alpha = row(r, 9);
            for c in 0..8 {
                jy[r * 9 + c] = row(r, c) + g_alpha * dalpha(c);
            }
            jy[r * 9 + 8] = 0.0; // λ_ac enters no rate
            jp[r] = row(r, 8) + g_alpha * dalpha(8);
        }
    }
    fn switch_gradient(&self, _k: usize, _t: f64, _y: &[f64]) -> (Vec<f64>, Vec<f64>, f64) {
        // A smooth control: the flight has no switches.
        (vec![0.0; 9], vec![0.0], 1.0)
    }
}

/// One sample of a steered-sail solution.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SteeredSample {
    pub nu_deg: f64,
    pub alpha_deg: f64,
    pub a_over_a0: f64,
    pub e_over_e0: f64,
    pub omega_minus_delta_deg: f64,
}

/// Result of the steered-sail `min_a_c` solve.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SteeredSolution {
    pub status: Status,
    pub dynamics: Dynamics,
    /// Minimum characteristic acceleration, L/T² and mm/s².
    pub a_c: f64,
    pub a_c_mm_s2: f64,
    /// The Sun-pointing value `a*` (mm/s²) of the same orbit, for comparison.
    pub a_c_sun_pointing_mm_s2: f64,
    pub lambda0: [f64; 4],
    pub residual: Vec<f64>,
    pub residual_norm: f64,
    pub jacobian_rank: usize,
    pub singular_values: Vec<f64>,
    /// `α(ν)` and the elements on a uniform grid.
    pub samples: Vec<SteeredSample>,
    pub max_abs_omega_minus_delta_deg: f64,
    pub t_f_days: f64,
    /// How the shooting Jacobian was obtained.
    pub jacobian: JacobianKind,
    /// How the solution was obtained, for people.
    pub method: String,
    pub stats: SolveStats,
}

/// Samples `(ν, y, α)` collected during a flight.
type Samples = Vec<(f64, [f64; 9], f64)>;

struct SteeredProblem<'a> {
    scaled: &'a Scaled,
    opts: &'a SolveOptions,
    scale: [f64; 5],
    lambda_scale: f64,
}

impl SteeredProblem<'_> {
    fn unpack(&self, u: &DVector<f64>) -> ([f64; 4], f64) {
        let z: Vec<f64> = u.iter().zip(&self.scale).map(|(a, b)| a * b).collect();
        ([z[0], z[1], z[2], z[3]], z[4])
    }

    /// Flies one revolution; with `grid`, samples `(ν, y, α)` at its points.
    fn fly(
        &self,
        lam0: [f64; 4],
        ac: f64,
        stats: &mut SolveStats,
        grid: Option<(&[f64], &mut Samples)>,
    ) -> Result<[f64; 9], Error> {
        if ac.is_nan() || ac <= 0.0 {
            return Err(ShootError::Unphysical {
                what: "a_c",
                value: ac,
            }
            .into());
        }
        if !lam0.iter().all(|l| l.is_finite()) {
            return Err(ShootError::Unphysical {
                what: "initial costate",
                value: lam0.iter().fold(0.0, |m: f64, l| m.max(l.abs())),
            }
            .into());
        }
        let mut sys = SteeredSystem {
            dynamics: self.scaled.dynamics,
            om: self.scaled.om,
            ac,
        };
        let mut y0 = [0.0; 9];
        y0[..4].copy_from_slice(&self.scaled.x0());
        y0[4..8].copy_from_slice(&lam0);
        y0[8] = 1.0;
        let mut st: AnyStepper = self.opts.stepper()?;
        // No events: the dense output is kept only when the flight is sampled.
        let plan = Plan {
            breaks: &[],
            keep_dense: grid.is_some(),
        };
        let none = |_: &mut SteeredSystem, _: usize, _: f64, _: &mut [f64]| Action::Continue;
        let out = drive(
            &mut st,
            &mut sys,
            0.0,
            &y0,
            std::f64::consts::TAU,
            plan,
            none,
            none,
        );
        let tr = match out {
            Ok(tr) => tr,
            Err(e) => {
                stats.add(st.stats());
                return Err(e.into());
            }
        };
        stats.add(tr.stats);
        if let Some((g, out)) = grid {
            let mut buf = [0.0; 9];
            for &nu in g {
                // A grid end that rounds past 2π reads the final state.
                tr.eval(nu.min(tr.t_final), &mut buf)?;
                out.push((nu, buf, sys.alpha(nu, &buf)));
            }
        }
        let mut y = [0.0; 9];
        y.copy_from_slice(&tr.y_final);
        Ok(y)
    }

    fn residual_of(&self, y: &[f64; 9]) -> DVector<f64> {
        let psi = self.scaled.terminal_residual(y);
        DVector::from_vec(vec![
            psi[0],
            psi[1],
            psi[2],
            (y[7] + self.scaled.om * y[6]) / self.lambda_scale,
            y[8] + 1.0,
        ])
    }
}

impl ShootingProblem for SteeredProblem<'_> {
    type Flown = ();

    fn n_unknowns(&self) -> usize {
        5
    }

    fn flight(&self, u: &DVector<f64>, stats: &mut SolveStats) -> Result<Shot<()>, Error> {
        let (lam0, ac) = self.unpack(u);
        Ok(Shot {
            residual: self.residual_of(&self.fly(lam0, ac, stats, None)?),
            structure: 0,
            flown: (),
        })
    }

    /// The variational equations of [`SteeredFlow`] (with `dα/dy` by the
    /// implicit-function theorem): one integration of the 9 × 6 augmented system.
    fn variational_jacobian(
        &self,
        u: &DVector<f64>,
        _at: &Shot<()>,
        stats: &mut SolveStats,
    ) -> Option<Result<DMatrix<f64>, Error>> {
        Some(self.variational(u, stats, true))
    }
}

impl SteeredProblem<'_> {
    /// The variational Jacobian, with `dα/dy` (`implicit`) or without it.
    fn variational(
        &self,
        u: &DVector<f64>,
        stats: &mut SolveStats,
        implicit: bool,
    ) -> Result<DMatrix<f64>, Error> {
        {
            let (lam0, ac) = self.unpack(u);
            let mut flow = SteeredFlow {
                sys: SteeredSystem {
                    dynamics: self.scaled.dynamics,
                    om: self.scaled.om,
                    ac,
                },
                implicit,
            };
            let mut y0 = [0.0; 9];
            y0[..4].copy_from_slice(&self.scaled.x0());
            y0[4..8].copy_from_slice(&lam0);
            y0[8] = 1.0;
            let mut phi0 = vec![0.0; 9 * 5];
            for i in 0..4 {
                phi0[(4 + i) * 5 + i] = self.scale[i];
            }
            let mut dp = vec![0.0; 5];
            dp[4] = self.scale[4];
            let mut st = self.opts.variational_stepper()?;
            let r = variational::integrate(
                &mut flow,
                &mut st,
                0.0,
                &y0,
                &phi0,
                &dp,
                &[],
                std::f64::consts::TAU,
            );
            stats.add_variational(st.stats());
            let phi = DMatrix::from_row_slice(9, 5, &r?.phi);
            let mut g = DMatrix::zeros(5, 9);
            g[(0, 0)] = 1.0;
            g[(1, 1)] = 1.0;
            g[(2, 2)] = 1.0;
            g[(2, 3)] = -self.scaled.om;
            g[(3, 7)] = 1.0 / self.lambda_scale;
            g[(3, 6)] = self.scaled.om / self.lambda_scale;
            g[(4, 8)] = 1.0;
            Ok(g * phi)
        }
    }
}

/// The linearised steered problem: `F(μ, a_c) = [ψ_lin; ∫ ∂H/∂a_c − 2]`.
#[allow(clippy::needless_range_loop)] // quadrature over parallel arrays
fn linear_residual(
    sens: &linear::Sensitivity,
    prim: &[[[f64; 2]; 3]],
    om: f64,
    u: &[f64; 4],
) -> [f64; 4] {
    let m = sens.nu.len();
    let h = sens.nu[1] - sens.nu[0];
    let mut f = [sens.psi_ref[0], sens.psi_ref[1], sens.psi_ref[2], -2.0];
    for j in 0..m {
        let w = if j == 0 || j == m - 1 { 0.5 * h } else { h };
        let nu = sens.nu[j];
        let x = sens.x[j];
        let p = [
            u[0] * prim[j][0][0] + u[1] * prim[j][1][0] + u[2] * prim[j][2][0],
            u[0] * prim[j][0][1] + u[1] * prim[j][1][1] + u[2] * prim[j][2][1],
        ];
        let al = primer_angle_from_sun_line(nu, &x, p, om).map_or(0.0, locally_optimal_cone_angle);
        let phi = sun_line_angle(nu, x[2], x[3], om);
        let k = al.cos().powi(2);
        let dir = [k * (phi + al).cos(), k * (phi + al).sin()];
        let sun = [phi.cos(), phi.sin()];
        for i in 0..3 {
            let pi = prim[j][i];
            f[i] += w
                * (pi[0] * (u[3] * dir[0] - sens.a_ref * sun[0])
                    + pi[1] * (u[3] * dir[1] - sens.a_ref * sun[1]));
        }
        f[3] += w * (p[0] * dir[0] + p[1] * dir[1]);
    }
    f
}

fn solve_linear_steered(
    sens: &linear::Sensitivity,
    dynamics: Dynamics,
    om: f64,
) -> Result<([f64; 3], f64, usize), Error> {
    let prim: Vec<[[f64; 2]; 3]> = (0..sens.nu.len())
        .map(|j| {
            let mut out = [[0.0; 2]; 3];
            for (i, o) in out.iter_mut().enumerate() {
                *o = match dynamics {
                    Dynamics::Paper => paper::primer(
                        sens.nu[j],
                        &sens.x[j],
                        &sens.p[j][i],
                        sens.a_ref,
                        0.0,
                        1.0,
                        om,
                    ),
                    Dynamics::Exact => exact::primer(
                        sens.nu[j],
                        &sens.x[j],
                        &sens.p[j][i],
                        sens.a_ref,
                        0.0,
                        1.0,
                        om,
                    ),
                };
            }
            out
        })
        .collect();
    // Start: the Sun-pointing sail's minimum-norm multipliers (normalisation only).
    let mut vbar = [0.0; 3];
    let h = sens.nu[1] - sens.nu[0];
    for v in &sens.v {
        for i in 0..3 {
            vbar[i] += h * v[i];
        }
    }
    let vv: f64 = vbar.iter().map(|x| x * x).sum();
    let mut u = [
        2.0 * vbar[0] / vv,
        2.0 * vbar[1] / vv,
        2.0 * vbar[2] / vv,
        sens.a_ref,
    ];
    let scale = [
        u[0].abs().max(u[1].abs()).max(u[2].abs()),
        0.0,
        0.0,
        sens.a_ref,
    ];
    let us = [scale[0], scale[0], scale[0], scale[3]];
    let mut iters = 0;
    let mut f = linear_residual(sens, &prim, om, &u);
    for _ in 0..60 {
        let fnorm = f.iter().map(|x| x * x).sum::<f64>().sqrt();
        if fnorm < 1e-14 {
            break;
        }
        let mut jac = DMatrix::zeros(4, 4);
        for c in 0..4 {
            let mut up = u;
            let d = 1e-7 * us[c];
            up[c] += d;
            let fp = linear_residual(sens, &prim, om, &up);
            for r in 0..4 {
                jac[(r, c)] = (fp[r] - f[r]) / d;
            }
        }
        let svd = jac.svd(true, true);
        let step = svd
            .solve(
                &DVector::from_iterator(4, f.iter().map(|x| -x)),
                1e-12 * svd.singular_values.max(),
            )
            .map_err(|_| ShootError::Singular {
                what: "linearised steered-sail cold start",
            })?;
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let mut trial = u;
            for c in 0..4 {
                trial[c] += t * step[c];
            }
            let ft = linear_residual(sens, &prim, om, &trial);
            let n = ft.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n < (1.0 - 1e-4 * t) * fnorm && trial[3] > 0.0 {
                u = trial;
                f = ft;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        iters += 1;
        if !accepted {
            break;
        }
    }
    Ok(([u[0], u[1], u[2]], u[3], iters))
}

/// Solves `min_a_c` for the steered sail on `scaled`'s orbit.
pub fn solve_min_ac(
    scaled: &Scaled,
    opts: &SolveOptions,
    n_samples: usize,
) -> Result<SteeredSolution, Error> {
    let start = Instant::now();
    let mut stats = SolveStats::default();
    let a_star = super::a_star(scaled, opts, &mut stats)?.a_star;
    let mut st = opts.stepper()?;
    let sens = linear::sensitivity(
        &mut st,
        scaled.dynamics,
        scaled.e0,
        scaled.om,
        a_star,
        opts.n_grid,
    )?;
    stats.add(sens.stats);
    let (mu, ac0, lin_iters) = solve_linear_steered(&sens, scaled.dynamics, scaled.om)?;
    stats.linear_newton_iterations = lin_iters;
    let mut lam0 = [0.0; 4];
    for (i, p) in sens.p0.iter().enumerate() {
        for k in 0..4 {
            lam0[k] += mu[i] * p[k];
        }
    }
    let lambda_scale = lam0.iter().fold(0.0_f64, |m, l| m.max(l.abs())).max(1.0);
    let op = SteeredProblem {
        scaled,
        opts,
        scale: [lambda_scale, lambda_scale, lambda_scale, lambda_scale, ac0],
        lambda_scale,
    };
    let mut u0: Vec<f64> = lam0.iter().map(|l| l / lambda_scale).collect();
    u0.push(1.0);
    // Forward differences by default (`SolveOptions::steered_jacobian`); the exact one
    // (`SteeredFlow`) on request.
    let mut gn = opts.gauss_newton();
    gn.jacobian = opts.steered_jacobian;
    let run = solve_problem(&op, DVector::from_vec(u0), &gn, &mut stats)?;
    let (lam0, ac) = op.unpack(&run.unknowns);
    let m = n_samples.max(2);
    let grid: Vec<f64> = (0..m)
        .map(|j| std::f64::consts::TAU * j as f64 / (m - 1) as f64)
        .collect();
    let mut pts = Vec::with_capacity(m);
    let y_f = op.fly(lam0, ac, &mut stats, Some((&grid, &mut pts)))?;
    let residual = op.residual_of(&y_f);
    let residual_norm = residual.norm();
    // The inner Newton on ∂H/∂α = 0 along the answer: a sample where it hit its limit
    // makes the law itself uncertain there.
    let sys = SteeredSystem {
        dynamics: scaled.dynamics,
        om: scaled.om,
        ac,
    };
    let alpha_unconverged = pts
        .iter()
        .filter(|(nu, y, _)| !sys.alpha_converged(*nu, y))
        .count();
    let status = match run.status {
        Status::Converged if alpha_unconverged > 0 => Status::NotConverged(format!(
            "the cone-angle Newton iteration on ∂H/∂α = 0 stopped at its iteration limit at {alpha_unconverged} of {} samples",
            pts.len()
        )),
        s => s,
    };
    let samples: Vec<SteeredSample> = pts
        .iter()
        .map(|(nu, y, al)| SteeredSample {
            nu_deg: nu.to_degrees(),
            alpha_deg: al.to_degrees(),
            a_over_a0: y[0],
            e_over_e0: y[1] / scaled.e0,
            omega_minus_delta_deg: (y[2] - scaled.om * y[3]).to_degrees(),
        })
        .collect();
    let max_wd = samples
        .iter()
        .fold(0.0_f64, |m, s| m.max(s.omega_minus_delta_deg.abs()));
    stats.wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let solver = run.rank;
    Ok(SteeredSolution {
        status,
        dynamics: scaled.dynamics,
        a_c: ac,
        a_c_mm_s2: scaled.units.accel_to_mm_s2(ac),
        a_c_sun_pointing_mm_s2: scaled.units.accel_to_mm_s2(a_star),
        lambda0: lam0,
        residual: residual.iter().copied().collect(),
        residual_norm,
        jacobian_rank: solver.rank,
        singular_values: solver.singular_values.clone(),
        samples,
        max_abs_omega_minus_delta_deg: max_wd,
        t_f_days: scaled.units.time_to_days(y_f[3], scaled.day_s),
        jacobian: gn.jacobian,
        method: format!(
            "costate shooting from the linearised cold start, {} Jacobian",
            match gn.jacobian {
                JacobianKind::Variational =>
                    "exact (variational equations with dα/dy = −H_αα⁻¹ H_αy)",
                JacobianKind::Forward => "forward-difference",
                JacobianKind::Central => "central-difference",
            }
        ),
        stats,
    })
}

#[cfg(test)]
#[path = "steered_tests.rs"]
mod tests;
