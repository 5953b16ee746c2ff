//! Section 3 of seed 002: closed-form G against quadrature, eq. (39) against the paper,
//! Δt_sp (43)–(45) against a direct Kepler-time integration, and the fit-(36) verdict.

use std::f64::consts::PI;

use smartdust::analytic::*;
use smartdust::case::Constants;
use smartdust::constants::*;
use smartdust::numerics::quadrature::QuadratureError;

const RE: f64 = R_EARTH_KM;
const MU: f64 = MU_EARTH_KM3_S2;
const E0_NOMINAL: f64 = 12.0 / 34.0;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn analytic_gk15_is_exact_for_polynomials_up_to_degree_22() {
    for k in 0..=22 {
        let q = integrate_gk15(|x: f64| x.powi(k), 0.0, 1.0, 1e-300, 0.5, 1).unwrap();
        let exact = 1.0 / (k as f64 + 1.0);
        assert!(
            rel(q.value, exact) < 1e-14,
            "k = {k}: {} vs {exact}",
            q.value
        );
    }
    // Degree 24 (the next even degree) is not integrated exactly by one panel, so the
    // degree-22 exactness above is the rule's order and not an accident.
    let q = integrate_gk15(|x: f64| x.powi(24), -1.0, 1.0, 1e-300, 0.5, 1).unwrap();
    assert!(
        rel(q.value, 2.0 / 25.0) > 1e-12,
        "{}",
        rel(q.value, 2.0 / 25.0)
    );
}

#[test]
fn analytic_gk15_adapts_to_a_peaked_integrand() {
    // ∫_{-1}^{1} dx/(1e-4 + x²) = 2·atan(100)/0.01
    let exact = 2.0 * (100.0f64).atan() / 0.01;
    let q = integrate_gk15(|x: f64| 1.0 / (1e-4 + x * x), -1.0, 1.0, 0.0, 1e-12, 2000).unwrap();
    assert!(rel(q.value, exact) < 1e-12, "{} vs {exact}", q.value);
    assert!(q.intervals > 1 && q.evals == 15 + 30 * (q.intervals - 1));
}

#[test]
fn analytic_gk15_reports_non_convergence_and_bad_integrands() {
    let err = integrate_gk15(|x: f64| x.abs().sqrt().recip(), -1.0, 1.0, 0.0, 1e-14, 5);
    assert!(matches!(
        err,
        Err(QuadratureError::NonFiniteIntegrand { .. }) | Err(QuadratureError::NotConverged { .. })
    ));
    let err = integrate_gk15(|x: f64| x.abs().sqrt(), -1.0, 1.0, 0.0, 1e-15, 3);
    assert!(matches!(
        err,
        Err(QuadratureError::NotConverged { intervals: 3, .. })
    ));
    assert!(integrate_gk15(|x: f64| x, 1.0, 0.0, 0.0, 1e-10, 10).is_err());
    assert!(integrate_gk15(|x: f64| x, 0.0, 1.0, 0.0, 0.0, 10).is_err());
}

#[test]
fn analytic_g_closed_form_matches_quadrature_to_1e12_on_0_to_0_95() {
    let mut worst = (0.0f64, 0.0f64);
    let mut worst_abs = 0.0f64;
    for i in 0..=190 {
        let e0 = 0.95 * i as f64 / 190.0;
        let q = g_quadrature(e0, 1e-14).unwrap();
        let r = rel(g_exact(e0), q.value);
        worst_abs = worst_abs.max((g_exact(e0) - q.value).abs());
        if r > worst.0 {
            worst = (r, e0);
        }
    }
    println!(
        "worst relative {:e} at e0 = {}, worst absolute {worst_abs:e}",
        worst.0, worst.1
    );
    assert!(
        worst.0 < 1e-12,
        "worst relative difference {:e} at e0 = {}",
        worst.0,
        worst.1
    );
    // Absolute too (G reaches 310 at e0 = 0.95): 2.8e-13 here.
    assert!(worst_abs < 1e-12, "worst absolute difference {worst_abs:e}");
}

#[test]
fn analytic_g_at_zero_is_three_pi() {
    // G(0) = ∫ (2 − cos²ν) dν = 4π − π = 3π.
    assert_eq!(g_exact(0.0), 3.0 * PI);
    assert!(rel(g_quadrature(0.0, 1e-14).unwrap().value, 3.0 * PI) < 1e-14);
}

#[test]
fn analytic_f_capital_is_the_integral_of_f_aux() {
    for &e0 in &[0.05, E0_NOMINAL, 0.7, 0.9] {
        let q = integrate_gk15(|nu| f_aux(e0, nu), 0.0, 2.0 * PI, 0.0, 1e-14, 2000).unwrap();
        assert!(rel(f_capital(e0), q.value) < 1e-12, "e0 = {e0}");
        // (34): F = (1 − e0²)² G / e0.
        let expected = (1.0 - e0 * e0).powi(2) * g_exact(e0) / e0;
        assert!(rel(f_capital(e0), expected) < 1e-15);
    }
    assert!(g_exact(1.0).is_nan() && g_fit(-0.1).is_nan() && f_aux(1.5, 0.0).is_nan());
}

#[test]
fn analytic_fit_matches_eq36_as_printed() {
    let e: f64 = 0.5;
    let printed = 7.003 / (e.powi(4) - 1.189 * e.powi(3) - 0.4256 * e * e - 0.1484 * e + 0.7508);
    assert!(rel(g_fit(e), printed) < 1e-15);
}

/// The paper claims |G_fit − G| < 0.1 on e0 ∈ [0, 0.9]. It does not hold: the error is
/// largest, ≈ −0.549 (fit low), at e0 ≈ 0.8942, and passes 0.1 at e0 ≈ 0.8309. The
/// relative error peaks at e0 = 0 (≈ 1.03 %, G_fit(0) = 9.3274 vs 3π = 9.4248).
#[test]
fn paper_fit_eq36_abs_error_claim_fails_near_e0_0_9() {
    let s = g_fit_error_scan(0.0, 0.9, 9001).unwrap();
    assert!((s.max_abs_error - 0.549_25).abs() < 1e-4, "{s:?}");
    assert!((s.max_abs_error_at_e0 - 0.8942).abs() < 1e-3, "{s:?}");
    assert!(s.signed_error_at_max_abs < 0.0);
    assert!(s.max_abs_error > 0.1, "the paper's claim would hold");
    assert!((s.max_rel_error - 0.010_334).abs() < 1e-5, "{s:?}");
    assert_eq!(s.max_rel_error_at_e0, 0.0);
    // A denser scan finds the same maximum (the refinement is doing its job).
    let s2 = g_fit_error_scan(0.0, 0.9, 91).unwrap();
    assert!((s2.max_abs_error - s.max_abs_error).abs() < 1e-9);
    assert!((s2.max_abs_error_at_e0 - s.max_abs_error_at_e0).abs() < 1e-5);

    let first = g_fit_first_exceedance(0.0, 0.9, 0.1, 9001)
        .unwrap()
        .unwrap();
    assert!(
        (first - 0.830_92).abs() < 1e-4,
        "first exceedance at {first}"
    );
    assert!(((g_fit(first) - g_exact(first)).abs() - 0.1).abs() < 1e-9);
    // On [0, 0.8] the claim does hold (max ≈ 0.097 at e0 = 0).
    let s08 = g_fit_error_scan(0.0, 0.8, 8001).unwrap();
    assert!(
        s08.max_abs_error < 0.1 && s08.max_abs_error_at_e0 == 0.0,
        "{s08:?}"
    );
    assert!(g_fit_first_exceedance(0.0, 0.8, 0.1, 801)
        .unwrap()
        .is_none());
}

#[test]
fn paper_eq39_nominal_orbit_is_0_096_mm_s2() {
    let a0 = 17.0 * RE;
    let a = a_pmin_max_eq39(a0, E0_NOMINAL, MU, OMEGA_SUN_RAD_S).unwrap();
    // Closed form: (2/3) Ω e0 √(μ/a0)/√(1 − e0²) = 0.0959979 mm/s².
    let closed = 2.0 / 3.0 * OMEGA_SUN_RAD_S * E0_NOMINAL * (MU / a0).sqrt()
        / (1.0 - E0_NOMINAL * E0_NOMINAL).sqrt()
        * 1e6;
    assert!(rel(a, closed) < 1e-14);
    assert!((a - 0.095_997_860_954).abs() < 1e-11, "eq (39) = {a}");
    // The paper prints ≈ 0.096 (two significant figures).
    assert!((a - 0.096).abs() < 5e-4);
    // With the fit (36) at e0 = 12/34 the fit is almost exact there (ΔG ≈ −5.5e-4).
    let af = a_pmin_max_eq39_fit(a0, E0_NOMINAL, MU, OMEGA_SUN_RAD_S).unwrap();
    assert!(rel(af, a) < 1e-4 && af > a);
    assert_eq!(a_pmin_max_eq39(a0, 0.0, MU, OMEGA_SUN_RAD_S).unwrap(), 0.0);
}

/// Eqs (39) and (41) against their derivation done numerically: the perigee rotation over
/// one revolution, `a (a0²/μ) ∫ f dν` with thrust `a` (τ ≡ 0) or `n a` (τ ≡ 1), equals the
/// Sun's motion `2π Ω⊕ √(a0³/μ)`; ∫ f dν by quadrature of eq (31), not the closed form of G.
#[test]
fn analytic_eq39_and_eq41_match_the_perigee_rotation_balance_by_quadrature() {
    for &(rp, ra, n) in &[
        (11.0, 23.0, 1.8),
        (11.0, 30.0, 1.8),
        (8.0, 20.0, 1.3),
        (11.0, 23.0, 2.0),
    ] {
        let (a0, e0) = a0_e0_from_rp_ra(rp, ra).unwrap();
        let a0 = a0 * RE;
        let f_int = integrate_gk15(|nu| f_aux(e0, nu), 0.0, 2.0 * PI, 0.0, 1e-13, 2000)
            .unwrap()
            .value;
        let sun = 2.0 * PI * OMEGA_SUN_RAD_S * (a0.powi(3) / MU).sqrt();
        let a_balance_mm_s2 = sun / (a0 * a0 / MU * f_int) * 1e6;
        let amax = a_pmin_max_eq39(a0, e0, MU, OMEGA_SUN_RAD_S).unwrap();
        let amin = a_pmin_min_eq41(a0, e0, MU, OMEGA_SUN_RAD_S, n).unwrap();
        assert!(
            rel(amax, a_balance_mm_s2) < 1e-11,
            "eq 39 {amax} vs {a_balance_mm_s2}"
        );
        assert!(
            rel(amin, a_balance_mm_s2 / n) < 1e-11,
            "eq 41 {amin} vs {}",
            a_balance_mm_s2 / n
        );
    }
}

#[test]
fn analytic_eq39_validates_inputs() {
    let a0 = 17.0 * RE;
    assert!(matches!(
        a_pmin_max_eq39(a0, 1.0, MU, OMEGA_SUN_RAD_S),
        Err(AnalyticError::EccentricityOutOfRange { .. })
    ));
    assert!(matches!(
        a_pmin_max_eq39(-1.0, 0.3, MU, OMEGA_SUN_RAD_S),
        Err(AnalyticError::NotPositive { name: "a0_km", .. })
    ));
    assert!(a_pmin_max_eq39(a0, f64::NAN, MU, OMEGA_SUN_RAD_S).is_err());
    assert!(matches!(
        a_pmin_min_eq41(a0, 0.3, MU, OMEGA_SUN_RAD_S, 2.5),
        Err(AnalyticError::ThrustRatioOutOfRange { .. })
    ));
    assert!(matches!(
        a0_e0_from_rp_ra(23.0, 11.0),
        Err(AnalyticError::ApogeeBelowPerigee { .. })
    ));
}

/// Time with r > r* by integrating dt/dν = r²/h over (ν*, 2π − ν*), with ν* located by
/// bisection on r(ν) = r* (independent of eqs. 44–45).
fn delta_t_by_kepler_integration_days(rp: f64, ra: f64, r_star: f64) -> f64 {
    let a = 0.5 * (rp + ra);
    let e = (ra - rp) / (ra + rp);
    let p = a * (1.0 - e * e);
    let h = (MU * p).sqrt();
    let r = |nu: f64| p / (1.0 + e * nu.cos());
    let (mut lo, mut hi) = (0.0, PI);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if r(mid) < r_star {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let nu_star = 0.5 * (lo + hi);
    let q = integrate_gk15(
        |nu| r(nu).powi(2) / h,
        nu_star,
        2.0 * PI - nu_star,
        0.0,
        1e-14,
        2000,
    )
    .unwrap();
    q.value / DAY_S
}

#[test]
fn analytic_delta_t_sp_matches_kepler_time_integration() {
    for &(rp, ra, rs) in &[
        (11.0, 23.0, 15.0),
        (11.0, 22.0, 15.0),
        (11.0, 30.0, 15.0),
        (11.0, 23.0, 11.001),
        (11.0, 23.0, 22.99),
        (2.0, 60.0, 30.0),
    ] {
        let dt = delta_t_sp_days(rp * RE, ra * RE, rs * RE, MU).unwrap();
        let num = delta_t_by_kepler_integration_days(rp * RE, ra * RE, rs * RE);
        assert!(
            rel(dt, num) < 1e-9,
            "rp {rp} ra {ra} r* {rs}: {dt} vs {num}"
        );
    }
}

#[test]
fn regress_delta_t_sp_nominal() {
    let sp = scientific_phase(11.0 * RE, 23.0 * RE, 15.0 * RE, MU).unwrap();
    assert_eq!(sp.regime, PhaseRegime::Arc);
    assert!((sp.delta_t_days - 2.936_745).abs() < 1e-6, "{sp:?}");
    assert!((sp.period_days - 4.112_552).abs() < 1e-6, "{sp:?}");
    // ν* from r = p/(1 + e cos ν*).
    let p = 17.0 * RE * (1.0 - E0_NOMINAL * E0_NOMINAL);
    assert!(rel(p / (1.0 + E0_NOMINAL * sp.nu_star_rad.cos()), 15.0 * RE) < 1e-13);
}

#[test]
fn analytic_delta_t_sp_edge_cases() {
    let period = period_s(17.0 * RE, MU).unwrap() / DAY_S;
    // r* ≤ r_p: the whole orbit counts.
    for rs in [5.0, 11.0] {
        let sp = scientific_phase(11.0 * RE, 23.0 * RE, rs * RE, MU).unwrap();
        assert_eq!(sp.regime, PhaseRegime::WholeOrbit);
        assert_eq!(sp.delta_t_days, period);
        assert_eq!(sp.fraction_of_period, 1.0);
    }
    // r* ≥ r_a: never.
    for rs in [23.0, 40.0] {
        let sp = scientific_phase(11.0 * RE, 23.0 * RE, rs * RE, MU).unwrap();
        assert_eq!(sp.regime, PhaseRegime::Never);
        assert_eq!(sp.delta_t_days, 0.0);
    }
    // Continuity at both ends.
    let near_p = delta_t_sp_days(11.0 * RE, 23.0 * RE, 11.0 * RE * (1.0 + 1e-12), MU).unwrap();
    let near_a = delta_t_sp_days(11.0 * RE, 23.0 * RE, 23.0 * RE * (1.0 - 1e-12), MU).unwrap();
    assert!(rel(near_p, period) < 1e-5 && near_a < 1e-5 * period);
    // Circular orbit: always one of the two regimes.
    assert_eq!(
        delta_t_sp_days(15.0 * RE, 15.0 * RE, 15.0 * RE, MU).unwrap(),
        period_s(15.0 * RE, MU).unwrap() / DAY_S
    );
    assert!(delta_t_sp_days(11.0 * RE, 23.0 * RE, 0.0, MU).is_err());
}

/// Fig 11 and the text beside it: a_pmin^(min) "increases of about 26%" when r_a goes from
/// 23 to 30 R⊕ (n = 1.8).
#[test]
fn paper_fig11_a_pmin_min_grows_about_26_percent_from_23_to_30_re() {
    let r = report(&Constants::default(), &AnalyticCase::default()).unwrap();
    let last = r.ra_sweep.last().unwrap();
    assert!((last.ra_re - 30.0).abs() < 1e-12);
    let at23 = r
        .ra_sweep
        .iter()
        .find(|row| (row.ra_re - 23.0).abs() < 1e-9)
        .unwrap();
    let growth = last.a_pmin_min_eq41_mm_s2 / at23.a_pmin_min_eq41_mm_s2 - 1.0;
    assert!((growth - 0.26).abs() < 0.01, "growth {growth}");
}

/// The report's nominal values and tables, pinned (our own output: the paper prints none of
/// these digits).
#[test]
fn regress_report_nominal_values_and_tables() {
    let r = report(&Constants::default(), &AnalyticCase::default()).unwrap();
    assert_eq!((r.a0_re, r.e0), (17.0, E0_NOMINAL));
    assert!(rel(r.g_quadrature, r.g_exact) < 1e-12);
    assert!((r.g_exact - 11.506_337_535_230_147).abs() < 1e-12);
    assert!(!r.g_fit_paper_claim_holds);
    assert_eq!(r.g_table.len(), 91);
    assert_eq!(r.ra_sweep.len(), 81);
    let first = r.ra_sweep.first().unwrap();
    let last = r.ra_sweep.last().unwrap();
    assert!((first.e0 - 1.0 / 3.0).abs() < 1e-15 && (last.e0 - 19.0 / 41.0).abs() < 1e-15);
    let at23 = r
        .ra_sweep
        .iter()
        .find(|row| (row.ra_re - 23.0).abs() < 1e-9)
        .unwrap();
    let growth = last.a_pmin_min_eq41_mm_s2 / at23.a_pmin_min_eq41_mm_s2 - 1.0;
    assert!((growth - 0.262_476).abs() < 1e-5, "growth {growth}");
    assert!(rel(at23.a_pmin_max_eq39_mm_s2, r.a_pmin_max_eq39_mm_s2) < 1e-14);
    // Monotone sweeps (Figs 11 and 12).
    for w in r.ra_sweep.windows(2) {
        assert!(w[1].a_pmin_max_eq39_mm_s2 > w[0].a_pmin_max_eq39_mm_s2);
        assert!(w[1].delta_t_sp_days > w[0].delta_t_sp_days);
    }
    let json = serde_json::to_value(&r).unwrap();
    for key in [
        "g_exact",
        "g_quadrature",
        "g_fit",
        "g_fit_max_abs_error",
        "g_fit_max_abs_error_at_e0",
        "g_fit_max_rel_error",
        "a_pmin_max_eq39_mm_s2",
        "a_pmin_max_eq39_fit_mm_s2",
        "a_pmin_min_eq41_mm_s2",
        "delta_t_sp_days",
        "g_table",
        "ra_sweep",
    ] {
        assert!(json.get(key).is_some(), "missing key {key}");
    }
}

/// PNG width and height from the IHDR chunk.
fn png_size(path: &std::path::Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    (be(16), be(20))
}

#[test]
fn regress_analytic_figures_are_written_at_full_size() {
    use smartdust::plot::analytic_figures;
    let r = report(&Constants::default(), &AnalyticCase::default()).unwrap();
    let dir = std::env::temp_dir().join(format!("smartdust_analytic_{}", std::process::id()));
    let paths = analytic_figures(&r, &dir).unwrap();
    let names: Vec<_> = paths
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "g_e0.png",
            "requirements_vs_ra.png",
            "dtsp_vs_ra.png",
            "requirements_vs_dtsp.png"
        ]
    );
    for p in &paths {
        let (w, h) = png_size(p);
        assert!(w >= 1200 && h >= 800, "{}: {w}x{h}", p.display());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn regress_plot_rejects_bad_data_with_the_path() {
    use smartdust::plot::{palette, LineChart, Series};
    let path = std::env::temp_dir().join(format!("smartdust_bad_{}.png", std::process::id()));
    let mut c = LineChart::new("bad", "x (–)", "y (–)");
    c.series.push(Series::line(
        "nan",
        vec![(0.0, 1.0), (1.0, f64::NAN)],
        palette::BLUE,
    ));
    let err = c.render_png(&path, 1200, 800).unwrap_err();
    assert_eq!(err.path, path);
    assert!(err.what.contains("non-finite"), "{err}");
    let empty = LineChart::new("empty", "x", "y");
    assert!(empty
        .render_png(&path, 1200, 800)
        .unwrap_err()
        .what
        .contains("no data"));
    let missing = std::env::temp_dir().join("smartdust_no_such_dir/x.png");
    c.series[0].points[1].1 = 2.0;
    assert!(c.render_png(&missing, 1200, 800).is_err());
    assert!(!path.exists());
}

#[test]
fn regress_plot_helper_draws_every_element_kind() {
    use smartdust::plot::*;
    let mut c = LineChart::new("every kind", "ν (deg)", "τ (–)");
    let nu: Vec<f64> = (0..=36).map(|i| 10.0 * i as f64).collect();
    let tau: Vec<(f64, f64)> = nu
        .iter()
        .map(|&v| (v, f64::from(u8::from((120.0..240.0).contains(&v)))))
        .collect();
    c.series
        .push(Series::line("τ(ν) step", tau, palette::BLUE).step());
    let kinds = [
        Marker::Circle,
        Marker::Ring,
        Marker::Square,
        Marker::Triangle,
        Marker::Cross,
    ];
    for (k, m) in kinds.into_iter().enumerate() {
        let y = 0.1 + 0.15 * k as f64;
        let pts: Vec<(f64, f64)> = nu.iter().step_by(6).map(|&v| (v, y)).collect();
        let s = if k % 2 == 0 {
            Series::line(format!("{m:?}"), pts, palette::RED).markers(m)
        } else {
            Series::line(format!("{m:?}"), pts, palette::GREEN).line_markers(m)
        };
        c.series.push(s);
    }
    c.series
        .push(Series::line("dashed", vec![(0.0, 0.5), (360.0, 0.9)], palette::GREY).dashed());
    c.bands.push(Band {
        name: "band".into(),
        points: nu.iter().map(|&v| (v, 0.2, 0.4)).collect(),
        color: palette::PURPLE,
        opacity: 0.2,
    });
    c.ref_lines
        .push(RefLine::vertical(180.0, "apogee", palette::BLACK).place(LabelPlace::BottomLeft));
    c.ref_lines
        .push(RefLine::horizontal(0.5, "half", palette::BLACK));
    c.annotations.push(Annotation {
        at: (90.0, 0.7),
        text: "note".into(),
        offset_px: (8, 8),
        color: palette::BROWN,
    });
    c.legend = LegendPos::MiddleRight;
    let mut fig = Figure::stacked(vec![c.clone(), c], vec![2.0, 1.0]);
    fig.title = Some("plot helper smoke test".into());
    let path = std::env::temp_dir().join(format!("smartdust_kinds_{}.png", std::process::id()));
    fig.render_png(&path, 1200, 1000).unwrap();
    assert_eq!(png_size(&path), (1200, 1000));
    if std::env::var_os("SMARTDUST_KEEP_PNG").is_none() {
        std::fs::remove_file(&path).unwrap();
    }
    fig.row_weights = vec![1.0];
    assert!(fig
        .render_png(&path, 1200, 1000)
        .unwrap_err()
        .what
        .contains("row_weights"));
}
