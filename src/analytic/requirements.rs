//! The ends of the admissible interval of `a_pmin`: eqs. (39) and (41), and the orbit
//! helpers they need.

use super::g::{g_exact, g_fit};
use std::f64::consts::PI;

use super::{check_e0, check_n, check_non_negative, check_positive, AnalyticError};

// ---------------------------------------------------------------------------------------
// Orbit helpers
// ---------------------------------------------------------------------------------------

/// Semimajor axis and eccentricity from perigee and apogee radii, eq. (42):
/// `a0 = (r_p + r_a)/2`, `e0 = (r_a − r_p)/(r_a + r_p)`. Any length unit; `a0` comes back
/// in the unit of the inputs.
///
/// # Errors
/// [`AnalyticError::NotPositive`] for `r_p ≤ 0`, [`AnalyticError::ApogeeBelowPerigee`].
///
/// # Example
/// ```
/// let (a0, e0) = smartdust::analytic::a0_e0_from_rp_ra(11.0, 23.0).unwrap();
/// assert_eq!((a0, e0), (17.0, 12.0 / 34.0));
/// ```
pub fn a0_e0_from_rp_ra(rp: f64, ra: f64) -> Result<(f64, f64), AnalyticError> {
    check_positive("r_p", rp)?;
    if !(ra.is_finite() && ra >= rp) {
        return Err(AnalyticError::ApogeeBelowPerigee {
            rp_km: rp,
            ra_km: ra,
        });
    }
    Ok((0.5 * (rp + ra), (ra - rp) / (ra + rp)))
}

/// Keplerian period `2π √(a0³/μ)` of eq. (37), in s.
///
/// # Errors
/// [`AnalyticError::NotPositive`] for `a0_km ≤ 0` or `mu_km3_s2 ≤ 0`.
pub fn period_s(a0_km: f64, mu_km3_s2: f64) -> Result<f64, AnalyticError> {
    check_positive("a0_km", a0_km)?;
    check_positive("mu_km3_s2", mu_km3_s2)?;
    Ok(2.0 * PI * (a0_km.powi(3) / mu_km3_s2).sqrt())
}

// ---------------------------------------------------------------------------------------
// Propulsive requirements, eqs. (39) and (41)
// ---------------------------------------------------------------------------------------

/// Eq. (39) with a given value of G, in mm/s².
fn eq39_with_g(
    a0_km: f64,
    e0: f64,
    mu_km3_s2: f64,
    omega_sun_rad_s: f64,
    g: f64,
) -> Result<f64, AnalyticError> {
    check_positive("a0_km", a0_km)?;
    check_e0(e0)?;
    check_positive("mu_km3_s2", mu_km3_s2)?;
    check_non_negative("omega_sun_rad_s", omega_sun_rad_s)?;
    let q = 1.0 - e0 * e0;
    let km_s2 = 2.0 * PI * omega_sun_rad_s * e0 / (g * q * q) * (mu_km3_s2 / a0_km).sqrt();
    Ok(km_s2 * 1e6)
}

/// Maximum `a_pmin` of the admissible region (τ ≡ 0), eq. (39), in mm/s², with the exact G.
///
/// ```text
/// a_pmin^(max) = 2π Ω⊕ e0 / (G (1 − e0²)²) · √(μ⊕/a0)                     (39)
///              = (2/3) Ω⊕ e0 √(μ⊕/a0) / √(1 − e0²)      (G = 3π(1 − e0²)^{−3/2})
/// ```
///
/// For the nominal orbit (a0 = 17 R⊕, e0 = 12/34, Ω⊕ = 0.9856 deg/day) this is
/// 0.0959981 mm/s² (paper: ≈ 0.096; the full optimum is a* ≈ 0.0974). It is 0 at e0 = 0.
/// It is also the characteristic acceleration a Sun-pointing sail needs (Section 3.3).
///
/// # Errors
/// [`AnalyticError::NotPositive`] (a0, μ), [`AnalyticError::EccentricityOutOfRange`],
/// [`AnalyticError::Negative`] (Ω⊕).
///
/// # Example
/// ```
/// use smartdust::{analytic::a_pmin_max_eq39, constants::*};
/// let a = a_pmin_max_eq39(17.0 * R_EARTH_KM, 12.0 / 34.0, MU_EARTH_KM3_S2, OMEGA_SUN_RAD_S).unwrap();
/// assert!((a - 0.096).abs() < 5e-4);
/// ```
pub fn a_pmin_max_eq39(
    a0_km: f64,
    e0: f64,
    mu_km3_s2: f64,
    omega_sun_rad_s: f64,
) -> Result<f64, AnalyticError> {
    eq39_with_g(a0_km, e0, mu_km3_s2, omega_sun_rad_s, g_exact(e0))
}

/// Eq. (39) evaluated, as in the paper, with the fitted G of eq. (36), in mm/s².
/// Compare with [`a_pmin_max_eq39`] to see what the fit costs.
///
/// # Errors
/// As [`a_pmin_max_eq39`].
pub fn a_pmin_max_eq39_fit(
    a0_km: f64,
    e0: f64,
    mu_km3_s2: f64,
    omega_sun_rad_s: f64,
) -> Result<f64, AnalyticError> {
    eq39_with_g(a0_km, e0, mu_km3_s2, omega_sun_rad_s, g_fit(e0))
}

/// Minimum `a_pmin` of the admissible region (τ ≡ 1), eq. (41), in mm/s², exact G:
/// `a_pmin^(min) = a_pmin^(max)/n`.
///
/// # Errors
/// As [`a_pmin_max_eq39`], plus [`AnalyticError::ThrustRatioOutOfRange`] for `n ∉ [1, 2]`.
pub fn a_pmin_min_eq41(
    a0_km: f64,
    e0: f64,
    mu_km3_s2: f64,
    omega_sun_rad_s: f64,
    n: f64,
) -> Result<f64, AnalyticError> {
    check_n(n)?;
    Ok(a_pmin_max_eq39(a0_km, e0, mu_km3_s2, omega_sun_rad_s)? / n)
}

/// Eq. (41) with the fitted G of eq. (36), in mm/s².
///
/// # Errors
/// As [`a_pmin_min_eq41`].
pub fn a_pmin_min_eq41_fit(
    a0_km: f64,
    e0: f64,
    mu_km3_s2: f64,
    omega_sun_rad_s: f64,
    n: f64,
) -> Result<f64, AnalyticError> {
    check_n(n)?;
    Ok(a_pmin_max_eq39_fit(a0_km, e0, mu_km3_s2, omega_sun_rad_s)? / n)
}
