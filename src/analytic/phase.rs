//! The scientific-phase time `Δt_sp` beyond `r*`, eqs. (43)–(45).

use std::f64::consts::PI;

use serde::Serialize;

use super::requirements::{a0_e0_from_rp_ra, period_s};
use super::{check_positive, AnalyticError};
use crate::constants::DAY_S;

// ---------------------------------------------------------------------------------------
// Scientific phase, eqs. (43)–(45)
// ---------------------------------------------------------------------------------------

/// How the reference distance r* sits relative to the orbit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseRegime {
    /// `r* ≤ r_p`: the whole orbit is beyond r*; Δt_sp is the full period (ν* = E* = 0).
    WholeOrbit,
    /// `r_p < r* < r_a`: the arc `ν ∈ (ν*, 2π − ν*)` around apogee; eqs. (43)–(45).
    Arc,
    /// `r* ≥ r_a`: the orbit never goes beyond r*; Δt_sp = 0 (ν* = E* = π).
    Never,
}

/// The scientific phase of one revolution: the time with `r > r*`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ScientificPhase {
    /// Δt_sp of eq. (43), days.
    pub delta_t_days: f64,
    /// Δt_sp as a fraction of the Keplerian period.
    pub fraction_of_period: f64,
    /// Keplerian period (37), days.
    pub period_days: f64,
    /// True anomaly ν* where r = r*, eq. (45), rad (0 or π at the regime limits).
    pub nu_star_rad: f64,
    /// Eccentric anomaly E* where r = r*, eq. (44), rad.
    pub e_star_rad: f64,
    /// Which case applied.
    pub regime: PhaseRegime,
}

/// The scientific phase for a perigee/apogee pair and a reference distance, eqs. (43)–(45).
///
/// ```text
/// ν*    = arccos[(a0(1 − e0²) − r*) / (e0 r*)]                               (45)
/// E*    = 2 arctan[√((1 − e0)/(1 + e0)) tan(ν*/2)]                           (44)
/// Δt_sp = [2π − 2(E* − e0 sin E*)] / √(μ⊕/a0³)                              (43)
/// ```
///
/// (44) is evaluated as `2 atan2(√(1 − e0) sin(ν*/2), √(1 + e0) cos(ν*/2))`, the same
/// value on `ν* ∈ [0, π]` without the pole at ν* = π.
///
/// Regimes, handled explicitly (the formulas are singular or undefined there):
/// `r* ≤ r_p` → [`PhaseRegime::WholeOrbit`], Δt_sp = period (r > r* everywhere except
/// possibly the perigee point, a set of zero duration); `r* ≥ r_a` →
/// [`PhaseRegime::Never`], Δt_sp = 0. A circular orbit (`r_p = r_a`) always falls into
/// one of these two.
///
/// # Errors
/// [`AnalyticError::NotPositive`] for `r_p`, `r*` or `μ` not positive,
/// [`AnalyticError::ApogeeBelowPerigee`].
pub fn scientific_phase(
    rp_km: f64,
    ra_km: f64,
    r_star_km: f64,
    mu_km3_s2: f64,
) -> Result<ScientificPhase, AnalyticError> {
    let (a0, e0) = a0_e0_from_rp_ra(rp_km, ra_km)?;
    check_positive("r_star_km", r_star_km)?;
    let period = period_s(a0, mu_km3_s2)?;
    let period_days = period / DAY_S;
    let (nu_star, e_star, regime) = if r_star_km <= rp_km {
        (0.0, 0.0, PhaseRegime::WholeOrbit)
    } else if r_star_km >= ra_km {
        (PI, PI, PhaseRegime::Never)
    } else {
        let p = a0 * (1.0 - e0 * e0);
        let cos_nu = ((p - r_star_km) / (e0 * r_star_km)).clamp(-1.0, 1.0);
        let nu = cos_nu.acos();
        let half = 0.5 * nu;
        let e = 2.0 * ((1.0 - e0).sqrt() * half.sin()).atan2((1.0 + e0).sqrt() * half.cos());
        (nu, e, PhaseRegime::Arc)
    };
    let mean_motion = (mu_km3_s2 / a0.powi(3)).sqrt();
    let dt_s = match regime {
        PhaseRegime::WholeOrbit => period,
        PhaseRegime::Never => 0.0,
        PhaseRegime::Arc => (2.0 * PI - 2.0 * (e_star - e0 * e_star.sin())) / mean_motion,
    };
    Ok(ScientificPhase {
        delta_t_days: dt_s / DAY_S,
        fraction_of_period: dt_s / period,
        period_days,
        nu_star_rad: nu_star,
        e_star_rad: e_star,
        regime,
    })
}

/// Δt_sp of eq. (43), in days: the time per revolution with `r > r*`. See
/// [`scientific_phase`] for the formulas and the documented edge cases
/// (`r* ≤ r_p` → full period, `r* ≥ r_a` → 0).
///
/// # Errors
/// As [`scientific_phase`].
///
/// # Example
/// ```
/// use smartdust::{analytic::delta_t_sp_days, constants::*};
/// let re = R_EARTH_KM;
/// let dt = delta_t_sp_days(11.0 * re, 23.0 * re, 15.0 * re, MU_EARTH_KM3_S2).unwrap();
/// assert!((dt - 2.9367).abs() < 1e-4); // of a 4.1126-day period
/// ```
pub fn delta_t_sp_days(
    rp_km: f64,
    ra_km: f64,
    r_star_km: f64,
    mu_km3_s2: f64,
) -> Result<f64, AnalyticError> {
    Ok(scientific_phase(rp_km, ra_km, r_star_km, mu_km3_s2)?.delta_t_days)
}
