//! 000 §4.3 on one ACS3 orbit: POINT (000's grid, ΔΛ = 1°, ΔR = 1.21, R ∈ [1/4, 55])
//! against the exact full-dynamics optimum — the angle between their normals along the
//! orbit and the relative error of Δa after one orbit (000 prints 0.1742° RMS and
//! ε_Δa,rel = 2.7537e-5 for its own grid search as reference).
//!
//! Run with `--nocapture` for the figures.

use smartdust::engine::system::Snapshot;
use smartdust::fly::build::build;
use smartdust::fly::{fly, FlyCase};

const CASE: &str = "cases/acs3_raise_nrlmsise00.toml";
/// One orbit of 000 eq 32: 2π √(a³/μ) = 5945.2 s.
const ORBIT_DAYS: f64 = 0.068_810_5;

fn variant(optimum: &str, averaged: bool, sample_minutes: f64) -> FlyCase {
    let text = std::fs::read_to_string(CASE).unwrap();
    let text = text
        .replace("optimum = \"point\"", &format!("optimum = \"{optimum}\""))
        .replace(
            "[run]\n",
            &format!("[run]\nsample_minutes = {sample_minutes}\n"),
        )
        .replace(
            "orbit_averaged_density = true",
            &format!("orbit_averaged_density = {averaged}"),
        );
    let text = if averaged {
        text
    } else {
        text.replace("segments_per_orbit = 25\n", "")
            .replace("nodes_per_segment = 4\n", "")
    };
    FlyCase::from_toml_str(&text, CASE).unwrap()
}

fn count(c: &[(&str, u64)], k: &str) -> u64 {
    c.iter().find(|e| e.0 == k).map_or(0, |e| e.1)
}

#[test]
fn regress_point_against_the_exact_optimum_on_one_acs3_orbit() {
    // Δa after one orbit, as flown (orbit-averaged NRLMSISE-00, SpO 25, NpS 4).
    let exact = fly(&variant("exact", true, 60.0), Some(ORBIT_DAYS), &mut |_| {
        true
    })
    .unwrap();
    let point = fly(&variant("point", true, 60.0), Some(ORBIT_DAYS), &mut |_| {
        true
    })
    .unwrap();
    let da_exact = exact.last.a_km - exact.initial.a_km;
    let da_point = point.last.a_km - point.initial.a_km;
    let rel = ((da_point - da_exact) / da_exact).abs();
    assert_eq!(count(&point.law_counts, "point_fallbacks"), 0);
    assert!(count(&point.law_counts, "point_lookups") > 100);
    assert_eq!(count(&exact.law_counts, "point_lookups"), 0);

    // The normals at 1-s-spaced states of the POINT flight, both laws given the same
    // state and the instantaneous NRLMSISE-00 density there (the averaged density is the
    // integrator's per-segment state, not a function of the position).
    let states = fly(
        &variant("point", false, 1.0 / 60.0),
        Some(ORBIT_DAYS),
        &mut |_| true,
    )
    .unwrap();
    let e_sys = build(&variant("exact", false, 1.0), ORBIT_DAYS)
        .unwrap()
        .system;
    let p_sys = build(&variant("point", false, 1.0), ORBIT_DAYS)
        .unwrap()
        .system;
    let mut sq = 0.0;
    let mut worst: f64 = 0.0;
    let n = states.result.samples.len();
    for s in &states.result.samples {
        let snap = Snapshot {
            t_s: s.t_s,
            r_km: s.r_km,
            v_km_s: s.v_km_s,
            mass_kg: None,
        };
        let a = e_sys.environment(&snap).normal;
        let b = p_sys.environment(&snap).normal;
        let c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).clamp(-1.0, 1.0);
        let ang = c.acos().to_degrees();
        sq += ang * ang;
        worst = worst.max(ang);
    }
    let rms = (sq / n as f64).sqrt();
    let pc = p_sys.attitude.counts();
    println!(
        "one ACS3 orbit ({CASE}): Δa exact {da_exact:.6} km ({} rhs), POINT {da_point:.6} km ({} rhs), ε_Δa,rel {rel:.4e} (000: 2.7537e-5)",
        exact.result.stats.rhs_evals, point.result.stats.rhs_evals
    );
    println!(
        "normals at {n} states 1 s apart: RMS {rms:.4}°, worst {worst:.4}° (000: 0.1742° RMS); POINT lookups {}, outside the table {}",
        count(&pc, "point_lookups"),
        count(&pc, "point_fallbacks")
    );
    assert!(n > 5000, "{n} samples");
    assert!(da_exact > 0.0 && da_point > 0.0);
    assert!(
        da_point <= da_exact * (1.0 + 1e-5),
        "POINT beat the exact optimum"
    );
    assert!(rel < 2e-3, "ε_Δa,rel {rel}");
    assert!(rms < 1.0 && rms > 1e-4, "RMS {rms}°");
}
