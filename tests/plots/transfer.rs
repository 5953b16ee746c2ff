//! Seed 001's Figs 6–8 (`smartdust::plot::transfer`) from a synthetic control history, and
//! `smartdust plot CASE --history FILE` reading a history CSV.

use std::path::Path;
use std::process::Command;

use smartdust::plot::transfer::{
    transfer_charts, transfer_figures, TransferPlot, TransferSample, TRANSFER_FILES,
};

use super::{finish, out_dir, png_size};

/// Three days every 0.005 d, shadow in [k + 0.5, k + 0.55), the radial component jumping
/// from +1 to −1 at k + 0.75 (a switch of the cone law's branch).
fn history(angles: bool) -> TransferPlot {
    let samples = (0..=600)
        .map(|j| {
            let t = j as f64 * 0.005;
            let frac = t.fract();
            let dark = (0.5..0.55).contains(&frac);
            let n_r = if frac < 0.75 {
                frac / 0.75
            } else {
                -1.0 + (frac - 0.75)
            };
            let n_t = (1.0 - n_r * n_r).sqrt();
            TransferSample {
                t_days: t,
                p_km: 42164.0 + 10.0 * t,
                e: 1e-3 * t / 3.0,
                rp_km: 42164.0 + 8.0 * t,
                in_shadow: dark,
                n_rtn: if dark { [0.0; 3] } else { [n_r, n_t, 0.0] },
                // ω passes 0 (wraps to 360) at t = 0.5.
                angles_deg: angles.then_some([0.02, 10.0 + t, (0.5 - t).rem_euclid(360.0)]),
            }
        })
        .collect();
    TransferPlot {
        title: "synthetic transfer".into(),
        samples,
        r_ref_km: 42164.0,
        rp_target_above_km: Some(250.0),
        e_max: Some(0.003),
    }
}

#[test]
fn regress_transfer_shadow_arcs_and_control_pieces() {
    let p = history(false);
    let arcs = p.shadow_arcs();
    assert_eq!(arcs.len(), 3, "{arcs:?}");
    for (k, &(a, b)) in arcs.iter().enumerate() {
        assert!(
            (a - (k as f64 + 0.5)).abs() < 1e-9 && (b - (k as f64 + 0.55)).abs() < 1e-9,
            "{a} {b}"
        );
    }
    // The control panels draw nothing in the shadow and never join across the jump.
    let figs = transfer_charts(&p);
    assert_eq!(figs.len(), 2);
    for panel in &figs[1].panels {
        let lines: Vec<_> = panel.series.iter().collect();
        assert!(lines.len() > 3, "the jumps and shadows split the lines");
        for s in lines {
            for w in s.points.windows(2) {
                assert!((w[1].1 - w[0].1).abs() <= 0.3, "{} joins {:?}", s.name, w);
            }
            for &(t, _) in &s.points {
                assert!(
                    !arcs.iter().any(|&(a, b)| t >= a && t < b),
                    "{} drawn in shadow at {t}",
                    s.name
                );
            }
        }
    }
}

#[test]
fn regress_transfer_figures_are_written() {
    let dir = out_dir("transfer");
    let written = transfer_figures(&history(false), &dir).unwrap();
    assert_eq!(written.len(), 2);
    let written = transfer_figures(&history(true), &dir).unwrap();
    assert_eq!(written.len(), 3);
    for (w, name) in written.iter().zip(TRANSFER_FILES) {
        assert!(w.ends_with(name));
        let (wpx, hpx) = png_size(w);
        assert_eq!(wpx, 1200);
        assert!(
            hpx == 900 || (name == "elements.png" && hpx == 1200),
            "{name} {hpx}"
        );
    }
    // ω is drawn unwrapped: no 360° jump where it passes 0.
    let figs = transfer_charts(&history(true));
    let omega = &figs[2].panels[3].series[0];
    assert!(omega
        .points
        .windows(2)
        .all(|w| (w[1].1 - w[0].1).abs() < 1.0));
    assert!(omega.points.last().unwrap().1 < 0.0);
    let mut bad = history(true);
    bad.samples[7].e = f64::NAN;
    let err = transfer_figures(&bad, &dir).unwrap_err();
    assert!(err.what.contains("e[7]"), "{err}");
    let mut bad = history(false);
    bad.samples.swap(3, 4);
    let err = transfer_figures(&bad, &dir).unwrap_err();
    assert!(err.what.contains("nondecreasing"), "{err}");
    finish(&dir);
}

fn smartdust(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_smartdust"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `smartdust plot CASE --history HISTORY --out OUT`.
fn plot_history(case: &str, history: &Path, out: &Path) -> (i32, String, String) {
    smartdust(&[
        "plot",
        case,
        "--history",
        history.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn regress_plot_history_reads_the_solve_csv_and_rejects_bad_input() {
    let dir = out_dir("history_cli");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("h.csv");
    let mut text = String::from("epoch,t_days,L_rad,p_km,e,rp_km,in_shadow,n_r,n_t,n_n\n");
    for s in &history(false).samples {
        text += &format!(
            "2018-03-20T16:15:00Z,{},0,{},{},{},{},{},{},{}\n",
            s.t_days,
            s.p_km,
            s.e,
            s.rp_km,
            u8::from(s.in_shadow),
            s.n_rtn[0],
            s.n_rtn[1],
            s.n_rtn[2]
        );
    }
    std::fs::write(&csv, &text).unwrap();
    let out = dir.join("figs");
    let case = "cases/geo_deorbit_vernal.toml";
    let (code, stdout, stderr) = plot_history(case, &csv, &out);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        stdout.lines().filter(|l| l.starts_with("wrote ")).count(),
        2,
        "{stdout}"
    );
    assert!(out.join("control.png").is_file());

    // A minimum-time case without a history, a history for a planar case, a missing
    // column, a bad number, a device: one line naming --history, exit 2.
    let o = out.to_str().unwrap();
    let (code, _, e) = smartdust(&["plot", case, "--out", o]);
    assert!(
        code == 2 && e.contains("--history") && e.contains("--csv"),
        "{code} {e}"
    );
    let (code, _, e) = plot_history("cases/spsd1.toml", &csv, &out);
    assert!(
        code == 2 && e.contains("--history") && e.contains("not one"),
        "{code} {e}"
    );
    let no_col = dir.join("no_col.csv");
    std::fs::write(&no_col, text.replace(",n_n\n", "\n")).unwrap();
    let (code, _, e) = plot_history(case, &no_col, &out);
    assert!(code == 2 && e.contains("no column \"n_n\""), "{code} {e}");
    let bad_num = dir.join("bad.csv");
    std::fs::write(
        &bad_num,
        text.replacen("Z,0,0,42164,0,42164,", "Z,0,0,42164,x,42164,", 1),
    )
    .unwrap();
    let (code, _, e) = plot_history(case, &bad_num, &out);
    assert!(code == 2 && e.contains("row 1: e = \"x\""), "{code} {e}");
    let (code, _, e) = plot_history(case, Path::new("/dev/zero"), &out);
    assert!(code == 2 && e.contains("not a regular file"), "{code} {e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    finish(&dir);
}

#[test]
fn regress_solve_history_plots_with_its_elements() {
    // The extremal a 1 s budget reaches (exit 3), its history, and the three figures.
    let dir = out_dir("solve_history");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("h.csv");
    let case = "cases/geo_deorbit_vernal_no_eclipse.toml";
    let (code, _, e) = smartdust(&[
        "solve",
        case,
        "--max-wall-s",
        "1",
        "--csv",
        csv.to_str().unwrap(),
        "--json",
    ]);
    assert!(code == 0 || code == 3, "{code} {e}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for col in [
        "t_days", "rp_km", "n_r", "n_t", "n_n", "i_deg", "raan_deg", "argp_deg",
    ] {
        assert!(header.contains(&col), "{col} missing from {header:?}");
    }
    // The in-plane steering from an equatorial orbit keeps i near 0 (Sun and Moon tilt it
    // by hundredths of a degree within days).
    let i_col = header.iter().position(|h| *h == "i_deg").unwrap();
    for line in text.lines().skip(1) {
        let i: f64 = line.split(',').nth(i_col).unwrap().parse().unwrap();
        assert!((0.0..0.1).contains(&i), "i = {i}");
    }
    let out = dir.join("figs");
    let (code, stdout, e) = plot_history(case, &csv, &out);
    assert_eq!(code, 0, "{e}");
    assert_eq!(stdout.lines().count(), 3, "{stdout}");
    assert_eq!(png_size(&out.join("elements.png")), (1200, 1200));
    finish(&dir);
}
