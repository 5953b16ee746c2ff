//! Output at requested points on the 25 non-stiff DETEST problems (Hull, Enright, Fellen &
//! Sedgwick 1972), 200 equally spaced output points on [0, 20], Adams at
//! rtol = atol = 1e-3 … 1e-11: RHS evaluations when `advance` cuts a step at every output
//! point against one `solve_dense` run read back by interpolation, the ratio, and the
//! largest error at the output points each way (against a 1e-13 run).
//!
//! Run: `cargo bench --bench detest`

#[path = "../tests/ode/detest_problems.rs"]
mod detest_problems;

use detest_problems::{all, compare, median};

fn main() {
    let tols = [1e-3, 1e-5, 1e-7, 1e-9, 1e-11];
    println!(
        "{:>4} {:>7} {:>9} {:>9} {:>6} {:>9} {:>9}",
        "prob", "tol", "evals_cut", "evals_int", "ratio", "err_cut", "err_int"
    );
    let mut all_ratios = Vec::new();
    for tol in tols {
        let mut ratios = Vec::new();
        for pb in &all() {
            let c = match compare(pb, tol, 200) {
                Ok(c) => c,
                Err(e) => {
                    println!("{:>4} {tol:>7.0e} failed: {e}", pb.name);
                    continue;
                }
            };
            println!(
                "{:>4} {tol:>7.0e} {:>9} {:>9} {:>6.2} {:>9.1e} {:>9.1e}",
                pb.name,
                c.evals_cut,
                c.evals_interp,
                c.ratio(),
                c.err_cut,
                c.err_interp
            );
            ratios.push(c.ratio());
        }
        let max = ratios.iter().copied().fold(0.0, f64::max);
        println!(
            "tol {tol:.0e}: median ratio {:.2}, max {max:.2}",
            median(&ratios)
        );
        all_ratios.extend(ratios);
    }
    let max = all_ratios.iter().copied().fold(0.0, f64::max);
    println!(
        "all {} runs: median ratio {:.2}, max {max:.2}",
        all_ratios.len(),
        median(&all_ratios)
    );
}
