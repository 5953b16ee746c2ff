//! Seed 002, Figs 10–13: G(e0) and the fit, the requirements (39)/(41) and Δt_sp (43).

use std::path::{Path, PathBuf};

use super::chart::*;
use super::{plot_err, PlotError};
use crate::analytic::AnalyticReport;

// ---------------------------------------------------------------------------------------
// Seed 002, Figs 10–13
// ---------------------------------------------------------------------------------------

/// The four figures of Section 3 of seed 002.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnalyticFigure {
    /// Fig. 10: G(e0) exact, quadrature and fit (36), with the fit error below.
    GOfE0,
    /// Fig. 11: (39) and (41) against the apogee radius.
    RequirementsVsRa,
    /// Fig. 12: Δt_sp (43) against the apogee radius.
    DtspVsRa,
    /// Fig. 13: (39) and (41) against Δt_sp.
    RequirementsVsDtsp,
}

impl AnalyticFigure {
    /// All four, in paper order.
    pub const ALL: [AnalyticFigure; 4] = [
        AnalyticFigure::GOfE0,
        AnalyticFigure::RequirementsVsRa,
        AnalyticFigure::DtspVsRa,
        AnalyticFigure::RequirementsVsDtsp,
    ];

    /// The file name used by [`analytic_figures`].
    pub fn file_name(self) -> &'static str {
        match self {
            AnalyticFigure::GOfE0 => "g_e0.png",
            AnalyticFigure::RequirementsVsRa => "requirements_vs_ra.png",
            AnalyticFigure::DtspVsRa => "dtsp_vs_ra.png",
            AnalyticFigure::RequirementsVsDtsp => "requirements_vs_dtsp.png",
        }
    }

    /// Pixel size used by [`analytic_figures`].
    pub fn size_px(self) -> (u32, u32) {
        match self {
            AnalyticFigure::GOfE0 => (1200, 1100),
            _ => (1200, 800),
        }
    }
}

/// Build one of the Section 3 figures from a report (no file access).
pub fn analytic_figure(report: &AnalyticReport, which: AnalyticFigure) -> Figure {
    use palette::*;
    let n = report.case.n;
    let rp = report.case.rp_re;
    let rs = report.case.r_star_re;
    let nominal_ra = report.case.ra_re;
    let rows = &report.ra_sweep;
    let band_between_41_39 = |x: &dyn Fn(&crate::analytic::RaRow) -> f64| Band {
        name: format!("admissible a_pmin (n = {n})"),
        points: rows
            .iter()
            .map(|r| (x(r), r.a_pmin_min_eq41_mm_s2, r.a_pmin_max_eq39_mm_s2))
            .collect(),
        color: GREEN,
        opacity: 0.18,
    };
    let requirement_series = |x: &dyn Fn(&crate::analytic::RaRow) -> f64| {
        vec![
            Series::line(
                "a_pmin^(max), eq (39), exact G",
                rows.iter()
                    .map(|r| (x(r), r.a_pmin_max_eq39_mm_s2))
                    .collect(),
                BLUE,
            ),
            Series::line(
                "eq (39) with fitted G (36)",
                rows.iter()
                    .map(|r| (x(r), r.a_pmin_max_eq39_fit_mm_s2))
                    .collect(),
                ORANGE,
            )
            .dashed()
            .width(2),
            Series::line(
                format!("a_pmin^(min), eq (41), exact G, n = {n}"),
                rows.iter()
                    .map(|r| (x(r), r.a_pmin_min_eq41_mm_s2))
                    .collect(),
                RED,
            ),
            Series::line(
                "eq (41) with fitted G (36)",
                rows.iter()
                    .map(|r| (x(r), r.a_pmin_min_eq41_fit_mm_s2))
                    .collect(),
                PURPLE,
            )
            .dashed()
            .width(2),
        ]
    };

    match which {
        AnalyticFigure::GOfE0 => {
            let t = &report.g_table;
            let mut top = LineChart::new(
                "G(e0), eq (35): closed form 3π/(1 − e0²)^(3/2), quadrature and fit (36)",
                "orbit eccentricity e0 (–)",
                "G(e0) (–)",
            );
            top.series = vec![
                Series::line(
                    "exact: 3π/(1 − e0²)^(3/2)",
                    t.iter().map(|r| (r.e0, r.g_exact)).collect(),
                    BLUE,
                ),
                Series::line(
                    "adaptive Gauss–Kronrod quadrature",
                    t.iter()
                        .step_by(5)
                        .map(|r| (r.e0, r.g_quadrature))
                        .collect(),
                    BLACK,
                )
                .markers(Marker::Ring)
                .marker_size(7),
                Series::line(
                    "fit, eq (36)",
                    t.iter().map(|r| (r.e0, r.g_fit)).collect(),
                    ORANGE,
                )
                .dashed()
                .width(2),
            ];
            top.x_range = Some((0.0, report.case.g_table_e0_max));
            let mut bottom = LineChart::new(
                format!(
                    "fit error: max |G_fit − G| = {:.4} at e0 = {:.4} (paper claims < 0.1)",
                    report.g_fit_max_abs_error, report.g_fit_max_abs_error_at_e0
                ),
                "orbit eccentricity e0 (–)",
                "G_fit − G (–)",
            );
            // The table rows plus the refined extremum, so the curve passes through it.
            let mut err: Vec<(f64, f64)> = t.iter().map(|r| (r.e0, r.fit_error)).collect();
            let peak = (
                report.g_fit_max_abs_error_at_e0,
                report.g_fit_signed_error_at_max,
            );
            if let Some(i) = err.iter().position(|p| p.0 >= peak.0) {
                if err[i].0 != peak.0 {
                    err.insert(i, peak);
                }
            }
            // Head-room above the +0.1 line for the labels.
            let lo = err.iter().map(|p| p.1).fold(-0.1, f64::min);
            let hi = err.iter().map(|p| p.1).fold(0.1, f64::max);
            let span = hi - lo;
            bottom.y_range = Some((lo - 0.06 * span, hi + 0.16 * span));
            bottom.series = vec![Series::line("G_fit − G_exact", err, RED)];
            bottom.ref_lines = vec![
                RefLine::horizontal(0.1, "+0.1 (paper's claimed bound)", GREY)
                    .place(LabelPlace::TopLeft),
                RefLine::horizontal(-0.1, "−0.1", GREY).place(LabelPlace::BottomLeft),
            ];
            if let Some(e) = report.g_fit_error_reaches_0_1_at_e0 {
                bottom.ref_lines.push(
                    RefLine::vertical(e, format!("|error| = 0.1 at e0 = {e:.4}"), PURPLE)
                        .place(LabelPlace::TopLeft),
                );
            }
            bottom.annotations = vec![Annotation {
                at: (
                    report.g_fit_max_abs_error_at_e0,
                    report.g_fit_signed_error_at_max,
                ),
                text: format!(
                    "{:+.4} at e0 = {:.4}",
                    report.g_fit_signed_error_at_max, report.g_fit_max_abs_error_at_e0
                ),
                offset_px: (-440, -12),
                color: RED,
            }];
            bottom.x_range = Some((0.0, report.case.g_table_e0_max));
            bottom.legend = LegendPos::LowerLeft;
            // F(e0) of (34), infinite at e0 = 0: drawn from e0 = 0.15.
            let mut f = LineChart::new(
                format!(
                    "F(e0) = (1 − e0²)² G(e0) / e0, eq (34): F = {:.4} at the design e0 = {:.4}",
                    report.f_capital, report.e0
                ),
                "orbit eccentricity e0 (–)",
                "F(e0) (–)",
            );
            f.series = vec![
                Series::line(
                    "F(e0) with the exact G",
                    t.iter()
                        .filter(|r| r.e0 >= 0.15)
                        .filter_map(|r| r.f_capital.map(|v| (r.e0, v)))
                        .collect(),
                    BLUE,
                ),
                Series::line("design orbit", vec![(report.e0, report.f_capital)], BLACK)
                    .markers(Marker::Square)
                    .marker_size(7),
            ];
            f.x_range = Some((0.0, report.case.g_table_e0_max));
            f.legend = LegendPos::UpperRight;
            Figure::stacked(vec![top, bottom, f], vec![1.4, 1.0, 1.0])
        }
        AnalyticFigure::RequirementsVsRa => {
            let mut c = LineChart::new(
                format!(
                    "Fig 11: propulsive requirements vs apogee radius (r_p = {rp} R⊕, n = {n})"
                ),
                "apogee radius r_a (R⊕)",
                "a_pmin (mm/s²)",
            );
            c.bands = vec![band_between_41_39(&|r| r.ra_re)];
            c.series = requirement_series(&|r| r.ra_re);
            c.ref_lines =
                vec![
                    RefLine::vertical(nominal_ra, format!("design r_a = {nominal_ra} R⊕"), GREY)
                        .place(LabelPlace::BottomRight),
                ];
            c.annotations = vec![
                Annotation {
                    at: (nominal_ra, report.a_pmin_max_eq39_mm_s2),
                    text: format!("eq (39): {:.4} mm/s²", report.a_pmin_max_eq39_mm_s2),
                    offset_px: (14, 8),
                    color: BLUE,
                },
                Annotation {
                    at: (nominal_ra, report.a_pmin_min_eq41_mm_s2),
                    text: format!("eq (41): {:.4} mm/s²", report.a_pmin_min_eq41_mm_s2),
                    offset_px: (14, -44),
                    color: RED,
                },
            ];
            Figure::single(c)
        }
        AnalyticFigure::DtspVsRa => {
            let mut c = LineChart::new(
                format!("Fig 12: scientific phase per orbit (r > r* = {rs} R⊕, r_p = {rp} R⊕)"),
                "apogee radius r_a (R⊕)",
                "time (days)",
            );
            c.series = vec![
                Series::line(
                    "Δt_sp, eq (43)",
                    rows.iter().map(|r| (r.ra_re, r.delta_t_sp_days)).collect(),
                    BLUE,
                ),
                Series::line(
                    "orbital period, eq (37)",
                    rows.iter().map(|r| (r.ra_re, r.period_days)).collect(),
                    GREY,
                )
                .dashed()
                .width(2),
            ];
            c.ref_lines = vec![RefLine::vertical(
                nominal_ra,
                format!("design r_a = {nominal_ra} R⊕"),
                GREY,
            )];
            c.annotations = vec![
                Annotation {
                    at: (nominal_ra, report.delta_t_sp_days),
                    text: format!("Δt_sp = {:.3} days", report.delta_t_sp_days),
                    offset_px: (14, 4),
                    color: BLUE,
                },
                Annotation {
                    at: (nominal_ra, report.scientific_phase.period_days),
                    text: format!("period = {:.3} days", report.scientific_phase.period_days),
                    offset_px: (14, 4),
                    color: GREY,
                },
            ];
            c.legend = LegendPos::LowerRight;
            Figure::single(c)
        }
        AnalyticFigure::RequirementsVsDtsp => {
            let mut c = LineChart::new(
                format!(
                    "Fig 13: propulsive requirements vs Δt_sp (r_a = {}–{} R⊕, n = {n})",
                    report.case.ra_sweep_lo_re, report.case.ra_sweep_hi_re
                ),
                "scientific phase per orbit Δt_sp (days)",
                "a_pmin (mm/s²)",
            );
            c.bands = vec![band_between_41_39(&|r| r.delta_t_sp_days)];
            c.series = requirement_series(&|r| r.delta_t_sp_days);
            c.annotations = vec![Annotation {
                at: (report.delta_t_sp_days, report.a_pmin_max_eq39_mm_s2),
                text: format!(
                    "design r_a = {nominal_ra} R⊕: {:.4} mm/s² at {:.3} days",
                    report.a_pmin_max_eq39_mm_s2, report.delta_t_sp_days
                ),
                offset_px: (14, 8),
                color: BLUE,
            }];
            // Mark whole apogee radii along the lower curve, to read r_a off the x axis.
            // Labels sit below the curve, kept inside the plot at both ends.
            let marks: Vec<_> = rows
                .iter()
                .filter(|r| (r.ra_re - r.ra_re.round()).abs() < 1e-9)
                .filter(|r| (r.ra_re.round() as i64) % 2 == 0)
                .collect();
            let last = marks.len().saturating_sub(1);
            c.annotations
                .extend(marks.iter().enumerate().map(|(i, r)| Annotation {
                    at: (r.delta_t_sp_days, r.a_pmin_min_eq41_mm_s2),
                    text: format!("r_a = {} R⊕", r.ra_re.round()),
                    offset_px: match i {
                        0 => (12, 8),
                        i if i == last => (-130, 12),
                        _ => (-40, 12),
                    },
                    color: GREY,
                }));
            Figure::single(c)
        }
    }
}

/// Draw Figs 10–13 of seed 002 into `out_dir` (created if missing) and return the paths:
/// `g_e0.png`, `requirements_vs_ra.png`, `dtsp_vs_ra.png`, `requirements_vs_dtsp.png`.
///
/// # Errors
/// [`PlotError`] naming the directory or file that failed.
pub fn analytic_figures(
    report: &AnalyticReport,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(out_dir).map_err(|e| plot_err(out_dir, e.to_string()))?;
    AnalyticFigure::ALL
        .iter()
        .map(|&which| {
            let path = out_dir.join(which.file_name());
            let (w, h) = which.size_px();
            analytic_figure(report, which).render_png(&path, w, h)?;
            Ok(path)
        })
        .collect()
}
