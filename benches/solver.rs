//! Solver benchmark (issue: SPSD switching-law solver): SPSD₁ `min_on_time` from a cold
//! start, release build, one thread. Reports the median wall time per solve and the RHS
//! evaluations in units of one single-revolution propagation of the state equations along
//! the same law.
//!
//! Run: `cargo bench --bench solver`

use std::time::Instant;

use smartdust::case::Case;
use smartdust::ode::{AnyStepper, Options};
use smartdust::propagate::{fly, Scaled};
use smartdust::shoot::{solve_with, SolveOptions, Status};
use smartdust::thrust::Spsd;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    for name in [
        "spsd1",
        "spsd1_exact",
        "nominal_min_a_pmin",
        "nominal_max_a_pmin",
    ] {
        let case =
            Case::from_path(std::path::Path::new(&format!("cases/{name}.toml"))).expect("case");
        let opts = SolveOptions::from_settings(&case.solver);
        let reps = 50;
        let mut times = Vec::with_capacity(reps);
        let mut last = None;
        for _ in 0..reps {
            let t0 = Instant::now();
            let s = solve_with(&case, &opts).expect("solve");
            times.push(t0.elapsed().as_secs_f64() * 1e3);
            assert_eq!(s.status, Status::Converged);
            last = Some(s);
        }
        let s = last.expect("runs");
        // One propagation of the state equations along the solved law, same tolerance.
        let scaled = Scaled::from_case(&case);
        let mut st = AnyStepper::new(false, Options::with_tol(case.solver.rtol)).expect("options");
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
        let q25 = {
            let mut t = times.clone();
            t.sort_by(|a, b| a.total_cmp(b));
            (t[reps / 4], t[3 * reps / 4])
        };
        println!(
            "{name:>20}: median {:.2} ms (IQR {:.2}–{:.2}) per solve, {} rhs evals = {:.1} propagations ({} per propagation), {} integrations, {} GN iterations, residual {:.1e}",
            median(times),
            q25.0,
            q25.1,
            s.stats.rhs_evals,
            s.stats.rhs_evals as f64 / one.stats.rhs_evals as f64,
            one.stats.rhs_evals,
            s.stats.integrations,
            s.stats.iterations,
            s.residual_norm
        );
    }
}
