//! Pontryagin's maximum principle for the SPSD problems of seed 002 (eqs 13–26): the
//! state–costate system, the switching function and the boundary conditions.
//!
//! Canonical units (`a0 = 1`, `μ = 1`). The integrated vector is
//! `y = [a, e, ω, t, λ_a, λ_e, λ_ω, λ_t, λ_ap]` (λ_ap only matters for min/max a_pmin).

use crate::case::ProblemKind;
use crate::model::Dynamics;
use crate::ocp::generated::{exact, paper};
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

    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Either,
            terminal: true,
        }
    }
}
