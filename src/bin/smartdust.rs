//! The `smartdust` command line. Each error kind maps to an exit code:
//! 0 success, 1 unexpected failure, 2 bad input (names the field and the bound),
//! 3 a solve that did not converge, 4 a numerical failure (integrator), 5 a file that
//! could not be written or merged.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use serde_json::json;

use smartdust::case::{Case, IntegratorKind, ThrustKind};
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
    /// The admissible (n, a_pmin) region from solved TPBVPs, beside eqs (39)/(41).
    #[command(allow_negative_numbers = true)]
    Region {
        /// Case file (TOML): orbit, constants, dynamics, tolerances; its SPSD is marked.
        case: PathBuf,
        #[arg(long, default_value_t = 1.0)]
        n_min: f64,
        #[arg(long, default_value_t = 2.0)]
        n_max: f64,
        /// Number of n values.
        #[arg(long, default_value_t = 51)]
        points: usize,
        /// Region figure (Fig 6); a* /n figure (Fig 5) and the on-time map are written beside it.
        #[arg(long)]
        png: Option<PathBuf>,
        /// Boundary rows as CSV (resumable: rerun to continue an interrupted sweep).
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Also solve min on-time on a grid inside S and colour S by the on-time fraction.
        #[arg(long)]
        on_time_map: bool,
        /// Grid size per axis of the on-time map.
        #[arg(long, default_value_t = 21)]
        map_points: usize,
        /// On-time map cells as CSV (resumable).
        #[arg(long)]
        map_csv: Option<PathBuf>,
        /// Evaluate only shard i of N (0 ≤ i < N); join shard CSVs with `smartdust merge`.
        #[arg(long)]
        shard: Option<String>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar on stderr.
        #[arg(long)]
        quiet: bool,
        #[arg(long)]
        json: bool,
    },
    /// G(e0) exact vs quadrature vs fit (36), eqs (39), (41) and Δt_sp (43)-(45).
    #[command(allow_negative_numbers = true)]
    Analytic {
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
        json: bool,
    },
    /// Apogee radii on which a given smart dust is admissible (eq 23), by root finding on TPBVPs.
    #[command(allow_negative_numbers = true)]
    Design {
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
        json: bool,
    },
    /// Plot a solved law: τ(ν), a/a0 and e/e0, ω and δ, ω − δ, S_W(ν) (Figs 7-9).
    Plot {
        case: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Samples over one revolution.
        #[arg(long, default_value_t = 1441)]
        samples: usize,
    },
    /// Join shard CSVs of a sweep into one, sorted by point index.
    Merge {
        /// Output CSV.
        #[arg(long)]
        out: PathBuf,
        /// Exit 0 even when indices are missing (a partial merge); by default the merged
        /// CSV is still written but the exit code is 5.
        #[arg(long)]
        allow_missing: bool,
        /// Shard CSVs.
        inputs: Vec<PathBuf>,
    },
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

impl From<smartdust::sweep::SweepError> for Failure {
    fn from(e: smartdust::sweep::SweepError) -> Self {
        Failure {
            code: 5,
            message: e.to_string(),
        }
    }
}

impl From<smartdust::plot::PlotError> for Failure {
    fn from(e: smartdust::plot::PlotError) -> Self {
        Failure {
            code: 5,
            message: e.to_string(),
        }
    }
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        let code = match e {
            Error::Case(_) => 2,
            Error::Ode(_) | Error::Shoot(_) => 4,
            Error::NotConverged(_) => 3,
            Error::Other(_) => 1,
        };
        Failure {
            code,
            message: e.to_string(),
        }
    }
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so a closed stdout (`smartdust solve ... | head`) would make
    // every println! panic; behave like any Unix tool instead and end quietly.
    #[cfg(unix)]
    // SAFETY: called first thing, before any thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) if e.use_stderr() => {
            // One line, like every other input error; `--help` has the rest.
            let text = e.render().to_string();
            let head: Vec<&str> = text
                .lines()
                .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect();
            eprintln!("{} (see smartdust --help)", head.join(" "));
            return ExitCode::from(2);
        }
        Err(e) => {
            let _ = e.print();
            return ExitCode::SUCCESS;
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
        Command::Region {
            case,
            n_min,
            n_max,
            points,
            png,
            csv,
            on_time_map,
            map_points,
            map_csv,
            shard,
            threads,
            quiet,
            json,
        } => cmd_region(RegionArgs {
            case,
            n_min,
            n_max,
            points,
            png,
            csv,
            on_time_map,
            map_points,
            map_csv,
            shard,
            threads,
            quiet,
            json,
        }),
        Command::Analytic {
            png,
            rp_re,
            ra_re,
            n,
            r_star_re,
            json,
        } => cmd_analytic(png, rp_re, ra_re, n, r_star_re, json),
        Command::Design {
            n,
            a_pmin_mm_s2,
            rp_re,
            ra_re_range,
            r_star_re,
            case,
            json,
        } => cmd_design(n, a_pmin_mm_s2, rp_re, ra_re_range, r_star_re, case, json),
        Command::Plot { case, out, samples } => cmd_plot(case, out, samples),
        Command::Merge {
            out,
            allow_missing,
            inputs,
        } => cmd_merge(out, inputs, allow_missing),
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
    if case.model == ThrustKind::SteeredSail {
        return Err(CaseError::invalid(
            "thrust.model",
            "propagate flies switching laws; a steered_sail has a cone-angle law (use solve or plot)",
        )
        .into());
    }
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
    if case.model == ThrustKind::SteeredSail {
        return solve_steered(&case, &opts, json_out);
    }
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

/// `a_c` of a sail case from its equivalent smart dust's `a_pmin`.
fn a_c_mm_s2(case: &Case, sol: &Solution) -> Option<f64> {
    match case.model {
        ThrustKind::Spsd => None,
        m => Some(sol.a_pmin_mm_s2 / m.a_pmin_per_a_c()),
    }
}

fn solution_json(case: &Case, opts: &SolveOptions, sol: &Solution) -> serde_json::Value {
    let law = sol.law.law();
    let mut v = solution_json_spsd(case, opts, sol, &law);
    v["thrust_model"] = json!(case.model.name());
    v["problem"] = json!(case.problem.name());
    if let Some(ac) = a_c_mm_s2(case, sol) {
        v["a_c_mm_s2"] = json!(ac);
        v["equivalent_spsd"] =
            json!({"n": sol.n, "a_pmin_mm_s2": sol.a_pmin_mm_s2, "problem": sol.problem.name()});
    }
    v
}

fn solution_json_spsd(
    case: &Case,
    opts: &SolveOptions,
    sol: &Solution,
    law: &SwitchingLaw,
) -> serde_json::Value {
    json!({
        "status": sol.status.label(),
        "command": "solve",
        "method": sol.method,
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
        "on_arcs_deg": arcs_deg(law),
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

struct RegionArgs {
    case: PathBuf,
    n_min: f64,
    n_max: f64,
    points: usize,
    png: Option<PathBuf>,
    csv: Option<PathBuf>,
    on_time_map: bool,
    map_points: usize,
    map_csv: Option<PathBuf>,
    shard: Option<String>,
    threads: Option<usize>,
    quiet: bool,
    json: bool,
}

fn cmd_region(a: RegionArgs) -> Result<(), Failure> {
    use smartdust::region::{self, RegionSetup};
    use smartdust::sweep::{self, Shard, SweepOptions};
    let case = Case::from_path(&a.case)?;
    let ns = region::n_grid(a.n_min, a.n_max, a.points)?;
    let cells = if a.on_time_map {
        region::on_time_grid(a.n_min, a.n_max, a.map_points)?
    } else {
        Vec::new()
    };
    let shard: Option<Shard> = match &a.shard {
        Some(s) => Some(
            s.parse()
                .map_err(|e: smartdust::sweep::SweepError| Failure {
                    code: 2,
                    message: e.to_string(),
                })?,
        ),
        None => None,
    };
    if let Some(0) = a.threads {
        return Err(CaseError::bounds("--threads", 0.0, ">= 1").into());
    }
    let start = Instant::now();
    let setup = RegionSetup::new(&case)?;
    let opts = |csv: &Option<PathBuf>| SweepOptions {
        shard,
        out_csv: csv.clone(),
        progress: !a.quiet,
        threads: a.threads,
    };
    let rows = sweep::run(&ns, &opts(&a.csv), |_, &n| {
        setup
            .boundary_row(n)
            .unwrap_or_else(|_| region::RegionRow::failed(n))
    })?;
    let map = if a.on_time_map {
        // One continuation chain per n, downward in a_pmin (see region.rs).
        sweep::run_chains(
            &cells,
            a.map_points,
            &opts(&a.map_csv),
            |_, &(n, f), prev| {
                setup
                    .on_time_cell(n, f, prev)
                    .unwrap_or_else(|_| region::OnTimeRow::failed(n, f))
            },
        )?
    } else {
        Vec::new()
    };
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let units = Scaled::from_case(&case).units;
    let a_star_mm = units.accel_to_mm_s2(setup.a_star);
    let all_converged = rows.iter().all(|(_, r)| r.min_converged && r.max_converged)
        && map.iter().all(|(_, c)| c.converged);
    if let Some(png) = &a.png {
        if shard.is_some() {
            eprintln!("note: --png skipped for a shard (plot the merged CSV's sweep unsharded)");
        } else {
            let curves = smartdust::plot::RegionCurves {
                n: rows.iter().map(|(_, r)| r.n).collect(),
                a_min_mm_s2: rows.iter().map(|(_, r)| r.a_pmin_min_mm_s2).collect(),
                a_max_mm_s2: rows.iter().map(|(_, r)| r.a_pmin_max_mm_s2).collect(),
                a_min_eq41_mm_s2: rows.iter().map(|(_, r)| r.a_pmin_min_eq41_mm_s2).collect(),
                a_max_eq39_mm_s2: rows.iter().map(|(_, r)| r.a_pmin_max_eq39_mm_s2).collect(),
                case_point: case
                    .thrust
                    .a_pmin_mm_s2
                    .map(|ap| (case.thrust.n, ap, case.name.clone())),
                title: format!(
                    "{} (a0 = {:.2} R⊕, e0 = {:.4}, {})",
                    case.name,
                    case.orbit.a0_km / case.constants.r_earth_km,
                    case.orbit.e0,
                    case.dynamics.name()
                ),
            };
            let cells_plot: Vec<smartdust::plot::OnTimeCell> = map
                .iter()
                .map(|(_, c)| smartdust::plot::OnTimeCell {
                    n: c.n,
                    a_pmin_mm_s2: c.a_pmin_mm_s2,
                    on_fraction: c.converged.then_some(c.on_fraction),
                    n_arcs: c.n_arcs,
                })
                .collect();
            let written = place_figures(png, "region.png", |dir| {
                smartdust::plot::region_figures(
                    &curves,
                    a.on_time_map.then_some(cells_plot.as_slice()),
                    dir,
                )
            })?;
            for w in written {
                eprintln!("wrote {}", w.display());
            }
        }
    }
    if a.json {
        let v = json!({
            "status": if all_converged { "converged" } else { "not converged: see rows" },
            "command": "region",
            "case": case.name,
            "dynamics": case.dynamics.name(),
            "rtol": case.solver.rtol,
            "atol": case.solver.atol,
            "a_star_mm_s2": a_star_mm,
            "shard": a.shard,
            "rows": rows.iter().map(|(i, r)| {
                let mut v = serde_json::to_value(r).unwrap_or_default();
                v["index"] = json!(i);
                v
            }).collect::<Vec<_>>(),
            "on_time_map": map.iter().map(|(i, r)| {
                let mut v = serde_json::to_value(r).unwrap_or_default();
                v["index"] = json!(i);
                v
            }).collect::<Vec<_>>(),
            "stats": {
                "solves": 2 * rows.len() + map.len() + 2,
                "rhs_evals": rows.iter().map(|(_, r)| r.rhs_evals).sum::<usize>()
                    + map.iter().map(|(_, r)| r.rhs_evals).sum::<usize>(),
                "wall_ms": wall_ms,
            },
        });
        println!("{v}");
    } else {
        println!(
            "smartdust region — {} ({} dynamics, rtol {:e}); a* = {:.9} mm/s² (n-independent)",
            case.name,
            case.dynamics.name(),
            case.solver.rtol,
            a_star_mm
        );
        println!(
            "{:>8} {:>16} {:>16} {:>16} {:>16} {:>10}",
            "n", "a_min [mm/s²]", "eq41 [mm/s²]", "a_max [mm/s²]", "eq39 [mm/s²]", "converged"
        );
        for (_, r) in &rows {
            println!(
                "{:>8.4} {:>16.9} {:>16.9} {:>16.9} {:>16.9} {:>10}",
                r.n,
                r.a_pmin_min_mm_s2,
                r.a_pmin_min_eq41_mm_s2,
                r.a_pmin_max_mm_s2,
                r.a_pmin_max_eq39_mm_s2,
                r.min_converged && r.max_converged
            );
        }
        if a.on_time_map {
            let ok = map.iter().filter(|(_, c)| c.converged).count();
            let arcs: std::collections::BTreeMap<usize, usize> =
                map.iter().fold(Default::default(), |mut m, (_, c)| {
                    *m.entry(c.n_arcs).or_insert(0) += 1;
                    m
                });
            let starts: std::collections::BTreeMap<&str, usize> =
                map.iter().fold(Default::default(), |mut m, (_, c)| {
                    *m.entry(c.start.as_str()).or_insert(0) += 1;
                    m
                });
            println!(
                "on-time map: {} cells, {} converged; cells by number of on-arcs: {:?}; by start: {:?}",
                map.len(),
                ok,
                arcs,
                starts
            );
        }
        println!("wall time {:.1} ms", wall_ms);
    }
    if all_converged {
        Ok(())
    } else {
        Err(Failure {
            code: 3,
            message: "some region points did not converge (see converged = false rows)".into(),
        })
    }
}

/// Writes the figures of `draw` into `target`'s directory: the one named `main` becomes
/// `target`, the others get `target`'s stem as a prefix.
fn place_figures(
    target: &std::path::Path,
    main: &str,
    draw: impl FnOnce(&std::path::Path) -> Result<Vec<PathBuf>, smartdust::plot::PlotError>,
) -> Result<Vec<PathBuf>, Failure> {
    let dir = target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map(|p| p.to_path_buf())
        .unwrap_or_else(|| PathBuf::from("."));
    std::fs::create_dir_all(&dir).map_err(|e| Failure {
        code: 5,
        message: format!("cannot create {}: {e}", dir.display()),
    })?;
    let stem = target
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "figure".into());
    let tmp = dir.join(format!(".{stem}.figures.tmp"));
    std::fs::create_dir_all(&tmp).map_err(|e| Failure {
        code: 5,
        message: format!("cannot create {}: {e}", tmp.display()),
    })?;
    let written = draw(&tmp)?;
    let mut out = Vec::new();
    for w in written {
        let name = w
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let dest = if name == main {
            target.to_path_buf()
        } else {
            dir.join(format!("{stem}_{name}"))
        };
        std::fs::rename(&w, &dest).map_err(|e| Failure {
            code: 5,
            message: format!("cannot write {}: {e}", dest.display()),
        })?;
        out.push(dest);
    }
    let _ = std::fs::remove_dir(&tmp);
    Ok(out)
}

fn cmd_analytic(
    png: Option<PathBuf>,
    rp_re: f64,
    ra_re: f64,
    n: f64,
    r_star_re: f64,
    json_out: bool,
) -> Result<(), Failure> {
    use smartdust::analytic::{self, AnalyticCase, PhysicalConstants};
    for (f, v) in [
        ("--rp-re", rp_re),
        ("--ra-re", ra_re),
        ("--r-star-re", r_star_re),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CaseError::bounds(f, v, "> 0 and finite").into());
        }
    }
    if rp_re <= 1.0 {
        return Err(CaseError::bounds("--rp-re", rp_re, "> 1 (above the Earth's surface)").into());
    }
    if ra_re <= rp_re {
        return Err(CaseError::bounds("--ra-re", ra_re, format!("> --rp-re = {rp_re}")).into());
    }
    if !(n.is_finite() && (1.0..=2.0).contains(&n)) {
        return Err(CaseError::bounds("--n", n, "in [1, 2]").into());
    }
    let case = AnalyticCase {
        rp_re,
        ra_re,
        n,
        r_star_re,
        ..AnalyticCase::default()
    };
    let rep = analytic::report(&PhysicalConstants::default(), &case).map_err(|e| Failure {
        code: 2,
        message: e.to_string(),
    })?;
    if let Some(p) = &png {
        let written = place_figures(p, "g_e0.png", |dir| {
            smartdust::plot::analytic_figures(&rep, dir)
        })?;
        for w in written {
            eprintln!("wrote {}", w.display());
        }
    }
    if json_out {
        let mut v = serde_json::to_value(&rep).unwrap_or_default();
        v["status"] = json!("computed");
        v["command"] = json!("analytic");
        println!("{v}");
    } else {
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
            if rep.g_fit_paper_claim_holds { "holds" } else { "does NOT hold" }
        );
        if let Some(e) = rep.g_fit_error_reaches_0_1_at_e0 {
            println!("                 |error| reaches 0.1 at e0 = {e:.5}");
        }
        println!(
            "  eq (39)      : a_pmin^(max) = {:.9} mm/s² (with fit: {:.9}){}",
            rep.a_pmin_max_eq39_mm_s2,
            rep.a_pmin_max_eq39_fit_mm_s2,
            // The paper's printed value is for its nominal 11 × 23 R⊕ orbit only.
            if (rep.e0 - 6.0 / 17.0).abs() < 1e-9 && (rep.a0_re - 17.0).abs() < 1e-9 {
                "; paper ≈ 0.096"
            } else {
                ""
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
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn cmd_design(
    n: f64,
    a_pmin_mm_s2: f64,
    rp_re: f64,
    ra_re_range: Option<Vec<f64>>,
    r_star_re: f64,
    case: Option<PathBuf>,
    json_out: bool,
) -> Result<(), Failure> {
    use smartdust::design::{self, DesignQuery, LUNAR_DISTANCE_RE};
    let range = match ra_re_range.as_deref() {
        None => [rp_re * 1.05, LUNAR_DISTANCE_RE],
        Some([lo, hi]) => [*lo, *hi],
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
        None => Case::from_toml_str(
            "[orbit]\nrp_re = 11.0\nra_re = 23.0\n[thrust]\nmodel = \"spsd\"\nn = 1.8\n[problem]\nkind = \"max_a_pmin\"\n",
            "built-in defaults",
        )?,
    };
    let q = DesignQuery {
        n,
        a_pmin_mm_s2,
        rp_re,
        ra_re_range: range,
        r_star_re,
    };
    design::validate(&q)?;
    let start = Instant::now();
    let d = design::design(&base, &q)?;
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    if json_out {
        let v = json!({
            "status": "computed",
            "command": "design",
            "dynamics": base.dynamics.name(),
            "n": d.n,
            "a_pmin_mm_s2": d.a_pmin_mm_s2,
            "rp_re": d.rp_re,
            "ra_re_range": d.ra_re_range,
            "r_star_re": d.r_star_re,
            "ra_re_min": d.lower.ra_re,
            "ra_re_min_reason": d.lower.reason,
            "ra_re_max": d.upper.ra_re,
            "ra_re_max_reason": d.upper.reason,
            "delta_t_sp_days_at_min": d.lower.delta_t_sp_days,
            "delta_t_sp_days_at_max": d.upper.delta_t_sp_days,
            "a_star_mm_s2_at_min": d.lower.a_star_mm_s2,
            "a_star_mm_s2_at_max": d.upper.a_star_mm_s2,
            "scan_ra_re_a_star_mm_s2": d.scan,
            "stats": {"solves": d.lower.solves + d.upper.solves - d.scan.len(), "wall_ms": wall_ms},
        });
        println!("{v}");
    } else {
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
    }
    Ok(())
}

fn cmd_plot(path: PathBuf, out: PathBuf, samples: usize) -> Result<(), Failure> {
    let case = Case::from_path(&path)?;
    if samples < 2 {
        return Err(CaseError::bounds("--samples", samples as f64, ">= 2").into());
    }
    let opts = SolveOptions::from_settings(&case.solver);
    if case.model == ThrustKind::SteeredSail {
        let s = shoot::steered::solve_min_ac(&Scaled::from_case(&case), &opts, samples)?;
        if let Status::NotConverged(why) = &s.status {
            return Err(Failure {
                code: 3,
                message: format!("solve did not converge, nothing plotted: {why}"),
            });
        }
        std::fs::create_dir_all(&out).map_err(|e| Failure {
            code: 5,
            message: format!("cannot create {}: {e}", out.display()),
        })?;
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
        return Err(Failure {
            code: 3,
            message: format!("solve did not converge, nothing plotted: {why}"),
        });
    }
    let pts = shoot::sample(&case, &sol, samples)?;
    let law = sol.law.law();
    let rule = match sol.problem {
        smartdust::case::ProblemKind::MinOnTime => "τ = 1 where S_W > 1 (eq 26)",
        smartdust::case::ProblemKind::MinAPmin | smartdust::case::ProblemKind::MinAC => {
            "τ = 1 where S_W > 0 (eq 19)"
        }
        smartdust::case::ProblemKind::MaxAPmin => "τ = 1 where S_W < 0 (eq 22)",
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
    std::fs::create_dir_all(&out).map_err(|e| Failure {
        code: 5,
        message: format!("cannot create {}: {e}", out.display()),
    })?;
    for w in smartdust::plot::trajectory_figures(&t, &out)? {
        println!("wrote {}", w.display());
    }
    Ok(())
}

fn cmd_merge(out: PathBuf, inputs: Vec<PathBuf>, allow_missing: bool) -> Result<(), Failure> {
    if inputs.is_empty() {
        return Err(CaseError::invalid("merge inputs", "give at least one shard CSV").into());
    }
    let r = smartdust::sweep::merge(&inputs, &out)?;
    println!(
        "merged {} files ({} empty) into {}: {} rows, {} duplicates, {} missing indices{}",
        r.files,
        r.empty_files,
        out.display(),
        r.rows,
        r.duplicates,
        r.missing.len(),
        if r.missing.is_empty() {
            String::new()
        } else {
            format!(" (first: {:?})", &r.missing[..r.missing.len().min(10)])
        }
    );
    if r.missing.is_empty() || allow_missing {
        Ok(())
    } else {
        Err(Failure {
            code: 5,
            message: format!(
                "merge incomplete: {} indices missing (a shard not run or not finished); {} was written; --allow-missing accepts a partial merge",
                r.missing.len(),
                out.display()
            ),
        })
    }
}

fn solve_steered(case: &Case, opts: &SolveOptions, json_out: bool) -> Result<(), Failure> {
    let scaled = Scaled::from_case(case);
    let s = shoot::steered::solve_min_ac(&scaled, opts, 73)?;
    if json_out {
        let v = json!({
            "status": s.status.label(),
            "command": "solve",
            "case": case.name,
            "thrust_model": case.model.name(),
            "problem": case.problem.name(),
            "dynamics": s.dynamics.name(),
            "integrator": opts.integrator.name(),
            "rtol": opts.ode.rtol,
            "atol": opts.ode.atol,
            "tol_residual": opts.tol_residual,
            "a_c_mm_s2": s.a_c_mm_s2,
            "a_c_sun_pointing_mm_s2": s.a_c_sun_pointing_mm_s2,
            "a_c_ratio_to_sun_pointing": s.a_c_mm_s2 / s.a_c_sun_pointing_mm_s2,
            "alpha_deg": s.samples.iter().map(|p| [p.nu_deg, p.alpha_deg]).collect::<Vec<_>>(),
            "residual": s.residual,
            "residual_norm": s.residual_norm,
            "max_abs_omega_minus_delta_deg": s.max_abs_omega_minus_delta_deg,
            "t_f_days": s.t_f_days,
            "lambda0": s.lambda0,
            "jacobian_rank": s.jacobian_rank,
            "singular_values": s.singular_values,
            "stats": {
                "rhs_evals": s.stats.rhs_evals,
                "integrations": s.stats.integrations,
                "iterations": s.stats.iterations,
                "linear_newton_iterations": s.stats.linear_newton_iterations,
                "wall_ms": s.stats.wall_ms,
            },
        });
        println!("{v}");
    } else {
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
    match &s.status {
        Status::Converged => Ok(()),
        Status::NotConverged(why) => Err(Failure {
            code: 3,
            message: format!("solve did not converge: {why}"),
        }),
    }
}
