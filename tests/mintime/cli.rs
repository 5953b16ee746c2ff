//! The minimum-time case files and `smartdust solve` on them: every shipped
//! `geo_deorbit_*` case loads into 001's deorbit problem, bad values name their field,
//! and a solve that runs out of its budget reports the path it reached and exits 3.

use std::process::Command;

use smartdust::fly::FlyCase;
use smartdust::mintime::case::{deorbit_case, min_time_kind};
use smartdust::mintime::deorbit::Targets;
use smartdust::mintime::seed001;
use smartdust::mintime::summary::{eclipses, margins};
use smartdust::mintime::{flight::Crossing, Steering};

const CASES: [(&str, bool, f64); 8] = [
    ("vernal", true, 0.0),
    ("vernal_no_eclipse", false, 0.0),
    ("summer", true, 0.0),
    ("summer_no_eclipse", false, 0.0),
    ("autumnal", true, 180.0),
    ("autumnal_no_eclipse", false, 180.0),
    ("winter", true, 0.0),
    ("winter_no_eclipse", false, 0.0),
];

#[test]
fn regress_shipped_deorbit_cases_load_as_001_eq_43() {
    let forms = [("", 1.0), ("_eq48", 0.0)];
    for ((name, shadow, l0_deg), (form, kappa)) in CASES
        .into_iter()
        .flat_map(|c| forms.into_iter().map(move |f| (c, f)))
    {
        let p = format!("cases/geo_deorbit_{name}{form}.toml");
        let fc =
            FlyCase::from_path(std::path::Path::new(&p)).unwrap_or_else(|e| panic!("{p}: {e}"));
        assert_eq!(min_time_kind(&fc).as_deref(), Some("min_time_deorbit"));
        let c = deorbit_case(&fc).unwrap_or_else(|e| panic!("{p}: {e}"));
        assert_eq!(c.terms.shadow, shadow, "{p}");
        assert!(c.terms.degree2 && c.terms.sun && c.terms.moon, "{p}");
        assert_eq!(c.steering, Steering::InPlane);
        assert_eq!(c.area_to_mass_m2_kg, 1.0);
        assert!(
            (c.l0_rad - l0_deg.to_radians()).abs() < 1e-12,
            "{p}: {}",
            c.l0_rad
        );
        assert_eq!(c.targets.e_max, 0.003);
        assert_eq!(c.targets.kappa, kappa, "{p}");
        assert!((c.targets.rp_min_km - seed001::r_geo_km() - 250.0).abs() < 1e-9);
    }
}

/// `raise_bound` picks the form of 001's raise target: the perigee (eq 43e, the default)
/// or the semi-latus rectum (eq 48, the bound 001 handed to GPOPS-II).
#[test]
fn regress_raise_bound_selects_perigee_or_semi_latus_rectum() {
    let fc = |text: &str| deorbit_case(&FlyCase::from_toml_str(text, "t").unwrap()).unwrap();
    let perigee = with(
        "rp_raise_km = 250.0",
        "rp_raise_km = 250.0\nraise_bound = \"perigee\"",
    );
    assert_eq!(fc(&perigee).targets.kappa, 1.0);
    let p = with(
        "rp_raise_km = 250.0",
        "rp_raise_km = 250.0\nraise_bound = \"semi_latus_rectum\"",
    );
    assert_eq!(fc(&p).targets.kappa, 0.0);
}

fn with(key_line: &str, replacement: &str) -> String {
    let text = std::fs::read_to_string("cases/geo_deorbit_vernal.toml").unwrap();
    assert!(text.contains(key_line), "{key_line}");
    text.replace(key_line, replacement)
}

#[test]
fn regress_bad_deorbit_values_name_field_and_bound() {
    let bad = [
        ("e_max = 0.003", "e_max = 0.5", "problem.e_max"),
        (
            "rp_raise_km = 250.0",
            "rp_raise_km = -1.0",
            "problem.rp_raise_km",
        ),
        (
            "steering = \"in_plane\"",
            "steering = \"free\"",
            "problem.steering",
        ),
        (
            "rp_raise_km = 250.0",
            "rp_raise_km = 250.0\nraise_bound = \"apogee\"",
            "problem.raise_bound",
        ),
        (
            "rp_raise_km = 250.0",
            "rp_raise_km = 250.0\neclipse_route = \"sideways\"",
            "problem.eclipse_route",
        ),
        (
            "max_wall_s = 14400.0",
            "max_wall_s = 0.0",
            "problem.max_wall_s",
        ),
        (
            "max_wall_s = 14400.0",
            "max_wall_s = 1.0\nfoo = 1",
            "problem",
        ),
        (
            "gravity = \"degree2\"",
            "gravity = \"j2\"",
            "forces.gravity",
        ),
        (
            "model = \"conical_penumbra_as_umbra\"",
            "model = \"conical\"",
            "shadow.model",
        ),
        ("a_km = 42164.16944", "a_km = 42500.0", "orbit"),
        (
            "mu_km3_s2 = 398600.4418",
            "mu_km3_s2 = 398600.436233",
            "constants.mu_km3_s2",
        ),
        (
            "kind = \"min_time_deorbit\"",
            "kind = \"min_time_phasing\"",
            "problem.kind",
        ),
    ];
    for (from, to, field) in bad {
        let text = with(from, to);
        let err = FlyCase::from_toml_str(&text, "t")
            .and_then(|fc| deorbit_case(&fc).map(|_| ()))
            .expect_err(to);
        let msg = err.to_string();
        assert!(msg.starts_with(field), "{to}: {msg}");
        assert!(!msg.contains('\n'), "{msg}");
    }
}

#[test]
fn analytic_margins_and_eclipse_hours() {
    let rp_min = seed001::r_geo_km() + 250.0;
    let targets = Targets {
        e_max: 0.003,
        rp_min_km: rp_min,
        kappa: 1.0,
    };
    // p and e such that r_p = p/(1 + e) is 1 km above the bound, e 1e-4 under.
    let e = 0.0029;
    let y = [(rp_min + 1.0) * (1.0 + e), 0.6 * e, 0.8 * e, 0.0, 0.0, 0.0];
    let m = margins(&y, &targets);
    assert!((m.rp_km - 1.0).abs() < 1e-9, "{m:?}");
    assert!((m.e - 1e-4).abs() < 1e-15, "{m:?}");
    // 001's eq 48 bound (`raise_bound = "semi_latus_rectum"`, κ = 0) measures p itself:
    // the same state is (rp_min + 1)·e ≈ 122.6 km further above it.
    let m0 = margins(
        &y,
        &Targets {
            kappa: 0.0,
            ..targets
        },
    );
    assert!((m0.rp_km - (y[0] - rp_min)).abs() < 1e-9, "{m0:?}");
    assert!(m0.rp_km > 120.0, "{m0:?}");
    let c = |t_s: f64, entry: bool| Crossing {
        l_rad: 0.0,
        t_s,
        entry,
        pi: 0.0,
        h_residual: 0.0,
    };
    // Lit start: two eclipses of 1 h and 0.5 h, the second still on at the end.
    let cr = [c(3600.0, true), c(7200.0, false), c(9000.0, true)];
    let (n, h) = eclipses(&cr, true, 10_800.0);
    assert_eq!(n, 2);
    assert!((h - 1.5).abs() < 1e-12, "{h}");
    // Start in the shadow: that eclipse counts, from t = 0.
    let (n, h) = eclipses(&[c(1800.0, false)], false, 7200.0);
    assert_eq!(n, 1);
    assert!((h - 0.5).abs() < 1e-12, "{h}");
}

/// With a budget too short for the continuation, `smartdust solve` prints the extremal it
/// reached as `not_converged` with the reason, the path and the work, and exits 3.
#[test]
fn regress_cli_solve_out_of_budget_reports_the_path_and_exits_3() {
    let out = Command::new(env!("CARGO_BIN_EXE_smartdust"))
        .args([
            "solve",
            "cases/geo_deorbit_vernal_no_eclipse.toml",
            "--json",
            "--max-wall-s",
            "1",
        ])
        .output()
        .expect("run smartdust");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stdout}\n{stderr}");
    let v: serde_json::Value = serde_json::from_str(stdout.trim()).expect("one JSON object");
    assert_eq!(v["status"], "not_converged");
    assert!(
        v["stop_reason"]
            .as_str()
            .is_some_and(|s| s.contains("wall-time budget")),
        "{}",
        v["stop_reason"]
    );
    let path = v["path"].as_array().unwrap();
    assert!(!path.is_empty());
    // The shipped cases take the averaged route: its first step is the averaged raise.
    assert_eq!(path[0]["parameter"], "avg_delta_rp_km");
    for key in [
        "t_f_days",
        "revolutions",
        "eclipse_count",
        "eclipse_hours",
        "residual_norm",
    ] {
        assert!(v[key].is_number(), "{key}: {}", v[key]);
    }
    assert!(v["constraint_margins"]["rp_km"].as_f64().unwrap() < 0.0);
    assert!(v["final_elements"]["a_km"].is_number());
    assert!(v["stats"]["rhs_evals"].as_u64().unwrap() > 0);
    assert!(stderr.contains("path:"), "{stderr}");
}

/// The converged extremals shipped in `cases/checkpoints/` (the README's seed 001 table)
/// still fit their cases and re-solve at once: `smartdust solve CASE --checkpoint FILE`
/// (a copy: a solve may rewrite its checkpoint) converges in at most one Gauss–Newton
/// iteration to the README's t_f and eclipses, and the Cartesian re-flight holds. Would
/// fail if the case key, the model or the shooting function changed under them.
#[test]
fn regress_shipped_checkpoints_warm_solve_to_the_readme_numbers() {
    for (name, t_f, eclipses, hours) in [
        ("vernal_no_eclipse", 99.0296, 0, 0.0),
        ("vernal", 99.0330, 23, 21.906),
        ("summer_no_eclipse", 99.3972, 0, 0.0),
        ("summer", 103.4965, 34, 33.737),
        ("autumnal_no_eclipse", 96.2524, 0, 0.0),
        ("autumnal", 96.2579, 23, 22.002),
        ("winter_no_eclipse", 95.9866, 0, 0.0),
        ("winter", 99.6751, 33, 33.401),
        ("vernal_no_eclipse_eq48", 54.6604, 0, 0.0),
        ("vernal_eq48", 55.6032, 23, 21.909),
        ("summer_no_eclipse_eq48", 59.2136, 0, 0.0),
        ("summer_eq48", 59.2136, 0, 0.0),
        ("autumnal_no_eclipse_eq48", 54.8873, 0, 0.0),
        ("autumnal_eq48", 55.9259, 23, 22.005),
        ("winter_no_eclipse_eq48", 55.8068, 0, 0.0),
        ("winter_eq48", 55.8068, 0, 0.0),
    ] {
        let copy = std::env::temp_dir().join(format!(
            "smartdust_shipped_ckpt_{name}_{}.json",
            std::process::id()
        ));
        std::fs::copy(format!("cases/checkpoints/geo_deorbit_{name}.json"), &copy).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_smartdust"))
            .args([
                "solve",
                &format!("cases/geo_deorbit_{name}.toml"),
                "--json",
                "--checkpoint",
                copy.to_str().unwrap(),
            ])
            .output()
            .expect("run smartdust");
        let _ = std::fs::remove_file(&copy);
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{name}: {stderr}");
        let v: serde_json::Value = serde_json::from_str(stdout.trim()).expect("one JSON object");
        assert_eq!(v["status"], "converged", "{name}");
        assert!(v["stats"]["iterations"].as_u64().unwrap() <= 1, "{name}");
        let path = v["path"].as_array().unwrap();
        assert_eq!(path.last().unwrap()["parameter"], "warm_full", "{name}");
        let got = v["t_f_days"].as_f64().unwrap();
        assert!((got - t_f).abs() < 1e-4, "{name}: t_f {got}");
        assert_eq!(v["eclipse_count"], eclipses, "{name}");
        let h = v["eclipse_hours"].as_f64().unwrap();
        assert!((h - hours).abs() < 1e-3, "{name}: {h} h");
        assert!(v["residual_norm"].as_f64().unwrap() <= 1e-8, "{name}");
        assert_eq!(v["refly"]["within_tolerance"], true, "{name}");
        assert_eq!(v["refly"]["eclipse_count"], eclipses, "{name}");
    }
}

/// `--descend` runs the revolution descent after a warm re-solve: without a checkpoint
/// (a cold start descends anyway) or on a case that is not a minimum-time one, it is
/// refused with one line naming it and exit code 2, before any solve.
#[test]
fn regress_descend_needs_a_checkpoint_of_a_min_time_case() {
    for case in [
        "cases/geo_deorbit_vernal.toml",
        "cases/geo_deorbit_vernal_no_eclipse_eq48.toml",
        "cases/acs3_incl_drag_free.toml",
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_smartdust"))
            .args(["solve", case, "--descend"])
            .output()
            .expect("run smartdust");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{case}: {stderr}");
        assert!(stderr.contains("--descend"), "{stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    }
}
