//! Bad and unusual input as an attacker would try it: every size bounded by validation,
//! every message naming the right field, nothing parsed leniently, failures in JSON.

use super::{json, smartdust, tmpdir};

/// Runs and asserts exit 2 with a one-line message containing every `needle`.
fn refused(args: &[&str], needles: &[&str]) -> (String, String) {
    let (code, out, err) = smartdust(args);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: {n:?} not in {err}");
    }
    (out, err)
}

#[test]
fn regress_sizes_are_bounded_by_the_flag_and_its_bound() {
    let t = std::time::Instant::now();
    refused(
        &[
            "plot",
            "cases/spsd1.toml",
            "--out",
            "/nonexistent/x",
            "--samples",
            "100000000",
        ],
        &["--samples", "100001"],
    );
    refused(
        &[
            "region",
            "cases/spsd1.toml",
            "--on-time-map",
            "--map-points",
            "1000000",
        ],
        &["--map-points", "101"],
    );
    refused(
        &["region", "cases/spsd1.toml", "--threads", "100000"],
        &["--threads", "256"],
    );
    refused(
        &["region", "cases/spsd1.toml", "--points", "10000000"],
        &["--points", "1001"],
    );
    // Refused before any work: all four together well under the cost of one sweep.
    assert!(t.elapsed().as_secs_f64() < 10.0, "{:?}", t.elapsed());
}

#[test]
fn regress_endless_case_file_is_refused_quickly() {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_smartdust"))
        .args(["solve", "/dev/zero"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let t = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if t.elapsed().as_secs() > 20 {
            let _ = child.kill();
            panic!("solve /dev/zero still reading after 20 s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    assert_eq!(status.code(), Some(2));
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    assert!(err.contains("/dev/zero") && err.contains("bytes"), "{err}");
}

#[test]
fn regress_design_messages_name_the_flag_given() {
    let base = [
        "design",
        "--n",
        "1.8",
        "--a-pmin-mm-s2",
        "0.0794",
        "--rp-re",
    ];
    // No --ra-re-range was given: the message must not blame it.
    let mut a = base.to_vec();
    a.push("100");
    let (_, err) = refused(&a, &["--rp-re", "--ra-re-range LO,HI"]);
    assert!(!err.contains("(high end)"), "{err}");
    // A huge value is printed as written, not with 300 digits.
    let mut a = base.to_vec();
    a.push("1e300");
    let (_, err) = refused(&a, &["--rp-re = 1e300"]);
    assert!(err.len() < 300, "{err}");
    // A range reaching far past any credible orbit is refused, not "computed".
    let mut a = base.to_vec();
    a.extend_from_slice(&["11", "--ra-re-range", "20,1e9", "--json"]);
    let (out, _) = refused(&a, &["--ra-re-range (high end)", "1e9", "10000"]);
    let v = json(&out);
    assert_eq!(v["status"], "error");
    assert_eq!(v["field"], "--ra-re-range (high end)");
}

#[test]
fn regress_lenient_parsing_is_an_error() {
    refused(
        &[
            "propagate",
            "cases/spsd1.toml",
            "--switches-deg",
            "119.6,,151.6",
        ],
        &["--switches-deg[1]", "empty"],
    );
    // The law without switches is still `--switches-deg ""` (or no flag at all).
    let (code, _, err) = smartdust(&[
        "propagate",
        "cases/nominal_min_a_pmin.toml",
        "--switches-deg",
        "",
        "--json",
    ]);
    assert!(code == 0, "{err}");
    refused(
        &["region", "cases/spsd1.toml", "--map-csv", "m.csv"],
        &["--on-time-map"],
    );
    let d = tmpdir("samecsv");
    let f = d.join("t.csv");
    let g = d.join(".").join("t.csv");
    let (f, g) = (f.to_str().unwrap(), g.to_str().unwrap());
    refused(
        &[
            "region",
            "cases/spsd1.toml",
            "--on-time-map",
            "--csv",
            f,
            "--map-csv",
            g,
        ],
        &["--map-csv", "--csv"],
    );
    assert!(!std::path::Path::new(f).exists(), "nothing written");
}

#[test]
fn regress_failed_json_command_prints_a_json_error_object() {
    // SPSD2 lies outside the admissible interval: exit 2, and with --json an object
    // scripts can read instead of an empty stdout.
    let (code, out, err) = smartdust(&["solve", "cases/spsd2.toml", "--json"]);
    assert_eq!(code, 2, "{err}");
    let v = json(&out);
    assert_eq!(v["status"], "error");
    assert_eq!(v["command"], "solve");
    assert_eq!(v["kind"], "bad_input");
    assert_eq!(v["exit_code"], 2);
    assert_eq!(v["field"], "thrust.a_pmin_mm_s2");
    assert_eq!(
        v["error"].as_str().unwrap(),
        err.trim().trim_start_matches("error: ")
    );
    // A command-line parse error too.
    let (code, out, _) = smartdust(&["analytic", "--n", "x", "--json"]);
    assert_eq!(code, 2);
    let v = json(&out);
    assert_eq!(
        (v["status"].as_str(), v["field"].as_str()),
        (Some("error"), Some("--n"))
    );
    // Without --json stdout stays empty.
    let (_, out, _) = smartdust(&["solve", "cases/spsd2.toml"]);
    assert!(out.is_empty(), "{out}");
}

#[test]
fn regress_analytic_json_quotes_the_paper_only_for_its_orbit() {
    let (code, out, err) = smartdust(&["analytic", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["paper_a_pmin_max_eq39_mm_s2"], 0.096);
    assert_eq!(v["paper_a_star_numerical_mm_s2"], 0.0974);
    let (code, out, err) = smartdust(&["analytic", "--rp-re", "8", "--ra-re", "30", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert!(
        v["paper_a_pmin_max_eq39_mm_s2"].is_null(),
        "{}",
        v["paper_a_pmin_max_eq39_mm_s2"]
    );
    assert!(v["paper_a_star_numerical_mm_s2"].is_null());
    // The text says it only on the paper's orbit too.
    let (_, out, _) = smartdust(&["analytic", "--rp-re", "8", "--ra-re", "30"]);
    assert!(!out.contains("paper ≈"), "{out}");
}

#[test]
fn regress_control_characters_in_a_case_name_are_escaped() {
    let d = tmpdir("ctl");
    let text = std::fs::read_to_string("cases/spsd1.toml").unwrap();
    let bad = text.replace("name = \"SPSD1\"", "name = \"A\\u001b[2JB\\u0007\"");
    let p = d.join("ctl.toml");
    std::fs::write(&p, bad).unwrap();
    let (code, out, err) = smartdust(&["solve", p.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.chars().any(|c| c.is_control() && c != '\n'), "{out:?}");
    assert!(out.contains("A\\u{1b}[2JB\\u{7}"), "{out}");
}

#[test]
fn regress_a_failed_region_point_keeps_its_error_and_kind() {
    use smartdust::error::Error;
    use smartdust::ode::OdeError;
    use smartdust::region::{OnTimeRow, RegionRow};
    let e = Error::Ode(OdeError::StepTooSmall {
        t: 2.88,
        h: 2.3e-16,
    });
    let r = RegionRow::from_error(1.5, &e);
    assert_eq!(r.error_kind.as_deref(), Some("integrator_failure"));
    assert!(r.error.as_deref().unwrap().contains("step size too small"));
    assert!(!r.converged());
    let c = OnTimeRow::from_error(1.5, 0.3, &e);
    assert_eq!(c.error_kind.as_deref(), Some("integrator_failure"));
    // The kind decides the exit code the CLI uses: an integrator failure is 4.
    assert_eq!(e.exit_code(), 4);
}
