//! Seed 001's Figs 9–10 (`smartdust::plot::phasing`) from a synthetic rendezvous history,
//! and `smartdust plot CASE --history FILE` on a `min_time_phasing` case.

use std::process::Command;

use smartdust::plot::phasing::{
    phasing_charts, phasing_figures, PhasingPlot, PhasingSample, PHASING_FILES,
};

use super::{finish, out_dir, png_size};

/// Four days every 0.005 d: the phase falls from 170° through the wrap at −180°, the
/// shadow in [k + 0.5, k + 0.55), the radial component jumping at k + 0.75.
fn history() -> PhasingPlot {
    let samples = (0..=800)
        .map(|j| {
            let t = j as f64 * 0.005;
            let frac = t.fract();
            let dark = (0.5..0.55).contains(&frac);
            let u_r = if frac < 0.75 {
                frac / 0.75
            } else {
                -1.0 + (frac - 0.75)
            };
            let u_s = -(1.0 - u_r * u_r).sqrt();
            PhasingSample {
                t_days: t,
                a_km: 42414.0 - 60.0 * t,
                e: 1e-3 * t,
                i_deg: 0.01 * t,
                phi_deg: ((170.0 + 20.0 * t) + 180.0_f64).rem_euclid(360.0) - 180.0,
                in_shadow: dark,
                u_rtn: if dark { [0.0; 3] } else { [u_r, u_s, 0.0] },
            }
        })
        .collect();
    PhasingPlot {
        title: "synthetic rendezvous".into(),
        samples,
        a_target_km: 42164.0,
        e_max: 200.0 / 42164.0,
        phi_tol_deg: 1.0,
    }
}

#[test]
fn regress_phasing_figures_split_the_wrap_and_the_shadow() {
    let p = history();
    let figs = phasing_charts(&p);
    assert_eq!(figs.len(), 2);
    assert_eq!(figs[0].panels.len(), 4);
    // The phase is not joined across its wrap at ±180°.
    let phi = &figs[0].panels[0].series;
    assert_eq!(phi.len(), 2, "one piece each side of the wrap");
    for s in phi {
        assert!(s.points.windows(2).all(|w| (w[1].1 - w[0].1).abs() < 1.0));
    }
    // Nothing drawn in the shadow, no line across a jump of the normal.
    for panel in &figs[1].panels {
        assert!(panel.series.len() > 3);
        for s in &panel.series {
            for w in s.points.windows(2) {
                assert!((w[1].1 - w[0].1).abs() <= 0.3, "{} joins {:?}", s.name, w);
            }
            assert!(s
                .points
                .iter()
                .all(|&(t, _)| !(0.5..0.55).contains(&t.fract())));
        }
    }
    let dir = out_dir("phasing");
    let written = phasing_figures(&p, &dir).unwrap();
    assert_eq!(written.len(), 2);
    for (w, name) in written.iter().zip(PHASING_FILES) {
        assert!(w.ends_with(name));
        let (wpx, hpx) = png_size(w);
        assert_eq!(wpx, 1200);
        assert_eq!(hpx, if name == "control.png" { 900 } else { 1200 });
    }
    let mut bad = history();
    bad.samples[5].phi_deg = f64::NAN;
    let err = phasing_figures(&bad, &dir).unwrap_err();
    assert!(err.what.contains("phi_deg[5]"), "{err}");
    finish(&dir);
}

#[test]
fn regress_plot_history_draws_a_rendezvous_csv_and_rejects_a_missing_column() {
    let dir = out_dir("phasing_cli");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("h.csv");
    let mut text = String::from("epoch,t_days,L_rad,a_km,e,i_deg,phi_deg,in_shadow,u_r,u_s,u_w\n");
    for s in &history().samples {
        text += &format!(
            "2018-01-01T00:00:00Z,{},0,{},{},{},{},{},{},{},{}\n",
            s.t_days,
            s.a_km,
            s.e,
            s.i_deg,
            s.phi_deg,
            u8::from(s.in_shadow),
            s.u_rtn[0],
            s.u_rtn[1],
            s.u_rtn[2]
        );
    }
    std::fs::write(&csv, &text).unwrap();
    let run = |h: &std::path::Path, out: &std::path::Path| {
        let o = Command::new(env!("CARGO_BIN_EXE_smartdust"))
            .args(["plot", "cases/geo_phasing_90.toml", "--history"])
            .arg(h)
            .arg("--out")
            .arg(out)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        (
            o.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let out = dir.join("figs");
    let (code, stdout, stderr) = run(&csv, &out);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        stdout.lines().filter(|l| l.starts_with("wrote ")).count(),
        2
    );
    assert!(out.join("rendezvous.png").is_file() && out.join("control.png").is_file());
    let no_col = dir.join("no_col.csv");
    std::fs::write(&no_col, text.replace(",u_w\n", "\n")).unwrap();
    let (code, _, e) = run(&no_col, &out);
    assert!(code == 2 && e.contains("no column \"u_w\""), "{code} {e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    finish(&dir);
}
