//! G(e0) of eqs. (34)–(36): the closed form, the quadrature, the paper's fit and its
//! measured error.

use std::f64::consts::PI;

use serde::Serialize;

use super::{check_e0, check_positive, check_range, AnalyticError, QUADRATURE_MAX_INTERVALS};
use crate::numerics::golden::scan_max;
use crate::numerics::linspace;
use crate::numerics::quadrature::{integrate_gk15, Quadrature};
use crate::numerics::roots::{illinois_from, RootTolerance};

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
