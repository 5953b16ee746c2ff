//! Section 3 of seed 002: build the analytic report for the nominal orbit, print the key
//! numbers and draw Figs 10–13 into `out/`.
//!
//! Run: `cargo run --release --example 02_analytic_plots`

use std::path::Path;

use smartdust::analytic::{report, AnalyticCase};
use smartdust::case::Constants;
use smartdust::plot::analytic_figures;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let r = report(&Constants::default(), &AnalyticCase::default())?;
    println!("a0 = {} R_E, e0 = {:.6}", r.a0_re, r.e0);
    println!(
        "G(e0): exact {:.15}, quadrature {:.15}, fit {:.6}",
        r.g_exact, r.g_quadrature, r.g_fit
    );
    println!(
        "fit (36): max |err| {:.6} at e0 = {:.6} (signed {:+.6}); max rel {:.6} at e0 = {}; \
         |err| reaches 0.1 at e0 = {:?}; paper claim holds: {}",
        r.g_fit_max_abs_error,
        r.g_fit_max_abs_error_at_e0,
        r.g_fit_signed_error_at_max,
        r.g_fit_max_rel_error,
        r.g_fit_max_rel_error_at_e0,
        r.g_fit_error_reaches_0_1_at_e0,
        r.g_fit_paper_claim_holds
    );
    println!(
        "eq (39): {:.7} mm/s^2 (fit G: {:.7}); eq (41): {:.7} mm/s^2 (fit G: {:.7})",
        r.a_pmin_max_eq39_mm_s2,
        r.a_pmin_max_eq39_fit_mm_s2,
        r.a_pmin_min_eq41_mm_s2,
        r.a_pmin_min_eq41_fit_mm_s2
    );
    println!(
        "dt_sp = {:.6} days of a {:.6}-day period (nu* = {:.4} deg)",
        r.delta_t_sp_days, r.scientific_phase.period_days, r.nu_star_deg
    );
    for path in analytic_figures(&r, Path::new("out"))? {
        println!("wrote {}", path.display());
    }
    Ok(())
}
