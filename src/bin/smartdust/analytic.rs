//! `smartdust analytic`: seed 002 Section 3 (G(e0), eqs 39, 41, 43-45) for one orbit.

use std::path::PathBuf;

use smartdust::analytic::{self, AnalyticCase};
use smartdust::case::Constants;
use smartdust::report::analytic::AnalyticJson;

use crate::common::{place_figures, print_json, Failure};

#[derive(clap::Args)]
pub struct Args {
    /// Fig 10 counterpart (G and the fit error); Figs 11-13 are written beside it.
    #[arg(long)]
    png: Option<PathBuf>,
    #[arg(long, default_value_t = 11.0)]
    rp_re: f64,
    #[arg(long, default_value_t = 23.0)]
    ra_re: f64,
    #[arg(long, default_value_t = 1.8)]
    n: f64,
    #[arg(long, default_value_t = 15.0)]
    r_star_re: f64,
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let Args {
        png,
        rp_re,
        ra_re,
        n,
        r_star_re,
        json,
    } = a;
    let case = AnalyticCase {
        rp_re,
        ra_re,
        n,
        r_star_re,
        ..AnalyticCase::default()
    };
    case.validate()?;
    let rep = analytic::report(&Constants::default(), &case)
        .map_err(|e| Failure::new(2, e.to_string()))?;
    if let Some(p) = &png {
        let written = place_figures(p, "g_e0.png", |dir| {
            smartdust::plot::analytic_figures(&rep, dir)
        })?;
        for w in written {
            eprintln!("wrote {}", w.display());
        }
    }
    if json {
        return print_json(&AnalyticJson::new(&rep));
    }
    println!("smartdust analytic — seed 002 Section 3 (a = a0, e = e0, ω = δ)");
    println!(
        "  orbit        : r_p = {rp_re} R⊕, r_a = {ra_re} R⊕ (a0 = {:.4} R⊕, e0 = {:.6})",
        rep.a0_re, rep.e0
    );
    println!(
        "  G(e0)        : closed form {} = {:.15}",
        rep.g_closed_form, rep.g_exact
    );
    println!(
        "                 quadrature {:.15} ({} evaluations), fit (36) {:.6}",
        rep.g_quadrature, rep.g_quadrature_evals, rep.g_fit
    );
    println!(
        "  fit (36)     : max |error| {:.5} at e0 = {:.5} on [0, 0.9]; paper's claim (< 0.1) {}",
        rep.g_fit_max_abs_error,
        rep.g_fit_max_abs_error_at_e0,
        if rep.g_fit_paper_claim_holds {
            "holds"
        } else {
            "does NOT hold"
        }
    );
    if let Some(e) = rep.g_fit_error_reaches_0_1_at_e0 {
        println!("                 |error| reaches 0.1 at e0 = {e:.5}");
    }
    println!(
        "  eq (39)      : a_pmin^(max) = {:.9} mm/s² (with fit: {:.9}){}",
        rep.a_pmin_max_eq39_mm_s2,
        rep.a_pmin_max_eq39_fit_mm_s2,
        // The paper's printed value is for its nominal 11 × 23 R⊕ orbit only.
        match rep.paper_a_pmin_max_eq39_mm_s2 {
            Some(p) => format!("; paper ≈ {p}"),
            None => String::new(),
        }
    );
    println!(
        "  eq (41)      : a_pmin^(min) = {:.9} mm/s² for n = {n}",
        rep.a_pmin_min_eq41_mm_s2
    );
    println!(
        "  Δt_sp (43)   : {:.6} days with r* = {r_star_re} R⊕ (ν* = {:.3} deg)",
        rep.delta_t_sp_days, rep.nu_star_deg
    );
    Ok(())
}
