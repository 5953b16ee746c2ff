//! The Section 3 report: the nominal values and the sweeps behind Figs 10–13.

use serde::Serialize;

use super::g::{f_capital, g_exact, g_fit, g_fit_error_scan, g_fit_first_exceedance, g_quadrature};
use super::phase::{scientific_phase, ScientificPhase};
use super::requirements::{
    a0_e0_from_rp_ra, a_pmin_max_eq39, a_pmin_max_eq39_fit, a_pmin_min_eq41, a_pmin_min_eq41_fit,
};
use super::{check_e0, check_n, check_non_negative, check_positive, check_range, AnalyticError};
use crate::case::Constants;
use crate::numerics::linspace;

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
