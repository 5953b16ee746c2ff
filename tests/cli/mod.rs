//! The command line as users drive it: JSON keys, exit codes, one-line errors.

use std::process::Command;

fn smartdust(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_smartdust"))
        .args(args)
        .output()
        .expect("run smartdust");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(s: &str) -> serde_json::Value {
    serde_json::from_str(s.trim()).unwrap_or_else(|e| panic!("not one JSON object ({e}): {s}"))
}

#[test]
fn paper_propagate_spsd1_printed_law() {
    let (code, out, err) = smartdust(&[
        "propagate",
        "cases/spsd1.toml",
        "--switches-deg",
        "119.6,151.6,208.4,240.4",
        "--tau0",
        "0",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    // Seed 002, Fig. 9: max |ω − δ| < 0.25 deg ("about 0.24").
    let m = v["max_abs_omega_minus_delta_deg"].as_f64().unwrap();
    assert!((0.23..0.25).contains(&m), "max |ω−δ| = {m}");
    // The printed angles are rounded to 0.1 deg: residuals of that size, not zero.
    let r = &v["terminal_residual"];
    assert!(r["a_over_a0_minus_1"].as_f64().unwrap().abs() < 1e-5);
    assert!(r["e_minus_e0"].as_f64().unwrap().abs() < 1e-5);
    assert!(r["omega_minus_omega_sun_t_deg"].as_f64().unwrap().abs() < 0.01);
    assert!(v["t_f_days"].as_f64().unwrap() > 4.2 && v["t_f_days"].as_f64().unwrap() < 4.22);
    assert!(v["stats"]["rhs_evals"].as_u64().unwrap() > 100);
    assert_eq!(v["dynamics"], "paper");
}

#[test]
fn regress_propagate_adams_and_dop853_agree() {
    let run = |integ: &str| {
        let (code, out, err) = smartdust(&[
            "propagate",
            "cases/spsd1.toml",
            "--switches-deg",
            "119.6,151.6,208.4,240.4",
            "--integrator",
            integ,
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        json(&out)
    };
    let (a, d) = (run("adams"), run("dop853"));
    for k in ["a_km", "e", "omega_deg", "t_days"] {
        let (x, y) = (
            a["final_state"][k].as_f64().unwrap(),
            d["final_state"][k].as_f64().unwrap(),
        );
        let scale = if k == "a_km" { 108428.0 } else { 1.0 };
        assert!((x - y).abs() / scale < 1e-10, "{k}: {x} vs {y}");
    }
}

#[test]
fn regress_bad_input_exit_code_and_one_line() {
    let bad = [
        vec!["propagate", "cases/nope.toml", "--switches-deg", "10"],
        vec!["propagate", "cases/spsd1.toml", "--switches-deg", "200,100"],
        vec!["propagate", "cases/spsd1.toml", "--switches-deg", "abc"],
        vec![
            "propagate",
            "cases/spsd1.toml",
            "--switches-deg",
            "10",
            "--tau0",
            "2",
        ],
        vec![
            "propagate",
            "cases/spsd1.toml",
            "--switches-deg",
            "10",
            "--integrator",
            "rk4",
        ],
        vec!["solve", "cases/spsd2.toml"],
    ];
    for args in bad {
        let (code, out, err) = smartdust(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn regress_spsd2_refused_with_interval() {
    let (code, _, err) = smartdust(&["solve", "cases/spsd2.toml", "--json"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("thrust.a_pmin_mm_s2") && err.contains("[a*/n, a*]"),
        "{err}"
    );
}

#[test]
fn paper_solve_spsd1_json() {
    let (code, out, err) = smartdust(&["solve", "cases/spsd1.toml", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    for key in [
        "status",
        "problem",
        "dynamics",
        "n",
        "a_pmin_mm_s2",
        "switches_deg",
        "on_arcs_deg",
        "on_fraction",
        "residual_norm",
        "max_abs_omega_minus_delta_deg",
        "t_f_days",
    ] {
        assert!(!v[key].is_null(), "missing {key}");
    }
    for key in ["rhs_evals", "iterations", "wall_ms"] {
        assert!(!v["stats"][key].is_null(), "missing stats.{key}");
    }
    assert_eq!(v["status"], "converged");
    assert!(v["residual_norm"].as_f64().unwrap() <= 1e-10);
    let s: Vec<f64> = v["switches_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let printed = [119.6, 151.6, 208.4, 240.4];
    assert_eq!(s.len(), 4, "{s:?}");
    for (a, b) in s.iter().zip(printed) {
        assert!((a - b).abs() <= 0.05 + 1e-9, "switch {a} vs printed {b}");
    }
}
