//! `smartdust solve` on a minimum-time GEO case (`[problem] kind = "min_time_deorbit"`):
//! the cold-start homotopy of `smartdust::mintime::cold`, its path printed on stderr as
//! it is walked, the result as a table or `--json`, the control history as `--csv`.

use std::path::Path;

use smartdust::fly::FlyCase;
use smartdust::mintime::case::{deorbit_case, min_time_kind};
use smartdust::mintime::checkpoint::Checkpoint;
use smartdust::mintime::cold::{solve_deorbit_cold, FirstStage, PathStep};
use smartdust::mintime::refly::{refly_deorbit, DeorbitRefly};
use smartdust::mintime::summary::history;
use smartdust::report::mintime::DeorbitReport;

use crate::common::{print_json, Failure};

/// Control-history sample interval in the true longitude, deg.
pub const HISTORY_STEP_DEG: f64 = 2.0;

/// Largest file looked into for a minimum-time `[problem]`, bytes (a case file is far
/// smaller; anything larger is left to the ordinary loader, which refuses it).
const MAX_PEEK_BYTES: u64 = 1 << 20;

/// Whether the TOML at `path` declares a minimum-time problem (`[problem] kind =
/// "min_time_…"`); unreadable, oversized or endless files say no and are left to the
/// ordinary loader's errors.
pub fn is_min_time(path: &Path) -> bool {
    use std::io::Read;
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    let mut bytes = Vec::new();
    if file
        .take(MAX_PEEK_BYTES + 1)
        .read_to_end(&mut bytes)
        .is_err()
        || bytes.len() as u64 > MAX_PEEK_BYTES
    {
        return false;
    }
    let Ok(text) = String::from_utf8(bytes) else {
        return false;
    };
    let Ok(doc) = text.parse::<toml::Table>() else {
        return false;
    };
    doc.get("problem")
        .and_then(|p| p.get("kind"))
        .and_then(|k| k.as_str())
        .is_some_and(|k| k.starts_with("min_time"))
}

fn print_step(p: &PathStep) {
    eprintln!(
        "  path: {:<18} {:>12.6} {} {:>2} it |r| {:.2e} t_f {:>9.4} d {:>8.4} rev raise {:>9.3} km cond {:.1e} crossings {}{}",
        p.parameter,
        p.value,
        if p.converged { "ok  " } else { "FAIL" },
        p.iterations,
        p.residual_norm,
        p.t_f_days,
        p.revolutions,
        p.p_raise_km,
        p.jacobian_condition,
        p.crossings,
        if p.branch_jump_revs > 0.0 {
            format!(" (branch jump +{} rev)", p.branch_jump_revs)
        } else {
            String::new()
        }
    );
}

/// The command line of a minimum-time solve.
pub struct Options<'a> {
    pub json: bool,
    pub csv: Option<&'a Path>,
    pub max_wall_s: Option<f64>,
    pub checkpoint: Option<&'a Path>,
    pub descend: bool,
}

pub fn run(path: &Path, opts: &Options) -> Result<(), Failure> {
    let Options {
        json,
        csv,
        max_wall_s,
        checkpoint,
        descend,
    } = *opts;
    if descend && checkpoint.is_none() {
        return Err(Failure::new(
            2,
            "--descend: only with --checkpoint (a cold start ends with the descent anyway)",
        ));
    }
    let fc = FlyCase::from_path(path)?;
    let kind = min_time_kind(&fc).unwrap_or_default();
    if kind == "min_time_phasing" {
        if checkpoint.is_some() {
            return Err(Failure::new(
                2,
                "--checkpoint: only for min_time_deorbit cases with first_stage = \"averaged\"",
            ));
        }
        return crate::phasing::run(&fc, json, csv, max_wall_s);
    }
    let mut case = deorbit_case(&fc)?;
    if checkpoint.is_some() && case.first_stage != FirstStage::Averaged {
        return Err(Failure::new(
            2,
            "--checkpoint: only for min_time_deorbit cases with first_stage = \"averaged\"",
        ));
    }
    case.checkpoint = checkpoint.map(Path::to_path_buf);
    case.descend_warm = descend;
    if let Some(w) = max_wall_s {
        if !(w.is_finite() && w >= 1.0) {
            return Err(smartdust::error::CaseError::bounds("--max-wall-s", w, "≥ 1 s").into());
        }
        case.max_wall_s = w;
    }
    case.progress = Some(print_step);
    let from = match checkpoint.map(Checkpoint::read).transpose()? {
        Some(Some(c)) => format!(
            "from the checkpoint ({:?} extremal at A/m {} m²/kg, {} path steps)",
            c.stage,
            c.area_to_mass_m2_kg,
            c.path.len()
        ),
        _ => "from a cold start".into(),
    };
    eprintln!(
        "smartdust solve: {kind} {from} (A/m {} m²/kg from {}, budget {} s)",
        case.area_to_mass_m2_kg, case.start_area_to_mass_m2_kg, case.max_wall_s
    );
    let s = solve_deorbit_cold(&case)?;
    let rep = DeorbitReport::new(&fc.name, &case, &s);
    // Issue 11 item 6: the returned control history re-flown by the engine (Cartesian).
    let refly = refly_deorbit(&fc, &case, &s).map_err(|e| {
        Failure::new(
            4,
            format!("Cartesian re-flight of the control history: {e}"),
        )
    })?;
    if json {
        print_json(&WithRefly {
            report: &rep,
            refly: &refly,
        })?;
    } else {
        print_table(&rep);
        print_refly(&refly);
    }
    if let Some(p) = csv {
        let rows = history(&case, &s, HISTORY_STEP_DEG.to_radians())
            .map_err(|e| Failure::new(4, format!("re-flight for the control history: {e}")))?;
        let mut w = csv::Writer::from_path(p).map_err(|e| Failure::file("create", p, e))?;
        w.write_record([
            "epoch",
            "t_days",
            "L_rad",
            "p_km",
            "e",
            "rp_km",
            "in_shadow",
            "n_r",
            "n_t",
            "n_n",
            "n_x_eme2000",
            "n_y_eme2000",
            "n_z_eme2000",
            "i_deg",
            "raan_deg",
            "argp_deg",
        ])
        .map_err(|e| Failure::file("write", p, e))?;
        for r in &rows {
            let mut rec = vec![
                r.epoch.clone(),
                format!("{:.9}", r.t_days),
                format!("{:.9}", r.l_rad),
                format!("{:.6}", r.p_km),
                format!("{:.9e}", r.e),
                format!("{:.6}", r.rp_km),
                u8::from(r.in_shadow).to_string(),
            ];
            rec.extend(r.n_rtn.iter().map(|v| format!("{v:.12}")));
            rec.extend(r.n_eme2000.iter().map(|v| format!("{v:.12}")));
            rec.extend([r.i_deg, r.raan_deg, r.argp_deg].map(|v| format!("{v:.9}")));
            w.write_record(&rec)
                .map_err(|e| Failure::file("write", p, e))?;
        }
        w.flush().map_err(|e| Failure::file("write", p, e))?;
        if !json {
            println!("  history      : {} rows -> {}", rows.len(), p.display());
        }
    }
    if rep.converged() {
        Ok(())
    } else {
        Err(Failure::reported(
            3,
            format!(
                "solve did not converge: {}",
                rep.stop_reason.as_deref().unwrap_or("see path")
            ),
        ))
    }
}

/// `--json`: the report with the re-flight under `refly` (spec "Interfaces").
#[derive(serde::Serialize)]
struct WithRefly<'a> {
    #[serde(flatten)]
    report: &'a DeorbitReport,
    refly: &'a DeorbitRefly,
}

fn print_refly(r: &DeorbitRefly) {
    let f = &r.refly;
    println!(
        "  re-flight    : {} — {} form, {} rtol {:e}, {} nodes every {} rad of L on {} lit arcs",
        if f.within_tolerance {
            "holds"
        } else {
            "DOES NOT HOLD"
        },
        f.state_form,
        f.integrator,
        f.rtol,
        f.nodes,
        f.node_step_rad,
        f.lit_arcs
    );
    println!(
        "    margins    : r_p − r_p,min {:+.6} km, e_max − e {:+.3e} (minus the solution's: {:+.3e} km, {:+.3e})",
        r.constraint_margins.rp_km, r.constraint_margins.e, r.margin_differences.rp_km, r.margin_differences.e
    );
    println!(
        "    vs MEOE    : dp {:+.3e} km, de {:+.3e}, dr_p {:+.3e} km, di {:+.2e} deg, dL {:+.2e} rad, |dr| {:.3e} km (tolerance {} km in p, {:e} in e)",
        f.dp_km, f.de, f.drp_km, f.di_deg, f.dl_rad, f.dposition_km, f.tolerance_p_km, f.tolerance_e
    );
    println!(
        "    engine     : {} eclipses ({:.4} h), {} steps, {} rhs evaluations, {:.0} ms wall",
        f.eclipse_count, f.eclipse_hours, f.steps, f.rhs_evals, f.wall_ms
    );
}

fn print_table(r: &DeorbitReport) {
    println!("smartdust solve — {} ({})", r.case, r.problem);
    println!(
        "  status       : {}{}",
        r.status,
        r.stop_reason
            .as_deref()
            .map(|w| format!(" — {w}"))
            .unwrap_or_default()
    );
    let terms: Vec<&str> = r.terms.iter().filter(|t| t.1).map(|t| t.0).collect();
    println!(
        "  model        : 001 point mass + [{}], steering {}, A/m {} m²/kg (solved at {}), rtol {:e}, residual tolerance {:e}",
        terms.join(", "),
        r.steering,
        r.area_to_mass_m2_kg,
        r.solved_area_to_mass_m2_kg,
        r.rtol,
        r.tol_residual
    );
    println!("  shadow       : {}", r.shadow_treatment);
    println!(
        "  t_f          : {:.6} days, {:.6} revolutions",
        r.t_f_days, r.revolutions
    );
    println!(
        "  eclipses     : {} ({:.4} hours; max Hamiltonian jump residual {:.2e})",
        r.eclipse_count, r.eclipse_hours, r.max_jump_h_residual
    );
    let fe = &r.final_elements;
    println!(
        "  final        : a {:.4} km, e {:.7}, i {:.6} deg, r_p {:.4} km, p {:.4} km",
        fe.a_km,
        fe.e,
        fe.i_deg,
        fe.a_km * (1.0 - fe.e),
        fe.a_km * (1.0 - fe.e * fe.e)
    );
    let bound = if r.targets.kappa == 0.0 { "p_f" } else { "r_p" };
    println!(
        "  margins      : {bound} − min {:+.6} km, e_max − e {:+.3e} (case targets {bound} ≥ {:.4} km, e ≤ {}; solved e_max {}, kappa {})",
        r.constraint_margins.rp_km,
        r.constraint_margins.e,
        r.targets.rp_min_km,
        r.targets.e_max,
        r.solved_targets.e_max,
        r.solved_targets.kappa
    );
    println!(
        "  multipliers  : nu_e {:.6e}, nu_rp {:.6e} (active: e {}, r_p {})",
        r.unknowns.nu_e, r.unknowns.nu_rp, r.active.e, r.active.rp
    );
    let res: Vec<String> = r
        .residual
        .iter()
        .map(|(n, v)| format!("{n} {v:+.2e}"))
        .collect();
    println!(
        "  residuals    : norm {:.3e}; {}",
        r.residual_norm,
        res.join(", ")
    );
    println!(
        "  costates λ(L₀): {}",
        r.unknowns
            .lam0
            .iter()
            .map(|v| format!("{v:.9e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "  path         : {} steps, {} converged, {} branch jumps",
        r.path.len(),
        r.path.iter().filter(|p| p.converged).count(),
        r.path
            .iter()
            .filter(|p| p.converged && p.branch_jump_revs > 0.0)
            .count()
    );
    println!(
        "  work         : {} Gauss-Newton iterations, {} integrations, {} rhs evaluations, {} events, {:.0} ms wall",
        r.stats.iterations,
        r.stats.integrations,
        r.stats.rhs_evals,
        r.stats.events_located,
        r.stats.wall_ms
    );
}
