//! Case-file loading and validation: every bad input names its field and bound.

use smartdust::case::{Case, ProblemKind};
use smartdust::error::CaseError;
use smartdust::model::Dynamics;

const GOOD: &str = r#"
name = "t"
[orbit]
rp_re = 11.0
ra_re = 23.0
[thrust]
model = "spsd"
n = 1.8
a_pmin_mm_s2 = 0.0794
[problem]
kind = "min_on_time"
[model]
dynamics = "exact"
"#;

fn err(text: &str) -> String {
    match Case::from_toml_str(text, "test.toml") {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn regress_nominal_orbit_from_rp_ra() {
    let c = Case::from_toml_str(GOOD, "t").unwrap();
    assert!((c.orbit.a0_km - 17.0 * 6378.137).abs() < 1e-9);
    assert!((c.orbit.e0 - 12.0 / 34.0).abs() < 1e-15);
    assert_eq!(c.problem, ProblemKind::MinOnTime);
    assert_eq!(c.dynamics, Dynamics::Exact);
}

#[test]
fn regress_the_three_orbit_pairs_agree() {
    let a = GOOD.replace(
        "rp_re = 11.0\nra_re = 23.0",
        "a0_re = 17.0\ne0 = 0.35294117647058826",
    );
    let b = GOOD.replace(
        "rp_re = 11.0\nra_re = 23.0",
        "a0_km = 108428.329\ne0 = 0.35294117647058826",
    );
    let c0 = Case::from_toml_str(GOOD, "t").unwrap();
    let ca = Case::from_toml_str(&a, "t").unwrap();
    let cb = Case::from_toml_str(&b, "t").unwrap();
    assert!((c0.orbit.a0_km - ca.orbit.a0_km).abs() < 1e-9);
    assert!((c0.orbit.a0_km - cb.orbit.a0_km).abs() < 1e-3);
    assert!((c0.orbit.e0 - cb.orbit.e0).abs() < 1e-15);
}

#[test]
fn regress_every_shipped_case_loads() {
    for entry in std::fs::read_dir("cases").unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            Case::from_path(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        }
    }
}

#[test]
fn regress_bad_values_name_field_and_bound() {
    let cases = [
        ("n = 1.8", "n = 2.5", "thrust.n", "[1, 2]"),
        ("n = 1.8", "n = nan", "thrust.n", "finite"),
        (
            "a_pmin_mm_s2 = 0.0794",
            "a_pmin_mm_s2 = -1.0",
            "thrust.a_pmin_mm_s2",
            "> 0",
        ),
        (
            "a_pmin_mm_s2 = 0.0794",
            "a_pmin_mm_s2 = 0.0",
            "thrust.a_pmin_mm_s2",
            "> 0",
        ),
        ("ra_re = 23.0", "ra_re = 10.0", "orbit.ra_re", "orbit.rp_re"),
        (
            "kind = \"min_on_time\"",
            "kind = \"fastest\"",
            "problem.kind",
            "min_a_pmin",
        ),
        (
            "dynamics = \"exact\"",
            "dynamics = \"exactish\"",
            "model.dynamics",
            "paper or exact",
        ),
        (
            "model = \"spsd\"",
            "model = \"ion\"",
            "thrust.model",
            "spsd",
        ),
    ];
    for (from, to, field, bound) in cases {
        let text = GOOD.replace(from, to);
        let m = err(&text);
        assert!(m.contains(field) && m.contains(bound), "{to}: {m}");
        assert!(!m.contains('\n'), "one line: {m}");
    }
}

#[test]
fn regress_eccentricity_bounds() {
    for e0 in ["0.0", "1.0", "1.5", "-0.2"] {
        let text = GOOD.replace(
            "rp_re = 11.0\nra_re = 23.0",
            &format!("a0_re = 17.0\ne0 = {e0}"),
        );
        let m = err(&text);
        assert!(m.contains("orbit.e0") && m.contains("(0, 1)"), "{m}");
    }
}

#[test]
fn regress_unknown_key_and_two_orbit_pairs_are_errors() {
    let m = err(&GOOD.replace("n = 1.8", "n = 1.8\ncolour = 3"));
    assert!(m.contains("colour") && m.contains("line"), "{m}");
    assert!(!m.contains('\n'));
    let m = err(&GOOD.replace("rp_re = 11.0", "rp_re = 11.0\na0_re = 17.0"));
    assert!(m.contains("exactly one"), "{m}");
    let m = err(&GOOD.replace("a_pmin_mm_s2 = 0.0794\n", ""));
    assert!(
        m.contains("thrust.a_pmin_mm_s2") && m.contains("min_on_time"),
        "{m}"
    );
}

#[test]
fn regress_missing_file_is_io_error() {
    match Case::from_path(std::path::Path::new("cases/does-not-exist.toml")) {
        Err(CaseError::Io { path, .. }) => assert!(path.contains("does-not-exist")),
        other => panic!("{other:?}"),
    }
}
