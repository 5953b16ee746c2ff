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
            // The 3D Earth-orbit cases of `smartdust fly` (seed00*.toml) have their own schema.
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
            if name.is_some_and(|n| n.starts_with("seed00")) {
                smartdust::fly::FlyCase::from_path(&p)
                    .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            } else {
                Case::from_path(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            }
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

#[test]
fn regress_physical_inputs_are_bounded_and_name_their_field() {
    let with_constant = |k: &str, v: &str| format!("{GOOD}[constants]\n{k} = {v}\n");
    for (text, field, bound) in [
        (
            with_constant("r_earth_km", "1e300"),
            "constants.r_earth_km",
            "1000000",
        ),
        (
            with_constant("mu_km3_s2", "1e-300"),
            "constants.mu_km3_s2",
            "[1, 1e12]",
        ),
        (with_constant("day_s", "1e-300"), "constants.day_s", "[1, "),
        (
            GOOD.replace("rp_re = 11.0\nra_re = 23.0", "a0_km = 1e300\ne0 = 0.3"),
            "orbit.a0_km",
            "1e9 km",
        ),
        (
            GOOD.replace("ra_re = 23.0", "ra_re = 1e300"),
            "orbit.ra_re",
            "10000",
        ),
        (
            GOOD.replace("a_pmin_mm_s2 = 0.0794", "a_pmin_mm_s2 = 1e300"),
            "thrust.a_pmin_mm_s2",
            "1000000",
        ),
    ] {
        let m = err(&text);
        assert!(m.contains(field) && m.contains(bound), "{field}: {m}");
        // Never the derived quantity with a meaningless value, never 300 digits.
        assert!(
            !m.contains("perigee") && !m.contains("NaN") && m.len() < 200,
            "{m}"
        );
    }
    // Inside the bounds a changed constant is used as given.
    let c = Case::from_toml_str(&with_constant("r_earth_km", "6371.0"), "t").unwrap();
    assert_eq!(c.orbit.a0_km, 17.0 * 6371.0);
}

#[test]
fn regress_missing_problem_section_is_an_error() {
    let m = err(&GOOD.replace("[problem]\nkind = \"min_on_time\"\n", ""));
    assert!(m.contains("problem.kind") && m.contains("[problem]"), "{m}");
}

#[test]
fn regress_panel_sail_without_a_c_names_a_c() {
    let text = std::fs::read_to_string("cases/geosail_panel.toml").unwrap();
    let bad: String = text
        .lines()
        .filter(|l| !l.starts_with("a_c_mm_s2"))
        .map(|l| format!("{l}\n"))
        .collect();
    let m = err(&bad);
    assert!(m.contains("thrust.a_c_mm_s2"), "{m}");
    assert!(!m.contains("a_pmin"), "{m}");
}

#[test]
fn regress_control_characters_in_the_name_are_escaped() {
    let c =
        Case::from_toml_str(&GOOD.replace("name = \"t\"", "name = \"a\\u001bb\""), "t").unwrap();
    assert_eq!(c.name, "a\\u{1b}b");
}
