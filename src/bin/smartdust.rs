//! The `smartdust` command line. Each error kind maps to an exit code:
//! 0 success, 1 unexpected failure, 2 bad input (names the field and the bound),
//! 3 a solve that did not converge, 4 a numerical failure (integrator).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use serde_json::json;

use smartdust::case::{Case, IntegratorKind};
use smartdust::error::{CaseError, Error};
use smartdust::propagate::{self, Flight, Scaled, SwitchingLaw};
use smartdust::shoot::{self, Solution, SolveOptions, Status};
use smartdust::thrust::Spsd;

#[derive(Parser)]
#[command(
    name = "smartdust",
    version,
    about = "Optimal steering of Sun-pointing smart dust and solar sails in Earth orbit"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Solve the case's optimal-control problem and print the switching law.
    Solve {
        /// Case file (TOML).
        case: PathBuf,
        /// adams (default, or the case's solver.integrator) or dop853.
        #[arg(long)]
        integrator: Option<String>,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Fly a given switching law for one revolution and report the terminal residuals.
    Propagate {
        /// Case file (TOML).
        case: PathBuf,
        /// Switch angles in deg, comma separated, strictly increasing in (0, 360).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        switches_deg: Vec<String>,
        /// ECS state at ν = 0: 0 (off) or 1 (on).
        #[arg(long, default_value = "0")]
        tau0: String,
        /// adams (default, or the case's solver.integrator) or dop853.
        #[arg(long)]
        integrator: Option<String>,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
}

/// A failure of the command, with its exit code.
struct Failure {
    code: u8,
    message: String,
}

impl From<CaseError> for Failure {
    fn from(e: CaseError) -> Self {
        Failure {
            code: 2,
            message: e.to_string(),
        }
    }
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        let code = match e {
            Error::Case(_) => 2,
            Error::Ode(_) => 4,
            Error::Other(_) => 1,
        };
        Failure {
            code,
            message: e.to_string(),
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message.replace('\n', " "));
            ExitCode::from(f.code)
        }
    }
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Solve {
            case,
            integrator,
            json,
        } => cmd_solve(case, integrator, json),
        Command::Propagate {
            case,
            switches_deg,
            tau0,
            integrator,
            json,
        } => cmd_propagate(case, switches_deg, tau0, integrator, json),
    }
}

fn parse_f64(field: &str, s: &str) -> Result<f64, CaseError> {
    s.trim()
        .parse::<f64>()
        .map_err(|_| CaseError::invalid(field, format!("{s:?} is not a number")))
}

fn cmd_propagate(
    path: PathBuf,
    switches: Vec<String>,
    tau0: String,
    integrator: Option<String>,
    json_out: bool,
) -> Result<(), Failure> {
    let case = Case::from_path(&path)?;
    let switches_deg = switches
        .iter()
        .filter(|s| !s.trim().is_empty())
        .enumerate()
        .map(|(i, s)| parse_f64(&format!("--switches-deg[{i}]"), s))
        .collect::<Result<Vec<_>, _>>()?;
    let tau0 = match tau0.trim() {
        "0" => 0,
        "1" => 1,
        other => {
            return Err(CaseError::invalid("--tau0", format!("{other:?}: must be 0 or 1")).into())
        }
    };
    let law = SwitchingLaw::from_degrees(tau0, &switches_deg)?;
    let kind = match integrator {
        Some(s) => IntegratorKind::parse(&s, "--integrator")?,
        None => case.solver.integrator,
    };
    let a_pmin_mm_s2 = case.a_pmin_mm_s2()?;
    let scaled = Scaled::from_case(&case);
    let spsd = Spsd {
        n: case.thrust.n,
        a_pmin: scaled.units.accel_from_mm_s2(a_pmin_mm_s2),
    };
    let start = Instant::now();
    let flight = propagate::fly_with(kind, &case.solver, &scaled, spsd, &law)?;
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    if json_out {
        print_flight_json(&case, kind, a_pmin_mm_s2, &law, &flight, wall_ms);
    } else {
        print_flight_table(&case, kind, a_pmin_mm_s2, &law, &flight, wall_ms);
    }
    Ok(())
}

fn arcs_deg(law: &SwitchingLaw) -> Vec<[f64; 2]> {
    law.on_arcs()
        .iter()
        .map(|(a, b)| [a.to_degrees(), b.to_degrees()])
        .collect()
}

fn print_flight_json(
    case: &Case,
    kind: IntegratorKind,
    a_pmin_mm_s2: f64,
    law: &SwitchingLaw,
    f: &Flight,
    wall_ms: f64,
) {
    let v = json!({
        "status": "propagated",
        "command": "propagate",
        "case": case.name,
        "dynamics": case.dynamics.name(),
        "integrator": kind.name(),
        "rtol": case.solver.rtol,
        "atol": case.solver.atol,
        "n": case.thrust.n,
        "a_pmin_mm_s2": a_pmin_mm_s2,
        "tau0": law.tau0,
        "switches_deg": law.switches_rad.iter().map(|s| s.to_degrees()).collect::<Vec<_>>(),
        "on_arcs_deg": arcs_deg(law),
        "on_fraction": law.on_fraction(),
        "terminal_residual": {
            "a_over_a0_minus_1": f.terminal_residual[0],
            "e_minus_e0": f.terminal_residual[1],
            "omega_minus_omega_sun_t_deg": f.terminal_residual[2],
        },
        "residual_norm": f.residual_norm,
        "max_abs_omega_minus_delta_deg": f.max_abs_omega_minus_delta_deg,
        "max_abs_omega_minus_delta_at_nu_deg": f.max_at_nu_deg,
        "t_f_days": f.t_f_days,
        "final_state": {
            "a_km": f.x_f[0] * case.orbit.a0_km,
            "e": f.x_f[1],
            "omega_deg": f.x_f[2].to_degrees(),
            "t_days": f.t_f_days,
        },
        "stats": {
            "rhs_evals": f.stats.rhs_evals,
            "accepted_steps": f.stats.accepted_steps,
            "rejected_steps": f.stats.rejected_steps,
            "events_located": f.stats.events_located,
            "restarts": f.stats.restarts,
            "max_order_used": f.stats.max_order_used,
            "iterations": 0,
            "wall_ms": wall_ms,
        },
    });
    println!("{v}");
}

fn print_flight_table(
    case: &Case,
    kind: IntegratorKind,
    a_pmin_mm_s2: f64,
    law: &SwitchingLaw,
    f: &Flight,
    wall_ms: f64,
) {
    println!(
        "smartdust propagate — {} (one revolution, no optimisation)",
        case.name
    );
    println!(
        "  model        : {} dynamics, integrator {}, rtol {:e}, atol {:e}",
        case.dynamics.name(),
        kind.name(),
        case.solver.rtol,
        case.solver.atol
    );
    println!(
        "  smart dust   : n = {}, a_pmin = {} mm/s², ECS {} at ν = 0",
        case.thrust.n,
        a_pmin_mm_s2,
        if law.tau0 == 1 { "on" } else { "off" }
    );
    let arcs: Vec<String> = arcs_deg(law)
        .iter()
        .map(|[a, b]| format!("[{a:.4}, {b:.4})"))
        .collect();
    println!(
        "  on-arcs (deg): {}   on-fraction {:.6}",
        if arcs.is_empty() {
            "none".to_string()
        } else {
            arcs.join(" ∪ ")
        },
        law.on_fraction()
    );
    println!("  terminal residuals (eq 14):");
    println!("    a/a0 − 1          = {:+.6e}", f.terminal_residual[0]);
    println!("    e − e0            = {:+.6e}", f.terminal_residual[1]);
    println!(
        "    ω − Ω⊕ t_f        = {:+.6e} deg",
        f.terminal_residual[2]
    );
    println!("    norm (ω in rad)   = {:.6e}", f.residual_norm);
    println!(
        "  max |ω − δ|  : {:.6} deg at ν = {:.4} deg",
        f.max_abs_omega_minus_delta_deg, f.max_at_nu_deg
    );
    println!("  t_f          : {:.9} days", f.t_f_days);
    println!(
        "  work         : {} rhs evaluations, {} accepted / {} rejected steps, {} restarts, max order {}, {:.2} ms",
        f.stats.rhs_evals,
        f.stats.accepted_steps,
        f.stats.rejected_steps,
        f.stats.restarts,
        f.stats.max_order_used,
        wall_ms
    );
}

fn cmd_solve(path: PathBuf, integrator: Option<String>, json_out: bool) -> Result<(), Failure> {
    let mut case = Case::from_path(&path)?;
    if let Some(s) = integrator {
        case.solver.integrator = IntegratorKind::parse(&s, "--integrator")?;
    }
    let opts = SolveOptions::from_settings(&case.solver);
    let sol = shoot::solve_with(&case, &opts)?;
    if json_out {
        println!("{}", solution_json(&case, &opts, &sol));
    } else {
        print_solution_table(&case, &opts, &sol);
    }
    match &sol.status {
        Status::Converged => Ok(()),
        Status::NotConverged(why) => Err(Failure {
            code: 3,
            message: format!("solve did not converge: {why}"),
        }),
    }
}

fn solution_json(case: &Case, opts: &SolveOptions, sol: &Solution) -> serde_json::Value {
    let law = sol.law.law();
    json!({
        "status": sol.status.label(),
        "command": "solve",
        "case": case.name,
        "problem": sol.problem.name(),
        "dynamics": sol.dynamics.name(),
        "integrator": opts.integrator.name(),
        "rtol": opts.ode.rtol,
        "atol": opts.ode.atol,
        "tol_residual": opts.tol_residual,
        "n": sol.n,
        "a_pmin_mm_s2": sol.a_pmin_mm_s2,
        "admissible_interval_mm_s2": sol.admissible_mm_s2,
        "tau0": law.tau0,
        "switches_deg": law.switches_rad.iter().map(|s| s.to_degrees()).collect::<Vec<_>>(),
        "on_arcs_deg": arcs_deg(&law),
        "on_fraction": law.on_fraction(),
        "J": sol.j,
        "residual": sol.residual,
        "residual_norm": sol.residual_norm,
        "terminal_residual": {
            "a_over_a0_minus_1": sol.flight.terminal_residual[0],
            "e_minus_e0": sol.flight.terminal_residual[1],
            "omega_minus_omega_sun_t_deg": sol.flight.terminal_residual[2],
        },
        "max_abs_omega_minus_delta_deg": sol.flight.max_abs_omega_minus_delta_deg,
        "t_f_days": sol.flight.t_f_days,
        "lambda0": sol.lambda0,
        "jacobian_rank": sol.jacobian_rank,
        "jacobian_size": sol.jacobian_size,
        "singular_values": sol.singular_values,
        "stats": {
            "rhs_evals": sol.stats.rhs_evals,
            "integrations": sol.stats.integrations,
            "iterations": sol.stats.iterations,
            "linear_newton_iterations": sol.stats.linear_newton_iterations,
            "accepted_steps": sol.stats.accepted_steps,
            "rejected_steps": sol.stats.rejected_steps,
            "events_located": sol.stats.events_located,
            "restarts": sol.stats.restarts,
            "wall_ms": sol.stats.wall_ms,
        },
    })
}

fn print_solution_table(case: &Case, opts: &SolveOptions, sol: &Solution) {
    let law = sol.law.law();
    println!("smartdust solve — {} ({})", case.name, sol.problem.name());
    println!("  status       : {}", sol.status.label());
    println!(
        "  model        : {} dynamics, integrator {}, rtol {:e}, atol {:e}, residual tolerance {:e}",
        sol.dynamics.name(),
        opts.integrator.name(),
        opts.ode.rtol,
        opts.ode.atol,
        opts.tol_residual
    );
    if let Some([lo, hi]) = sol.admissible_mm_s2 {
        println!(
            "  admissible   : a_pmin ∈ [a*/n, a*] = [{lo:.6}, {hi:.6}] mm/s² (eq 23, n = {})",
            sol.n
        );
    }
    println!("  a_pmin       : {:.9} mm/s²", sol.a_pmin_mm_s2);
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
