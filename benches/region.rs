//! Sweep benchmark (issue: region, analytic, design, plots): the 51-point admissible
//! region and the 21 × 21 on-time map of SPSD₁'s orbit (cold-first and warm-first
//! continuation), parallel over both cores, as
//! `smartdust region` runs them (pilot solves included). Medians over repeated runs.
//!
//! Each is run as this build does it (`now`) and as the build before the Runge–Kutta
//! restart and the shared cold-start sensitivities did (`before`), in the same run.
//!
//! Run: `cargo bench --bench region`

use std::time::Instant;

use smartdust::case::Case;
use smartdust::ode::Restart;
use smartdust::region::{self, RegionSetup};
use smartdust::shoot::SolveOptions;
use smartdust::sweep::{self, SweepOptions};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// This build (`now`: Runge–Kutta restart, cold-start sensitivities shared by the sweep)
/// or the behaviour before them (`before`: restart from order 1, every cold start its own).
fn setup(case: &Case, before: bool) -> RegionSetup {
    let mut o = SolveOptions::from_settings(&case.solver);
    if before {
        o.ode.restart = Restart::Ramp;
    }
    RegionSetup::with_options(case, o, !before).expect("pilot")
}

fn main() {
    let case = Case::from_path(std::path::Path::new("cases/spsd1.toml")).expect("case");
    let opts = SweepOptions::default();
    let threads = rayon::current_num_threads();
    for (cold, before) in [(false, false), (false, true), (true, false), (true, true)] {
        let mut t_region = Vec::new();
        let mut rhs = 0;
        for _ in 0..7 {
            let t0 = Instant::now();
            let mut setup = setup(&case, before);
            setup.cold = cold;
            let ns = region::n_grid(1.0, 2.0, 51).expect("grid");
            let rows =
                sweep::run(&ns, &opts, |_, &n| setup.boundary_row(n).expect("row")).expect("sweep");
            t_region.push(t0.elapsed().as_secs_f64());
            assert!(rows.iter().all(|(_, r)| r.min_converged && r.max_converged));
            rhs = rows.iter().map(|(_, r)| r.rhs_evals).sum::<usize>();
        }
        println!(
        "{} region, 51 n values (102 TPBVPs + 2 pilots, {}), {threads} threads: median {:.3} s over {} runs (min {:.3} s), {rhs} rhs evals",
        if before { "before" } else { "now   " },
        if cold { "every point from the cold start" } else { "warm-started from the pilot" },
        median(t_region.clone()),
        t_region.len(),
        t_region.iter().cloned().fold(f64::INFINITY, f64::min)
    );
    }
    // The on-time map as `region --on-time-map` sweeps it (one continuation chain per n,
    // cold start first), against the same chains with the warm start tried first.
    for (warm_first, before) in [(false, false), (false, true), (true, false)] {
        let mut t_map = Vec::new();
        let mut summary = String::new();
        for _ in 0..3 {
            let t0 = Instant::now();
            let mut setup = setup(&case, before);
            setup.warm_first = warm_first;
            let cells = region::on_time_grid(1.0, 2.0, 21).expect("grid");
            let rows = sweep::run_chains(&cells, 21, &opts, |_, &(n, f), prev| {
                setup.on_time_cell(n, f, prev).expect("cell")
            })
            .expect("sweep");
            t_map.push(t0.elapsed().as_secs_f64());
            let ok = rows.iter().filter(|(_, r)| r.converged).count();
            let one = rows.iter().filter(|(_, r)| r.n_arcs == 1).count();
            let two = rows.iter().filter(|(_, r)| r.n_arcs == 2).count();
            let rhs: usize = rows.iter().map(|(_, r)| r.rhs_evals).sum();
            let mut starts = std::collections::BTreeMap::new();
            for (_, r) in &rows {
                *starts.entry(r.start.clone()).or_insert(0) += 1;
            }
            summary = format!(
                "{ok}/{} converged, {one} one-arc and {two} two-arc cells, {rhs} rhs evals, starts {starts:?}",
                rows.len()
            );
        }
        println!(
            "{} on-time map, 21 x 21 min_on_time solves, {} first, {threads} threads: median {:.3} s over {} runs ({summary})",
            if before { "before" } else { "now   " },
            if warm_first { "continuation warm start" } else { "cold start" },
            median(t_map.clone()),
            t_map.len()
        );
    }
}
