//! `smartdust design`: the apogee radii on which a given smart dust is admissible.

use std::path::PathBuf;
use std::time::Instant;

use smartdust::case::Case;
use smartdust::design::{self, DesignQuery};
use smartdust::error::CaseError;
use smartdust::report::design::DesignReport;

use crate::common::{print_json, Failure};

#[derive(clap::Args)]
pub struct Args {
    #[arg(long)]
    n: f64,
    #[arg(long)]
    a_pmin_mm_s2: f64,
    #[arg(long)]
    rp_re: f64,
    /// Searched apogee range LO,HI in R⊕ (default: 1.05·rp to lunar distance).
    #[arg(long, value_delimiter = ',')]
    ra_re_range: Option<Vec<f64>>,
    /// The scientific phase is r > r* (R⊕).
    #[arg(long, default_value_t = 15.0)]
    r_star_re: f64,
    /// Case file for constants, dynamics and tolerances (its orbit is ignored).
    #[arg(long)]
    case: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let Args {
        n,
        a_pmin_mm_s2,
        rp_re,
        ra_re_range,
        r_star_re,
        case,
        json,
    } = a;
    let range = match ra_re_range.as_deref() {
        None => None,
        Some([lo, hi]) => Some([*lo, *hi]),
        Some(other) => {
            return Err(CaseError::invalid(
                "--ra-re-range",
                format!("needs exactly two values LO,HI, got {}", other.len()),
            )
            .into())
        }
    };
    let base = match &case {
        Some(p) => Case::from_path(p)?,
        None => design::default_base_case()?,
    };
    let q = DesignQuery::new(n, a_pmin_mm_s2, rp_re, range, r_star_re)?;
    let range = q.ra_re_range;
    design::validate(&q)?;
    let start = Instant::now();
    let d = design::design(&base, &q)?;
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let failed = d.failure_exit_code().map(|code| {
        let why = d.failure_reason().unwrap_or_default();
        Failure::reported(code, format!("design incomplete: {why}"))
    });
    if json {
        print_json(&DesignReport::new(base.dynamics.name(), &d, wall_ms))?;
        return failed.map_or(Ok(()), Err);
    }
    println!(
        "smartdust design — n = {n}, a_pmin = {a_pmin_mm_s2} mm/s², r_p = {rp_re} R⊕, r_a searched in [{:.3}, {:.3}] R⊕ ({} dynamics)",
        range[0], range[1], base.dynamics.name()
    );
    println!("  admissible when a*(r_a)/n ≤ a_pmin ≤ a*(r_a) (eq 23)");
    for (label, e) in [
        ("r_a,min (a* = a_pmin)  ", &d.lower),
        ("r_a,max (a* = n a_pmin)", &d.upper),
    ] {
        match e.ra_re {
            Some(ra) => println!(
                "  {label}: {ra:.6} R⊕, Δt_sp = {:.4} days",
                e.delta_t_sp_days.unwrap_or(f64::NAN)
            ),
            None => println!("  {label}: none — {}", e.reason.clone().unwrap_or_default()),
        }
    }
    println!("  wall time {wall_ms:.1} ms");
    failed.map_or(Ok(()), Err)
}
