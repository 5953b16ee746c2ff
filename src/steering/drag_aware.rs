//! Seed 000 §3: the drag-aware choice of law by the acceleration ratio `R` (eq 27), the
//! aerodynamic-based law (eqs 20–26) and the closed-form limit of orbit raising.
//!
//! * `R = a_c / a_aero,max`, `a_aero,max = ½ρv²(A/m) C_D(0)`, `C_D(0) = 2[2 − σ_N(1 − V_R)]`
//!   (eq 27 written with `a_c = 2S/(cσ)`: `R = (S/c)(2/(ρv²))/[2 − σ_N(1 − V_R)]`).
//! * `R > R_max`: SRP-based law (McInnes, [`super::cone`]); `R < R_min` or in eclipse:
//!   aerodynamic law ([`aero_optimal_normal`]); otherwise the full dynamics
//!   ([`super::full_optimum`] or [`super::point`]). 000 §5 uses `R ∈ [1/4, 55]` for the
//!   semi-major axis and `[1/100, 30]` for the inclination ([`RatioBounds`]).

use std::f64::consts::{FRAC_PI_2, PI};

use crate::error::CaseError;
use crate::force::plate::{dynamic_acceleration_km_s2, FreeMolecular};

use super::v3::{angle, any_perpendicular, axpy, dot, reject, scale, unit, V3};
use super::SteeringError;

/// `R = a_c / a_aero,max` (000 eq 27) for an SRP acceleration `a_c_km_s2` (what the sail
/// gives face-on at this instant), a density, a speed relative to the atmosphere and the
/// area-to-mass ratio. Independent of `A/m` when `a_c` is proportional to it.
pub fn acceleration_ratio(
    coeffs: &FreeMolecular,
    a_c_km_s2: f64,
    density_kg_m3: f64,
    speed_km_s: f64,
    area_to_mass_m2_kg: f64,
) -> f64 {
    let q = dynamic_acceleration_km_s2(density_kg_m3, speed_km_s, area_to_mass_m2_kg);
    a_c_km_s2 / (q * coeffs.c_d_face_on())
}

/// The `1/R` above which no sail attitude raises the semi-major axis in any geometry:
/// `1/R* = C_D(0) / (2 σ_T) = [2 − σ_N(1 − V_R)] / σ_T` (1.55 for 000's coefficients;
/// 000 §4.4.1 finds 1.54 on its grid).
///
/// Derivation: `λ̂ = v̂`, so lift does not count and `J = a_c cos²α (n̂·v̂) − q C_D(cos ζ)`
/// with `cos ζ = n̂·v̂`. For a given `cos ζ`, `cos α ≤ 1` is reached with the Sun along
/// `n̂`, so `J ≤ q[R C_D(0) cos ζ − C_D(cos ζ)]`, and `C_D(c)/c = 2[σ_T + σ_N V_R c + B c²]`
/// is smallest (`2σ_T`) as `c → 0`: raising is possible iff `R C_D(0) > 2σ_T`.
pub fn orbit_raising_limit_inverse_ratio(coeffs: &FreeMolecular) -> f64 {
    coeffs.c_d_face_on() / (2.0 * coeffs.sigma_t)
}

/// The ratio bounds `R_min < R_max` of the full-dynamics regime.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RatioBounds {
    pub r_min: f64,
    pub r_max: f64,
}

impl RatioBounds {
    /// 000 §4.4.1 / §5 for the semi-major axis: `1/R_min = 4`, `R_max = 55`.
    pub const SEMI_MAJOR_AXIS: RatioBounds = RatioBounds {
        r_min: 0.25,
        r_max: 55.0,
    };
    /// 000 §4.4.2 / §5 for the inclination: `1/R_min = 100`, `R_max = 30`.
    pub const INCLINATION: RatioBounds = RatioBounds {
        r_min: 0.01,
        r_max: 30.0,
    };

    /// # Errors
    /// [`CaseError::OutOfBounds`] naming `control.r_min` or `control.r_max`.
    pub fn new(r_min: f64, r_max: f64) -> Result<Self, CaseError> {
        if !(r_min.is_finite() && r_min > 0.0) {
            return Err(CaseError::bounds("control.r_min", r_min, "> 0 and finite"));
        }
        if !(r_max.is_finite() && r_max > r_min) {
            return Err(CaseError::bounds(
                "control.r_max",
                r_max,
                format!("finite and > control.r_min = {r_min}"),
            ));
        }
        Ok(RatioBounds { r_min, r_max })
    }
}

/// Which optimisation 000 §3 applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    Srp,
    Aero,
    Full,
}

/// 000 §3's choice: aerodynamic in eclipse (`sunlit = false`) or below `R_min`, SRP above
/// `R_max`, the full dynamics in between.
pub fn select_regime(ratio: f64, bounds: &RatioBounds, sunlit: bool) -> Regime {
    if !sunlit || ratio < bounds.r_min {
        Regime::Aero
    } else if ratio > bounds.r_max {
        Regime::Srp
    } else {
        Regime::Full
    }
}

/// `ψ = atan(C_L/C_D)` (eq 20) at `ζ`.
pub fn psi(coeffs: &FreeMolecular, zeta: f64) -> f64 {
    coeffs.c_l(zeta).atan2(coeffs.c_d(zeta.cos()))
}

/// `(ζ, ψ_max)`: the largest angle between drag and aerodynamic acceleration, the root of
/// eq 21 `C_L' C_D − C_L C_D' = 0` on `(0, π/2)` (bracketed on a 1° grid, then bisected to
/// `1e-15` rad).
pub fn psi_max(coeffs: &FreeMolecular) -> (f64, f64) {
    let n =
        |z: f64| coeffs.c_l_prime(z) * coeffs.c_d(z.cos()) - coeffs.c_l(z) * coeffs.c_d_prime(z);
    let mut best = (0.0, 0.0);
    let steps = 90;
    let h = FRAC_PI_2 / steps as f64;
    for k in 0..steps {
        let (mut a, mut b) = (h * k as f64, h * (k + 1) as f64);
        if k == steps - 1 {
            b -= 1e-9; // C_D and C_L both vanish edge-on.
        }
        if !(n(a) > 0.0 && n(b) <= 0.0) {
            continue;
        }
        while b - a > 1e-15 {
            let m = 0.5 * (a + b);
            if n(m) > 0.0 {
                a = m;
            } else {
                b = m;
            }
        }
        let z = 0.5 * (a + b);
        let p = psi(coeffs, z);
        if p > best.1 {
            best = (z, p);
        }
    }
    best
}

/// The aerodynamic-based normal and how it was chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroNormal {
    pub n_hat: V3,
    /// Angle `ζ*` between `n̂` and the flow direction `v̂` (`π/2`: edge-on).
    pub zeta: f64,
    /// `ψ_λ ∈ [0, π]`, the angle from the drag direction to the primer.
    pub psi_lambda: f64,
    /// `ψ_max < ψ_λ − π/2`: no aerodynamic acceleration helps; the sail is edge-on.
    pub edge_on: bool,
    /// `n̂·ŝ < 0` was corrected by taking `−n̂` (same aerodynamics).
    pub flipped: bool,
}

/// 000 §3.2: maximise the aerodynamic acceleration along `λ` for a flow along `v_hat`
/// (unit), then orient by eq 26 and flip to the sunlit side of `s_hat`.
///
/// `ζ*` maximises `C_D(ζ) cos ψ_λ + C_L(ζ) sin ψ_λ` on `[0, π/2]`; its interior stationary
/// points are the roots of `C_D' cos ψ_λ + C_L' sin ψ_λ = 0`, which is eq 24 (the AE
/// tangent perpendicular to `λ̂`) — found by bracketing on a 1° grid and bisection, with the
/// ends `ζ = 0` and `ζ = π/2` (edge-on, eq 26 with `p̂ = r̂`) as candidates. `ψ_max` decides
/// edge-on first, as in the paper.
///
/// # Errors
/// [`SteeringError::ZeroPrimer`].
pub fn aero_optimal_normal(
    coeffs: &FreeMolecular,
    psi_max_rad: f64,
    v_hat: &V3,
    lambda: &V3,
    r_hat: &V3,
    s_hat: &V3,
) -> Result<AeroNormal, SteeringError> {
    let l_hat = unit(lambda).ok_or(SteeringError::ZeroPrimer)?;
    let d_hat = scale(-1.0, v_hat);
    let psi_lambda = angle(&d_hat, &l_hat);
    let (sp, cp) = psi_lambda.sin_cos();
    let f = |z: f64| coeffs.c_d(z.cos()) * cp + coeffs.c_l(z) * sp;
    let edge_on = psi_max_rad < psi_lambda - FRAC_PI_2;
    let zeta = if edge_on {
        FRAC_PI_2
    } else {
        let df = |z: f64| coeffs.c_d_prime(z) * cp + coeffs.c_l_prime(z) * sp;
        let mut best = (0.0, f(0.0));
        if f(FRAC_PI_2) > best.1 {
            best = (FRAC_PI_2, f(FRAC_PI_2));
        }
        let steps = 90;
        let h = FRAC_PI_2 / steps as f64;
        for k in 0..steps {
            let (mut a, mut b) = (h * k as f64, h * (k + 1) as f64);
            if !(df(a) > 0.0 && df(b) <= 0.0) {
                continue;
            }
            while b - a > 1e-15 {
                let m = 0.5 * (a + b);
                if df(m) > 0.0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            let z = 0.5 * (a + b);
            if f(z) > best.1 {
                best = (z, f(z));
            }
        }
        best.0
    };
    // Eq 26: n̂ = cos ζ v̂ + sin ζ unit(p̂⊥v̂), p̂ = −λ̂ (p̂ = r̂ edge-on).
    let p_hat = if zeta == FRAC_PI_2 {
        *r_hat
    } else {
        scale(-1.0, &l_hat)
    };
    let perp = unit(&reject(&p_hat, v_hat))
        .or_else(|| unit(&reject(r_hat, v_hat)))
        .unwrap_or_else(|| any_perpendicular(v_hat));
    let (sz, cz) = zeta.sin_cos();
    let mut n_hat = axpy(&scale(cz, v_hat), sz, &perp);
    let flipped = dot(&n_hat, s_hat) < 0.0;
    if flipped {
        n_hat = scale(-1.0, &n_hat);
    }
    Ok(AeroNormal {
        n_hat,
        zeta,
        psi_lambda,
        edge_on,
        flipped,
    })
}

/// `ψ_λ − π/2 ≤ ψ_max` is never met for `ψ_λ = π` (`λ̂ = v̂`): orbit raising by drag alone
/// is impossible. Exposed for reports: the smallest `ψ_λ` for which the sail goes edge-on.
pub fn edge_on_threshold(psi_max_rad: f64) -> f64 {
    (psi_max_rad + FRAC_PI_2).min(PI)
}
