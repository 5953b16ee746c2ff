//! `design --json`: the admissible apogee interval of a given smart dust.

use serde::Serialize;

use crate::design::Design;

/// Work of the design search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignStatsReport {
    /// TPBVP solves run.
    pub solves: usize,
    pub wall_ms: f64,
}

/// `smartdust design --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    pub status: String,
    pub command: &'static str,
    pub dynamics: &'static str,
    pub n: f64,
    pub a_pmin_mm_s2: f64,
    pub rp_re: f64,
    pub ra_re_range: [f64; 2],
    pub r_star_re: f64,
    pub ra_re_min: Option<f64>,
    pub ra_re_min_reason: Option<String>,
    pub ra_re_max: Option<f64>,
    pub ra_re_max_reason: Option<String>,
    pub delta_t_sp_days_at_min: Option<f64>,
    pub delta_t_sp_days_at_max: Option<f64>,
    pub a_star_mm_s2_at_min: Option<f64>,
    pub a_star_mm_s2_at_max: Option<f64>,
    /// `integrator_failure` / `not_converged` when an end is missing because a
    /// computation failed.
    pub ra_re_min_error_kind: Option<&'static str>,
    pub ra_re_max_error_kind: Option<&'static str>,
    /// `(r_a, a*)` samples of the scan, R⊕ and mm/s².
    pub scan_ra_re_a_star_mm_s2: Vec<[f64; 2]>,
    pub stats: DesignStatsReport,
}

impl DesignReport {
    pub fn new(dynamics: &'static str, d: &Design, wall_ms: f64) -> Self {
        Self {
            status: match (d.lower.error_kind, d.upper.error_kind) {
                (None, None) => "computed".into(),
                (lo, hi) => format!(
                    "incomplete: {} (see ra_re_min_reason, ra_re_max_reason)",
                    lo.or(hi).unwrap_or_default()
                ),
            },
            command: "design",
            dynamics,
            n: d.n,
            a_pmin_mm_s2: d.a_pmin_mm_s2,
            rp_re: d.rp_re,
            ra_re_range: d.ra_re_range,
            r_star_re: d.r_star_re,
            ra_re_min: d.lower.ra_re,
            ra_re_min_reason: d.lower.reason.clone(),
            ra_re_max: d.upper.ra_re,
            ra_re_max_reason: d.upper.reason.clone(),
            delta_t_sp_days_at_min: d.lower.delta_t_sp_days,
            delta_t_sp_days_at_max: d.upper.delta_t_sp_days,
            a_star_mm_s2_at_min: d.lower.a_star_mm_s2,
            a_star_mm_s2_at_max: d.upper.a_star_mm_s2,
            ra_re_min_error_kind: d.lower.error_kind,
            ra_re_max_error_kind: d.upper.error_kind,
            scan_ra_re_a_star_mm_s2: d.scan.clone(),
            stats: DesignStatsReport {
                solves: d.solves,
                wall_ms,
            },
        }
    }
}
