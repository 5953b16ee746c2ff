//! Figures of a minimum-time GEO transfer (`smartdust plot --history FILE`), in the manner
//! of seed 001's Figs 6–8: perigee altitude above GEO and eccentricity against time with
//! the terminal targets, the sail normal's radial / transverse / normal components against
//! time (the whole transfer and its first days), and the osculating elements.
//!
//! Shadow arcs (no thrust) are shaded grey in every panel.

use std::path::{Path, PathBuf};

use super::chart::palette::*;
use super::chart::{Band, Figure, LabelPlace, LegendPos, LineChart, RefLine, Series};
use super::{check_finite, plot_err, PlotError};

/// One sample of the control history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferSample {
    /// Days since the start.
    pub t_days: f64,
    /// Semilatus rectum, km.
    pub p_km: f64,
    pub e: f64,
    /// Perigee radius, km.
    pub rp_km: f64,
    /// In the shadow model's shadow (sail off).
    pub in_shadow: bool,
    /// Sail normal in RTN (radial, transverse, normal); zero in the shadow.
    pub n_rtn: [f64; 3],
    /// Inclination, right ascension of the node and argument of perigee (deg), when the
    /// history carries them.
    pub angles_deg: Option<[f64; 3]>,
}

/// Input of [`transfer_figures`].
#[derive(Debug, Clone, PartialEq)]
pub struct TransferPlot {
    /// Overall title (case, status, t_f).
    pub title: String,
    pub samples: Vec<TransferSample>,
    /// The reference radius the perigee is measured from (r_GEO), km.
    pub r_ref_km: f64,
    /// Terminal perigee target above `r_ref_km`, km (a reference line), if any.
    pub rp_target_above_km: Option<f64>,
    /// Terminal eccentricity bound (a reference line), if any.
    pub e_max: Option<f64>,
}

/// The files [`transfer_figures`] writes, in order (`elements.png` only when every sample
/// has its angles).
pub const TRANSFER_FILES: [&str; 3] = ["perigee_eccentricity.png", "control.png", "elements.png"];

const SIZE_PX: (u32, u32) = (1200, 900);
const ELEMENTS_PX: (u32, u32) = (1200, 1200);
/// Days of the zoomed control panel.
const ZOOM_DAYS: f64 = 3.0;

impl TransferPlot {
    fn validate(&self, path: &Path) -> Result<(), PlotError> {
        if self.samples.len() < 2 {
            return Err(plot_err(
                path,
                format!(
                    "{} sample(s): at least two are needed to draw",
                    self.samples.len()
                ),
            ));
        }
        let col = |f: fn(&TransferSample) -> f64| self.samples.iter().map(f).collect::<Vec<_>>();
        check_finite(path, "t_days", &col(|s| s.t_days))?;
        check_finite(path, "p_km", &col(|s| s.p_km))?;
        check_finite(path, "e", &col(|s| s.e))?;
        check_finite(path, "rp_km", &col(|s| s.rp_km))?;
        for k in 0..3 {
            let v: Vec<f64> = self.samples.iter().map(|s| s.n_rtn[k]).collect();
            check_finite(path, ["n_r", "n_t", "n_n"][k], &v)?;
        }
        if self.samples.windows(2).any(|w| w[1].t_days < w[0].t_days) {
            return Err(plot_err(path, "t_days is not nondecreasing"));
        }
        Ok(())
    }

    fn series(&self, f: impl Fn(&TransferSample) -> f64) -> Vec<(f64, f64)> {
        self.samples.iter().map(|s| (s.t_days, f(s))).collect()
    }

    /// The shadow arcs as `(start, end)` in days: from the first sample in the shadow to
    /// the first lit sample after it.
    pub fn shadow_arcs(&self) -> Vec<(f64, f64)> {
        shadow_arcs_of(self.samples.iter().map(|s| (s.t_days, s.in_shadow)))
    }
}

/// The shadow arcs of samples `(t_days, in_shadow)` as `(start, end)` in days: from the
/// first sample in the shadow to the first lit sample after it (an arc still open at the
/// last sample ends there).
pub(super) fn shadow_arcs_of(samples: impl Iterator<Item = (f64, bool)>) -> Vec<(f64, f64)> {
    let mut arcs = Vec::new();
    let mut start = None;
    let mut last = None;
    for (t, dark) in samples {
        match (dark, start) {
            (true, None) => start = Some(t),
            (false, Some(t0)) => {
                arcs.push((t0, t));
                start = None;
            }
            _ => {}
        }
        last = Some(t);
    }
    if let (Some(t0), Some(t1)) = (start, last) {
        arcs.push((t0, t1));
    }
    arcs
}

/// Shades `arcs` between `lo` and `hi`; the first band carries the legend entry.
pub(super) fn shade(c: &mut LineChart, arcs: &[(f64, f64)], lo: f64, hi: f64) {
    for (k, &(a, b)) in arcs.iter().enumerate() {
        c.bands.push(Band {
            name: if k == 0 {
                "shadow (no thrust)".into()
            } else {
                String::new()
            },
            points: vec![(a, lo, hi), (b, lo, hi)],
            color: GREY,
            opacity: 0.25,
        });
    }
}

/// Largest change between neighbouring samples drawn as one line: the normal jumps at a
/// switch of the cone law's branch, and a line through the jump would be a false
/// (and, drawn thick, a mitred) stroke.
const JUMP: f64 = 0.3;

/// The lit runs of `(t, value, in_shadow)` samples, split at jumps larger than [`JUMP`]
/// (no thrust in the shadow: nothing is drawn there).
fn lit_pieces(pts: &[(f64, f64, bool)]) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for &(t, v, dark) in pts {
        let jump = cur.last().is_some_and(|&(_, u)| (v - u).abs() > JUMP);
        if dark || jump {
            if cur.len() > 1 {
                pieces.push(std::mem::take(&mut cur));
            }
            cur.clear();
        }
        if !dark {
            cur.push((t, v));
        }
    }
    if cur.len() > 1 {
        pieces.push(cur);
    }
    pieces
}

/// Data extent of `v` with 6 % margins (and a floor so a flat curve still has a range).
fn padded(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
        (l.min(x), h.max(x))
    });
    // A flat curve (e.g. the inclination of an in-plane transfer) gets a range of 0.2 %
    // of its value, so its tick labels stay distinct.
    let scale = hi.abs().max(lo.abs());
    let pad = if hi - lo > 1e-6 * scale {
        0.06 * (hi - lo)
    } else {
        (1e-3 * scale).max(1e-9)
    };
    (lo - pad, hi + pad)
}

fn day_chart(title: &str, y_label: &str) -> LineChart {
    let mut c = LineChart::new(title, "time since the start [days]", y_label);
    // Perigee and eccentricity rise towards their targets: the lower right stays free.
    c.legend = LegendPos::LowerRight;
    c
}

/// A panel of `f` against time with the shadow shaded and an optional target line.
/// `labels` = (panel title, y-axis label, series name).
fn element_panel(
    p: &TransferPlot,
    arcs: &[(f64, f64)],
    labels: (&str, &str, &str),
    color: super::chart::Rgb,
    f: impl Fn(&TransferSample) -> f64,
    target: Option<(f64, String)>,
) -> LineChart {
    let (title, y_label, name) = labels;
    let mut c = day_chart(title, y_label);
    let (mut lo, mut hi) = padded(p.samples.iter().map(&f));
    if let Some((v, _)) = &target {
        // Room above the target line for its label.
        let (l2, h2) = (lo.min(*v), hi.max(*v));
        lo = l2 - 0.06 * (h2 - l2);
        hi = h2 + 0.14 * (h2 - l2);
    }
    c.y_range = Some((lo, hi));
    shade(&mut c, arcs, lo, hi);
    c.series.push(Series::line(name, p.series(&f), color));
    if let Some((v, label)) = target {
        c.ref_lines
            .push(RefLine::horizontal(v, label, RED).place(LabelPlace::TopLeft));
    }
    c
}

/// The charts of [`transfer_figures`]: two, or three with the angles.
pub fn transfer_charts(p: &TransferPlot) -> Vec<Figure> {
    let arcs = p.shadow_arcs();
    let titled = |mut f: Figure| {
        f.title = Some(p.title.clone());
        f
    };
    // Fig 6: perigee and eccentricity.
    let rp = element_panel(
        p,
        &arcs,
        (
            "Perigee radius above r_GEO",
            "r_p − r_GEO [km]",
            "r_p − r_GEO",
        ),
        BLUE,
        |s| s.rp_km - p.r_ref_km,
        p.rp_target_above_km.map(|v| (v, format!("target {v} km"))),
    );
    let e = element_panel(
        p,
        &arcs,
        ("Eccentricity", "e [-]", "e"),
        ORANGE,
        |s| s.e,
        p.e_max.map(|v| (v, format!("e_max = {v}"))),
    );
    // Fig 7: the control, whole transfer and its first days.
    let control = |title: &str, t_max: f64| {
        let mut c = day_chart(title, "sail normal, RTN components [-]");
        c.legend = LegendPos::UpperRight;
        c.y_range = Some((-1.1, 1.45));
        let t0 = p.samples[0].t_days;
        c.x_range = Some((t0, t_max));
        let inside = |s: &&TransferSample| s.t_days <= t_max;
        shade(
            &mut c,
            &arcs
                .iter()
                .filter(|a| a.0 <= t_max)
                .map(|&(a, b)| (a, b.min(t_max)))
                .collect::<Vec<_>>(),
            -1.1,
            1.45,
        );
        for (k, (name, color)) in [
            ("n_r (radial)", BLUE),
            ("n_t (transverse)", ORANGE),
            ("n_n (normal)", GREEN),
        ]
        .into_iter()
        .enumerate()
        {
            let pts: Vec<(f64, f64, bool)> = p
                .samples
                .iter()
                .filter(inside)
                .map(|s| (s.t_days, s.n_rtn[k], s.in_shadow))
                .collect();
            for (j, piece) in lit_pieces(&pts).into_iter().enumerate() {
                let label = if j == 0 { name } else { "" };
                c.series.push(Series::line(label, piece, color));
            }
        }
        c
    };
    let t_end = p.samples.last().map_or(0.0, |s| s.t_days);
    let t0 = p.samples[0].t_days;
    let whole = control("Sail normal over the transfer", t_end);
    let zoom = control(
        &format!("Sail normal, first {ZOOM_DAYS} days"),
        (t0 + ZOOM_DAYS).min(t_end),
    );
    let mut figs = vec![
        titled(Figure::stacked(vec![rp, e], vec![1.0, 1.0])),
        titled(Figure::stacked(vec![whole, zoom], vec![1.0, 1.0])),
    ];
    // Fig 8: elements, when the history carries the angles.
    if p.samples.iter().all(|s| s.angles_deg.is_some()) {
        let ang = |k: usize| move |s: &TransferSample| s.angles_deg.map_or(f64::NAN, |a| a[k]);
        // Ω and ω unwrapped (no 360° jumps where they pass 0).
        let mut q = p.clone();
        let mut prev: Option<[f64; 3]> = None;
        for s in &mut q.samples {
            if let (Some(a), Some(b)) = (s.angles_deg.as_mut(), prev) {
                for k in 1..3 {
                    a[k] += 360.0 * ((b[k] - a[k]) / 360.0).round();
                }
            }
            prev = s.angles_deg;
        }
        let p = &q;
        let a = element_panel(
            p,
            &arcs,
            ("Semimajor axis", "a [km]", "a = p / (1 − e²)"),
            BLUE,
            |s| s.p_km / (1.0 - s.e * s.e),
            None,
        );
        let mut i = element_panel(
            p,
            &arcs,
            ("Inclination", "i [deg]", "i"),
            GREEN,
            ang(0),
            None,
        );
        let mut raan = element_panel(
            p,
            &arcs,
            ("Right ascension of the ascending node", "Ω [deg]", "Ω"),
            PURPLE,
            ang(1),
            None,
        );
        let mut argp = element_panel(
            p,
            &arcs,
            ("Argument of perigee", "ω [deg]", "ω"),
            BROWN,
            ang(2),
            None,
        );
        // One legend (on `a`) says what the shading is; the others are named by their axes.
        for c in [&mut i, &mut raan, &mut argp] {
            c.legend = LegendPos::None;
        }
        figs.push(titled(Figure::stacked(
            vec![a, i, raan, argp],
            vec![1.0; 4],
        )));
    }
    figs
}

/// Writes [`TRANSFER_FILES`] (the first two, and `elements.png` when the samples carry
/// their angles) into `out_dir`.
///
/// # Errors
/// [`PlotError`] naming the file, if there are fewer than two samples, a non-finite
/// value, times out of order, or drawing or writing fails.
pub fn transfer_figures(p: &TransferPlot, out_dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(out_dir).map_err(|e| plot_err(out_dir, e.to_string()))?;
    p.validate(&out_dir.join(TRANSFER_FILES[0]))?;
    if let Some(k) = p.samples.iter().position(|s| {
        s.angles_deg
            .is_some_and(|a| a.iter().any(|x| !x.is_finite()))
    }) {
        return Err(plot_err(
            &out_dir.join(TRANSFER_FILES[2]),
            format!("angles of sample {k} are not finite"),
        ));
    }
    transfer_charts(p)
        .iter()
        .zip(TRANSFER_FILES)
        .map(|(fig, name)| {
            let path = out_dir.join(name);
            let (w, h) = if name == "elements.png" {
                ELEMENTS_PX
            } else {
                SIZE_PX
            };
            fig.render_png(&path, w, h)?;
            Ok(path)
        })
        .collect()
}
