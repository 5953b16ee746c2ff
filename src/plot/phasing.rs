//! Figures of a minimum-time GEO slot rendezvous (`smartdust plot CASE --history FILE` on
//! a `min_time_phasing` case), in the manner of seed 001's Figs 9–10: the phase error,
//! semi-major axis, eccentricity and inclination against time with their terminal
//! bounds (Fig 9), and the sail normal's radial and transverse components against time,
//! the whole transfer and its first days (Fig 10). Shadow arcs are shaded grey.

use std::path::{Path, PathBuf};

use super::chart::palette::*;
use super::chart::{Figure, LabelPlace, LegendPos, LineChart, RefLine, Series};
use super::transfer::{shade, shadow_arcs_of};
use super::{check_finite, plot_err, PlotError};

/// One sample of the rendezvous history (the columns `smartdust solve --csv` writes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhasingSample {
    pub t_days: f64,
    pub a_km: f64,
    pub e: f64,
    pub i_deg: f64,
    /// Phase error, wrapped to [−180°, 180°).
    pub phi_deg: f64,
    pub in_shadow: bool,
    /// Sail normal in RTN; zero in the shadow.
    pub u_rtn: [f64; 3],
}

/// Input of [`phasing_figures`].
#[derive(Debug, Clone, PartialEq)]
pub struct PhasingPlot {
    pub title: String,
    pub samples: Vec<PhasingSample>,
    /// `a*` (r_GEO), km: the semi-major axis is drawn as `a − a*`.
    pub a_target_km: f64,
    pub e_max: f64,
    pub phi_tol_deg: f64,
}

/// The files [`phasing_figures`] writes, in order.
pub const PHASING_FILES: [&str; 2] = ["rendezvous.png", "control.png"];

const SIZE_PX: (u32, u32) = (1200, 1200);
const CONTROL_PX: (u32, u32) = (1200, 900);
/// Days of the zoomed control panel.
const ZOOM_DAYS: f64 = 3.0;

fn shadow_arcs(p: &PhasingPlot) -> Vec<(f64, f64)> {
    shadow_arcs_of(p.samples.iter().map(|s| (s.t_days, s.in_shadow)))
}

/// Splits `(t, v)` where `v` jumps by more than `jump` (the wrap of the phase at ±180°,
/// the sail normal's branch switches) or the sample is `skip`ped (the shadow).
fn pieces(pts: &[(f64, f64, bool)], jump: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for &(t, v, skip) in pts {
        let jumped = cur.last().is_some_and(|&(_, u)| (v - u).abs() > jump);
        if skip || jumped {
            if cur.len() > 1 {
                out.push(std::mem::take(&mut cur));
            }
            cur.clear();
        }
        if !skip {
            cur.push((t, v));
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let pad = if hi - lo > 1e-9 * hi.abs().max(lo.abs()) {
        0.08 * (hi - lo)
    } else {
        1e-3 * hi.abs().max(1e-6)
    };
    (lo - pad, hi + pad)
}

/// A panel of `f` against time, with the bounds `refs` (value, label) drawn and inside
/// its range.
fn panel(
    p: &PhasingPlot,
    arcs: &[(f64, f64)],
    labels: (&str, &str, &str),
    color: super::chart::Rgb,
    f: impl Fn(&PhasingSample) -> f64,
    jump: f64,
    refs: &[(f64, String)],
) -> LineChart {
    let (title, y_label, name) = labels;
    let mut c = LineChart::new(title, "time since the start [days]", y_label);
    c.legend = LegendPos::UpperRight;
    let vals = p.samples.iter().map(&f).chain(refs.iter().map(|r| r.0));
    let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
        (l.min(x), h.max(x))
    });
    let (lo, hi) = padded(lo, hi);
    // Room at the top for the legend and the bound labels.
    let hi = hi + 0.15 * (hi - lo);
    c.y_range = Some((lo, hi));
    shade(&mut c, arcs, lo, hi);
    let pts: Vec<(f64, f64, bool)> = p.samples.iter().map(|s| (s.t_days, f(s), false)).collect();
    for (j, piece) in pieces(&pts, jump).into_iter().enumerate() {
        c.series
            .push(Series::line(if j == 0 { name } else { "" }, piece, color));
    }
    for (v, label) in refs {
        c.ref_lines
            .push(RefLine::horizontal(*v, label.clone(), RED).place(LabelPlace::TopLeft));
    }
    c
}

/// The two figures of [`phasing_figures`].
pub fn phasing_charts(p: &PhasingPlot) -> Vec<Figure> {
    let arcs = shadow_arcs(p);
    let tol = p.phi_tol_deg;
    let phi = panel(
        p,
        &arcs,
        (
            "Phase error (Earth-fixed longitude minus the slot's)",
            "φ [deg]",
            "φ",
        ),
        BLUE,
        |s| s.phi_deg,
        180.0,
        &[(tol, format!("±{tol}°")), (-tol, String::new())],
    );
    let mut a = panel(
        p,
        &arcs,
        ("Semi-major axis", "a − r_GEO [km]", "a − r_GEO"),
        ORANGE,
        |s| s.a_km - p.a_target_km,
        f64::INFINITY,
        &[(0.0, "a_f = r_GEO".into())],
    );
    let mut e = panel(
        p,
        &arcs,
        ("Eccentricity", "e [-]", "e"),
        GREEN,
        |s| s.e,
        f64::INFINITY,
        &[(p.e_max, format!("e_max = {:.6}", p.e_max))],
    );
    let mut i = panel(
        p,
        &arcs,
        ("Inclination", "i [deg]", "i"),
        PURPLE,
        |s| s.i_deg,
        f64::INFINITY,
        &[],
    );
    for c in [&mut a, &mut e, &mut i] {
        c.legend = LegendPos::None;
    }
    let control = |title: &str, t_max: f64| {
        let mut c = LineChart::new(
            title,
            "time since the start [days]",
            "sail normal, RTN components [-]",
        );
        c.legend = LegendPos::UpperRight;
        c.y_range = Some((-1.1, 1.45));
        c.x_range = Some((p.samples[0].t_days, t_max));
        let clipped: Vec<(f64, f64)> = arcs
            .iter()
            .filter(|a| a.0 <= t_max)
            .map(|&(a, b)| (a, b.min(t_max)))
            .collect();
        shade(&mut c, &clipped, -1.1, 1.45);
        for (k, (name, color)) in [("u_r (radial)", BLUE), ("u_s (transverse)", ORANGE)]
            .into_iter()
            .enumerate()
        {
            let pts: Vec<(f64, f64, bool)> = p
                .samples
                .iter()
                .filter(|s| s.t_days <= t_max)
                .map(|s| (s.t_days, s.u_rtn[k], s.in_shadow))
                .collect();
            for (j, piece) in pieces(&pts, 0.3).into_iter().enumerate() {
                c.series
                    .push(Series::line(if j == 0 { name } else { "" }, piece, color));
            }
        }
        c
    };
    let t0 = p.samples[0].t_days;
    let t_end = p.samples.last().map_or(t0, |s| s.t_days);
    let whole = control("Sail normal over the rendezvous", t_end);
    let zoom = control(
        &format!("Sail normal, first {ZOOM_DAYS} days"),
        (t0 + ZOOM_DAYS).min(t_end),
    );
    let titled = |mut f: Figure| {
        f.title = Some(p.title.clone());
        f
    };
    vec![
        titled(Figure::stacked(vec![phi, a, e, i], vec![1.0; 4])),
        titled(Figure::stacked(vec![whole, zoom], vec![1.0, 1.0])),
    ]
}

/// Writes [`PHASING_FILES`] into `out_dir`.
///
/// # Errors
/// [`PlotError`] naming the file, if there are fewer than two samples, a non-finite
/// value, times out of order, or drawing or writing fails.
pub fn phasing_figures(p: &PhasingPlot, out_dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(out_dir).map_err(|e| plot_err(out_dir, e.to_string()))?;
    let first = out_dir.join(PHASING_FILES[0]);
    if p.samples.len() < 2 {
        return Err(plot_err(&first, "at least two samples are needed to draw"));
    }
    let col = |f: fn(&PhasingSample) -> f64| p.samples.iter().map(f).collect::<Vec<_>>();
    check_finite(&first, "t_days", &col(|s| s.t_days))?;
    check_finite(&first, "a_km", &col(|s| s.a_km))?;
    check_finite(&first, "e", &col(|s| s.e))?;
    check_finite(&first, "i_deg", &col(|s| s.i_deg))?;
    check_finite(&first, "phi_deg", &col(|s| s.phi_deg))?;
    for k in 0..3 {
        let v: Vec<f64> = p.samples.iter().map(|s| s.u_rtn[k]).collect();
        check_finite(&first, ["u_r", "u_s", "u_w"][k], &v)?;
    }
    if p.samples.windows(2).any(|w| w[1].t_days < w[0].t_days) {
        return Err(plot_err(&first, "t_days is not nondecreasing"));
    }
    phasing_charts(p)
        .iter()
        .zip(PHASING_FILES)
        .map(|(fig, name)| {
            let path = out_dir.join(name);
            let (w, h) = if name == "control.png" {
                CONTROL_PX
            } else {
                SIZE_PX
            };
            fig.render_png(&path, w, h)?;
            Ok(path)
        })
        .collect()
}
