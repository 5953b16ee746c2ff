//! Pontryagin's maximum principle for the SPSD problems of seed 002 (eqs 13–26): the
//! state–costate system, the switching function and the boundary conditions.
//!
//! Canonical units (`a0 = 1`, `μ = 1`). The integrated vector is
//! `y = [a, e, ω, t, λ_a, λ_e, λ_ω, λ_t, λ_ap]` (λ_ap only matters for min/max a_pmin).

use crate::model::Dynamics;
use crate::ocp::generated::{exact, paper};
use crate::ocp::ProblemKind;
use crate::ode::{Direction, EventSpec, OdeSystem};

/// Length of the integrated state–costate vector.
pub const DIM: usize = 9;

/// `f(ν, x, A)`, the state rates in canonical units (`μ = 1`).
#[inline]
pub fn state_rhs(d: Dynamics, nu: f64, x: &[f64; 4], amag: f64, om: f64) -> [f64; 4] {
    match d {
        Dynamics::Paper => paper::state_rhs(nu, x, amag, 1.0, om),
        Dynamics::Exact => exact::state_rhs(nu, x, amag, 1.0, om),
    }
}

/// `−∂H/∂x` with `H = λ·f` (eq 18).
#[inline]
pub fn costate_rhs(
    d: Dynamics,
    nu: f64,
    x: &[f64; 4],
    lam: &[f64; 4],
    amag: f64,
    om: f64,
) -> [f64; 4] {
    match d {
        Dynamics::Paper => paper::costate_rhs(nu, x, lam, amag, 1.0, om),
        Dynamics::Exact => exact::costate_rhs(nu, x, lam, amag, 1.0, om),
    }
}

/// `∂H/∂A = λ·∂f/∂A`.
#[inline]
pub fn h1(d: Dynamics, nu: f64, x: &[f64; 4], lam: &[f64; 4], amag: f64, om: f64) -> f64 {
    match d {
        Dynamics::Paper => paper::h1(nu, x, lam, amag, 1.0, om),
        Dynamics::Exact => exact::h1(nu, x, lam, amag, 1.0, om),
    }
}

/// `∂f/∂A`.
#[inline]
pub fn df_damag(d: Dynamics, nu: f64, x: &[f64; 4], amag: f64, om: f64) -> [f64; 4] {
    match d {
        Dynamics::Paper => paper::df_damag(nu, x, amag, 1.0, om),
        Dynamics::Exact => exact::df_damag(nu, x, amag, 1.0, om),
    }
}

/// `∂f/∂x` (row `i` = `∂f_i/∂x_j`).
#[inline]
pub fn jac_x(d: Dynamics, nu: f64, x: &[f64; 4], amag: f64, om: f64) -> [[f64; 4]; 4] {
    match d {
        Dynamics::Paper => paper::jac_x(nu, x, amag, 1.0, om),
        Dynamics::Exact => exact::jac_x(nu, x, amag, 1.0, om),
    }
}

/// The derivatives of the costate rates and of `h1` that the variational equations need:
/// `(∂(−∂H/∂x)/∂x, ∂(−∂H/∂x)/∂A, ∂h1/∂x, ∂h1/∂A)`.
#[inline]
#[allow(clippy::type_complexity)]
fn second_derivatives(
    d: Dynamics,
    nu: f64,
    x: &[f64; 4],
    lam: &[f64; 4],
    amag: f64,
    om: f64,
) -> ([[f64; 4]; 4], [f64; 4], [f64; 4], f64) {
    match d {
        Dynamics::Paper => (
            paper::dcostate_dx(nu, x, lam, amag, 1.0, om),
            paper::dcostate_damag(nu, x, lam, amag, 1.0, om),
            paper::dh1_dx(nu, x, lam, amag, 1.0, om),
            paper::dh1_damag(nu, x, lam, amag, 1.0, om),
        ),
        Dynamics::Exact => (
            exact::dcostate_dx(nu, x, lam, amag, 1.0, om),
            exact::dcostate_damag(nu, x, lam, amag, 1.0, om),
            exact::dh1_dx(nu, x, lam, amag, 1.0, om),
            exact::dh1_damag(nu, x, lam, amag, 1.0, om),
        ),
    }
}

/// How the control `τ` is chosen along the integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Control {
    /// Exact bang-bang `τ ∈ {0, 1}`; the switching function is an event.
    Bang(u8),
    /// A fixed (possibly fractional) `τ`, no events: reference trajectories.
    Fixed(f64),
    /// Smoothed `τ = ½ (1 + tanh(g/ε))` (continuation only, no events).
    Smooth(f64),
}

/// The state–costate system of one SPSD problem.
#[derive(Debug, Clone, Copy)]
pub struct PmpSystem {
    pub dynamics: Dynamics,
    pub problem: ProblemKind,
    /// `Ω⊕` in rad per time unit.
    pub om: f64,
    pub n: f64,
    /// `a_pmin` in L/T².
    pub a_pmin: f64,
    pub control: Control,
}

impl PmpSystem {
    /// Thrust magnitude for switching parameter `tau` (eq 9).
    #[inline]
    pub fn amag(&self, tau: f64) -> f64 {
        self.a_pmin * (1.0 + tau * (self.n - 1.0))
    }

    /// Switching function `S_W = H(τ=1) − H(τ=0)`. For the paper's dynamics, which are
    /// linear in the thrust, this is `∂H/∂τ = a_pmin (n − 1) λ·∂f/∂A` of eq (19); for the
    /// exact form (nonlinear in the thrust through `dt/dν`) the difference is what the
    /// maximum principle compares for a control in `{0, 1}`.
    #[inline]
    pub fn switching_function(&self, nu: f64, y: &[f64]) -> f64 {
        let x = [y[0], y[1], y[2], y[3]];
        let lam = [y[4], y[5], y[6], y[7]];
        match self.dynamics {
            Dynamics::Paper => {
                self.a_pmin * (self.n - 1.0) * h1(self.dynamics, nu, &x, &lam, self.a_pmin, self.om)
            }
            Dynamics::Exact => {
                let on = state_rhs(self.dynamics, nu, &x, self.amag(1.0), self.om);
                let off = state_rhs(self.dynamics, nu, &x, self.amag(0.0), self.om);
                (0..4).map(|i| lam[i] * (on[i] - off[i])).sum()
            }
        }
    }

    /// The function whose sign picks `τ`: `τ = 1` where it is positive.
    /// min a_pmin: `S_W` (eq 19); max a_pmin: `−S_W` (eq 22, H minimised);
    /// min on-time: `S_W − 1` (eq 26).
    #[inline]
    pub fn switch_indicator(&self, nu: f64, y: &[f64]) -> f64 {
        let s = self.switching_function(nu, y);
        match self.problem {
            // `min_a_c` of a Sun-pointing sail is solved as its smart-dust equivalent
            // (`Case::spsd_equivalent`); as a PMP system it is min a_pmin.
            ProblemKind::MinAPmin | ProblemKind::MinAC => s,
            ProblemKind::MaxAPmin => -s,
            ProblemKind::MinOnTime => s - 1.0,
        }
    }

    /// The control value at `(ν, y)` for the current [`Control`].
    #[inline]
    pub fn tau(&self, nu: f64, y: &[f64]) -> f64 {
        match self.control {
            Control::Bang(t) => t as f64,
            Control::Fixed(t) => t,
            Control::Smooth(eps) => 0.5 * (1.0 + (self.switch_indicator(nu, y) / eps).tanh()),
        }
    }
}

impl PmpSystem {
    /// The right-hand side `F` at a fixed control `tau` and its Jacobians: `jy = ∂F/∂y`
    /// (`DIM × DIM`, row `i` = `∂F_i/∂y_j`) and `jp = ∂F/∂a_pmin`, from the generated
    /// second derivatives of `H` (`tools/derive_costates.py`). `F` is what
    /// [`OdeSystem::rhs`] computes for the same `tau`.
    pub fn rhs_jacobian(
        &self,
        nu: f64,
        y: &[f64],
        tau: f64,
        f_out: &mut [f64],
        jy: &mut [[f64; DIM]; DIM],
        jp: &mut [f64; DIM],
    ) {
        let c = 1.0 + tau * (self.n - 1.0);
        let amag = self.a_pmin * c;
        let x = [y[0], y[1], y[2], y[3]];
        let lam = [y[4], y[5], y[6], y[7]];
        let d = self.dynamics;
        let f = state_rhs(d, nu, &x, amag, self.om);
        let g = costate_rhs(d, nu, &x, &lam, amag, self.om);
        let h = h1(d, nu, &x, &lam, amag, self.om);
        let jx = jac_x(d, nu, &x, amag, self.om);
        let fa = df_damag(d, nu, &x, amag, self.om);
        let (gx, ga, hx, ha) = second_derivatives(d, nu, &x, &lam, amag, self.om);
        f_out[..4].copy_from_slice(&f);
        f_out[4..8].copy_from_slice(&g);
        f_out[8] = -c * h;
        for row in jy.iter_mut() {
            *row = [0.0; DIM];
        }
        for i in 0..4 {
            for j in 0..4 {
                jy[i][j] = jx[i][j];
                jy[4 + i][j] = gx[i][j];
                // ∂(−∂H/∂x)_i/∂λ_j = −∂f_j/∂x_i.
                jy[4 + i][4 + j] = -jx[j][i];
            }
            jy[8][i] = -c * hx[i];
            // h1 = λ·∂f/∂A, so ∂h1/∂λ = ∂f/∂A.
            jy[8][4 + i] = -c * fa[i];
            jp[i] = c * fa[i];
            jp[4 + i] = c * ga[i];
        }
        jp[8] = -c * c * ha;
    }

    /// The switch indicator's gradient: `(∂g/∂y, ∂g/∂a_pmin, ∂g/∂ν)` at `(ν, y)`, the
    /// first two from the generated derivatives, the explicit `ν`-derivative by a
    /// fourth-order central difference (step 1e-3 rad, truncation ≈ 1e-13 relative).
    pub fn indicator_gradient(&self, nu: f64, y: &[f64]) -> ([f64; DIM], f64, f64) {
        let x = [y[0], y[1], y[2], y[3]];
        let lam = [y[4], y[5], y[6], y[7]];
        let (d, om, a, n) = (self.dynamics, self.om, self.a_pmin, self.n);
        let sign = match self.problem {
            ProblemKind::MaxAPmin => -1.0,
            _ => 1.0,
        };
        let mut gy = [0.0; DIM];
        let gp;
        match d {
            Dynamics::Paper => {
                let (_, _, hx, ha) = second_derivatives(d, nu, &x, &lam, a, om);
                let fa = df_damag(d, nu, &x, a, om);
                let k = sign * a * (n - 1.0);
                for i in 0..4 {
                    gy[i] = k * hx[i];
                    gy[4 + i] = k * fa[i];
                }
                gp = sign * (n - 1.0) * (h1(d, nu, &x, &lam, a, om) + a * ha);
            }
            Dynamics::Exact => {
                let (a1, a0) = (self.amag(1.0), self.amag(0.0));
                let (j1, j0) = (jac_x(d, nu, &x, a1, om), jac_x(d, nu, &x, a0, om));
                let (f1, f0) = (state_rhs(d, nu, &x, a1, om), state_rhs(d, nu, &x, a0, om));
                let (fa1, fa0) = (df_damag(d, nu, &x, a1, om), df_damag(d, nu, &x, a0, om));
                let mut p = 0.0;
                for i in 0..4 {
                    for j in 0..4 {
                        gy[j] += sign * lam[i] * (j1[i][j] - j0[i][j]);
                    }
                    gy[4 + i] = sign * (f1[i] - f0[i]);
                    p += lam[i] * (fa1[i] * n - fa0[i]);
                }
                gp = sign * p;
            }
        }
        let h = 1e-3;
        let g = |v: f64| self.switch_indicator(v, y);
        let gt =
            (-g(nu + 2.0 * h) + 8.0 * g(nu + h) - 8.0 * g(nu - h) + g(nu - 2.0 * h)) / (12.0 * h);
        (gy, gp, gt)
    }
}

impl OdeSystem for PmpSystem {
    fn dim(&self) -> usize {
        DIM
    }

    fn rhs(&self, nu: f64, y: &[f64], dy: &mut [f64]) {
        let tau = self.tau(nu, y);
        let amag = self.amag(tau);
        let x = [y[0], y[1], y[2], y[3]];
        let lam = [y[4], y[5], y[6], y[7]];
        let f = state_rhs(self.dynamics, nu, &x, amag, self.om);
        let g = costate_rhs(self.dynamics, nu, &x, &lam, amag, self.om);
        dy[..4].copy_from_slice(&f);
        dy[4..8].copy_from_slice(&g);
        // dλ_ap/dν = −∂H/∂a_pmin = −(1 + τ(n − 1)) λ·∂f/∂A (eq 18).
        dy[8] = -(1.0 + tau * (self.n - 1.0)) * h1(self.dynamics, nu, &x, &lam, amag, self.om);
    }

    fn n_events(&self) -> usize {
        match self.control {
            Control::Bang(_) => 1,
            Control::Fixed(_) | Control::Smooth(_) => 0,
        }
    }

    fn event(&self, _i: usize, nu: f64, y: &[f64]) -> f64 {
        self.switch_indicator(nu, y)
    }

    /// `d/dν` of the switch indicator along the solution, by a central difference along
    /// `(1, f)`: lets the integrator see a short off-gap (or on-arc) between two close
    /// switches inside one step.
    fn event_rate(&self, _i: usize, nu: f64, y: &[f64], dy: &[f64]) -> Option<f64> {
        let d = 1e-5;
        let (mut yp, mut ym) = ([0.0; DIM], [0.0; DIM]);
        for k in 0..DIM {
            yp[k] = y[k] + d * dy[k];
            ym[k] = y[k] - d * dy[k];
        }
        Some((self.switch_indicator(nu + d, &yp) - self.switch_indicator(nu - d, &ym)) / (2.0 * d))
    }

    /// The switch indicator is a smooth function of the state and costates, so the steps
    /// that resolve them resolve it too, and its rate is supplied: sampling the step ends
    /// with the Hermite extremum check finds every switch (a pair inside one step as well)
    /// at a quarter of the interpolations and indicator evaluations of four sub-intervals.
    fn event_subintervals(&self) -> usize {
        1
    }

    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Either,
            terminal: true,
        }
    }
}
