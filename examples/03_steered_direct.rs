//! How much less characteristic acceleration does an attitude-steered sail need than a
//! Sun-pointing one to keep the GeoSail apse line on the Sun–Earth line?
//!
//! Direct shooting ([`smartdust::direct`]) on the nominal 11 × 23 R⊕ orbit of seed 002:
//! the cone-angle law is a Chebyshev series of `N` terms; the table shows the minimal
//! `a_c` settling as `N` grows (each solve warm-started from the previous one), then
//! the optimal `α(ν)`.
//!
//! Run: `cargo run --release --example 03_steered_direct`

use std::time::Instant;

use smartdust::case::Case;
use smartdust::direct::{min_ac_direct, DirectOptions, DirectStart};
use smartdust::propagate::Scaled;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let case = Case::from_path(std::path::Path::new("cases/spsd1.toml"))?;
    let scaled = Scaled::from_case(&case);
    let mm = |a: f64| scaled.units.accel_to_mm_s2(a);
    let (e0, om, dynamics) = (scaled.e0, scaled.om, scaled.dynamics);
    let sun = min_ac_direct(dynamics, e0, om, 0, &DirectOptions::default())?;
    println!(
        "nominal orbit (e0 = {e0:.6}, Ω⊕ = {om:.6e} rad/T), {} dynamics",
        dynamics.name()
    );
    println!("Sun-pointing a* (α ≡ 0): {:.8} mm/s²\n", mm(sun.a_c));
    println!(
        "{:>3} {:>14} {:>12} {:>10} {:>10} {:>5} {:>6} {:>9} {:>8}",
        "N", "a_c [mm/s²]", "a_c / a*", "|ψ|", "KKT", "iter", "integ", "max|α|°", "wall ms"
    );
    let mut last = None;
    let mut warm: Option<DirectStart> = None;
    for n in [4, 8, 12, 16, 24, 32, 48] {
        let opts = DirectOptions {
            warm_start: warm.clone(),
            n_samples: 721,
            ..DirectOptions::default()
        };
        let t0 = Instant::now();
        let r = min_ac_direct(dynamics, e0, om, n, &opts)?;
        let wall = t0.elapsed().as_secs_f64() * 1e3;
        let max_alpha = r
            .alpha_nodes_deg
            .iter()
            .fold(0.0_f64, |m, &(_, a)| m.max(a.abs()));
        println!(
            "{n:>3} {:>14.9} {:>12.9} {:>10.2e} {:>10.2e} {:>5} {:>6} {:>9.3} {:>8.0}{}",
            mm(r.a_c),
            r.a_c / sun.a_c,
            r.psi_norm,
            r.kkt_norm,
            r.iterations,
            r.integrations,
            max_alpha,
            wall,
            if r.converged { "" } else { "  NOT CONVERGED" }
        );
        warm = Some(DirectStart {
            coefficients: r.coefficients.clone(),
            a_c: r.a_c,
        });
        last = Some(r);
    }
    if let Some(r) = last {
        let nodes = &r.alpha_nodes_deg;
        let (nu_max, a_max) = nodes.iter().copied().fold((0.0, 0.0_f64), |b, (nu, a)| {
            if a.abs() > b.1.abs() {
                (nu, a)
            } else {
                b
            }
        });
        // Zeros of α by linear interpolation between samples.
        let zeros: Vec<String> = nodes
            .windows(2)
            .filter(|w| w[0].1 != 0.0 && w[0].1 * w[1].1 <= 0.0)
            .map(|w| {
                let (n0, a0, n1, a1) = (w[0].0, w[0].1, w[1].0, w[1].1);
                format!("{:.1}", n0 - a0 * (n1 - n0) / (a1 - a0))
            })
            .collect();
        println!(
            "\nα(ν) of the largest basis (N = {}):",
            r.coefficients.len()
        );
        println!(
            "  max |α| = {:.3}° at ν = {:.1}° and {nu_max:.1}° (α(2π − ν) = −α(ν))",
            a_max.abs(),
            360.0 - nu_max
        );
        println!("  α = 0 at ν ≈ {} deg", zeros.join(", "));
        println!("{:>8} {:>10}", "ν [deg]", "α [deg]");
        for (nu, a) in nodes.iter().step_by(30) {
            println!("{nu:>8.1} {a:>10.4}");
        }
        let ex = min_ac_direct(
            smartdust::model::Dynamics::Exact,
            e0,
            om,
            r.coefficients.len(),
            &DirectOptions {
                warm_start: Some(DirectStart {
                    coefficients: r.coefficients.clone(),
                    a_c: r.a_c,
                }),
                ..DirectOptions::default()
            },
        )?;
        let ex_sun = min_ac_direct(
            smartdust::model::Dynamics::Exact,
            e0,
            om,
            0,
            &DirectOptions::default(),
        )?;
        println!(
            "\nexact dynamics, N = {}: a_c = {:.9} mm/s² vs a* = {:.9} (ratio {:.6}, |ψ| {:.1e}, converged {})",
            r.coefficients.len(),
            mm(ex.a_c),
            mm(ex_sun.a_c),
            ex.a_c / ex_sun.a_c,
            ex.psi_norm,
            ex.converged
        );
    }
    Ok(())
}
