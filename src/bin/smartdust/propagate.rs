//! `smartdust propagate`: fly a given switching law for one revolution.

use std::path::PathBuf;
use std::time::Instant;

use smartdust::case::{Case, IntegratorKind};
use smartdust::error::CaseError;
use smartdust::propagate::{self, Flight, SwitchingLaw};
use smartdust::report::arcs_deg;
use smartdust::report::propagate::PropagateReport;

use crate::common::{parse_f64, print_json, Failure};

#[derive(clap::Args)]
pub struct Args {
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
    pub json: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let case = Case::from_path(&a.case)?;
    // Refused before the law is parsed, as before fly_case existed.
    propagate::flies_switching_laws(&case)?;
    // `--switches-deg ""` is the law without switches; an empty value among others
    // (`119.6,,151.6`) is a typo, not a value to drop.
    let given: &[String] = match a.switches_deg.as_slice() {
        [only] if only.trim().is_empty() => &[],
        all => all,
    };
    let switches_deg = given
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let field = format!("--switches-deg[{i}]");
            if s.trim().is_empty() {
                Err(CaseError::invalid(
                    field,
                    "empty value (two commas in a row?)",
                ))
            } else {
                parse_f64(&field, s)
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let tau0 = match a.tau0.trim() {
        "0" => 0,
        "1" => 1,
        other => {
            return Err(CaseError::invalid("--tau0", format!("{other:?}: must be 0 or 1")).into())
        }
    };
    let law = SwitchingLaw::from_degrees(tau0, &switches_deg)?;
    let kind = match a.integrator {
        Some(s) => IntegratorKind::parse(&s, "--integrator")?,
        None => case.solver.integrator,
    };
    let start = Instant::now();
    let (a_pmin_mm_s2, flight) = propagate::fly_case(&case, &law, kind)?;
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    if a.json {
        print_json(&PropagateReport::new(
            &case,
            kind,
            a_pmin_mm_s2,
            &law,
            &flight,
            wall_ms,
        ))
    } else {
        print_table(&case, kind, a_pmin_mm_s2, &law, &flight, wall_ms);
        Ok(())
    }
}

fn print_table(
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
