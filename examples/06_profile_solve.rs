//! One solve path, run alone, for a profiler: the load-independent counterpart of
//! `benches/solver.rs`. Under `valgrind --tool=callgrind --toggle-collect='*solve_with*'`
//! the instruction count of the solves is the same on an idle and a loaded machine, so
//! two paths (the Adams integrator with the Runge–Kutta restart or with the order-1 ramp,
//! DOP853; exact or finite-difference Jacobian) can be compared while other jobs run.
//!
//! Run: `cargo run --release --example 06_profile_solve -- [CASE.toml] [adams|ramp|dop853]
//! [variational|forward] [REPS]` (defaults: `cases/spsd1.toml adams variational 1`).

use smartdust::case::{Case, IntegratorKind};
use smartdust::ode::Restart;
use smartdust::shoot::{solve_with, JacobianKind, SolveOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: &str| args.get(i).cloned().unwrap_or(default.to_string());
    let case = Case::from_path(std::path::Path::new(&arg(0, "cases/spsd1.toml")))?;
    let mut opts = SolveOptions::from_settings(&case.solver);
    match arg(1, "adams").as_str() {
        "adams" => opts.integrator = IntegratorKind::Adams,
        "ramp" => {
            opts.integrator = IntegratorKind::Adams;
            opts.ode.restart = Restart::Ramp;
        }
        "dop853" => opts.integrator = IntegratorKind::Dop853,
        other => return Err(format!("path: {other:?} is not adams, ramp or dop853").into()),
    }
    opts.jacobian = match arg(2, "variational").as_str() {
        "variational" => JacobianKind::Variational,
        "forward" => JacobianKind::Forward,
        other => return Err(format!("jacobian: {other:?} is not variational or forward").into()),
    };
    let reps: usize = arg(3, "1")
        .parse()
        .map_err(|_| "REPS: not a positive integer")?;
    for _ in 0..reps.max(1) {
        let s = solve_with(&case, &opts)?;
        println!(
            "{}: {} rhs evals ({} variational), {} GN iterations, residual {:.1e}, {:.2} ms",
            s.status.label(),
            s.stats.rhs_evals,
            s.stats.variational_rhs_evals,
            s.stats.iterations,
            s.residual_norm,
            s.stats.wall_ms
        );
    }
    Ok(())
}
