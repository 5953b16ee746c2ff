//! Solver benchmark (issue 12 item 5): SPSD₁ `min_on_time` and three more cases from the
//! cold start, release build, one thread. For each case and each path — the Adams
//! integrator or DOP853, the exact (variational) Jacobian or forward differences — it
//! reports the median wall time per solve and the work: RHS evaluations in units of one
//! single-revolution propagation of the state equations along the solved law (same
//! integrator, same tolerance), of which how many were evaluations of the 9 × (1 + m)
//! variational system (each costs more than a plain one: see the callgrind figures in
//! the README).
//!
//! `adams/ramp` is the Adams path with the restart after a switch climbing from order 1
//! ([`Restart::Ramp`], the behaviour before the Runge–Kutta restart), in the same run.
//!
//! Run: `cargo bench --bench solver` (`SMARTDUST_BENCH_REPS=N` to change the 50 repeats).

use std::time::Instant;

use smartdust::case::{Case, IntegratorKind};
use smartdust::ode::{AnyStepper, Restart};
use smartdust::propagate::{fly, Scaled};
use smartdust::shoot::{solve_with, JacobianKind, SolveOptions, Status};
use smartdust::thrust::Spsd;

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let reps: usize = std::env::var("SMARTDUST_BENCH_REPS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(50)
        .max(1);
    println!(
        "{:>20} {:>10} {:>12} {:>9} {:>17} {:>9} {:>10} {:>6} {:>5} {:>9}",
        "case", "ode", "jacobian", "median", "IQR ms", "rhs", "of which", "props", "GN", "residual"
    );
    println!(
        "{:>20} {:>10} {:>12} {:>9} {:>17} {:>9} {:>10} {:>6} {:>5} {:>9}",
        "", "", "", "ms", "", "evals", "variat.", "", "iter", ""
    );
    for name in [
        "spsd1",
        "spsd1_exact",
        "nominal_min_a_pmin",
        "nominal_max_a_pmin",
    ] {
        let case =
            Case::from_path(std::path::Path::new(&format!("cases/{name}.toml"))).expect("case");
        for (integrator, restart) in [
            (IntegratorKind::Adams, Restart::RungeKutta),
            (IntegratorKind::Adams, Restart::Ramp),
            (IntegratorKind::Dop853, Restart::RungeKutta),
        ] {
            for jacobian in [JacobianKind::Variational, JacobianKind::Forward] {
                let mut opts = SolveOptions::from_settings(&case.solver);
                opts.integrator = integrator;
                opts.jacobian = jacobian;
                opts.ode.restart = restart;
                let mut times = Vec::with_capacity(reps);
                let mut last = None;
                for _ in 0..reps {
                    let t0 = Instant::now();
                    let s = solve_with(&case, &opts).expect("solve");
                    times.push(t0.elapsed().as_secs_f64() * 1e3);
                    assert_eq!(s.status, Status::Converged, "{name}");
                    last = Some(s);
                }
                let s = last.expect("runs");
                times.sort_by(|a, b| a.total_cmp(b));
                // One propagation of the state equations along the solved law.
                let scaled = Scaled::from_case(&case);
                let mut st =
                    AnyStepper::new(integrator == IntegratorKind::Dop853, opts.ode.clone())
                        .expect("options");
                let one = fly(
                    &mut st,
                    &scaled,
                    Spsd {
                        n: s.n,
                        a_pmin: s.a_pmin,
                    },
                    &s.law.law(),
                )
                .expect("flight");
                println!(
                    "{name:>20} {:>10} {:>12} {:>9.2} {:>8.2}–{:<8.2} {:>9} {:>10} {:>6.1} {:>5} {:>9.1e}",
                    match (integrator, restart) {
                        (IntegratorKind::Dop853, _) => "dop853".to_string(),
                        (_, Restart::RungeKutta) => "adams".to_string(),
                        (_, Restart::Ramp) => "adams/ramp".to_string(),
                    },
                    format!("{jacobian:?}").to_lowercase(),
                    quantile(&times, 0.5),
                    quantile(&times, 0.25),
                    quantile(&times, 0.75),
                    s.stats.rhs_evals,
                    s.stats.variational_rhs_evals,
                    s.stats.rhs_evals as f64 / one.stats.rhs_evals as f64,
                    s.stats.iterations,
                    s.residual_norm
                );
            }
        }
    }
}
