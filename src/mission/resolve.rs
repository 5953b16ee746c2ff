//! The perigee re-solve: seed 002's `min_on_time` problem (eqs 24–26) from a given
//! osculating state instead of the design orbit.
//!
//! Seed 002 starts every revolution on the design orbit, `x(0) = [a0, e0, 0, 0]` at
//! `ν = 0`. A guided smart dust is never quite there: at each perigee the loop hands this
//! problem the osculating state it actually has, `x(ν0) = [a/a0, e, ω0, 0]` at the
//! osculating true anomaly `ν0` (near 0), with `ω0` measured from the Sun direction at that
//! epoch, and asks for the least on-time `−∫τ dν` over `ν ∈ [ν0, 2π]` that ends on the
//! design orbit with the apse line on the Sun line again: eq (14) unchanged,
//! `a(2π) = a0, e(2π) = e0, ω(2π) = Ω t(2π)`, with `Ω` the real Sun's rate at the epoch
//! and the thrust scaled by its distance. The costates obey the same Euler–Lagrange
//! equations and transversality (eq 20: `λ_t(2π) = −Ω λ_ω(2π)`), so the unknowns are the
//! four initial costates and the residuals the four conditions of
//! [`crate::shoot::spsd`]; only the initial state and the start anomaly differ.
//!
//! The flight switches at the located roots of `S_W − 1` (eq 26) as the costate shooting
//! of [`crate::shoot::spsd`] does, and the exact Jacobian comes from the variational
//! equations with the saltation at the switches ([`crate::shoot::variational`]).

use nalgebra::{DMatrix, DVector};

use crate::case::ProblemKind;
use crate::error::Error;
use crate::ocp::pmp::{Control, PmpSystem, DIM};
use crate::ode::{drive, Action, AnyStepper, Options, Plan, Stepper};
use crate::propagate::Scaled;
use crate::shoot::spsd::costate::PmpFlow;
use crate::shoot::variational;
use crate::shoot::{
    solve_problem, GaussNewton, JacobianKind, ShootError, ShootingProblem, Shot, SolveStats,
};

/// One revolution's problem in canonical units of the design orbit (`L = a0`,
/// `T = sqrt(a0³/μ)`).
#[derive(Debug, Clone, Copy)]
pub struct Revolution {
    /// Dynamics, design `e0`, Sun rate `Ω` (rad/T) and units.
    pub scaled: Scaled,
    /// `n` of eq (9).
    pub n: f64,
    /// `a_pmin` at the Sun's distance of the epoch (L/T²).
    pub a_pmin: f64,
    /// Start anomaly `ν0` (rad, in `(−π, π)`).
    pub nu0: f64,
    /// `[a/a0, e, ω0 (rad, from the Sun direction), t = 0]` at `ν0`.
    pub x0: [f64; 4],
    /// Terminal `[a/a0, e, ω − Ω t (rad)]` aimed at: `[1, e0, 0]` restores the design
    /// (eq 14); the loop aims part of the way when that is out of reach in one revolution.
    pub target: [f64; 3],
}

impl Revolution {
    /// The design target of eq (14): `a = a0`, `e = e0`, `ω = Ω t`.
    pub fn design_target(&self) -> [f64; 3] {
        [1.0, self.scaled.e0, 0.0]
    }
}

/// What one bang-bang flight of a [`Revolution`] gives.
#[derive(Debug, Clone)]
pub struct Law {
    /// `τ` on `[ν0, first switch)`.
    pub tau0: u8,
    /// Switch anomalies (rad), increasing in `(ν0, 2π)`.
    pub switches_rad: Vec<f64>,
    /// Time of each switch since the start (T).
    pub switch_t: Vec<f64>,
    /// Final state–costate vector at `ν = 2π`.
    pub y_f: [f64; DIM],
}

impl Law {
    /// Time at `ν = 2π` (T).
    pub fn t_f(&self) -> f64 {
        self.y_f[3]
    }

    /// The ECS on-fraction of the anomaly span `[ν0, 2π]`: `−J_ac / (2π − ν0)`.
    pub fn on_fraction(&self, nu0: f64) -> f64 {
        let mut edges = vec![nu0];
        edges.extend_from_slice(&self.switches_rad);
        edges.push(std::f64::consts::TAU);
        let on: f64 = edges
            .windows(2)
            .enumerate()
            .filter(|(k, _)| self.tau_after(*k) == 1)
            .map(|(_, w)| w[1] - w[0])
            .sum();
        on / (std::f64::consts::TAU - nu0)
    }

    /// `τ` after `k` switches.
    pub fn tau_after(&self, k: usize) -> u8 {
        if k.is_multiple_of(2) {
            self.tau0
        } else {
            1 - self.tau0
        }
    }
}

/// The outcome of one perigee re-solve.
#[derive(Debug, Clone)]
pub struct Resolved {
    pub law: Law,
    /// Initial costates `[λ_a, λ_e, λ_ω, λ_t]` (canonical units): the next warm start.
    pub lambda0: [f64; 4],
    pub residual_norm: f64,
    pub converged: bool,
    /// Why not, when not.
    pub reason: Option<String>,
    pub iterations: u64,
    pub stats: SolveStats,
}

/// Most switches allowed in one revolution (chattering guard).
const MAX_SWITCHES: usize = 40;

/// The shooting problem of one [`Revolution`]: unknowns `λ(ν0) / λ_scale`.
struct Problem<'a> {
    rev: &'a Revolution,
    base: PmpSystem,
    ode: &'a Options,
    variational_tol: f64,
    lambda_scale: f64,
}

impl Problem<'_> {
    fn y0(&self, lam0: &[f64; 4]) -> [f64; DIM] {
        let mut y0 = [0.0; DIM];
        y0[..4].copy_from_slice(&self.rev.x0);
        y0[4..8].copy_from_slice(lam0);
        y0[8] = 1.0;
        y0
    }

    fn lam(&self, u: &DVector<f64>) -> [f64; 4] {
        let l = self.lambda_scale;
        [u[0] * l, u[1] * l, u[2] * l, u[3] * l]
    }

    fn fly(&self, lam0: &[f64; 4], stats: &mut SolveStats) -> Result<Law, Error> {
        if !lam0.iter().all(|l| l.is_finite()) {
            return Err(ShootError::Unphysical {
                what: "initial costate",
                value: lam0.iter().fold(0.0, |m: f64, l| m.max(l.abs())),
            }
            .into());
        }
        let mut sys = self.base;
        let y0 = self.y0(lam0);
        let nu0 = self.rev.nu0;
        let tau0 = u8::from(sys.switch_indicator(nu0, &y0) > 0.0);
        sys.control = Control::Bang(tau0);
        let mut st = AnyStepper::new(false, self.ode.clone())?;
        let plan = Plan {
            breaks: &[],
            keep_dense: false,
        };
        // Each located root of the switch indicator flips τ and restarts the stepper there.
        let (mut switches, mut switch_t) = (Vec::new(), Vec::new());
        let mut chattering = false;
        let out = drive(
            &mut st,
            &mut sys,
            nu0,
            &y0,
            std::f64::consts::TAU,
            plan,
            |sys, _, nu, y| {
                switches.push(nu);
                switch_t.push(y[3]);
                if switches.len() > MAX_SWITCHES {
                    chattering = true;
                    return Action::Stop;
                }
                let Control::Bang(tau) = sys.control else {
                    unreachable!("a bang-bang flight keeps a bang-bang control")
                };
                sys.control = Control::Bang(1 - tau);
                Action::Jump
            },
            |_, _, _, _| Action::Continue,
        );
        let tr = match out {
            Ok(tr) => tr,
            Err(e) => {
                stats.add(st.stats());
                return Err(e.into());
            }
        };
        stats.add(tr.stats);
        if chattering {
            return Err(ShootError::Chattering { max: MAX_SWITCHES }.into());
        }
        let mut y_f = [0.0; DIM];
        y_f.copy_from_slice(&tr.y_final);
        Ok(Law {
            tau0,
            switches_rad: switches,
            switch_t,
            y_f,
        })
    }

    /// Eq (14) scaled and the transversality of eq (20).
    fn residual(&self, y: &[f64; DIM]) -> DVector<f64> {
        let s = &self.rev.scaled;
        let g = &self.rev.target;
        DVector::from_vec(vec![
            y[0] - g[0],
            y[1] - g[1],
            y[2] - s.om * y[3] - g[2],
            (y[7] + s.om * y[6]) / self.lambda_scale,
        ])
    }

    fn residual_gradient(&self) -> DMatrix<f64> {
        let om = self.rev.scaled.om;
        let mut g = DMatrix::zeros(4, DIM);
        g[(0, 0)] = 1.0;
        g[(1, 1)] = 1.0;
        g[(2, 2)] = 1.0;
        g[(2, 3)] = -om;
        g[(3, 7)] = 1.0 / self.lambda_scale;
        g[(3, 6)] = om / self.lambda_scale;
        g
    }
}

impl ShootingProblem for Problem<'_> {
    type Flown = Law;

    fn n_unknowns(&self) -> usize {
        4
    }

    fn flight(&self, u: &DVector<f64>, stats: &mut SolveStats) -> Result<Shot<Law>, Error> {
        let law = self.fly(&self.lam(u), stats)?;
        Ok(Shot {
            residual: self.residual(&law.y_f),
            structure: law.switches_rad.len(),
            flown: law,
        })
    }

    fn variational_jacobian(
        &self,
        u: &DVector<f64>,
        at: &Shot<Law>,
        stats: &mut SolveStats,
    ) -> Option<Result<DMatrix<f64>, Error>> {
        Some((|| {
            let lam0 = self.lam(u);
            let mut flow = PmpFlow {
                sys: self.base,
                tau0: at.flown.tau0,
                tau: 0.0,
            };
            let y0 = self.y0(&lam0);
            let m = 4;
            let mut phi0 = vec![0.0; DIM * m];
            for i in 0..4 {
                phi0[(4 + i) * m + i] = self.lambda_scale;
            }
            let dp = vec![0.0; m];
            let mut o = self.ode.clone();
            o.rtol = o.rtol.max(self.variational_tol);
            o.atol = o.atol.max(self.variational_tol);
            let mut st = AnyStepper::new(false, o)?;
            let s = variational::integrate(
                &mut flow,
                &mut st,
                self.rev.nu0,
                &y0,
                &phi0,
                &dp,
                &at.flown.switches_rad,
                std::f64::consts::TAU,
            )?;
            stats.add_variational(s.stats);
            let phi = DMatrix::from_row_slice(DIM, m, &s.phi);
            Ok(self.residual_gradient() * phi)
        })())
    }
}

/// How the re-solve iterates.
#[derive(Debug, Clone)]
pub struct ResolveOptions {
    /// Integration tolerances of the state–costate flights (seed 002: 1e-12).
    pub ode: Options,
    /// Converged when the scaled residual norm is at most this.
    pub tol_residual: f64,
    pub max_iterations: u64,
    /// Tolerance of the variational flights (the Jacobian only steers the steps).
    pub variational_tol: f64,
}

impl Default for ResolveOptions {
    fn default() -> Self {
        Self {
            ode: Options::with_tol(1e-12),
            tol_residual: 1e-10,
            max_iterations: 20,
            variational_tol: crate::shoot::VARIATIONAL_TOL,
        }
    }
}

/// Solves one [`Revolution`] from the costates `lambda0` (the last revolution's, or the
/// design-orbit solution's). A solve that stops above the tolerance is returned with
/// `converged = false` and its reason.
///
/// # Errors
/// [`Error::Shoot`] / [`Error::Ode`] when the start itself cannot be flown.
pub fn resolve(
    rev: &Revolution,
    lambda0: [f64; 4],
    opts: &ResolveOptions,
) -> Result<Resolved, Error> {
    let start = std::time::Instant::now();
    let lambda_scale = lambda0.iter().fold(0.0_f64, |m, l| m.max(l.abs())).max(1.0);
    let problem = Problem {
        rev,
        base: PmpSystem {
            dynamics: rev.scaled.dynamics,
            problem: ProblemKind::MinOnTime,
            om: rev.scaled.om,
            n: rev.n,
            a_pmin: rev.a_pmin,
            control: Control::Bang(0),
        },
        ode: &opts.ode,
        variational_tol: opts.variational_tol,
        lambda_scale,
    };
    let gn = GaussNewton {
        tol: opts.tol_residual,
        rank_rtol: 1e-7,
        max_iterations: opts.max_iterations,
        jacobian: JacobianKind::Variational,
        fd_step: 1e-7,
    };
    let mut stats = SolveStats::default();
    let u0 = DVector::from_iterator(4, lambda0.iter().map(|l| l / lambda_scale));
    let solved = solve_problem(&problem, u0, &gn, &mut stats)?;
    stats.wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let converged = solved.residual_norm <= opts.tol_residual;
    let reason = (!converged).then(|| {
        format!(
            "{} (residual norm {:.3e} above {:.1e} after {} iterations)",
            solved.status.label(),
            solved.residual_norm,
            opts.tol_residual,
            solved.iterations
        )
    });
    Ok(Resolved {
        lambda0: problem.lam(&solved.unknowns),
        law: solved.shot.flown,
        residual_norm: solved.residual_norm,
        converged,
        reason,
        iterations: solved.iterations,
        stats,
    })
}
