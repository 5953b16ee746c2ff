//! The GeoSail sail cases on the smart-dust model (seed 002 Section 3.3, Fig. 14).

use smartdust::case::{Case, ThrustKind};
use smartdust::propagate::Scaled;
use smartdust::report::solve::SteeredSolveReport;
use smartdust::shoot::steered::solve_min_ac;
use smartdust::shoot::{solve, JacobianKind, SolveOptions, Status};
use smartdust::thrust::{PanelSail, ThrustModel};

fn case(name: &str) -> Case {
    Case::from_path(std::path::Path::new(&format!("cases/{name}.toml"))).unwrap()
}

fn a_star_mm_s2() -> f64 {
    let s = solve(&case("nominal_max_a_pmin")).unwrap();
    assert_eq!(s.status, Status::Converged);
    s.a_pmin_mm_s2
}

#[test]
fn regress_sun_pointing_sail_min_a_c_is_a_star() {
    let c = case("geosail_sun_pointing");
    let s = solve(&c).unwrap();
    assert_eq!(s.status, Status::Converged);
    assert!(s.residual_norm <= 1e-10);
    let ac = s.a_pmin_mm_s2 / c.model.a_pmin_per_a_c();
    let a = a_star_mm_s2();
    assert!((ac - a).abs() < 1e-9 * a, "{ac} vs a* = {a}");
}

#[test]
fn analytic_panel_sail_optics_and_min_a_c() {
    let c = case("geosail_panel_min_a_c");
    let ThrustKind::PanelSail(p) = c.model else {
        panic!("not a panel sail")
    };
    // (1 + ρ) pressure law: n = [0.7·1.9 + 0.3·1.9] / [0.7·1.9 + 0.3·1.1].
    assert!((p.n() - 1.9 / 1.66).abs() < 1e-15);
    assert!((p.factor_off() - 0.83).abs() < 1e-15);
    let s = solve(&c).unwrap();
    assert_eq!(s.status, Status::Converged);
    // All panels on (τ ≡ 1): a_c = a*/(n · factor_off).
    assert!(s.law.switches_rad.is_empty() && s.law.tau0 == 1);
    let ac = s.a_pmin_mm_s2 / p.factor_off();
    let want = a_star_mm_s2() / (p.n() * p.factor_off());
    assert!((ac - want).abs() < 1e-9 * want, "{ac} vs {want}");
    // The trait's components: ECS on gives n times the off thrust.
    let sail = PanelSail { a_c: 1.0, ..p };
    let (r0, t0) = sail.components(0.4, 0.01, 0.2, 0.0113, 0.0);
    let (r1, t1) = sail.components(0.4, 0.01, 0.2, 0.0113, 1.0);
    assert!((r1.hypot(t1) / r0.hypot(t0) - p.n()).abs() < 1e-12);
}

#[test]
fn regress_panel_sail_min_on_time_converges_with_two_arcs() {
    let s = solve(&case("geosail_panel")).unwrap();
    assert_eq!(s.status, Status::Converged);
    assert_eq!(s.law.switches_rad.len(), 4, "{:?}", s.law);
}

#[test]
fn regress_steered_sail_needs_less_than_sun_pointing() {
    let c = case("geosail_steered");
    let s = solve_min_ac(
        &Scaled::from_case(&c),
        &SolveOptions::from_settings(&c.solver),
        37,
    )
    .unwrap();
    assert_eq!(s.status, Status::Converged, "{:?}", s.status);
    assert!(s.residual_norm <= 1e-10);
    assert!(s.a_c_mm_s2 < s.a_c_sun_pointing_mm_s2);
    let ratio = s.a_c_mm_s2 / s.a_c_sun_pointing_mm_s2;
    assert!(ratio > 0.9 && ratio < 0.999, "{ratio}");
    assert!((s.a_c_sun_pointing_mm_s2 - a_star_mm_s2()).abs() < 1e-9);
    // α(ν) is antisymmetric about apogee (found, not imposed).
    let n = s.samples.len();
    for k in 0..n {
        let (a, b) = (s.samples[k].alpha_deg, s.samples[n - 1 - k].alpha_deg);
        assert!(
            (a + b).abs() < 1e-5,
            "α({}) = {a}, α({}) = {b}",
            s.samples[k].nu_deg,
            s.samples[n - 1 - k].nu_deg
        );
    }
    assert_eq!(s.jacobian_rank, 5);
    // `solve --json` says which Jacobian was used and how the answer was obtained, as the
    // SPSD problems' JSON does: the default forward differences, then the exact one.
    let opts = SolveOptions::from_settings(&c.solver);
    let v = serde_json::to_value(SteeredSolveReport::new(&c, &opts, &s)).unwrap();
    assert_eq!(v["jacobian"], "forward", "{v}");
    let method = v["method"].as_str().unwrap();
    assert!(method.contains("forward-difference Jacobian"), "{method}");
    let exact_opts = SolveOptions {
        steered_jacobian: JacobianKind::Variational,
        ..opts
    };
    let exact = solve_min_ac(&Scaled::from_case(&c), &exact_opts, 37).unwrap();
    let v = serde_json::to_value(SteeredSolveReport::new(&c, &exact_opts, &exact)).unwrap();
    assert_eq!(v["jacobian"], "variational", "{v}");
    assert!(v["method"].as_str().unwrap().contains("exact"), "{v}");
    assert!((exact.a_c_mm_s2 - s.a_c_mm_s2).abs() < 1e-9);
}

#[test]
fn regress_sail_cases_refuse_foreign_problems() {
    let text = std::fs::read_to_string("cases/geosail_steered.toml").unwrap();
    let bad = text.replace("kind = \"min_a_c\"", "kind = \"min_on_time\"");
    let e = Case::from_toml_str(&bad, "t").unwrap_err().to_string();
    assert!(e.contains("problem.kind") && e.contains("min_a_c"), "{e}");
    let bad = text.replace(
        "model = \"steered_sail\"",
        "model = \"steered_sail\"\nn = 1.5",
    );
    let e = Case::from_toml_str(&bad, "t").unwrap_err().to_string();
    assert!(e.contains("thrust.n"), "{e}");
    let panel = std::fs::read_to_string("cases/geosail_panel.toml").unwrap();
    let bad = panel.replace("rho_panel_off = 0.1", "rho_panel_off = 0.95");
    let e = Case::from_toml_str(&bad, "t").unwrap_err().to_string();
    assert!(
        e.contains("thrust.rho_panel_on") && e.contains("rho_panel_off"),
        "{e}"
    );
}
