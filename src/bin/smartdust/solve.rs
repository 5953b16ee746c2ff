//! `smartdust solve`: the case's optimal-control problem from a cold start.

use std::path::PathBuf;

use smartdust::case::{Case, IntegratorKind, ThrustKind};
use smartdust::propagate::Scaled;
use smartdust::report::arcs_deg;
use smartdust::report::solve::{a_c_mm_s2, SolveReport, SteeredSolveReport, STEERED_ALPHA_SAMPLES};
use smartdust::shoot::steered::SteeredSolution;
use smartdust::shoot::{self, Solution, SolveOptions, Status};

use crate::common::{print_json, Failure};

#[derive(clap::Args)]
pub struct Args {
    /// Case file (TOML).
    case: PathBuf,
    /// adams (default, or the case's solver.integrator) or dop853.
    #[arg(long)]
    integrator: Option<String>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Minimum-time cases: write the control history (epoch, L, sail normal in RTN and
    /// EME2000, shadow flag) to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Minimum-time cases: wall-time budget of the continuation, s (overrides the case's
    /// problem.max_wall_s).
    #[arg(long)]
    max_wall_s: Option<f64>,
    /// Minimum-time deorbit with `first_stage = "averaged"`: checkpoint file of the
    /// continuation, written as it goes and resumed from when it exists (a converged
    /// full extremal in it: one warm re-solve).
    #[arg(long)]
    checkpoint: Option<PathBuf>,
    /// With --checkpoint holding a converged extremal: after its warm re-solve, also
    /// search the neighbouring revolution counts (the descent a cold start ends with) and
    /// keep a faster extremal in the checkpoint.
    #[arg(long)]
    descend: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    if crate::mintime::is_min_time(&a.case) {
        let opts = crate::mintime::Options {
            json: a.json,
            csv: a.csv.as_deref(),
            max_wall_s: a.max_wall_s,
            checkpoint: a.checkpoint.as_deref(),
            descend: a.descend,
        };
        return crate::mintime::run(&a.case, &opts);
    }
    if a.csv.is_some() || a.max_wall_s.is_some() || a.checkpoint.is_some() || a.descend {
        return Err(Failure::new(
            2,
            "--csv, --max-wall-s, --checkpoint and --descend: only for minimum-time cases ([problem] kind = \"min_time_deorbit\")",
        ));
    }
    let mut case = Case::from_path(&a.case)?;
    if let Some(s) = a.integrator {
        case.solver.integrator = IntegratorKind::parse(&s, "--integrator")?;
    }
    let opts = SolveOptions::from_settings(&case.solver);
    let status = if case.model == ThrustKind::SteeredSail {
        let s =
            shoot::steered::solve_min_ac(&Scaled::from_case(&case), &opts, STEERED_ALPHA_SAMPLES)?;
        if a.json {
            print_json(&SteeredSolveReport::new(&case, &opts, &s))?;
        } else {
            print_steered_table(&case, &opts, &s);
        }
        s.status
    } else {
        let sol = shoot::solve_with(&case, &opts)?;
        if a.json {
            print_json(&SolveReport::new(&case, &opts, &sol))?;
        } else {
            print_table(&case, &opts, &sol);
        }
        sol.status
    };
    match status {
        Status::Converged => Ok(()),
        Status::NotConverged(why) => Err(Failure::reported(
            3,
            format!("solve did not converge: {why}"),
        )),
    }
}

fn print_table(case: &Case, opts: &SolveOptions, sol: &Solution) {
    let law = sol.law.law();
    println!("smartdust solve — {} ({})", case.name, case.problem.name());
    println!("  status       : {}", sol.status.label());
    println!(
        "  model        : {} dynamics, integrator {}, rtol {:e}, atol {:e}, residual tolerance {:e}",
        sol.dynamics.name(),
        opts.integrator.name(),
        opts.ode.rtol,
        opts.ode.atol,
        opts.tol_residual
    );
    println!("  method       : {}", sol.method);
    if let Some([lo, hi]) = sol.admissible_mm_s2 {
        println!(
            "  admissible   : a_pmin ∈ [a*/n, a*] = [{lo:.9}, {hi:.9}] mm/s² (eq 23, n = {})",
            sol.n
        );
    }
    println!("  a_pmin       : {:.9} mm/s²", sol.a_pmin_mm_s2);
    if let Some(ac) = a_c_mm_s2(case, sol) {
        println!(
            "  a_c          : {ac:.9} mm/s² ({} as the smart dust n = {:.6}, problem {})",
            case.model.name(),
            sol.n,
            sol.problem.name()
        );
    }
    let arcs: Vec<String> = arcs_deg(&law)
        .iter()
        .map(|[a, b]| format!("[{a:.6}, {b:.6})"))
        .collect();
    println!(
        "  ECS on (deg) : {}",
        if arcs.is_empty() {
            "never".to_string()
        } else {
            arcs.join(" ∪ ")
        }
    );
    println!("  on-fraction  : {:.9}", law.on_fraction());
    println!("  J            : {:.9e}", sol.j);
    println!(
        "  residuals    : a/a0−1 {:+.3e}, e−e0 {:+.3e}, ω−Ω⊕t_f {:+.3e} deg; shooting norm {:.3e}",
        sol.flight.terminal_residual[0],
        sol.flight.terminal_residual[1],
        sol.flight.terminal_residual[2],
        sol.residual_norm
    );
    let pmp = &sol.pmp_check;
    println!(
        "  PMP check    : {} ({} probes per segment, sign tolerance {:e}{})",
        if pmp.passed() { "passed" } else { "FAILED" },
        pmp.probes_per_segment,
        pmp.sign_tol,
        match pmp.worst_violation {
            Some((nu, v)) => format!("; worst wrong-sign indicator {v:+.3e} at ν = {nu:.6} deg"),
            None => String::new(),
        }
    );
    println!(
        "  max |ω − δ|  : {:.6} deg",
        sol.flight.max_abs_omega_minus_delta_deg
    );
    println!("  t_f          : {:.9} days", sol.flight.t_f_days);
    println!(
        "  Jacobian     : rank {} of {} (singular values {})",
        sol.jacobian_rank,
        sol.jacobian_size,
        sol.singular_values
            .iter()
            .map(|s| format!("{s:.2e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "  work         : {} Gauss-Newton iterations, {} integrations, {} rhs evaluations, {} events, {:.2} ms",
        sol.stats.iterations,
        sol.stats.integrations,
        sol.stats.rhs_evals,
        sol.stats.events_located,
        sol.stats.wall_ms
    );
}

fn print_steered_table(case: &Case, opts: &SolveOptions, s: &SteeredSolution) {
    println!(
        "smartdust solve — {} (min_a_c, attitude-steered ideal sail)",
        case.name
    );
    println!("  status       : {}", s.status.label());
    println!(
        "  model        : {} dynamics, integrator {}, rtol {:e}, atol {:e}, residual tolerance {:e}",
        s.dynamics.name(),
        opts.integrator.name(),
        opts.ode.rtol,
        opts.ode.atol,
        opts.tol_residual
    );
    println!("  method       : {}", s.method);
    println!(
        "  a_c          : {:.9} mm/s² (Sun-pointing sail: {:.9} mm/s², ratio {:.6})",
        s.a_c_mm_s2,
        s.a_c_sun_pointing_mm_s2,
        s.a_c_mm_s2 / s.a_c_sun_pointing_mm_s2
    );
    println!("  α(ν) (deg)   :");
    for row in s.samples.chunks(12) {
        let cells: Vec<String> = row
            .iter()
            .map(|p| format!("{:>5.0}:{:>+6.2}", p.nu_deg, p.alpha_deg))
            .collect();
        println!("    {}", cells.join(" "));
    }
    println!(
        "  residuals    : shooting norm {:.3e}; max |ω − δ| {:.6} deg; t_f {:.9} days",
        s.residual_norm, s.max_abs_omega_minus_delta_deg, s.t_f_days
    );
    println!(
        "  Jacobian     : rank {} of 5 (singular values {})",
        s.jacobian_rank,
        s.singular_values
            .iter()
            .map(|v| format!("{v:.2e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "  work         : {} Gauss-Newton iterations, {} integrations, {} rhs evaluations, {:.2} ms",
        s.stats.iterations, s.stats.integrations, s.stats.rhs_evals, s.stats.wall_ms
    );
}
