//! `smartdust solve` on a minimum-time rendezvous case (`[problem] kind =
//! "min_time_phasing"`, 001 eq 59): the cold start of `smartdust::mintime::phasing_cold`,
//! its path on stderr, the result as a table or `--json`, the history as `--csv`.

use std::path::Path;

use hifitime::Unit;
use smartdust::astro::time::format_iso_utc;
use smartdust::fly::FlyCase;
use smartdust::mintime::case::phasing_case;
use smartdust::mintime::deorbit::flight_options;
use smartdust::mintime::flight::fly;
use smartdust::mintime::phasing::{a_and_grad, phase, wrap, PhasingActive, RESIDUAL_NAMES};
use smartdust::mintime::phasing_cold::{
    solve_phasing_cold, PhasingCase, PhasingSolution, PhasingStep,
};
use smartdust::mintime::refly::{refly_phasing, PhasingRefly};
use smartdust::mintime::summary::eclipses;
use smartdust::shoot::{SolveStats, Status};

use crate::common::{print_json, Failure};

fn print_step(p: &PhasingStep) {
    eprintln!(
        "  path: {:<12} {:>9.4} rev target {:>11.5} {} {:>2} it |r| {:.2e} t_f {:>9.4} d e_f {:.6}{} cond {:.1e} crossings {}",
        p.stage,
        p.revolutions,
        p.target,
        if p.converged { "ok  " } else { "FAIL" },
        p.iterations,
        p.residual_norm,
        p.t_f_days,
        p.e_f,
        if p.e_active { " (active)" } else { "" },
        p.jacobian_condition,
        p.crossings
    );
}

/// Terminal margins, each ≥ 0 when its constraint holds.
#[derive(serde::Serialize)]
struct Margins {
    /// `a_f − r_GEO`, km (an equality: 0).
    a_km: f64,
    /// `e_max − e_f`.
    e: f64,
    /// `i_max − i_f`, deg.
    i_deg: f64,
    /// `φ_tol − |φ_f|`, deg.
    phi_deg: f64,
}

/// The final osculating elements the constraints read (spec "Interfaces": `final_elements`).
#[derive(serde::Serialize)]
struct FinalElements {
    a_km: f64,
    e: f64,
    i_deg: f64,
    /// The phase error `φ_f`, deg.
    phi_deg: f64,
}

#[derive(serde::Serialize)]
struct Report<'a> {
    case: &'a str,
    problem: &'static str,
    status: String,
    converged: bool,
    stop_reason: Option<String>,
    epoch_utc: String,
    area_to_mass_m2_kg: f64,
    phi0_deg: f64,
    slot_longitude_deg: f64,
    earth_rotation_angle: &'static str,
    t_f_days: f64,
    revolutions: f64,
    eclipse_count: usize,
    eclipse_hours: f64,
    final_elements: FinalElements,
    phi_free_deg: f64,
    /// Spec "Interfaces" name; each margin ≥ 0 when its constraint holds.
    constraint_margins: Margins,
    active: PhasingActive,
    /// `ν_a, ν_e, ν_i, ν_φ`.
    multipliers: [f64; 4],
    costates_l0: [f64; 6],
    l_f_rad: f64,
    residual_norm: f64,
    residual: Vec<(&'static str, f64)>,
    tol_residual: f64,
    rtol: f64,
    path: &'a [PhasingStep],
    stats: &'a SolveStats,
    /// Issue 11 item 6: the control history re-flown by the engine (Cartesian).
    refly: PhasingRefly,
}

fn report<'a>(
    name: &'a str,
    case: &PhasingCase,
    s: &'a PhasingSolution,
    refly: PhasingRefly,
) -> Report<'a> {
    let y = &s.flown.y_f;
    let (a, _) = a_and_grad(y);
    let e = y[1].hypot(y[2]);
    let i = 2.0 * y[3].hypot(y[4]).atan();
    let phi = wrap(s.flown.phi_f);
    let (count, hours) = eclipses(&s.flown.crossings, s.flown.lit0, y[5]);
    Report {
        case: name,
        problem: "min_time_phasing",
        status: s.status.label(),
        converged: s.status == Status::Converged,
        stop_reason: s.stop_reason.clone(),
        epoch_utc: format_iso_utc(case.epoch),
        area_to_mass_m2_kg: case.area_to_mass_m2_kg,
        phi0_deg: case.phi0_rad.to_degrees(),
        slot_longitude_deg: s
            .lambda_geo_rad
            .rem_euclid(std::f64::consts::TAU)
            .to_degrees(),
        earth_rotation_angle:
            "IERS 2010 Earth rotation angle (UT1 = UTC) at the epoch + omega_earth t",
        t_f_days: s.t_f_days(),
        revolutions: s.revolutions(case.l0_rad),
        eclipse_count: count,
        eclipse_hours: hours,
        final_elements: FinalElements {
            a_km: a,
            e,
            i_deg: i.to_degrees(),
            phi_deg: phi.to_degrees(),
        },
        phi_free_deg: s.phi_free_rad.to_degrees(),
        constraint_margins: Margins {
            a_km: a - case.a_km,
            e: case.e_max - e,
            i_deg: (case.i_max_rad - i).to_degrees(),
            phi_deg: (case.phi_tol_rad - phi.abs()).to_degrees(),
        },
        active: s.active,
        multipliers: s.unknowns.nu,
        costates_l0: s.unknowns.lam0,
        l_f_rad: s.unknowns.l_f,
        residual_norm: s.residual_norm,
        residual: RESIDUAL_NAMES
            .iter()
            .zip(s.residual.iter())
            .map(|(n, v)| (*n, *v))
            .collect(),
        tol_residual: case.tol,
        rtol: case.rtol,
        path: &s.path,
        stats: &s.stats,
        refly,
    }
}

fn write_history(case: &PhasingCase, s: &PhasingSolution, p: &Path) -> Result<usize, Failure> {
    let ocp = case.ocp();
    let fl = fly(
        &ocp,
        case.l0_rad,
        &case.y0(),
        &s.unknowns.lam0,
        s.unknowns.l_f,
        &flight_options(case.rtol),
    )
    .map_err(|e| Failure::new(4, format!("re-flight for the history: {e}")))?;
    let step = 2f64.to_radians();
    let n = ((s.unknowns.l_f - case.l0_rad) / step).ceil().max(1.0) as usize;
    let mut w = csv::Writer::from_path(p).map_err(|e| Failure::file("create", p, e))?;
    w.write_record([
        "epoch",
        "t_days",
        "L_rad",
        "a_km",
        "e",
        "i_deg",
        "phi_deg",
        "in_shadow",
        "u_r",
        "u_s",
        "u_w",
    ])
    .map_err(|e| Failure::file("write", p, e))?;
    let mut z = vec![0.0; 12];
    for j in 0..=n {
        let l = if j == n {
            s.unknowns.l_f
        } else {
            case.l0_rad + j as f64 * step
        };
        fl.trajectory
            .eval(l, &mut z)
            .map_err(|e| Failure::new(4, format!("history: {e}")))?;
        let y: [f64; 6] = std::array::from_fn(|i| z[i]);
        let lam: [f64; 6] = std::array::from_fn(|i| z[6 + i]);
        let lit = !case.terms.shadow || ocp.model.shadow_function(&y, l) >= 0.0;
        let u = ocp
            .control(l, &y, &lam, lit)
            .map_err(|e| Failure::new(4, format!("history: {e}")))?
            .unwrap_or([0.0; 3]);
        let (phi, _) = phase(&ocp, s.lambda_geo_rad, &y, l);
        let mut rec = vec![
            format_iso_utc(case.epoch + Unit::Second * y[5]),
            format!("{:.9}", y[5] / 86_400.0),
            format!("{l:.9}"),
            format!("{:.6}", a_and_grad(&y).0),
            format!("{:.9e}", y[1].hypot(y[2])),
            format!("{:.9}", (2.0 * y[3].hypot(y[4]).atan()).to_degrees()),
            format!("{:.6}", wrap(phi).to_degrees()),
            u8::from(!lit).to_string(),
        ];
        rec.extend(u.iter().map(|v| format!("{v:.12}")));
        w.write_record(&rec)
            .map_err(|e| Failure::file("write", p, e))?;
    }
    w.flush().map_err(|e| Failure::file("write", p, e))?;
    Ok(n + 1)
}

pub fn run(
    fc: &FlyCase,
    json: bool,
    csv: Option<&Path>,
    max_wall_s: Option<f64>,
) -> Result<(), Failure> {
    let mut case = phasing_case(fc)?;
    if let Some(w) = max_wall_s {
        if !(w.is_finite() && w >= 1.0) {
            return Err(smartdust::error::CaseError::bounds("--max-wall-s", w, "≥ 1 s").into());
        }
        case.max_wall_s = w;
    }
    case.progress = Some(print_step);
    eprintln!(
        "smartdust solve: min_time_phasing from a cold start (phi0 {} deg, A/m {} m²/kg, budget {} s)",
        case.phi0_rad.to_degrees(),
        case.area_to_mass_m2_kg,
        case.max_wall_s
    );
    let s = solve_phasing_cold(&case)?;
    let refly = refly_phasing(fc, &case, &s).map_err(|e| {
        Failure::new(
            4,
            format!("Cartesian re-flight of the control history: {e}"),
        )
    })?;
    let r = report(&fc.name, &case, &s, refly);
    if json {
        print_json(&r)?;
    } else {
        print_table(&r);
    }
    if let Some(p) = csv {
        let rows = write_history(&case, &s, p)?;
        if !json {
            println!("  history      : {rows} rows -> {}", p.display());
        }
    }
    if r.converged {
        Ok(())
    } else {
        Err(Failure::reported(
            3,
            format!(
                "solve did not converge: {}",
                r.stop_reason.as_deref().unwrap_or("see path")
            ),
        ))
    }
}

fn print_table(r: &Report<'_>) {
    println!("smartdust solve — {} ({})", r.case, r.problem);
    println!("  status       : {}", r.status);
    println!(
        "  start        : {} UTC, A/m {} m²/kg, phi0 {} deg, slot at Earth-fixed longitude {:.6} deg ({})",
        r.epoch_utc, r.area_to_mass_m2_kg, r.phi0_deg, r.slot_longitude_deg, r.earth_rotation_angle
    );
    println!(
        "  t_f          : {:.6} days, {:.6} revolutions",
        r.t_f_days, r.revolutions
    );
    println!(
        "  eclipses     : {} ({:.4} hours)",
        r.eclipse_count, r.eclipse_hours
    );
    println!(
        "  final        : a {:.6} km, e {:.7}, i {:.6} deg, phi {:+.6} deg (free lowering ended at {:+.4} deg)",
        r.final_elements.a_km,
        r.final_elements.e,
        r.final_elements.i_deg,
        r.final_elements.phi_deg,
        r.phi_free_deg
    );
    let m = &r.constraint_margins;
    println!(
        "  margins      : a − r_GEO {:+.3e} km, e_max − e {:+.3e}, i_max − i {:+.4} deg, phi_tol − |phi| {:+.6} deg",
        m.a_km, m.e, m.i_deg, m.phi_deg
    );
    println!(
        "  multipliers  : nu_a {:.6e}, nu_e {:.6e}, nu_i {:.3e}, nu_phi {:.6e} (active: e {}, i {}, phi {})",
        r.multipliers[0], r.multipliers[1], r.multipliers[2], r.multipliers[3], r.active.e, r.active.i, r.active.phi
    );
    let res: Vec<String> = r
        .residual
        .iter()
        .map(|(n, v)| format!("{n} {v:+.2e}"))
        .collect();
    println!(
        "  residuals    : norm {:.3e} (tolerance {:e}); {}",
        r.residual_norm,
        r.tol_residual,
        res.join(", ")
    );
    println!(
        "  costates λ(L₀): {}; L_f {:.9} rad",
        r.costates_l0
            .iter()
            .map(|v| format!("{v:.9e}"))
            .collect::<Vec<_>>()
            .join(", "),
        r.l_f_rad
    );
    println!(
        "  path         : {} solves, {} converged",
        r.path.len(),
        r.path.iter().filter(|p| p.converged).count()
    );
    println!(
        "  work         : {} Gauss-Newton iterations, {} integrations, {} rhs evaluations, {} events, {:.0} ms wall (rtol {:e})",
        r.stats.iterations, r.stats.integrations, r.stats.rhs_evals, r.stats.events_located, r.stats.wall_ms, r.rtol
    );
    let f = &r.refly.refly;
    println!(
        "  re-flight    : {} — {} form, {} rtol {:e}, {} nodes every {} rad of L on {} lit arcs, {} eclipses ({:.4} h), {:.0} ms",
        if f.within_tolerance { "holds" } else { "DOES NOT HOLD" },
        f.state_form,
        f.integrator,
        f.rtol,
        f.nodes,
        f.node_step_rad,
        f.lit_arcs,
        f.eclipse_count,
        f.eclipse_hours,
        f.wall_ms
    );
    let (m, d) = (&r.refly.constraint_margins, &r.refly.margin_differences);
    println!(
        "    margins    : a − r_GEO {:+.6} km, e_max − e {:+.3e}, i_max − i {:+.4} deg, phi_tol − |phi| {:+.6} deg (minus the solution's: {:+.3e} km, {:+.3e}, {:+.2e} deg, {:+.3e} deg)",
        m.a_km, m.e, m.i_deg, m.phi_deg, d.a_km, d.e, d.i_deg, d.phi_deg
    );
    println!(
        "    vs MEOE    : dp {:+.3e} km, de {:+.3e}, di {:+.2e} deg, dL {:+.2e} rad, |dr| {:.3e} km (tolerance {} km in p, {:e} in e)",
        f.dp_km, f.de, f.di_deg, f.dl_rad, f.dposition_km, f.tolerance_p_km, f.tolerance_e
    );
}
