//! `smartdust plot`: solve the case and draw Figs 7-9 (or the steered sail's α(ν)); for a
//! minimum-time GEO case, draw seed 001's Figs 6–8 from its control history (`--history`).

use std::path::PathBuf;

use smartdust::case::{Case, ProblemKind, ThrustKind};
use smartdust::error::CaseError;
use smartdust::propagate::Scaled;
use smartdust::report::arcs_deg;
use smartdust::report::solve::a_c_mm_s2;
use smartdust::shoot::{self, SolveOptions, Status};

use crate::common::Failure;

/// Most samples per revolution `--samples` accepts (a plot is 1–2 k pixels wide; the
/// default 1441 is every 0.25°).
const MAX_SAMPLES: usize = 100_001;

#[derive(clap::Args)]
pub struct Args {
    case: PathBuf,
    #[arg(long)]
    out: PathBuf,
    /// A minimum-time GEO case: the control history `smartdust solve CASE --csv FILE`
    /// wrote, drawn as seed 001's Figs 6–8 (no solve).
    #[arg(long)]
    history: Option<PathBuf>,
    /// Samples over one revolution (2 to 100001).
    #[arg(long, default_value_t = 1441)]
    samples: usize,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let Args {
        case: path,
        out,
        history,
        samples,
    } = a;
    match (crate::mintime::is_min_time(&path), history) {
        (true, Some(h)) => return crate::plot_transfer::run(&path, &h, &out),
        (true, None) => {
            return Err(CaseError::Invalid {
                field: "--history".into(),
                what: format!(
                    "{} is a minimum-time case: give the control history its solve wrote \
                     (`smartdust solve {0} --csv FILE`, then `--history FILE`)",
                    path.display()
                ),
            }
            .into())
        }
        (false, Some(_)) => {
            return Err(CaseError::Invalid {
                field: "--history".into(),
                what: format!(
                    "only for a minimum-time case ([problem] kind = \"min_time_…\"); {} is not one",
                    path.display()
                ),
            }
            .into())
        }
        (false, None) => {}
    }
    let case = Case::from_path(&path)?;
    if !(2..=MAX_SAMPLES).contains(&samples) {
        return Err(CaseError::bounds(
            "--samples",
            samples as f64,
            format!("in [2, {MAX_SAMPLES}]"),
        )
        .into());
    }
    let opts = SolveOptions::from_settings(&case.solver);
    if case.model == ThrustKind::SteeredSail {
        let s = shoot::steered::solve_min_ac(&Scaled::from_case(&case), &opts, samples)?;
        if let Status::NotConverged(why) = &s.status {
            return Err(Failure::new(
                3,
                format!("solve did not converge, nothing plotted: {why}"),
            ));
        }
        std::fs::create_dir_all(&out).map_err(|e| Failure::file("create", &out, e))?;
        let pts: Vec<smartdust::plot::SteeredPlotSample> = s
            .samples
            .iter()
            .map(|p| smartdust::plot::SteeredPlotSample {
                nu_deg: p.nu_deg,
                alpha_deg: p.alpha_deg,
                omega_minus_delta_deg: p.omega_minus_delta_deg,
            })
            .collect();
        let title = format!(
            "{}: min a_c = {:.6} mm/s², {} dynamics",
            case.name,
            s.a_c_mm_s2,
            s.dynamics.name()
        );
        for w in smartdust::plot::steered_figures(&title, &pts, &out)? {
            println!("wrote {}", w.display());
        }
        return Ok(());
    }
    let sol = shoot::solve_with(&case, &opts)?;
    if let Status::NotConverged(why) = &sol.status {
        return Err(Failure::new(
            3,
            format!("solve did not converge, nothing plotted: {why}"),
        ));
    }
    let pts = shoot::sample(&case, &sol, samples)?;
    let law = sol.law.law();
    let rule = match sol.problem {
        ProblemKind::MinOnTime => "τ = 1 where S_W > 1 (eq 26)",
        ProblemKind::MinAPmin | ProblemKind::MinAC => "τ = 1 where S_W > 0 (eq 19)",
        ProblemKind::MaxAPmin => "τ = 1 where S_W < 0 (eq 22)",
    };
    let t = smartdust::plot::TrajectoryPlot {
        title: format!(
            "{} — {} ({} dynamics), {}",
            case.name,
            case.problem.name(),
            sol.dynamics.name(),
            match a_c_mm_s2(&case, &sol) {
                Some(ac) if sol.n == 1.0 => format!("a_c = {ac:.6} mm/s²"),
                Some(ac) => format!("a_c = {ac:.6} mm/s² (n = {:.4})", sol.n),
                None => format!("n = {}, a_pmin = {:.6} mm/s²", sol.n, sol.a_pmin_mm_s2),
            }
        ),
        samples: pts
            .iter()
            .map(|p| smartdust::plot::TrajectorySample {
                nu_deg: p.nu_deg,
                tau: p.tau,
                a_over_a0: p.a_over_a0,
                e_over_e0: p.e_over_e0,
                omega_deg: p.omega_deg,
                delta_deg: p.delta_deg,
                omega_minus_delta_deg: p.omega_minus_delta_deg,
                s_w: p.s_w,
                threshold: p.threshold,
            })
            .collect(),
        on_arcs_deg: arcs_deg(&law),
        switch_rule: rule.into(),
    };
    std::fs::create_dir_all(&out).map_err(|e| Failure::file("create", &out, e))?;
    for w in smartdust::plot::trajectory_figures(&t, &out)? {
        println!("wrote {}", w.display());
    }
    Ok(())
}
