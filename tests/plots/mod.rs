//! Figs 5–9 plots of seed 002 on synthetic data shaped like the paper's: every file is
//! written, is a PNG and has the documented size. Set `SMARTDUST_KEEP_PNG=1` to keep
//! the images (the path is printed) and look at them.

use std::path::{Path, PathBuf};

mod phasing;
mod transfer;

use smartdust::plot::{
    region_figures, trajectory_figures, OnTimeCell, RegionCurves, TrajectoryPlot, TrajectorySample,
    ELEMENTS_SIZE_PX, FIGURE_SIZE_PX, REGION_FILES, TRAJECTORY_FILES,
};

/// PNG width and height from the IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    (be(16), be(20))
}

fn out_dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("smartdust_plots_{name}_{}", std::process::id()))
}

fn finish(dir: &Path) {
    if std::env::var_os("SMARTDUST_KEEP_PNG").is_some() {
        println!("kept {}", dir.display());
    } else {
        std::fs::remove_dir_all(dir).unwrap();
    }
}

/// S for a* = 0.0974 mm/s²: a_max = a*, a_min = a*/n on n ∈ [1, 2]; eqs (39), (41) with
/// 0.096 mm/s²; SPSD₁ at (1.8, 0.0794).
fn region() -> RegionCurves {
    let a_star = 0.0974;
    let n: Vec<f64> = (0..=30).map(|i| 1.0 + f64::from(i) / 30.0).collect();
    RegionCurves {
        a_min_mm_s2: n.iter().map(|n| a_star / n).collect(),
        a_max_mm_s2: vec![a_star; n.len()],
        a_min_eq41_mm_s2: n.iter().map(|n| 0.096 / n).collect(),
        a_max_eq39_mm_s2: vec![0.096; n.len()],
        case_point: Some((1.8, 0.0794, "SPSD₁".into())),
        title: "a0 = 17 R⊕, e0 = 12/34".into(),
        n,
    }
}

/// A 21 × 21 map over [1, 2] × [a*/2, a*]: the on fraction falls from 1 on a_min to 0
/// on a_max; 1 arc above a fraction of 0.45, 2 below; two cells failed.
fn on_time() -> Vec<OnTimeCell> {
    let a_star = 0.0974;
    let mut cells = Vec::new();
    for i in 0..21 {
        for j in 0..21 {
            let n = 1.0 + f64::from(i) / 20.0;
            let a = 0.5 * a_star * (1.0 + f64::from(j) / 20.0);
            let f = if i == 0 {
                1.0
            } else {
                ((a_star / a - 1.0) / (n - 1.0)).clamp(0.0, 1.0)
            };
            cells.push(OnTimeCell {
                n,
                a_pmin_mm_s2: a,
                on_fraction: (![(14, 16), (18, 13)].contains(&(i, j))).then_some(f),
                n_arcs: if f > 0.45 { 1 } else { 2 },
            });
        }
    }
    cells
}

/// Eq (27)'s arcs; ω − δ of amplitude 0.24 deg; S_W crossing 1 at the switch points.
fn trajectory() -> TrajectoryPlot {
    let arcs = vec![[119.6, 151.6], [208.4, 240.4]];
    let on = |nu: f64| arcs.iter().any(|a: &[f64; 2]| a[0] <= nu && nu < a[1]);
    let width = 18.0_f64;
    let hump = |nu: f64, c: f64| (-(nu - c).powi(2) / (2.0 * width * width)).exp();
    let scale = 1.0 / hump(16.0, 0.0);
    let samples = (0..=720)
        .map(|k| {
            let nu = 0.5 * f64::from(k);
            let r = nu.to_radians();
            let delta = 4.8 * nu / 360.0;
            let wmd = 0.24 / 0.65 * r.sin() * (0.5 * r).sin().powi(2);
            TrajectorySample {
                nu_deg: nu,
                tau: f64::from(u8::from(on(nu))),
                a_over_a0: 1.0 + 1.0e-4 * (1.0 - r.cos()),
                e_over_e0: 1.0 - 6.0e-4 * (0.5 * r).sin().powi(2),
                omega_deg: delta + wmd,
                delta_deg: delta,
                omega_minus_delta_deg: wmd,
                s_w: scale * hump(nu, 135.6).max(hump(nu, 224.4)),
                threshold: 1.0,
            }
        })
        .collect();
    TrajectoryPlot {
        title: "SPSD₁: n = 1.8, a_pmin = 0.0794 mm/s² (synthetic data)".into(),
        samples,
        on_arcs_deg: arcs,
        switch_rule: "τ = 1 where S_W > 1 (eq 26)".into(),
    }
}

fn names(paths: &[PathBuf]) -> Vec<String> {
    paths
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn regress_region_figures_are_written_at_full_size() {
    let dir = out_dir("region");
    let cells = on_time();
    let paths = region_figures(&region(), Some(&cells), &dir).unwrap();
    assert_eq!(names(&paths), REGION_FILES);
    for p in &paths {
        assert_eq!(png_size(p), FIGURE_SIZE_PX, "{}", p.display());
    }
    // Without a map: only Figs 5 and 6.
    let dir2 = out_dir("region_nomap");
    let paths = region_figures(&region(), None, &dir2).unwrap();
    assert_eq!(names(&paths), REGION_FILES[..2]);
    std::fs::remove_dir_all(&dir2).unwrap();
    finish(&dir);
}

#[test]
fn regress_trajectory_figures_are_written_at_full_size() {
    let dir = out_dir("trajectory");
    let paths = trajectory_figures(&trajectory(), &dir).unwrap();
    assert_eq!(names(&paths), TRAJECTORY_FILES);
    for p in &paths {
        let want = if p.ends_with("elements.png") {
            ELEMENTS_SIZE_PX
        } else {
            FIGURE_SIZE_PX
        };
        let got = png_size(p);
        assert_eq!(got, want, "{}", p.display());
        assert!(got.0 >= 1200 && got.1 >= 800);
    }
    finish(&dir);
}

#[test]
fn regress_plot_inputs_are_validated_with_the_path() {
    let dir = out_dir("bad");
    let mut c = region();
    c.a_max_mm_s2.pop();
    let err = region_figures(&c, None, &dir).unwrap_err();
    assert!(err.what.contains("a_max_mm_s2 has 30 values"), "{err}");
    assert!(err.path.starts_with(&dir));

    let outside = [OnTimeCell {
        n: 1.5,
        a_pmin_mm_s2: 0.2,
        on_fraction: Some(0.5),
        n_arcs: 1,
    }];
    let err = region_figures(&region(), Some(&outside), &dir).unwrap_err();
    assert!(err.what.contains("inside S"), "{err}");

    let mut t = trajectory();
    t.on_arcs_deg.push([200.0, 100.0]);
    let err = trajectory_figures(&t, &dir).unwrap_err();
    assert!(err.what.contains("on_arcs_deg[2]"), "{err}");
    t.on_arcs_deg.pop();
    t.samples[3].s_w = f64::NAN;
    let err = trajectory_figures(&t, &dir).unwrap_err();
    assert!(err.what.contains("samples[3]"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
