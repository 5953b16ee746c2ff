//! The minimum-time OCP's Pontryagin system (seed 001, issue 11): the sail law that
//! maximises the Hamiltonian, the state–costate right-hand side in the true longitude, and
//! the costate jump at a shadow boundary.
//!
//! **Hamiltonian.** With `y = [p, f, g, h, k, t]`, `L` independent and
//! `F(y, L, Δ) = dy/dL`, `H = λ·F` (cost `t_f`, maximum principle with `λ_t(L_f) < 0`).
//! `Δ = Cᵀ(y, L) a(r(y, L), t, n̂)` is the RTN perturbation: degree-2 gravity, Sun, Moon
//! and, when lit, the sail at normal `n̂`.
//!
//! **Sail law.** `n̂` maximises `H` over the admissible normals: McInnes' cone angle
//! ([`crate::steering::cone`]) about the sunlight direction Sun → sail (spec misprint 3)
//! with the primer `∂H/∂Δ` (= `Bᵀλ/L̇` plus the `L̇(Δ_n)` term):
//! - [`Steering::InPlane`] (001 eqs 51–52): `n̂` in the `r̂–ŝ` plane; McInnes' law on the
//!   in-plane projections of the sunlight and the primer is the exact maximiser there, and
//!   the in-plane sail has `Δ_n = 0`, so `L̇` does not depend on `n̂`;
//! - [`Steering::Unrestricted`]: any `n̂`; `H = N(Δ)/L̇(Δ)` is a ratio, maximised by the
//!   fixed point `n̂ = cone(ŝ, ∂H/∂Δ(n̂))` (Dinkelbach's iteration; it converges in two or
//!   three passes because `∂L̇/∂Δ_n ∝ h sin L − k cos L` is tiny near the equator).
//!
//! **Costates.** `λ' = −∂H/∂y` with `n̂` held fixed in RTN components (the envelope theorem:
//! `n̂` maximises `H` over a set that does not depend on `y` in those coordinates), by the
//! chain rule `∂H/∂y = (∂H/∂y)|_Δ + (∂H/∂Δ)·∂Δ/∂y`. The first factor and `∂H/∂Δ` are the
//! sympy-generated [`super::generated`] functions; `∂Δ/∂y` (frame, gravity with Earth
//! rotation, Sun and Moon at the epoch `t`, sail geometry) is num-dual's forward mode
//! (`DualSVec64<7>`) through the generic force code. `∂Δ/∂t` — the ephemerides and Earth
//! rotation — is the derivative of the tabulated ephemeris' cubic Hermite interpolant
//! ([`super::sky`]) and of `θ₀ + ω⊕ t`, exact for the model flown.
//!
//! **Shadow.** The shadow is sharp: the thrust is off where the event function
//! `S(y, L) = c − (a + b) < 0`. At a boundary `S = 0` the dynamics switch, and the
//! necessary conditions (Bryson & Ho §3.5, a discontinuity of the state equations on a
//! state-dependent surface) are `λ⁺ = λ⁻ + π ∂S/∂y`, `H⁺ = H⁻ − π ∂S/∂L`, so
//! `π = λ⁻·(F⁻ − F⁺) / (∂S/∂y·F⁺ + ∂S/∂L)`. At an exit `F⁺` is flown with the sail law
//! at `λ⁺`, so `π` is found by a fixed-point iteration ([`GeoOcp::jump`]).
//!
//! **Smoothed shadow** (a homotopy only, [`super::route::EclipseRoute::Smoothed`]): with
//! [`super::forces::GeoModel::shadow_width`] `ε > 0` the sail's acceleration is scaled by
//! the share `ν = 1 − d (1 − tanh(S/ε))/2` at every point, no boundary is located, and
//! `∂ν/∂y` enters `λ'` with the rest of `∂Δ/∂y` through the same forward mode. The sail
//! law is unchanged (`ν > 0` scales `H`'s sail term, not its maximiser). As `ε → 0` the
//! smoothed flight tends to the sharp one with its jumps (`tests/mintime/smooth.rs`).

use nalgebra::{Const, SVector, U1};
use num_dual::{Derivative, DualSVec64};

use super::forces::GeoModel;
use super::generated;
use super::meoe::{position_and_rtn, to_rtn};
use crate::steering::cone::locally_optimal_normal;
use crate::steering::SteeringError;

/// The admissible sail normals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Steering {
    /// `n̂` in the orbital `r̂–ŝ` plane (001 eqs 51–52).
    InPlane,
    /// Any `n̂` with `n̂·ŝ ≥ 0`.
    Unrestricted,
}

impl Steering {
    pub fn name(self) -> &'static str {
        match self {
            Steering::InPlane => "in_plane",
            Steering::Unrestricted => "unrestricted",
        }
    }
}

/// The OCP: force model and admissible controls.
#[derive(Debug, Clone)]
pub struct GeoOcp {
    pub model: GeoModel,
    pub steering: Steering,
}

/// One evaluation of the Pontryagin system at `(L, y, λ)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eval {
    /// Sail normal in RTN (`None`: no thrust, in shadow or no sail).
    pub n_rtn: Option<[f64; 3]>,
    /// RTN perturbation, km/s².
    pub delta: [f64; 3],
    /// `dy/dL`.
    pub f: [f64; 6],
    /// `dλ/dL = −∂H/∂y`.
    pub lam_dot: [f64; 6],
    /// `H = λ·F`.
    pub h: f64,
}

/// A costate jump at a shadow boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jump {
    /// Multiplier `π`.
    pub pi: f64,
    /// Costates after the boundary.
    pub lam_after: [f64; 6],
    /// `|H⁺ − (H⁻ − π ∂S/∂L)|`, the residual of the Hamiltonian condition (relative to
    /// `max(|H⁻|, 1e-300)`).
    pub h_residual: f64,
    /// Fixed-point passes used.
    pub passes: usize,
}

type D7 = DualSVec64<7>;

fn seeded(y: &[f64; 6], l: f64) -> ([D7; 6], D7) {
    let mk = |re: f64, i: usize| {
        D7::new(
            re,
            Derivative::some(SVector::<f64, 7>::from_fn(
                |r, _| {
                    if r == i {
                        1.0
                    } else {
                        0.0
                    }
                },
            )),
        )
    };
    let yd = [
        mk(y[0], 0),
        mk(y[1], 1),
        mk(y[2], 2),
        mk(y[3], 3),
        mk(y[4], 4),
        mk(y[5], 5),
    ];
    (yd, mk(l, 6))
}

fn grad(d: D7) -> [f64; 7] {
    let g = d.eps.unwrap_generic(Const::<7>, U1);
    let mut out = [0.0; 7];
    out.copy_from_slice(g.as_slice());
    out
}

fn dot6(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl GeoOcp {
    /// Sunlight direction (Sun → sail) in RTN at `(L, y)`.
    pub fn sunlight_rtn(&self, l: f64, y: &[f64; 6]) -> [f64; 3] {
        let (r, basis) = position_and_rtn(y, l);
        let (s, _) = self.model.sunlight(y[5], &r);
        to_rtn(&basis, &s)
    }

    /// The sail normal (RTN) that maximises `H` at `(L, y, λ)`, `None` in shadow or without
    /// a sail.
    ///
    /// # Errors
    /// [`SteeringError`] when the primer vanishes or the sunlight has no in-plane part.
    pub fn control(
        &self,
        l: f64,
        y: &[f64; 6],
        lam: &[f64; 6],
        lit: bool,
    ) -> Result<Option<[f64; 3]>, SteeringError> {
        let light = self.light_at(l, y, lit);
        if light <= 0.0 || self.model.a_c_km_s2 == 0.0 {
            return Ok(None);
        }
        let mu = self.model.mu_km3_s2;
        let s = self.sunlight_rtn(l, y);
        let d0 = self.model.perturbation(y, l, None);
        match self.steering {
            Steering::InPlane => {
                let p = generated::dh_dd(l, y, &d0, lam, mu);
                let sp = s[0].hypot(s[1]);
                if sp.is_nan() || sp <= 1e-12 {
                    return Err(SteeringError::BadSunDirection { norm: sp });
                }
                let n = locally_optimal_normal(&[s[0] / sp, s[1] / sp, 0.0], &[p[0], p[1], 0.0])?;
                Ok(Some([n.n_hat[0], n.n_hat[1], 0.0]))
            }
            Steering::Unrestricted => {
                let mut n =
                    locally_optimal_normal(&s, &generated::dh_dd(l, y, &d0, lam, mu))?.n_hat;
                for _ in 0..30 {
                    let d = self.model.perturbation_dimmed(y, l, Some(&n), light);
                    let next =
                        locally_optimal_normal(&s, &generated::dh_dd(l, y, &d, lam, mu))?.n_hat;
                    let change = (0..3).map(|j| (next[j] - n[j]).abs()).fold(0.0, f64::max);
                    n = next;
                    if change <= 1e-15 {
                        break;
                    }
                }
                Ok(Some(n))
            }
        }
    }

    /// The Pontryagin right-hand side at `(L, y, λ)` with the sail on (`lit`) or off.
    ///
    /// # Errors
    /// As [`GeoOcp::control`].
    pub fn eval(
        &self,
        l: f64,
        y: &[f64; 6],
        lam: &[f64; 6],
        lit: bool,
    ) -> Result<Eval, SteeringError> {
        let n = self.control(l, y, lam, lit)?;
        Ok(self.eval_at(l, y, lam, n.as_ref(), lit))
    }

    /// The share of the sail's acceleration left on one side of the shadow boundary: 1 in
    /// sunlight, `1 − d` in the shadow ([`super::forces::GeoModel::shadow_depth`]).
    pub fn light(&self, lit: bool) -> f64 {
        if lit {
            1.0
        } else {
            (1.0 - self.model.shadow_depth).clamp(0.0, 1.0)
        }
    }

    /// The share of the sail's acceleration at `(L, y)`: the smoothed one when the
    /// shadow is smoothed ([`super::forces::GeoModel::smooth_light`]; `lit` ignored),
    /// else [`GeoOcp::light`].
    pub fn light_at(&self, l: f64, y: &[f64; 6], lit: bool) -> f64 {
        if self.model.smoothed() {
            self.model.smooth_light(y, l)
        } else {
            self.light(lit)
        }
    }

    /// [`GeoOcp::eval`] at a given normal (`None`: sail off), the normal held fixed in the
    /// costate equations, the sail's acceleration times the share of sunlight: with the
    /// sharp shadow [`GeoOcp::light`] on the side `lit` of the boundary; with a smoothed
    /// one [`super::forces::GeoModel::smooth_light`] at `(L, y)` (no side: `lit` is not
    /// read), its gradient entering `λ'` through `∂Δ/∂y`.
    pub fn eval_at(
        &self,
        l: f64,
        y: &[f64; 6],
        lam: &[f64; 6],
        n_rtn: Option<&[f64; 3]>,
        lit: bool,
    ) -> Eval {
        let mu = self.model.mu_km3_s2;
        let (yd, ld) = seeded(y, l);
        let light = if self.model.smoothed() {
            self.model.smooth_light(&yd, ld)
        } else {
            D7::from(self.light(lit))
        };
        let dd = self.model.perturbation_dimmed(&yd, ld, n_rtn, light);
        let delta = [dd[0].re, dd[1].re, dd[2].re];
        let jac = [grad(dd[0]), grad(dd[1]), grad(dd[2])];
        let f = generated::rates(l, y, &delta, mu);
        let hy = generated::dh_dy(l, y, &delta, lam, mu);
        let hd = generated::dh_dd(l, y, &delta, lam, mu);
        let mut lam_dot = [0.0; 6];
        for (j, ld) in lam_dot.iter_mut().enumerate() {
            *ld = -(hy[j] + hd[0] * jac[0][j] + hd[1] * jac[1][j] + hd[2] * jac[2][j]);
        }
        Eval {
            n_rtn: n_rtn.copied(),
            delta,
            f,
            lam_dot,
            h: dot6(lam, &f),
        }
    }

    /// Shadow event function `S(y, L)` and its gradient `[∂S/∂y (6), ∂S/∂L]`.
    pub fn shadow_with_gradient(&self, l: f64, y: &[f64; 6]) -> (f64, [f64; 7]) {
        let (yd, ld) = seeded(y, l);
        let s = self.model.shadow_function(&yd, ld);
        (s.re, grad(s))
    }

    /// The costate jump where the flight crosses the shadow boundary at `(L, y)` with
    /// costates `lam` before it, going from `lit_before` to the other side (see the
    /// module docs).
    ///
    /// # Errors
    /// As [`GeoOcp::control`].
    pub fn jump(
        &self,
        l: f64,
        y: &[f64; 6],
        lam: &[f64; 6],
        lit_before: bool,
    ) -> Result<Jump, SteeringError> {
        let (_, gs) = self.shadow_with_gradient(l, y);
        let sy = [gs[0], gs[1], gs[2], gs[3], gs[4], gs[5]];
        let sl = gs[6];
        let before = self.eval(l, y, lam, lit_before)?;
        let mut lam_after = *lam;
        let mut pi = 0.0;
        let mut passes = 0;
        for k in 0..50 {
            passes = k + 1;
            let after = self.eval(l, y, &lam_after, !lit_before)?;
            let df: [f64; 6] = std::array::from_fn(|j| before.f[j] - after.f[j]);
            let rate = dot6(&sy, &after.f) + sl;
            let next_pi = dot6(lam, &df) / rate;
            let change = (next_pi - pi).abs();
            pi = next_pi;
            lam_after = std::array::from_fn(|j| lam[j] + pi * sy[j]);
            if change <= 1e-15 * pi.abs().max(1e-300) {
                break;
            }
        }
        let after_final = self.eval(l, y, &lam_after, !lit_before)?;
        let h_residual = (after_final.h - (before.h - pi * sl)).abs() / before.h.abs().max(1e-300);
        Ok(Jump {
            pi,
            lam_after,
            h_residual,
            passes,
        })
    }
}
