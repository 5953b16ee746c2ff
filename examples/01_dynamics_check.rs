//! Which ν-form of the Gauss equations is the faithful one?
//!
//! Flies one switching law (SPSD₁'s printed law, eq 27 of seed 002) through the paper's
//! printed equations (1)–(4), the exact ν-form, and an independent planar Cartesian
//! two-body propagation with the same Sun-pointing thrust, and prints the final osculating
//! elements of each and their differences from the Cartesian truth.
//!
//! Run: `cargo run --release --example 01_dynamics_check`

use smartdust::case::{Case, SolverSettings};
use smartdust::model::Dynamics;
use smartdust::ode::{Adams, Options};
use smartdust::propagate::{fly, fly_cartesian, Scaled, SwitchingLaw};
use smartdust::thrust::Spsd;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let case = Case::from_path(std::path::Path::new("cases/spsd1.toml"))?;
    let law = SwitchingLaw::from_degrees(0, &[119.6, 151.6, 208.4, 240.4])?;
    let opts = Options::with_tol(SolverSettings::default().rtol);
    let mut scaled = Scaled::from_case(&case);
    let spsd = Spsd {
        n: case.thrust.n,
        a_pmin: scaled.units.accel_from_mm_s2(case.a_pmin_mm_s2()?),
    };
    let cart = fly_cartesian(&mut Adams::new(opts.clone())?, &scaled, spsd, &law)?;
    println!("SPSD1, law (27), one revolution; final osculating elements at ν = 2π");
    println!(
        "{:>10} {:>22} {:>22} {:>22} {:>22}",
        "model", "a/a0", "e", "omega [deg]", "t_f [days]"
    );
    let days = |t: f64| scaled.units.time_to_days(t, scaled.day_s);
    println!(
        "{:>10} {:>22.15} {:>22.15} {:>22.15} {:>22.15}",
        "cartesian",
        cart.x_f[0],
        cart.x_f[1],
        cart.x_f[2].to_degrees(),
        days(cart.x_f[3])
    );
    for d in [Dynamics::Paper, Dynamics::Exact] {
        scaled.dynamics = d;
        let f = fly(&mut Adams::new(opts.clone())?, &scaled, spsd, &law)?;
        println!(
            "{:>10} {:>22.15} {:>22.15} {:>22.15} {:>22.15}",
            d.name(),
            f.x_f[0],
            f.x_f[1],
            f.x_f[2].to_degrees(),
            days(f.x_f[3])
        );
        println!(
            "{:>10} {:>22.3e} {:>22.3e} {:>22.3e} {:>22.3e}",
            "  − cart",
            f.x_f[0] - cart.x_f[0],
            f.x_f[1] - cart.x_f[1],
            (f.x_f[2] - cart.x_f[2]).to_degrees(),
            days(f.x_f[3] - cart.x_f[3])
        );
    }
    Ok(())
}
