//! How the minimum deorbit time depends on the terminal targets: from the averaged
//! extremal in a deorbit checkpoint (`smartdust solve CASE --checkpoint FILE` writes one
//! at every step of its A/m walk; the stage must be `averaged`), one target is walked to
//! each value given, in the averaged problem (secant in the value, a failed step halved),
//! and at each value the full shooting is solved from the averaged extremal (the `L_f`
//! scan of `full_from_averaged`). `e_max` walks the eccentricity bound (both constraints
//! stay active while `ν_e > 0`); `kappa` the perigee form (`r_p = p/(1 + κe)`: 1 is 001's
//! eq 43e, 0 its eq 48 bound `p_f ≥ r_GEO + 250 km`).
//!
//! ```text
//! cargo run --release --example 08_deorbit_target_sweep -- CASE.toml CHECKPOINT.json e_max 0.0035 0.00424
//! ```
use smartdust::fly::case::FlyCase;
use smartdust::mintime::averaged_am::{secant, walk_route};
use smartdust::mintime::averaged_cold::{full_from_averaged, solve_averaged_at, AveragedRoute};
use smartdust::mintime::case::deorbit_case;
use smartdust::mintime::checkpoint::{Checkpoint, Stage};
use smartdust::mintime::deorbit::{Targets, Unknowns};
use smartdust::shoot::{SolveStats, Status};
use std::time::{Duration, Instant};

fn with(t: Targets, param: &str, v: f64) -> Targets {
    match param {
        "e_max" => Targets { e_max: v, ..t },
        _ => Targets { kappa: v, ..t },
    }
}

fn value(t: &Targets, param: &str) -> f64 {
    if param == "e_max" {
        t.e_max
    } else {
        t.kappa
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let usage = "usage: 08_deorbit_target_sweep CASE.toml CHECKPOINT.json (e_max|kappa) VALUE...";
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 5 || !(args[3] == "e_max" || args[3] == "kappa") {
        return Err(usage.into());
    }
    let fc = FlyCase::from_path(std::path::Path::new(&args[1]))?;
    let case = deorbit_case(&fc)?;
    let ck = Checkpoint::load(std::path::Path::new(&args[2]), &case)?
        .ok_or("no checkpoint file at that path")?;
    if ck.stage != Stage::Averaged {
        return Err("the checkpoint must hold an averaged extremal (stage averaged)".into());
    }
    let param = args[3].as_str();
    let values: Vec<f64> = args[4..]
        .iter()
        .map(|s| s.parse::<f64>())
        .collect::<Result<_, _>>()?;
    let am = ck.area_to_mass_m2_kg;
    let ocp = case.ocp(am);
    let route = walk_route(&AveragedRoute::default());
    let mut stats = SolveStats::default();
    let mut steps = Vec::new();
    let t0 = Instant::now();
    // The checkpoint's extremal re-solved, then walked.
    let first = solve_averaged_at(
        &ocp,
        &case,
        &route,
        ck.targets,
        ck.active,
        &ck.unknowns,
        &mut stats,
    )?;
    if first.status != Status::Converged {
        return Err(format!(
            "the checkpoint's extremal did not re-converge: |r| {:.2e}",
            first.norm
        )
        .into());
    }
    let mut pts: Vec<(f64, Unknowns)> = vec![(value(&ck.targets, param), first.u)];
    let mut targets = ck.targets;
    println!(
        "A/m {am} m²/kg, {param} from {}: averaged t_f {:.4} d, {:.4} rev",
        value(&ck.targets, param),
        first.flown.y_f[5] / 86400.0,
        (first.flown.l_f - case.l0_rad) / std::f64::consts::TAU
    );
    println!(
        "{param:>8} | averaged t_f (d) revs it |r| | full t_f (d) revs |r| L_f offset | nu_e nu_rp"
    );
    for &goal in &values {
        let mut step = goal - pts.last().map_or(goal, |p| p.0);
        while (goal - pts.last().map_or(goal, |p| p.0)).abs() > 1e-15 {
            let (v0, u0) = *pts.last().ok_or("no point")?;
            let v = if (goal - v0).abs() <= step.abs() {
                goal
            } else {
                v0 + step
            };
            let guess = match pts.len() {
                1 => u0,
                n => secant(&pts[n - 2].1, pts[n - 2].0, &u0, v0, v),
            };
            let it0 = stats.iterations;
            let h = solve_averaged_at(
                &ocp,
                &case,
                &route,
                with(targets, param, v),
                ck.active,
                &guess,
                &mut stats,
            );
            match h {
                Ok(h) if h.status == Status::Converged => {
                    eprintln!(
                        "  averaged {param} {v}: ok {} it, t_f {:.4} d, |r| {:.2e} ({:.0} s)",
                        stats.iterations - it0,
                        h.flown.y_f[5] / 86400.0,
                        h.norm,
                        t0.elapsed().as_secs_f64()
                    );
                    pts.push((v, h.u));
                }
                other => {
                    eprintln!(
                        "  averaged {param} {v}: failed ({:?}), step halved",
                        other.map(|h| h.norm).ok()
                    );
                    step *= 0.5;
                    if step.abs() < 1e-6 * goal.abs().max(1e-3) {
                        return Err(format!("the averaged walk stalled at {param} {v0}").into());
                    }
                }
            }
        }
        targets = with(targets, param, goal);
        let (_, u) = *pts.last().ok_or("no point")?;
        let avg = solve_averaged_at(&ocp, &case, &route, targets, ck.active, &u, &mut stats)?;
        let deadline = Instant::now() + Duration::from_secs(3600);
        let (full, offset) = full_from_averaged(
            &ocp, &case, targets, ck.active, &avg.u, &mut steps, &mut stats, deadline,
        )?;
        println!(
            "{goal:>8} | {:.4} {:.4} {} {:.2e} | {:.4} {:.4} {:.2e} {} | {:.4e} {:.4e}",
            avg.flown.y_f[5] / 86400.0,
            (avg.flown.l_f - case.l0_rad) / std::f64::consts::TAU,
            stats.iterations,
            avg.norm,
            full.flown.y_f[5] / 86400.0,
            (full.flown.l_f - case.l0_rad) / std::f64::consts::TAU,
            full.norm,
            match offset {
                Some(d) => format!("{d:+.1} rev"),
                None => format!("none converged ({:?})", full.status),
            },
            full.u.nu_e,
            full.u.nu_rp
        );
    }
    println!(
        "work: {} Gauss-Newton iterations, {} integrations, {} rhs evaluations, {:.1} s wall",
        stats.iterations,
        stats.integrations,
        stats.rhs_evals,
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
