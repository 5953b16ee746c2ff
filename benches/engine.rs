//! One year of GEO through the engine (issue 9 item 8): J2 + Sun + Moon + ideal sail
//! (A/m = 1 m²/kg, (AU/r)², Sun-pointing) + conical shadow, rtol 1e-10, from
//! 2018-01-01, built from a case exactly as `smartdust fly` builds it (Chebyshev-tabulated
//! Meeus Sun and Moon). Adams against DOP853, Cartesian against MEOE (time and L). Prints
//! RHS evaluations, steps, eclipses and the median wall time of 3 runs, one thread.
//!
//! Run: `cargo bench --bench engine`

use smartdust::fly::{fly, FlyCase};

const CASE: &str = r#"
name = "GEO year"
epoch = "2018-01-01T00:00:00Z"
[orbit]
a_km = 42164.1696
i_deg = 0.0
[forces]
gravity = "j2"
third_bodies = ["sun", "moon"]
[sail]
model = "ideal_flat"
area_to_mass_m2_kg = 1.0
distance_scaling = true
[shadow]
model = "conical"
[run]
days = 365.25
rtol = 1e-10
state_form = "FORM"
integrator = "INTEGRATOR"
"#;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    println!(
        "{:<8} {:<15} {:>10} {:>9} {:>9} {:>9} {:>12}",
        "method", "state form", "rhs evals", "steps", "rejected", "eclipses", "median s"
    );
    for integrator in ["adams", "dop853"] {
        for form in ["cartesian", "meoe_time", "meoe_longitude"] {
            let text = CASE.replace("FORM", form).replace("INTEGRATOR", integrator);
            let case = match FlyCase::from_toml_str(&text, "bench") {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("bench case: {e}");
                    std::process::exit(2);
                }
            };
            let mut times = Vec::new();
            let mut last = None;
            for _ in 0..3 {
                match fly(&case, None, &mut |_| true) {
                    Ok(f) => {
                        times.push(f.result.wall_ms / 1e3);
                        last = Some(f);
                    }
                    Err(e) => {
                        eprintln!("{integrator} {form}: {e}");
                        std::process::exit(4);
                    }
                }
            }
            if let Some(f) = last {
                let s = f.result.stats;
                println!(
                    "{:<8} {:<15} {:>10} {:>9} {:>9} {:>9} {:>12.3}",
                    integrator,
                    form,
                    s.rhs_evals,
                    f.result.steps,
                    s.rejected_steps,
                    f.result.eclipses.len(),
                    median(times)
                );
            }
        }
    }
}
