//! Analytic approximations of the admissible region (seed 002, Section 3, eqs. 28–45).
//!
//! With `a = a0`, `e = e0` and the apse line kept on the Sun–Earth line (`δ = ω`), the
//! Sun-pointing thrust has the components (28)–(29) and the perigee drifts as (30):
//!
//! ```text
//! dω/dν = a_pmin [1 + τ(n − 1)] (a0²/μ⊕) f(e0, ν)                                  (30)
//! f(e0, ν) = (2 − cos²ν + e0 cos ν)(1 − e0²)² / (e0 (1 + e0 cos ν)³)               (31)
//! F(e0) = ∫₀^{2π} f dν = (1 − e0²)² G(e0) / e0                                     (34)
//! G(e0) = ∫₀^{2π} (2 − cos²ν + e0 cos ν)/(1 + e0 cos ν)³ dν = 3π (1 − e0²)^(−3/2)  (35)
//! ```
//!
//! Matching the perigee rotation over one revolution to the Sun's motion, `2π Ω⊕ √(a0³/μ⊕)`
//! (37)–(38), gives the two ends of the admissible interval of `a_pmin`: (39) for `τ ≡ 0`
//! and (41) for `τ ≡ 1`. The scientific-phase time `Δt_sp` (43)–(45) is the time spent
//! beyond `r*` per revolution; Figs 11–13 trade it against (39) and (41).
//!
//! The closed form of G (derived symbolically in `tools/derive_g_closed_form.py`) makes
//! (39) collapse to `a_pmin^(max) = (2/3) Ω⊕ e0 √(μ⊕/a0) / √(1 − e0²)`. The paper's
//! curve fit (36) is kept for comparison; its true error is measured by
//! [`g_fit_error_scan`] (it exceeds the paper's "absolute error below 0.1" near e0 = 0.9).
//!
//! Everything here is a pure function: no files, no printing. Inputs a user can get wrong
//! are validated and rejected with an [`AnalyticError`] that carries the offending numbers.
//!
//! Units: distances in km, μ in km³/s², Ω⊕ in rad/s, accelerations returned in mm/s²,
//! times returned in days (86 400 s), angles in rad unless a name says `_deg`.

use std::f64::consts::PI;

use serde::Serialize;
use thiserror::Error;

use crate::case::Constants;
use crate::constants::DAY_S;
use crate::numerics::golden::scan_max;
use crate::numerics::linspace;
use crate::numerics::quadrature::QuadratureError;
pub use crate::numerics::quadrature::{integrate_gk15, Quadrature};
use crate::numerics::roots::{illinois_from, RootNotConverged, RootTolerance};

/// Why an analytic evaluation was refused or did not converge.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AnalyticError {
    /// The eccentricity must lie in `[0, 1)` (closed orbit).
    #[error("e0 = {e0} is outside [0, 1)")]
    EccentricityOutOfRange {
        /// The rejected eccentricity.
        e0: f64,
    },
    /// A quantity that must be finite and strictly positive was not.
    #[error("{name} = {value} must be finite and > 0")]
    NotPositive {
        /// Parameter name, with its unit.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A quantity that must be finite and non-negative was not.
    #[error("{name} = {value} must be finite and >= 0")]
    Negative {
        /// Parameter name, with its unit.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The apogee radius is below the perigee radius.
    #[error("apogee radius r_a = {ra_km} km is below perigee radius r_p = {rp_km} km")]
    ApogeeBelowPerigee {
        /// Perigee radius, km.
        rp_km: f64,
        /// Apogee radius, km.
        ra_km: f64,
    },
    /// The thrust ratio `n = a_pmax/a_pmin` must lie in `[1, 2]` (seed 002, below eq. 9).
    #[error("n = {n} is outside [1, 2]")]
    ThrustRatioOutOfRange {
        /// The rejected ratio.
        n: f64,
    },
    /// A scan or table range is empty, reversed, not finite or has too few points.
    #[error("invalid range {name} = [{lo}, {hi}] with {n_points} points (need lo < hi, finite, n_points >= {min_points})")]
    InvalidRange {
        /// Range name, with its unit.
        name: &'static str,
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// Requested number of points.
        n_points: usize,
        /// Minimum number of points accepted.
        min_points: usize,
    },
    /// A quadrature tolerance is not finite, negative, a relative one ≥ 1, or both are 0.
    #[error("quadrature tolerance {tol} is unusable (need abs >= 0, 0 <= rel < 1, not both 0)")]
    InvalidTolerance {
        /// The rejected tolerance.
        tol: f64,
    },
    /// A quadrature was refused or did not converge.
    #[error(transparent)]
    Quadrature(#[from] QuadratureError),
    /// A root search did not meet its residual tolerance.
    #[error(transparent)]
    RootNotConverged(#[from] RootNotConverged),
}

// ---------------------------------------------------------------------------------------
// Validation helpers
// ---------------------------------------------------------------------------------------

fn check_e0(e0: f64) -> Result<(), AnalyticError> {
    if e0.is_finite() && (0.0..1.0).contains(&e0) {
        Ok(())
    } else {
        Err(AnalyticError::EccentricityOutOfRange { e0 })
    }
}

fn check_positive(name: &'static str, value: f64) -> Result<(), AnalyticError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(AnalyticError::NotPositive { name, value })
    }
}

fn check_non_negative(name: &'static str, value: f64) -> Result<(), AnalyticError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(AnalyticError::Negative { name, value })
    }
}

fn check_n(n: f64) -> Result<(), AnalyticError> {
    if n.is_finite() && (1.0..=2.0).contains(&n) {
        Ok(())
    } else {
        Err(AnalyticError::ThrustRatioOutOfRange { n })
    }
}

fn check_range(
    name: &'static str,
    lo: f64,
    hi: f64,
    n_points: usize,
    min_points: usize,
) -> Result<(), AnalyticError> {
    if lo.is_finite() && hi.is_finite() && lo < hi && n_points >= min_points {
        Ok(())
    } else {
        Err(AnalyticError::InvalidRange {
            name,
            lo,
            hi,
            n_points,
            min_points,
        })
    }
}

/// Subinterval budget used by [`g_quadrature`] and the scientific-phase checks.
pub const QUADRATURE_MAX_INTERVALS: usize = 2000;

// ---------------------------------------------------------------------------------------
// f, F, G
// ---------------------------------------------------------------------------------------

/// Auxiliary function f(e0, ν) of eq. (31), dimensionless.
///
/// ```text
/// f(e0, ν) = (2 − cos²ν + e0 cos ν)(1 − e0²)² / (e0 (1 + e0 cos ν)³)        (31)
/// ```
///
/// It is the perigee drift rate (30) per unit `a_pmin a0²/μ⊕`. Domain `e0 ∈ (0, 1)`;
/// it is +∞ at `e0 = 0` (the apse line is undefined) and NaN for `e0 ∉ [0, 1)`.
pub fn f_aux(e0: f64, nu: f64) -> f64 {
    if !(e0.is_finite() && (0.0..1.0).contains(&e0)) {
        return f64::NAN;
    }
    let c = nu.cos();
    let q = 1.0 - e0 * e0;
    (2.0 - c * c + e0 * c) * q * q / (e0 * (1.0 + e0 * c).powi(3))
}

/// The integrand of eq. (35): `(2 − cos²ν + e0 cos ν)/(1 + e0 cos ν)³`.
pub fn g_integrand(e0: f64, nu: f64) -> f64 {
    let c = nu.cos();
    (2.0 - c * c + e0 * c) / (1.0 + e0 * c).powi(3)
}

/// G(e0) of eq. (35), exact closed form: `G(e0) = 3π (1 − e0²)^(−3/2)`.
///
/// ```text
/// G(e0) ≜ ∫₀^{2π} (2 − cos²ν + e0 cos ν)/(1 + e0 cos ν)³ dν = 3π / (1 − e0²)^{3/2}
/// ```
///
/// Derivation (done symbolically in `tools/derive_g_closed_form.py`, sympy 1.14):
/// with `u = 1 + e cos ν` the numerator is quadratic in `u` and the integrand splits into
/// `[(e² − 1)/u³ + (e² + 2)/u² − 1/u] / e²`. The standard integrals
/// `I_k = ∫₀^{2π} dν/(1 + e cos ν)^k` are `I_1 = 2π(1 − e²)^{−1/2}`,
/// `I_2 = 2π(1 − e²)^{−3/2}`, `I_3 = π(2 + e²)(1 − e²)^{−5/2}` (from
/// `J(α) = ∫ dν/(α + e cos ν) = 2π/√(α² − e²)`: `I_2 = −J'(1)`, `I_3 = J''(1)/2`), and
/// `[(e² − 1)I_3 + (e² + 2)I_2 − I_1]/e² = 3π(1 − e²)^{−3/2}`: the `1/e²` cancels, so
/// G is smooth at 0 with `G(0) = 3π` (directly, `∫(2 − cos²ν) dν = 4π − π`).
///
/// Returns NaN for `e0 ∉ [0, 1)`.
///
/// # Example
/// ```
/// use smartdust::analytic::g_exact;
/// assert!((g_exact(0.0) - 3.0 * std::f64::consts::PI).abs() < 1e-15);
/// ```
pub fn g_exact(e0: f64) -> f64 {
    if !(e0.is_finite() && (0.0..1.0).contains(&e0)) {
        return f64::NAN;
    }
    let q = 1.0 - e0 * e0;
    3.0 * PI / (q * q.sqrt())
}

/// G(e0) of eq. (35) by adaptive Gauss–Kronrod 7-15 quadrature ([`integrate_gk15`]) over
/// the full period `[0, 2π]`, to relative tolerance `rel_tol` (the paper used MATLAB's
/// adaptive Simpson `quad`). An independent check of [`g_exact`].
///
/// # Errors
/// [`AnalyticError::EccentricityOutOfRange`], [`AnalyticError::InvalidTolerance`],
/// [`AnalyticError::Quadrature`].
pub fn g_quadrature(e0: f64, rel_tol: f64) -> Result<Quadrature, AnalyticError> {
    check_e0(e0)?;
    if !(rel_tol.is_finite() && rel_tol > 0.0 && rel_tol < 1.0) {
        return Err(AnalyticError::InvalidTolerance { tol: rel_tol });
    }
    Ok(integrate_gk15(
        |nu| g_integrand(e0, nu),
        0.0,
        2.0 * PI,
        0.0,
        rel_tol,
        QUADRATURE_MAX_INTERVALS,
    )?)
}

/// The paper's curve fit of G(e0), eq. (36):
///
/// ```text
/// G(e0) ≃ 7.003 / (e0⁴ − 1.189 e0³ − 0.4256 e0² − 0.1484 e0 + 0.7508)      (36)
/// ```
///
/// The paper claims an absolute error below 0.1 on `e0 ∈ [0, 0.9]`; that is false near
/// the upper end (max |error| ≈ 0.549 at e0 ≈ 0.894, see [`g_fit_error_scan`]).
/// Returns NaN for `e0 ∉ [0, 1)`.
pub fn g_fit(e0: f64) -> f64 {
    if !(e0.is_finite() && (0.0..1.0).contains(&e0)) {
        return f64::NAN;
    }
    let den = (((e0 - 1.189) * e0 - 0.4256) * e0 - 0.1484) * e0 + 0.7508;
    7.003 / den
}

/// F(e0) of eq. (34), dimensionless: `F = ∫₀^{2π} f dν = (1 − e0²)² G / e0
/// = 3π √(1 − e0²) / e0` (closed form of G). +∞ at `e0 = 0`, NaN for `e0 ∉ [0, 1)`.
pub fn f_capital(e0: f64) -> f64 {
    if !(e0.is_finite() && (0.0..1.0).contains(&e0)) {
        return f64::NAN;
    }
    let q = 1.0 - e0 * e0;
    q * q * g_exact(e0) / e0
}

// ---------------------------------------------------------------------------------------
// Fit accuracy
// ---------------------------------------------------------------------------------------

/// Where the fit (36) is worst on an interval of e0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FitErrorScan {
    /// `max |G_fit − G_exact|`.
    pub max_abs_error: f64,
    /// The e0 where it occurs (refined by golden-section search, to ~1e-10).
    pub max_abs_error_at_e0: f64,
    /// Signed `G_fit − G_exact` there (negative: the fit is low).
    pub signed_error_at_max_abs: f64,
    /// `max |G_fit − G_exact| / G_exact`.
    pub max_rel_error: f64,
    /// The e0 where it occurs.
    pub max_rel_error_at_e0: f64,
    /// The scanned interval and grid size.
    pub e_lo: f64,
    /// Upper end of the scan.
    pub e_hi: f64,
    /// Grid points of the dense scan.
    pub n_points: usize,
}

/// The tolerance on `|G_fit − G_exact| − threshold` in [`g_fit_first_exceedance`].
fn exceedance_tolerance(threshold: f64) -> Result<RootTolerance, AnalyticError> {
    RootTolerance::new(1e-13 * (1.0 + threshold), 1e-15, 200).map_err(|_| {
        AnalyticError::NotPositive {
            name: "threshold",
            value: threshold,
        }
    })
}

/// Measure the true error of the fit (36) against the closed form on `[e_lo, e_hi]`.
///
/// A dense scan of `n_points` equally spaced e0 locates the worst grid point for the
/// absolute and for the relative error; each is refined by golden-section search on the
/// neighbouring grid cells. The paper's claim is `max_abs_error < 0.1` on `[0, 0.9]`;
/// the scan finds ≈ 0.549 at e0 ≈ 0.8942 (the claim holds only up to e0 ≈ 0.8309).
///
/// # Errors
/// [`AnalyticError::InvalidRange`] unless `0 ≤ e_lo < e_hi < 1` and `n_points ≥ 3`.
pub fn g_fit_error_scan(
    e_lo: f64,
    e_hi: f64,
    n_points: usize,
) -> Result<FitErrorScan, AnalyticError> {
    check_range("e0 scan", e_lo, e_hi, n_points, 3)?;
    check_e0(e_lo)?;
    check_e0(e_hi)?;
    let abs_err = |e: f64| (g_fit(e) - g_exact(e)).abs();
    let rel_err = |e: f64| (g_fit(e) - g_exact(e)).abs() / g_exact(e);
    let (at_abs, max_abs) = scan_max(abs_err, e_lo, e_hi, n_points);
    let (at_rel, max_rel) = scan_max(rel_err, e_lo, e_hi, n_points);
    Ok(FitErrorScan {
        max_abs_error: max_abs,
        max_abs_error_at_e0: at_abs,
        signed_error_at_max_abs: g_fit(at_abs) - g_exact(at_abs),
        max_rel_error: max_rel,
        max_rel_error_at_e0: at_rel,
        e_lo,
        e_hi,
        n_points,
    })
}

/// The smallest e0 in `[e_lo, e_hi]` at which `|G_fit − G_exact|` reaches `threshold`,
/// located by a scan of `n_points` and the Illinois method on the first cell where it
/// does, to `| |G_fit − G_exact| − threshold | ≤ 1e-13 (1 + threshold)` (about 50 ulps of
/// G; e0 then to ~1e-14); `None` if it never does.
///
/// # Errors
/// [`AnalyticError::InvalidRange`] unless `0 ≤ e_lo < e_hi < 1` and `n_points ≥ 2`;
/// [`AnalyticError::NotPositive`] for a threshold that is not positive;
/// [`AnalyticError::RootNotConverged`] if the crossing cannot be resolved to that tolerance.
pub fn g_fit_first_exceedance(
    e_lo: f64,
    e_hi: f64,
    threshold: f64,
    n_points: usize,
) -> Result<Option<f64>, AnalyticError> {
    check_range("e0 scan", e_lo, e_hi, n_points, 2)?;
    check_e0(e_lo)?;
    check_e0(e_hi)?;
    check_positive("threshold", threshold)?;
    let excess = |e: f64| (g_fit(e) - g_exact(e)).abs() - threshold;
    if excess(e_lo) >= 0.0 {
        return Ok(Some(e_lo));
    }
    let mut prev = (e_lo, excess(e_lo));
    for x in linspace(e_lo, e_hi, n_points).skip(1) {
        let fx = excess(x);
        if fx >= 0.0 {
            let root = illinois_from(
                |e| Ok::<_, AnalyticError>(excess(e)),
                prev,
                (x, fx),
                &exceedance_tolerance(threshold)?,
            )?
            .into_converged()?;
            return Ok(Some(root.x));
        }
        prev = (x, fx);
    }
    Ok(None)
}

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

// ---------------------------------------------------------------------------------------
// Report
// ---------------------------------------------------------------------------------------

/// The orbit and the sweeps of the Section 3 report; `Default` is the paper's nominal
/// case: r_p = 11 R⊕, r_a = 23 R⊕ (a0 = 17 R⊕, e0 = 12/34), n = 1.8, r* = 15 R⊕, G on
/// e0 ∈ [0, 0.9], r_a ∈ [22, 30] R⊕ (Figs 10–13).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalyticCase {
    /// Perigee radius, R⊕.
    pub rp_re: f64,
    /// Apogee radius, R⊕.
    pub ra_re: f64,
    /// Thrust ratio n = a_pmax/a_pmin.
    pub n: f64,
    /// Start of the scientific phase r*, R⊕.
    pub r_star_re: f64,
    /// Upper end of the G(e0) table and of the fit-error scan (lower end is 0).
    pub g_table_e0_max: f64,
    /// Rows of the G(e0) table.
    pub g_table_points: usize,
    /// Grid of the fit-error scan before refinement.
    pub fit_scan_points: usize,
    /// Lower end of the r_a sweep, R⊕.
    pub ra_sweep_lo_re: f64,
    /// Upper end of the r_a sweep, R⊕.
    pub ra_sweep_hi_re: f64,
    /// Rows of the r_a sweep.
    pub ra_sweep_points: usize,
    /// Relative tolerance of the G quadrature.
    pub quadrature_rel_tol: f64,
}

impl AnalyticCase {
    /// Checks the four inputs a user gives (`r_p`, `r_a`, `n`, `r*`), naming each by its
    /// command-line flag and the bound.
    pub fn validate(&self) -> Result<(), crate::error::CaseError> {
        use crate::error::CaseError;
        for (f, v) in [
            ("--rp-re", self.rp_re),
            ("--ra-re", self.ra_re),
            ("--r-star-re", self.r_star_re),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CaseError::bounds(f, v, "> 0 and finite"));
            }
        }
        if self.rp_re <= 1.0 {
            return Err(CaseError::bounds(
                "--rp-re",
                self.rp_re,
                "> 1 (above the Earth's surface)",
            ));
        }
        if self.ra_re <= self.rp_re {
            return Err(CaseError::bounds(
                "--ra-re",
                self.ra_re,
                format!("> --rp-re = {}", self.rp_re),
            ));
        }
        if !(self.n.is_finite() && (1.0..=2.0).contains(&self.n)) {
            return Err(CaseError::bounds("--n", self.n, "in [1, 2]"));
        }
        Ok(())
    }
}

impl Default for AnalyticCase {
    fn default() -> Self {
        Self {
            rp_re: 11.0,
            ra_re: 23.0,
            n: 1.8,
            r_star_re: 15.0,
            g_table_e0_max: 0.9,
            g_table_points: 91,
            fit_scan_points: 9001,
            ra_sweep_lo_re: 22.0,
            ra_sweep_hi_re: 30.0,
            ra_sweep_points: 81,
            quadrature_rel_tol: 1e-13,
        }
    }
}

/// One row of the G(e0) table (Fig. 10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GRow {
    /// Eccentricity.
    pub e0: f64,
    /// Closed form 3π(1 − e0²)^(−3/2).
    pub g_exact: f64,
    /// Adaptive Gauss–Kronrod quadrature of (35).
    pub g_quadrature: f64,
    /// Fit (36).
    pub g_fit: f64,
    /// F(e0) of eq (34) from the exact G (`None` at e0 = 0, where it is infinite).
    pub f_capital: Option<f64>,
    /// `G_fit − G_exact` (signed).
    pub fit_error: f64,
    /// `(G_fit − G_exact)/G_exact` (signed).
    pub fit_rel_error: f64,
}

/// One row of the r_a sweep at fixed r_p, n and r* (Figs 11, 12 and 13 all read from
/// these rows: Fig 11 plots the requirements against `ra_re`, Fig 12 `delta_t_sp_days`
/// against `ra_re`, Fig 13 the requirements against `delta_t_sp_days`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RaRow {
    /// Apogee radius, R⊕.
    pub ra_re: f64,
    /// Semimajor axis, R⊕ (42).
    pub a0_re: f64,
    /// Eccentricity (42).
    pub e0: f64,
    /// Eq. (39), exact G, mm/s².
    pub a_pmin_max_eq39_mm_s2: f64,
    /// Eq. (39), fitted G, mm/s².
    pub a_pmin_max_eq39_fit_mm_s2: f64,
    /// Eq. (41), exact G, mm/s².
    pub a_pmin_min_eq41_mm_s2: f64,
    /// Eq. (41), fitted G, mm/s².
    pub a_pmin_min_eq41_fit_mm_s2: f64,
    /// Eq. (43), days.
    pub delta_t_sp_days: f64,
    /// Keplerian period (37), days.
    pub period_days: f64,
}

/// Everything Section 3 gives for one orbit, plus the tables behind Figs 10–13.
/// Serialises to the JSON of `smartdust analytic --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalyticReport {
    /// Constants used.
    pub constants: Constants,
    /// Orbit and sweep settings used.
    pub case: AnalyticCase,
    /// Semimajor axis, km.
    pub a0_km: f64,
    /// Semimajor axis, R⊕.
    pub a0_re: f64,
    /// Eccentricity.
    pub e0: f64,
    /// Ω⊕, rad/s.
    pub omega_sun_rad_s: f64,
    /// The closed form used for `g_exact`.
    pub g_closed_form: &'static str,
    /// G(e0) closed form at the nominal e0.
    pub g_exact: f64,
    /// G(e0) by adaptive quadrature at the nominal e0.
    pub g_quadrature: f64,
    /// Error estimate of that quadrature.
    pub g_quadrature_abs_error_estimate: f64,
    /// Integrand evaluations it used.
    pub g_quadrature_evals: usize,
    /// G(e0) by the fit (36) at the nominal e0.
    pub g_fit: f64,
    /// F(e0) of (34) at the nominal e0.
    pub f_capital: f64,
    /// max |G_fit − G| on [0, g_table_e0_max].
    pub g_fit_max_abs_error: f64,
    /// Where it occurs.
    pub g_fit_max_abs_error_at_e0: f64,
    /// Signed G_fit − G there.
    pub g_fit_signed_error_at_max: f64,
    /// max |G_fit − G|/G on the same interval.
    pub g_fit_max_rel_error: f64,
    /// Where it occurs.
    pub g_fit_max_rel_error_at_e0: f64,
    /// Whether the paper's claim |G_fit − G| < 0.1 holds on the whole interval.
    pub g_fit_paper_claim_holds: bool,
    /// The smallest e0 where |G_fit − G| reaches 0.1 (None if never).
    pub g_fit_error_reaches_0_1_at_e0: Option<f64>,
    /// Eq. (39), exact G, mm/s².
    pub a_pmin_max_eq39_mm_s2: f64,
    /// Eq. (39), fitted G (as the paper did), mm/s².
    pub a_pmin_max_eq39_fit_mm_s2: f64,
    /// Eq. (41), exact G, mm/s².
    pub a_pmin_min_eq41_mm_s2: f64,
    /// Eq. (41), fitted G, mm/s².
    pub a_pmin_min_eq41_fit_mm_s2: f64,
    /// The paper's printed value of (39), mm/s²: only for the paper's nominal orbit
    /// (11 × 23 R⊕ with the default constants), `None` for any other.
    pub paper_a_pmin_max_eq39_mm_s2: Option<f64>,
    /// The paper's numerical optimum a* (Fig. 6), mm/s², under the same condition.
    pub paper_a_star_numerical_mm_s2: Option<f64>,
    /// Eq. (43), days.
    pub delta_t_sp_days: f64,
    /// The whole scientific-phase result (ν*, E*, regime, period).
    pub scientific_phase: ScientificPhase,
    /// ν* of eq. (45), deg.
    pub nu_star_deg: f64,
    /// G(e0) table (Fig. 10).
    pub g_table: Vec<GRow>,
    /// r_a sweep (Figs 11–13).
    pub ra_sweep: Vec<RaRow>,
}

/// Build the Section 3 report: values at the case's orbit, the fit-error verdict and the
/// tables behind Figs 10–13.
///
/// # Errors
/// Any [`AnalyticError`] from the inputs (orbit, n, ranges, tolerance) or a quadrature
/// that does not converge.
///
/// # Example
/// ```
/// use smartdust::analytic::{report, AnalyticCase};
/// use smartdust::case::Constants;
/// let r = report(&Constants::default(), &AnalyticCase::default()).unwrap();
/// assert!(!r.g_fit_paper_claim_holds);
/// assert!((r.a_pmin_max_eq39_mm_s2 - 0.096).abs() < 5e-4);
/// ```
pub fn report(consts: &Constants, case: &AnalyticCase) -> Result<AnalyticReport, AnalyticError> {
    check_positive("r_earth_km", consts.r_earth_km)?;
    check_positive("mu_km3_s2", consts.mu_km3_s2)?;
    check_positive("day_s", consts.day_s)?;
    check_non_negative("omega_sun_deg_day", consts.omega_sun_deg_day)?;
    check_n(case.n)?;
    check_positive("r_star_re", case.r_star_re)?;
    check_range("e0 table", 0.0, case.g_table_e0_max, case.g_table_points, 2)?;
    check_e0(case.g_table_e0_max)?;
    check_range(
        "ra sweep (R_earth)",
        case.ra_sweep_lo_re,
        case.ra_sweep_hi_re,
        case.ra_sweep_points,
        2,
    )?;
    let re = consts.r_earth_km;
    let mu = consts.mu_km3_s2;
    let om = consts.omega_sun_rad_s();
    let tol = case.quadrature_rel_tol;

    let (a0_re, e0) = a0_e0_from_rp_ra(case.rp_re, case.ra_re)?;
    // The paper's printed numbers belong to its nominal orbit and constants only.
    let paper_orbit = case.rp_re == 11.0 && case.ra_re == 23.0 && *consts == Constants::default();
    let a0_km = a0_re * re;
    let q = g_quadrature(e0, tol)?;
    let scan = g_fit_error_scan(0.0, case.g_table_e0_max, case.fit_scan_points)?;
    let first = g_fit_first_exceedance(0.0, case.g_table_e0_max, 0.1, case.fit_scan_points)?;
    let phase = scientific_phase(case.rp_re * re, case.ra_re * re, case.r_star_re * re, mu)?;

    let g_table = linspace(0.0, case.g_table_e0_max, case.g_table_points)
        .map(|e| {
            let ge = g_exact(e);
            let gf = g_fit(e);
            Ok(GRow {
                e0: e,
                g_exact: ge,
                g_quadrature: g_quadrature(e, tol)?.value,
                g_fit: gf,
                f_capital: (e > 0.0).then(|| f_capital(e)),
                fit_error: gf - ge,
                fit_rel_error: (gf - ge) / ge,
            })
        })
        .collect::<Result<Vec<_>, AnalyticError>>()?;

    let ra_sweep = linspace(
        case.ra_sweep_lo_re,
        case.ra_sweep_hi_re,
        case.ra_sweep_points,
    )
    .map(|ra| {
        let (a_re, e) = a0_e0_from_rp_ra(case.rp_re, ra)?;
        let a_km = a_re * re;
        let sp = scientific_phase(case.rp_re * re, ra * re, case.r_star_re * re, mu)?;
        Ok(RaRow {
            ra_re: ra,
            a0_re: a_re,
            e0: e,
            a_pmin_max_eq39_mm_s2: a_pmin_max_eq39(a_km, e, mu, om)?,
            a_pmin_max_eq39_fit_mm_s2: a_pmin_max_eq39_fit(a_km, e, mu, om)?,
            a_pmin_min_eq41_mm_s2: a_pmin_min_eq41(a_km, e, mu, om, case.n)?,
            a_pmin_min_eq41_fit_mm_s2: a_pmin_min_eq41_fit(a_km, e, mu, om, case.n)?,
            delta_t_sp_days: sp.delta_t_days,
            period_days: sp.period_days,
        })
    })
    .collect::<Result<Vec<_>, AnalyticError>>()?;

    Ok(AnalyticReport {
        constants: *consts,
        case: case.clone(),
        a0_km,
        a0_re,
        e0,
        omega_sun_rad_s: om,
        g_closed_form: "G(e0) = 3*pi/(1 - e0^2)^(3/2)",
        g_exact: g_exact(e0),
        g_quadrature: q.value,
        g_quadrature_abs_error_estimate: q.abs_error,
        g_quadrature_evals: q.evals,
        g_fit: g_fit(e0),
        f_capital: f_capital(e0),
        g_fit_max_abs_error: scan.max_abs_error,
        g_fit_max_abs_error_at_e0: scan.max_abs_error_at_e0,
        g_fit_signed_error_at_max: scan.signed_error_at_max_abs,
        g_fit_max_rel_error: scan.max_rel_error,
        g_fit_max_rel_error_at_e0: scan.max_rel_error_at_e0,
        g_fit_paper_claim_holds: scan.max_abs_error < 0.1,
        g_fit_error_reaches_0_1_at_e0: first,
        a_pmin_max_eq39_mm_s2: a_pmin_max_eq39(a0_km, e0, mu, om)?,
        a_pmin_max_eq39_fit_mm_s2: a_pmin_max_eq39_fit(a0_km, e0, mu, om)?,
        a_pmin_min_eq41_mm_s2: a_pmin_min_eq41(a0_km, e0, mu, om, case.n)?,
        a_pmin_min_eq41_fit_mm_s2: a_pmin_min_eq41_fit(a0_km, e0, mu, om, case.n)?,
        paper_a_pmin_max_eq39_mm_s2: paper_orbit.then_some(0.096),
        paper_a_star_numerical_mm_s2: paper_orbit.then_some(0.0974),
        delta_t_sp_days: phase.delta_t_days,
        scientific_phase: phase,
        nu_star_deg: phase.nu_star_rad.to_degrees(),
        g_table,
        ra_sweep,
    })
}
