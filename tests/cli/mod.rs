//! The command line as users drive it: JSON keys, exit codes, one-line errors.

use std::process::Command;

mod bounds;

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
    // Which Jacobian answered: the costate shooting's exact (variational) one.
    assert_eq!(v["jacobian"], "variational", "{}", v["jacobian"]);
    assert!(v["method"]
        .as_str()
        .unwrap()
        .starts_with("costate shooting"));
    assert_eq!(v["status"], "converged");
    assert!(v["residual_norm"].as_f64().unwrap() <= 1e-10);
    // The maximum-principle probes ran on the answer and found no wrong-sign indicator.
    assert_eq!(v["pmp_check"]["passed"], true, "{}", v["pmp_check"]);
    assert!(v["pmp_check"]["probes_per_segment"].as_u64().unwrap() > 0);
    assert!(v["pmp_check"]["worst_violation"].is_null());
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

fn tmpdir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("smartdust-cli-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `smartdust region cases/spsd1.toml ARGS --quiet --json CSV_FLAG CSV [--shard SHARD]`,
/// which must exit 0; its JSON.
fn region_sweep(
    args: &[&str],
    csv_flag: &str,
    csv: &std::path::Path,
    shard: Option<&str>,
) -> serde_json::Value {
    let csv = csv.display().to_string();
    let mut a = vec!["region", "cases/spsd1.toml"];
    a.extend_from_slice(args);
    a.extend_from_slice(&["--quiet", "--json", csv_flag, &csv]);
    if let Some(s) = shard {
        a.extend_from_slice(&["--shard", s]);
    }
    let (code, out, err) = smartdust(&a);
    assert_eq!(code, 0, "{err}");
    json(&out)
}

/// `smartdust merge --out DIR/merged.csv INPUTS...`, which must exit 0; the output path.
fn merge_ok(dir: &std::path::Path, inputs: &[&std::path::Path]) -> std::path::PathBuf {
    let merged = dir.join("merged.csv");
    let mut a = vec![
        "merge".to_string(),
        "--out".into(),
        merged.display().to_string(),
    ];
    a.extend(inputs.iter().map(|p| p.display().to_string()));
    let refs: Vec<&str> = a.iter().map(String::as_str).collect();
    let (code, _, err) = smartdust(&refs);
    assert_eq!(code, 0, "{err}");
    merged
}

#[test]
fn regress_region_boundaries_are_a_star_over_n_and_a_star() {
    let (code, out, err) = smartdust(&[
        "region",
        "cases/spsd1.toml",
        "--points",
        "6",
        "--quiet",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let a_star = v["a_star_mm_s2"].as_f64().unwrap();
    assert!((a_star - 0.0974).abs() < 5e-5, "{a_star}");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    // Against an independent computation: each boundary solved again here, from the cold
    // start (the sweep warm-starts from a pilot), in this process.
    let cold = |kind: &str, n: f64| {
        let text = std::fs::read_to_string("cases/spsd1.toml")
            .unwrap()
            .replace("kind = \"min_on_time\"", &format!("kind = \"{kind}\""))
            .replace("n = 1.8", &format!("n = {n}"));
        let c = smartdust::case::Case::from_toml_str(&text, "t").unwrap();
        let s = smartdust::shoot::solve(&c).unwrap();
        assert_eq!(s.status, smartdust::shoot::Status::Converged);
        s.a_pmin_mm_s2
    };
    for (k, r) in rows.iter().enumerate() {
        let n = r["n"].as_f64().unwrap();
        let (lo, hi) = (
            r["a_pmin_min_mm_s2"].as_f64().unwrap(),
            r["a_pmin_max_mm_s2"].as_f64().unwrap(),
        );
        if k % 2 == 1 || n == 1.0 {
            let (clo, chi) = (cold("min_a_pmin", n), cold("max_a_pmin", n));
            assert!(
                (lo - clo).abs() < 1e-9 * a_star,
                "n {n}: {lo} vs cold {clo}"
            );
            assert!(
                (hi - chi).abs() < 1e-9 * a_star,
                "n {n}: {hi} vs cold {chi}"
            );
        }
        // Eq (23): the region is [a*/n, a*].
        assert!((lo * n - a_star).abs() < 1e-9 * a_star, "n {n}: {lo}");
        assert!((hi - a_star).abs() < 1e-9 * a_star, "n {n}: {hi}");
        assert_eq!(r["solves"], 2);
        assert!(r["error"].is_null() && r["error_kind"].is_null(), "{r}");
        // The analytic eqs (39)/(41) are within 2 % (they assume a = a0, e = e0, ω = δ).
        let e41 = r["a_pmin_min_eq41_mm_s2"].as_f64().unwrap();
        assert!(((e41 - lo) / lo).abs() < 0.02, "{e41} vs {lo}");
        assert_eq!(r["min_converged"], true);
        assert_eq!(r["max_converged"], true);
    }
    // Solves counted, not a formula: two pilots plus each row's own.
    assert_eq!(v["stats"]["solves"], 2 + 2 * 6);
    assert_eq!(v["pilot_n"], 1.8);
    let rows_evals: u64 = rows.iter().map(|r| r["rhs_evals"].as_u64().unwrap()).sum();
    assert!(
        v["stats"]["rhs_evals"].as_u64().unwrap() > rows_evals,
        "pilot work counted"
    );
}

#[test]
fn regress_region_shards_merge_to_the_unsharded_csv() {
    let d = tmpdir("shard");
    let full = d.join("full.csv");
    let run = |csv: &std::path::Path, shard| region_sweep(&["--points", "5"], "--csv", csv, shard);
    run(&full, None);
    let (p0, p1) = (d.join("p0.csv"), d.join("p1.csv"));
    run(&p0, Some("0/2"));
    run(&p1, Some("1/2"));
    let merged = merge_ok(&d, &[&p1, &p0]);
    // One shard alone is an incomplete merge: exit 5 unless asked for.
    let part = d.join("part.csv");
    let (p, q) = (part.to_str().unwrap(), p0.to_str().unwrap());
    let (code, _, err) = smartdust(&["merge", "--out", p, q]);
    assert_eq!(code, 5, "{err}");
    assert!(
        err.contains("missing") && err.contains("--allow-missing"),
        "{err}"
    );
    let (code, _, err) = smartdust(&["merge", "--out", p, "--allow-missing", q]);
    assert_eq!(code, 0, "{err}");
    let a = std::fs::read_to_string(&full).unwrap();
    let b = std::fs::read_to_string(&merged).unwrap();
    assert_eq!(a, b);
    assert!(a.starts_with("index,n,a_pmin_min_mm_s2,"), "{}", &a[..60]);
    // A rerun with the finished CSV in place recomputes nothing and changes nothing.
    run(&full, None);
    assert_eq!(std::fs::read_to_string(&full).unwrap(), a);
    let (code, _, err) = smartdust(&["region", "cases/spsd1.toml", "--shard", "2/2"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--shard"), "{err}");
}

#[test]
fn regress_on_time_map_shards_are_whole_chains_and_merge_to_the_unsharded_csv() {
    let d = tmpdir("mapshard");
    let run = |csv: &std::path::Path, shard| {
        let map = ["--points", "2", "--on-time-map", "--map-points", "3"];
        region_sweep(&map, "--map-csv", csv, shard)
    };
    let full = d.join("full.csv");
    let v = run(&full, None);
    let cells = v["on_time_map"].as_array().unwrap();
    assert_eq!(cells.len(), 9);
    // Counted: the pilots, two per boundary row, and every attempt at every cell.
    let cell_solves: u64 = cells.iter().map(|c| c["solves"].as_u64().unwrap()).sum();
    assert!(cells
        .iter()
        .all(|c| (1..=2).contains(&c["solves"].as_u64().unwrap())));
    assert_eq!(
        v["stats"]["solves"].as_u64().unwrap(),
        2 + 2 * 2 + cell_solves
    );
    // One chain per n, fractions descending, each cell recording its start.
    for c in cells {
        assert_eq!(c["converged"], true, "{c}");
        let start = c["start"].as_str().unwrap();
        assert!(
            start.starts_with("cold") || start.starts_with("warm_after_cold"),
            "{start}"
        );
    }
    let f: Vec<f64> = cells[..3]
        .iter()
        .map(|c| c["fraction_of_interval"].as_f64().unwrap())
        .collect();
    assert!(f[0] > f[1] && f[1] > f[2], "{f:?}");
    let (p0, p1) = (d.join("p0.csv"), d.join("p1.csv"));
    let v0 = run(&p0, Some("0/2"));
    // Shard 0/2 owns chains 0 and 2: cells 0-2 and 6-8.
    let idx: Vec<u64> = v0["on_time_map"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["index"].as_u64().unwrap())
        .collect();
    assert_eq!(idx, [0, 1, 2, 6, 7, 8]);
    run(&p1, Some("1/2"));
    let merged = merge_ok(&d, &[&p0, &p1]);
    let a = std::fs::read_to_string(&full).unwrap();
    assert_eq!(a, std::fs::read_to_string(&merged).unwrap());
    assert!(
        a.contains("asymmetry_deg") && a.contains("lambda0_omega_canonical"),
        "{a}"
    );
}

/// `smartdust design --n 1.8 --a-pmin-mm-s2 A --rp-re 11 EXTRA --json`, which must exit 0;
/// its JSON.
fn design_json(a_pmin_mm_s2: &str, extra: &[&str]) -> serde_json::Value {
    let mut a = vec![
        "design",
        "--n",
        "1.8",
        "--a-pmin-mm-s2",
        a_pmin_mm_s2,
        "--rp-re",
        "11",
    ];
    a.extend_from_slice(extra);
    a.push("--json");
    let (code, out, err) = smartdust(&a);
    assert_eq!(code, 0, "{err}");
    json(&out)
}

#[test]
fn regress_design_ends_satisfy_their_equations() {
    let v = design_json("0.0794", &[]);
    let (lo, hi) = (
        v["ra_re_min"].as_f64().unwrap(),
        v["ra_re_max"].as_f64().unwrap(),
    );
    assert!(
        lo < 23.0 && 23.0 < hi,
        "SPSD1 is admissible on the nominal orbit: {lo} {hi}"
    );
    // a*(r_a,min) = a_pmin and a*(r_a,max) = n a_pmin, by TPBVPs re-solved here.
    let a_star_at = |ra: f64| {
        let toml = format!(
            "[orbit]\nrp_re = 11.0\nra_re = {ra}\n[thrust]\nmodel = \"spsd\"\nn = 1.8\n[problem]\nkind = \"max_a_pmin\"\n"
        );
        let c = smartdust::case::Case::from_toml_str(&toml, "t").unwrap();
        smartdust::shoot::solve(&c).unwrap().a_pmin_mm_s2
    };
    assert!((a_star_at(lo) - 0.0794).abs() < 1e-9, "{}", a_star_at(lo));
    assert!(
        (a_star_at(hi) - 1.8 * 0.0794).abs() < 1e-9,
        "{}",
        a_star_at(hi)
    );
    assert!(v["delta_t_sp_days_at_min"].as_f64().unwrap() > 0.0);
    // SPSD2 needs a longer orbit; its upper end lies beyond lunar distance.
    let v = design_json("0.1487", &[]);
    assert!(v["ra_re_min"].as_f64().unwrap() > 30.0);
    assert!(v["ra_re_max"].is_null());
    assert!(v["ra_re_max_reason"].as_str().unwrap().contains("lunar"));
    let (code, _, err) = smartdust(&[
        "design",
        "--n",
        "2.5",
        "--a-pmin-mm-s2",
        "0.1",
        "--rp-re",
        "11",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--n") && err.contains("[1, 2]"), "{err}");
}

#[test]
fn regress_analytic_json_and_pngs() {
    let d = tmpdir("analytic");
    let png = d.join("g.png");
    let (code, out, err) = smartdust(&["analytic", "--json", "--png", png.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert!((v["a_pmin_max_eq39_mm_s2"].as_f64().unwrap() - 0.096).abs() < 5e-4);
    assert!(
        v["g_fit_max_abs_error"].as_f64().unwrap() > 0.1,
        "the paper's < 0.1 claim fails on [0, 0.9]"
    );
    assert!(!v["g_fit_max_abs_error_at_e0"].is_null());
    for f in [
        "g.png",
        "g_requirements_vs_ra.png",
        "g_dtsp_vs_ra.png",
        "g_requirements_vs_dtsp.png",
    ] {
        let bytes = std::fs::read(d.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_eq!(&bytes[1..4], b"PNG", "{f}");
    }
}

#[test]
fn regress_plot_writes_the_five_figures() {
    let d = tmpdir("plot");
    let (code, out, err) = smartdust(&[
        "plot",
        "cases/spsd1.toml",
        "--out",
        d.to_str().unwrap(),
        "--samples",
        "361",
    ]);
    assert_eq!(code, 0, "{err}");
    for f in [
        "tau.png",
        "elements.png",
        "omega_delta.png",
        "omega_minus_delta.png",
        "switching.png",
    ] {
        assert!(out.contains(f), "{out}");
        let bytes = std::fs::read(d.join(f)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
    }
}

#[cfg(unix)]
#[test]
fn regress_closed_stdout_ends_quietly_not_with_a_panic() {
    // `smartdust solve ... | head -1`: the reader is gone before the table is printed. The
    // pipe's read end is closed before the child starts, so the first write always meets a
    // closed pipe (closing it after `spawn` raced with the child on a loaded machine: a
    // child that wrote its whole table into the pipe's buffer first exited 0).
    use std::os::fd::{FromRawFd, OwnedFd};
    use std::os::unix::process::ExitStatusExt;
    use std::process::Stdio;
    let mut fds = [0; 2];
    // SAFETY: `fds` has room for the two descriptors pipe(2) writes.
    assert_eq!(unsafe { libc::pipe(fds.as_mut_ptr()) }, 0, "pipe(2)");
    // SAFETY: both descriptors were just opened by pipe(2) and are owned by nobody else.
    let (read_end, write_end) =
        unsafe { (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1])) };
    drop(read_end);
    let out = Command::new(env!("CARGO_BIN_EXE_smartdust"))
        .args(["solve", "cases/spsd1.toml"])
        .stdout(Stdio::from(write_end))
        .stderr(Stdio::piped())
        .output()
        .expect("run smartdust");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    // Ended by SIGPIPE like any Unix tool (a panic would exit 101, an error 1).
    assert_eq!(out.status.signal(), Some(libc::SIGPIPE), "{:?}", out.status);
}

#[test]
fn regress_solve_that_does_not_converge_prints_its_status_and_exits_3() {
    let d = tmpdir("noconv");
    let text = std::fs::read_to_string("cases/spsd1.toml").unwrap();
    let one = d.join("one_iteration.toml");
    std::fs::write(&one, format!("{text}max_iterations = 1\n")).unwrap();
    let (code, out, err) = smartdust(&["solve", one.to_str().unwrap(), "--json"]);
    assert_eq!(code, 3, "{err}");
    let v = json(&out);
    let status = v["status"].as_str().unwrap();
    assert!(status.starts_with("not converged"), "{status}");
    assert!(v["residual_norm"].as_f64().unwrap() > 1e-10);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("did not converge") && err.contains("residual norm"),
        "{err}"
    );
    // The table says so too.
    let (code, out, _) = smartdust(&["solve", one.to_str().unwrap()]);
    assert_eq!(code, 3);
    assert!(out.contains("status       : not converged"), "{out}");
    // And the setting is validated like every other.
    let zero = d.join("zero.toml");
    std::fs::write(&zero, format!("{text}max_iterations = 0\n")).unwrap();
    let (code, _, err) = smartdust(&["solve", zero.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.contains("solver.max_iterations") && err.contains("[1, 1000]"),
        "{err}"
    );
}

#[test]
fn regress_design_end_past_an_unsolvable_orbit_is_null_with_the_reason() {
    // Out to 100 R⊕ the max a_pmin TPBVP stops converging; SPSD2's upper end lies out
    // there. The lower end must still be found and the upper one reported null, with why.
    let v = design_json("0.1487", &["--ra-re-range", "30,100"]);
    let lo = v["ra_re_min"].as_f64().unwrap();
    assert!((lo - 40.03).abs() < 0.01, "{lo}");
    assert!(v["ra_re_max"].is_null());
    let why = v["ra_re_max_reason"].as_str().unwrap();
    assert!(
        why.contains("did not converge") && why.contains("lunar"),
        "{why}"
    );
}
