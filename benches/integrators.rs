//! Integrator benchmark (issue: foundation): one revolution along SPSD₁'s printed law
//! (seed 002 eq 27), Adams vs DOP853, at a sweep of tolerances. For each run: RHS
//! evaluations, median wall time per revolution, and the achieved error of the final state
//! against a 1e-14 reference run.
//!
//! Run: `cargo bench --bench integrators`

use std::time::Instant;

use smartdust::case::Case;
use smartdust::ode::{AnyStepper, Options};
use smartdust::propagate::{fly, Flight, Scaled, SwitchingLaw};
use smartdust::thrust::Spsd;

fn run(dop853: bool, tol: f64, scaled: &Scaled, spsd: Spsd, law: &SwitchingLaw) -> Flight {
    let mut st = AnyStepper::new(dop853, Options::with_tol(tol)).expect("options");
    fly(&mut st, scaled, spsd, law).expect("flight")
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn err(f: &Flight, r: &Flight) -> f64 {
    // Max over components of the final state, t relative to t_f.
    let d = [
        (f.x_f[0] - r.x_f[0]).abs(),
        (f.x_f[1] - r.x_f[1]).abs(),
        (f.x_f[2] - r.x_f[2]).abs(),
        (f.x_f[3] - r.x_f[3]).abs() / r.x_f[3],
    ];
    d.into_iter().fold(0.0, f64::max)
}

fn main() {
    let case = Case::from_path(std::path::Path::new("cases/spsd1.toml")).expect("case");
    let law = SwitchingLaw::from_degrees(0, &[119.6, 151.6, 208.4, 240.4]).expect("law");
    let scaled = Scaled::from_case(&case);
    let spsd = Spsd {
        n: case.thrust.n,
        a_pmin: scaled.units.accel_from_mm_s2(0.0794),
    };
    let ref_a = run(false, 1e-14, &scaled, spsd, &law);
    let ref_d = run(true, 1e-14, &scaled, spsd, &law);
    println!(
        "reference runs at 1e-14: Adams vs DOP853 differ by {:.2e} (max component)",
        err(&ref_a, &ref_d)
    );
    println!(
        "{:>8} {:>8} {:>10} {:>12} {:>12}",
        "method", "tol", "rhs_evals", "median_us", "error"
    );
    let reps = 200;
    for tol in [1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13] {
        for (name, dop) in [("adams", false), ("dop853", true)] {
            let mut times = Vec::with_capacity(reps);
            let mut last = None;
            for _ in 0..reps {
                let t0 = Instant::now();
                let f = run(dop, tol, &scaled, spsd, &law);
                times.push(t0.elapsed().as_secs_f64() * 1e6);
                last = Some(f);
            }
            let f = last.expect("runs");
            println!(
                "{:>8} {:>8.0e} {:>10} {:>12.1} {:>12.2e}",
                name,
                tol,
                f.stats.rhs_evals,
                median(times),
                err(&f, &ref_a)
            );
        }
    }
}
