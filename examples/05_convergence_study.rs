//! Convergence study of SPSD₁'s switching law over the integration tolerance: each solve
//! from a cold start at `rtol = atol = tol`, switch angles and their change from the next
//! tighter tolerance.
//!
//! Run: `cargo run --release --example 05_convergence_study`

use smartdust::case::{Case, IntegratorKind};
use smartdust::shoot::{solve_with, SolveOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut case = Case::from_path(std::path::Path::new("cases/spsd1.toml"))?;
    for integrator in [IntegratorKind::Adams, IntegratorKind::Dop853] {
        case.solver.integrator = integrator;
        let mut rows = Vec::new();
        for tol in [1e-9, 1e-10, 1e-11, 1e-12, 1e-13] {
            case.solver.rtol = tol;
            case.solver.atol = tol;
            let s = solve_with(&case, &SolveOptions::from_settings(&case.solver))?;
            let sw: Vec<f64> = s.law.switches_rad.iter().map(|x| x.to_degrees()).collect();
            rows.push((
                tol,
                sw,
                s.residual_norm,
                s.status.label(),
                s.stats.rhs_evals,
            ));
        }
        println!("{} integrator", integrator.name());
        println!(
            "{:>7} {:>48} {:>11} {:>9} {:>10}",
            "tol", "switches [deg]", "|Δ| [deg]", "residual", "rhs_evals"
        );
        for k in 0..rows.len() {
            let (tol, sw, res, status, rhs) = &rows[k];
            let delta = rows.get(k + 1).map(|next| {
                sw.iter()
                    .zip(&next.1)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max)
            });
            println!(
                "{:>7.0e} {:>48} {:>11} {:>9.1e} {:>10}  {}",
                tol,
                sw.iter()
                    .map(|x| format!("{x:.8}"))
                    .collect::<Vec<_>>()
                    .join(" "),
                delta.map_or("—".to_string(), |d| format!("{d:.1e}")),
                res,
                rhs,
                status
            );
        }
    }
    Ok(())
}
