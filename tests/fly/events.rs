//! Terminal events (target semi-major axis, re-entry altitude) and 000's orbit-averaged
//! density, through `fly` on cases.

use smartdust::fly::{fly, FlyCase};
use smartdust::model::vec3::norm;

fn case(text: &str) -> FlyCase {
    FlyCase::from_toml_str(text, "test").unwrap()
}

#[test]
fn analytic_target_a_event_stops_on_the_target() {
    let c = case(
        r#"
name = "raise"
epoch = "2018-03-20T16:15:00Z"
[orbit]
a_km = 42164.0
i_deg = 0.0
[sail]
model = "spsd"
a_pmin_mm_s2 = 1.0
parallel_rays = true
[run]
days = 30.0
target_a_km = 42200.0
"#,
    );
    let f = fly(&c, None, &mut |_| true).unwrap();
    assert_eq!(f.result.reason.name(), "target_a");
    assert!((f.last.a_km - 42200.0).abs() < 1e-6, "a = {}", f.last.a_km);
    assert!(f.result.last.t_s < 30.0 * 86_400.0);
}

#[test]
fn analytic_reentry_event_stops_at_the_altitude() {
    let c = case(
        r#"
name = "decay"
epoch = "2022-07-01T12:00:00Z"
[orbit]
altitude_km = 300.0
i_deg = 51.6
[forces]
drag = "constant"
density_kg_m3 = 1e-9
[sail]
area_to_mass_m2_kg = 1.0
[control]
attitude = "fixed"
cone_deg = 0.0
frame = "velocity"
[run]
days = 30.0
reentry_altitude_km = 250.0
"#,
    );
    let f = fly(&c, None, &mut |_| true).unwrap();
    assert_eq!(f.result.reason.name(), "reentry");
    let h = norm(&f.result.last.r_km) - c.constants.r_earth_km;
    assert!((h - 250.0).abs() < 1e-6, "h = {h}");
}

fn leo_exponential(averaged: bool) -> f64 {
    let avg = if averaged {
        "orbit_averaged_density = true\nsegments_per_orbit = 25\nnodes_per_segment = 4"
    } else {
        ""
    };
    let c = case(&format!(
        r#"
name = "avg"
epoch = "2022-07-01T12:00:00Z"
[orbit]
rp_km = 6778.137
ra_km = 6978.137
i_deg = 51.6
[forces]
drag = "exponential"
{avg}
[sail]
area_to_mass_m2_kg = 1.0
[control]
attitude = "fixed"
cone_deg = 0.0
frame = "velocity"
[run]
days = 1.0
"#
    ));
    let f = fly(&c, None, &mut |_| true).unwrap();
    assert_eq!(f.result.reason.name(), "duration");
    f.last.a_km - f.initial.a_km
}

#[test]
fn analytic_orbit_averaged_density_tracks_the_full_atmosphere() {
    // 000 §2.2.2.1: the density averaged over 25 segments per orbit, 4 nodes each, on an
    // eccentric orbit (300 × 600 km) where the density changes by a factor ~60 along it.
    let full = leo_exponential(false);
    let avg = leo_exponential(true);
    assert!(full < -1.0, "decay {full} km");
    let rel = (avg - full).abs() / full.abs();
    assert!(rel < 0.05, "averaged Δa {avg} vs full {full} ({rel:.3e})");
    eprintln!("Δa over 1 d: full {full:.4} km, averaged {avg:.4} km ({rel:.2e})");
}
