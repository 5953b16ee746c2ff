//! The classical GeoSail: minimum characteristic acceleration of an attitude-steered ideal
//! sail on seed 002's nominal orbit, against the Sun-pointing sail (`a*`).
//!
//! Run: `cargo run --release --example 04_steered_sail`

use smartdust::case::Case;
use smartdust::propagate::Scaled;
use smartdust::shoot::steered::solve_min_ac;
use smartdust::shoot::SolveOptions;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let case = Case::from_path(std::path::Path::new("cases/spsd1.toml"))?;
    for dynamics in [
        smartdust::model::Dynamics::Paper,
        smartdust::model::Dynamics::Exact,
    ] {
        let mut scaled = Scaled::from_case(&case);
        scaled.dynamics = dynamics;
        let opts = SolveOptions::from_settings(&case.solver);
        let s = solve_min_ac(&scaled, &opts, 73)?;
        println!(
            "{:>6}: {}  a_c = {:.9} mm/s² (Sun-pointing a* = {:.9}, ratio {:.6}), residual {:.2e}, rank {}, {} GN iterations, {} rhs evals, {:.1} ms",
            dynamics.name(),
            s.status.label(),
            s.a_c_mm_s2,
            s.a_c_sun_pointing_mm_s2,
            s.a_c_mm_s2 / s.a_c_sun_pointing_mm_s2,
            s.residual_norm,
            s.jacobian_rank,
            s.stats.iterations,
            s.stats.rhs_evals,
            s.stats.wall_ms
        );
        for p in s.samples.iter().step_by(6) {
            print!("{:.0}:{:.1} ", p.nu_deg, p.alpha_deg);
        }
        println!();
    }
    Ok(())
}
