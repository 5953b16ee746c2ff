//! The minimum-time GEO slot rendezvous of seed 001 (eq 59, Table 3) as a shooting
//! problem: from a circular orbit `r_GEO + 250 km` to `a_f = a*` (equality),
//! `e_f ≤ e_max`, `i_f ≤ i_max` and the phase `|φ_f| ≤ φ_tol`, final true longitude free.
//!
//! **Phase.** `φ` is the Earth-fixed longitude of the sail minus the slot's, wrapped as the
//! spec corrects 001 eq 60 (`mod(λ − λ_GEO + π, 2π) − π`). The Earth-fixed frame is the
//! one the force model turns (`θ = θ₀ + ω⊕ t`, `θ₀` the Earth rotation angle of
//! [`crate::astro::frames::earth_rotation_angle_rad`] at the epoch), so
//! `Φ(y, L) = α(h, k, L) − θ₀ − ω⊕ t − λ_GEO` with `α` the right ascension of the sail.
//! [`phase`] returns `Φ` unwrapped (continuous along a flight: `α − L` is wrapped, `L`
//! is not), so a transfer that catches up `m` turns ends near `Φ = 2π m`.
//!
//! **Constraints** (all scaled to O(1)): `ψ_a = (a − a*)/A` (`A` = 250 km, equality),
//! `ψ_e = (f² + g²)/e_max² − 1`, `ψ_i = (h² + k²)/tan²(i_max/2) − 1`, and the phase on
//! the side `s = ±1` it is approached from, `ψ_φ = s(Φ − Φ*)/φ_tol ≤ 0` with
//! `Φ* = 2π m + s φ_tol` (`s = −1`: the sail catches the slot up from behind, as every
//! case of 001 does by lowering its orbit first).
//!
//! **Necessary conditions at `L_f`** (maximum principle, cost `t_f/T`, `T` = 1 day,
//! `G = t_f/T + Σ ν ψ`): `λ(L_f) = −∂G/∂y`, so `λ_t = −1/T + ν_φ s ω⊕/φ_tol`, and
//! `λ_h, λ_k` carry `ψ_i` and the phase's dependence on the node; free `L_f`:
//! `H(L_f) = ∂G/∂L_f = ν_φ s (∂α/∂L)/φ_tol` (the phase depends on `L_f`). Each inequality
//! is either active (`ψ = 0`, `ν ≥ 0`) or inactive (`ν = 0`, `ψ < 0`, checked).
//!
//! Unknowns (scaled): `λ(L₀)·σ` (σ of [`super::deorbit::SIGMA`]), one slot that is the
//! revolutions `(L_f − L₀)/2π` when `L_f` is free ([`Free::Longitude`]) or, at a fixed
//! `L_f`, the target `(a* − a₀)/A` ([`Free::ATarget`], the lowering walk of
//! [`super::phasing_cold`]) or the phase reached `Φ_f` in rad ([`Free::PhaseFree`]), then
//! `ν_a, ν_e, ν_i, ν_φ`. Residuals:
//! `ψ_a`, then `ψ` or `ν` for e, i, φ, the six costate rows (× σ) and `H` (× 2π).
//!
//! **The phase-free problem at fixed `L_f`** ([`Free::PhaseFree`], the catch-up walk):
//! minimum `t_f` with `a_f = a*`, `e`/`i` by active set, the phase free and `L_f` fixed,
//! so there is no `H(L_f)` condition and `ν_φ = 0`. The slot holds `Φ*`, and the rows
//! that the phase constraint and `H` use in the other problems hold `ψ_φ = s(Φ_f − Φ*)/φ_tol`
//! (so `Φ*` reports the phase reached) and `ν_φ`. Since `Φ_f = L_f − ω⊕ t_f + (α − L)`,
//! it maximises (up to the small `α − L`) the phase reached in that many revolutions.

use nalgebra::DVector;

use super::deorbit::{flight_error, COST_SCALE_S, SIGMA};
use super::flight::{fly, Crossing, FlightError, Flown};
use super::ocp::GeoOcp;
use crate::error::Error;
use crate::ode::Options;
use crate::shoot::{ShootError, ShootingProblem, Shot, SolveStats};

/// Scale `A` of the semi-major axis constraint, km.
pub const A_SCALE_KM: f64 = 250.0;
/// Number of scaled unknowns and residuals.
pub const N: usize = 11;

/// Names of the eleven scaled residuals.
pub const RESIDUAL_NAMES: [&str; N] = [
    "psi_a",
    "psi_e_or_nu_e",
    "psi_i_or_nu_i",
    "psi_phi_or_nu_phi",
    "lambda_p",
    "lambda_f",
    "lambda_g",
    "lambda_h",
    "lambda_k",
    "lambda_t",
    "hamiltonian",
];

/// Terminal targets of the rendezvous (001 eq 59d–g).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PhasingTargets {
    /// `a*`, km.
    pub a_km: f64,
    pub e_max: f64,
    pub i_max_rad: f64,
    /// `φ_tol`, rad.
    pub phi_tol_rad: f64,
    /// `Φ*` (unwrapped), rad: the boundary of the phase constraint that is approached.
    pub phi_target_rad: f64,
    /// `s`: −1 approaching the slot from behind (`Φ ≥ Φ*`), +1 from ahead.
    pub side: f64,
}

/// Which terminal inequality constraints are treated as active (`a` always is).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct PhasingActive {
    pub e: bool,
    pub i: bool,
    pub phi: bool,
}

/// What the scaled unknown slot 6 is.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Free {
    /// The revolutions: `L_f` free (the problem of 001 eq 59).
    Longitude,
    /// `L_f` fixed at the value, the target `a*` an unknown.
    ATarget(f64),
    /// `L_f` fixed at the value, the phase free (`ν_φ = 0`, no `H` row); the slot is the
    /// phase reached `Φ_f` (module docs).
    PhaseFree(f64),
}

/// Unscaled unknowns.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PhasingUnknowns {
    pub lam0: [f64; 6],
    pub l_f: f64,
    pub a_target_km: f64,
    pub phi_target_rad: f64,
    /// `ν_a, ν_e, ν_i, ν_φ`.
    pub nu: [f64; 4],
}

/// What one flight of the problem leaves.
#[derive(Debug, Clone)]
pub struct PhasingFlown {
    pub l_f: f64,
    pub y_f: [f64; 6],
    pub lam_f: [f64; 6],
    pub h_f: f64,
    /// `Φ(L_f)` unwrapped, rad.
    pub phi_f: f64,
    pub crossings: Vec<Crossing>,
    pub lit0: bool,
}

/// `Φ` and its partials `[∂/∂h, ∂/∂k, ∂/∂t, ∂/∂L]` at `(y, L)` for the slot `λ_GEO`.
pub fn phase(ocp: &GeoOcp, lambda_geo_rad: f64, y: &[f64; 6], l: f64) -> (f64, [f64; 4]) {
    let (h, k) = (y[3], y[4]);
    let (sl, cl) = l.sin_cos();
    let a2 = h * h - k * k;
    // Direction of the position in EME2000 times 1 + h² + k² (position_and_rtn's r̂).
    let ux = cl * (1.0 + a2) + 2.0 * h * k * sl;
    let uy = sl * (1.0 - a2) + 2.0 * h * k * cl;
    let dux = [
        2.0 * h * cl + 2.0 * k * sl,
        -2.0 * k * cl + 2.0 * h * sl,
        -sl * (1.0 + a2) + 2.0 * h * k * cl,
    ];
    let duy = [
        -2.0 * h * sl + 2.0 * k * cl,
        2.0 * k * sl + 2.0 * h * cl,
        cl * (1.0 - a2) - 2.0 * h * k * sl,
    ];
    let q = ux * ux + uy * uy;
    let da: [f64; 3] = std::array::from_fn(|j| (ux * duy[j] - uy * dux[j]) / q);
    let d = (uy.atan2(ux) - l + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    let m = &ocp.model;
    let phi = l + d - m.theta0_rad - m.omega_earth_rad_s * y[5] - lambda_geo_rad;
    (phi, [da[0], da[1], -m.omega_earth_rad_s, da[2]])
}

/// `φ` wrapped to `[−π, π)` (the spec's corrected 001 eq 60).
pub fn wrap(phi: f64) -> f64 {
    (phi + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// `a = p/(1 − f² − g²)` and its gradient in `(p, f, g)`.
pub fn a_and_grad(y: &[f64; 6]) -> (f64, [f64; 3]) {
    let q = 1.0 - y[1] * y[1] - y[2] * y[2];
    let a = y[0] / q;
    (
        a,
        [
            1.0 / q,
            2.0 * y[0] * y[1] / (q * q),
            2.0 * y[0] * y[2] / (q * q),
        ],
    )
}

/// The shooting problem of one rendezvous solve.
#[derive(Debug, Clone)]
pub struct PhasingShooting<'a> {
    pub ocp: &'a GeoOcp,
    pub l0: f64,
    pub y0: [f64; 6],
    /// Slot longitude `λ_GEO` (Earth-fixed), rad.
    pub lambda_geo_rad: f64,
    pub targets: PhasingTargets,
    pub active: PhasingActive,
    pub free: Free,
    pub ode: Options,
}

impl PhasingShooting<'_> {
    /// `a₀ = p₀/(1 − e₀²)`.
    pub fn a0(&self) -> f64 {
        a_and_grad(&self.y0).0
    }

    pub fn scale(&self, x: &PhasingUnknowns) -> DVector<f64> {
        let mut u: Vec<f64> = (0..6).map(|j| x.lam0[j] * SIGMA[j]).collect();
        u.push(match self.free {
            Free::Longitude => (x.l_f - self.l0) / std::f64::consts::TAU,
            Free::ATarget(_) => (x.a_target_km - self.a0()) / A_SCALE_KM,
            Free::PhaseFree(_) => x.phi_target_rad,
        });
        u.extend_from_slice(&x.nu);
        DVector::from_vec(u)
    }

    pub fn unscale(&self, u: &DVector<f64>) -> PhasingUnknowns {
        let mut x = PhasingUnknowns {
            lam0: std::array::from_fn(|j| u[j] / SIGMA[j]),
            l_f: self.l0,
            a_target_km: self.targets.a_km,
            phi_target_rad: self.targets.phi_target_rad,
            nu: [u[7], u[8], u[9], u[10]],
        };
        match self.free {
            Free::Longitude => x.l_f = self.l0 + u[6] * std::f64::consts::TAU,
            Free::ATarget(l_f) => {
                x.l_f = l_f;
                x.a_target_km = self.a0() + u[6] * A_SCALE_KM;
            }
            Free::PhaseFree(l_f) => {
                x.l_f = l_f;
                x.phi_target_rad = u[6];
            }
        }
        x
    }

    /// Flies the unknowns `x`.
    ///
    /// # Errors
    /// [`FlightError`].
    pub fn fly_unknowns(&self, x: &PhasingUnknowns) -> Result<(Flown, PhasingFlown), FlightError> {
        let fl = fly(self.ocp, self.l0, &self.y0, &x.lam0, x.l_f, &self.ode)?;
        let z = &fl.trajectory.y_final;
        let y_f: [f64; 6] = std::array::from_fn(|j| z[j]);
        let lam_f: [f64; 6] = std::array::from_fn(|j| z[6 + j]);
        let h_f = self.ocp.eval(x.l_f, &y_f, &lam_f, fl.lit_final)?.h;
        let (phi_f, _) = phase(self.ocp, self.lambda_geo_rad, &y_f, x.l_f);
        let d = PhasingFlown {
            l_f: x.l_f,
            y_f,
            lam_f,
            h_f,
            phi_f,
            crossings: fl.crossings.clone(),
            lit0: fl.lit0,
        };
        Ok((fl, d))
    }

    /// The eleven scaled residuals of the module docs.
    pub fn residual(&self, x: &PhasingUnknowns, d: &PhasingFlown) -> DVector<f64> {
        let y = &d.y_f;
        let tg = &self.targets;
        let [nu_a, nu_e, nu_i, nu_phi] = x.nu;
        let (a, da) = a_and_grad(y);
        let psi_a = (a - x.a_target_km) / A_SCALE_KM;
        let em2 = tg.e_max * tg.e_max;
        let psi_e = (y[1] * y[1] + y[2] * y[2]) / em2 - 1.0;
        let ti = (0.5 * tg.i_max_rad).tan().powi(2);
        let psi_i = (y[3] * y[3] + y[4] * y[4]) / ti - 1.0;
        let (phi, dphi) = phase(self.ocp, self.lambda_geo_rad, y, d.l_f);
        let c = tg.side / tg.phi_tol_rad;
        let psi_phi = c * (phi - x.phi_target_rad);
        let g = [
            nu_a * da[0] / A_SCALE_KM,
            nu_a * da[1] / A_SCALE_KM + nu_e * 2.0 * y[1] / em2,
            nu_a * da[2] / A_SCALE_KM + nu_e * 2.0 * y[2] / em2,
            nu_i * 2.0 * y[3] / ti + nu_phi * c * dphi[0],
            nu_i * 2.0 * y[4] / ti + nu_phi * c * dphi[1],
            1.0 / COST_SCALE_S + nu_phi * c * dphi[2],
        ];
        let phase_free = matches!(self.free, Free::PhaseFree(_));
        let mut r = Vec::with_capacity(N);
        r.push(psi_a);
        r.push(if self.active.e { psi_e } else { nu_e });
        r.push(if self.active.i { psi_i } else { nu_i });
        r.push(if self.active.phi || phase_free {
            psi_phi
        } else {
            nu_phi
        });
        for j in 0..6 {
            r.push((d.lam_f[j] + g[j]) * SIGMA[j]);
        }
        r.push(if phase_free {
            nu_phi
        } else {
            (d.h_f - nu_phi * c * dphi[3]) * std::f64::consts::TAU
        });
        DVector::from_vec(r)
    }
}

impl ShootingProblem for PhasingShooting<'_> {
    type Flown = PhasingFlown;
    fn n_unknowns(&self) -> usize {
        N
    }
    fn flight(
        &self,
        u: &DVector<f64>,
        stats: &mut SolveStats,
    ) -> Result<Shot<PhasingFlown>, Error> {
        let x = self.unscale(u);
        if x.l_f.is_nan() || x.l_f <= self.l0 || x.lam0.iter().any(|v| !v.is_finite()) {
            return Err(ShootError::Unphysical {
                what: "final true longitude minus initial, rad",
                value: x.l_f - self.l0,
            }
            .into());
        }
        let (fl, d) = self.fly_unknowns(&x).map_err(flight_error)?;
        stats.add(fl.stats);
        Ok(Shot {
            residual: self.residual(&x, &d),
            structure: d.crossings.len(),
            flown: d,
        })
    }
}
