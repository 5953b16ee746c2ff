//! Flat-plate sail forces as pure functions of the sail normal: ideal solar-radiation
//! pressure and hyperthermal free-molecular aerodynamics (seed 000 §2.2).
//!
//! Vectors are `[f64; 3]` in any one inertial frame (the caller's, e.g. EME2000); the
//! functions only take dot and cross products, so the frame never matters as long as all
//! arguments share it.
//!
//! * SRP, ideal flat sail (000 eqs 8–10, spec "Forces"):
//!   `a = a_c (AU/r)^k cos²α n̂`, `cos α = n̂·ŝ`, `ŝ` the sunlight direction Sun → sail.
//! * Aerodynamics (000 eqs 4, 12–14, after Storch): `a = ½ ρ v² (A/m) (C_D D̂ + C_L L̂)`,
//!   `D̂ = −v̂`, `cos ζ = |n̂·v̂|`, `L̂ = −sign(n̂·v̂) n̂⊥/|n̂⊥|` with `n̂⊥ = n̂ − (n̂·v̂) v̂`,
//!   `C_D = 2[σ_T + σ_N V_R cos ζ + (2 − σ_N − σ_T) cos²ζ] cos ζ`,
//!   `C_L = 2[σ_N V_R + (2 − σ_N − σ_T) cos ζ] cos ζ sin ζ`.
//!   Because `|n̂⊥| = sin ζ`, `C_L L̂ = −2[σ_N V_R + (2 − σ_N − σ_T) cos ζ] (n̂·v̂) n̂⊥`
//!   needs no division and stays finite edge-on and face-on; that is the form evaluated.

use crate::error::CaseError;
use crate::steering::v3::{axpy, dot, norm, scale, V3};

/// Hyperthermal free-molecular flat-plate coefficients (000 eqs 13–14).
///
/// `sigma_n`, `sigma_t`: normal and tangential momentum accommodation coefficients;
/// `v_r`: ratio of the mean thermal speed of the particles to the sail's speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeMolecular {
    pub sigma_n: f64,
    pub sigma_t: f64,
    pub v_r: f64,
}

impl FreeMolecular {
    /// Seed 000's values (§2.2.2, after its ref. 37): `σ_N = σ_T = 0.8`, `V_R = 0.05`.
    pub const SEED000: FreeMolecular = FreeMolecular {
        sigma_n: 0.8,
        sigma_t: 0.8,
        v_r: 0.05,
    };

    /// Validated coefficients: `σ_N, σ_T ∈ [0, 1]`, `V_R ∈ [0, 1)`.
    ///
    /// # Errors
    /// [`CaseError::OutOfBounds`] naming `sigma_n`, `sigma_t` or `v_r`.
    pub fn new(sigma_n: f64, sigma_t: f64, v_r: f64) -> Result<Self, CaseError> {
        for (field, v) in [("sigma_n", sigma_n), ("sigma_t", sigma_t)] {
            if !(0.0..=1.0).contains(&v) {
                return Err(CaseError::bounds(field, v, "in [0, 1]"));
            }
        }
        if !(0.0..1.0).contains(&v_r) {
            return Err(CaseError::bounds("v_r", v_r, "in [0, 1)"));
        }
        Ok(FreeMolecular {
            sigma_n,
            sigma_t,
            v_r,
        })
    }

    /// `2 − σ_N − σ_T`, the specular part.
    #[inline]
    fn b(&self) -> f64 {
        2.0 - self.sigma_n - self.sigma_t
    }

    /// `C_D` (eq 13) at `cos ζ ≥ 0`.
    #[inline]
    pub fn c_d(&self, cos_zeta: f64) -> f64 {
        let c = cos_zeta.abs();
        2.0 * (self.sigma_t + self.sigma_n * self.v_r * c + self.b() * c * c) * c
    }

    /// `C_L` (eq 14) at `ζ ∈ [0, π/2]`.
    #[inline]
    pub fn c_l(&self, zeta: f64) -> f64 {
        let (s, c) = zeta.sin_cos();
        let c = c.abs();
        2.0 * (self.sigma_n * self.v_r + self.b() * c) * c * s
    }

    /// `dC_D/dζ` (eq 22) at `ζ ∈ [0, π/2]`.
    #[inline]
    pub fn c_d_prime(&self, zeta: f64) -> f64 {
        -(2.0 * self.sigma_n * self.v_r + 3.0 * self.b() * zeta.cos()) * (2.0 * zeta).sin()
            - 2.0 * self.sigma_t * zeta.sin()
    }

    /// `dC_L/dζ` (eq 23) at `ζ ∈ [0, π/2]`.
    #[inline]
    pub fn c_l_prime(&self, zeta: f64) -> f64 {
        1.5 * self.b() * (3.0 * zeta).cos()
            + 2.0 * self.sigma_n * self.v_r * (2.0 * zeta).cos()
            + 0.5 * self.b() * zeta.cos()
    }

    /// Face-on drag coefficient `C_D(ζ = 0) = 2 [2 − σ_N (1 − V_R)]`, the largest
    /// aerodynamic acceleration's coefficient (000 eq 27's denominator).
    #[inline]
    pub fn c_d_face_on(&self) -> f64 {
        2.0 * (2.0 - self.sigma_n * (1.0 - self.v_r))
    }
}

/// SRP scale `a_c (AU/r)^k` for a Sun distance `r_sun_au` (in AU) and exponent `k`
/// (`k = 2` for seeds 001 and 003, `k = 0` for seed 000, which prints no scaling).
#[inline]
pub fn srp_scale(a_c: f64, r_sun_au: f64, k: i32) -> f64 {
    a_c * r_sun_au.powi(-k)
}

/// Ideal flat-sail SRP acceleration `a_srp cos²α n̂` (000 eq 10) for a unit normal `n̂`
/// and the unit sunlight direction `ŝ` (Sun → sail); `a_srp` already carries the shadow
/// factor and distance scaling ([`srp_scale`]). Same units as `a_srp`.
///
/// The laws keep `n̂·ŝ ≥ 0`; for `n̂·ŝ < 0` the sail is modelled as a two-sided mirror, so
/// the force still points away from the Sun: `a_srp (n̂·ŝ)|n̂·ŝ| n̂`.
///
/// ```
/// use smartdust::force::plate::srp_flat;
/// let a = srp_flat(1.0, &[1.0, 0.0, 0.0], &[0.5f64.sqrt(), 0.5f64.sqrt(), 0.0]);
/// assert!((a[0] - 0.5 * 0.5f64.sqrt()).abs() < 1e-15);
/// ```
#[inline]
pub fn srp_flat(a_srp: f64, s_hat: &V3, n_hat: &V3) -> V3 {
    let c = dot(n_hat, s_hat);
    scale(a_srp * c * c.abs(), n_hat)
}

/// Dynamic pressure per unit sail loading `q = ½ ρ v² (A/m)` in km/s², for a density in
/// kg/m³, a speed relative to the atmosphere in km/s and an area-to-mass ratio in m²/kg.
#[inline]
pub fn dynamic_acceleration_km_s2(
    density_kg_m3: f64,
    speed_km_s: f64,
    area_to_mass_m2_kg: f64,
) -> f64 {
    // ½ ρ (1000 v)² A/m in m/s², ÷ 1000 for km/s².
    0.5 * density_kg_m3 * speed_km_s * speed_km_s * 1e3 * area_to_mass_m2_kg
}

/// Aerodynamic acceleration (000 eqs 4, 12–14) of a flat plate with unit normal `n̂`
/// moving with velocity `v_rel_km_s` relative to the atmosphere (000 uses the inertial
/// velocity), in km/s². Zero for a zero velocity.
///
/// ```
/// use smartdust::force::plate::{aero_flat, FreeMolecular};
/// let fm = FreeMolecular::SEED000;
/// // Face-on: pure drag with C_D(0) = 2 [2 − σ_N (1 − V_R)].
/// let a = aero_flat(&fm, &[1.0, 0.0, 0.0], &[7.5, 0.0, 0.0], 1e-12, 10.0);
/// let q = 0.5 * 1e-12 * 7.5e3f64.powi(2) * 10.0 / 1e3;
/// assert!((a[0] + q * fm.c_d_face_on()).abs() < 1e-18 && a[1] == 0.0);
/// ```
pub fn aero_flat(
    coeffs: &FreeMolecular,
    n_hat: &V3,
    v_rel_km_s: &V3,
    density_kg_m3: f64,
    area_to_mass_m2_kg: f64,
) -> V3 {
    let v = norm(v_rel_km_s);
    if v == 0.0 {
        return [0.0; 3];
    }
    let v_hat = scale(1.0 / v, v_rel_km_s);
    let q = dynamic_acceleration_km_s2(density_kg_m3, v, area_to_mass_m2_kg);
    scale(q, &aero_per_q(coeffs, n_hat, &v_hat))
}

/// `C_D D̂ + C_L L̂` for a unit normal and a unit velocity: the aerodynamic acceleration
/// divided by `q = ½ ρ v² A/m`.
#[inline]
pub fn aero_per_q(coeffs: &FreeMolecular, n_hat: &V3, v_hat: &V3) -> V3 {
    let c = dot(n_hat, v_hat);
    let n_perp = axpy(n_hat, -c, v_hat);
    let lift = -2.0 * (coeffs.sigma_n * coeffs.v_r + coeffs.b() * c.abs()) * c;
    axpy(&scale(lift, &n_perp), -coeffs.c_d(c), v_hat)
}

/// Lift direction `L̂` of 000 eq 4, or `None` face-on or edge-on (no lift, direction
/// undefined).
pub fn lift_direction(n_hat: &V3, v_hat: &V3) -> Option<V3> {
    let c = dot(n_hat, v_hat);
    let n_perp = axpy(n_hat, -c, v_hat);
    let s = norm(&n_perp);
    (c != 0.0 && s > 0.0).then(|| scale(-c.signum() / s, &n_perp))
}
