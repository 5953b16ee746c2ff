//! Seed 002, Figs 7–9: a solved switching law along ν; the steered sail's cone-angle law.

use std::path::{Path, PathBuf};

use super::axes::*;
use super::chart::*;
use super::{check_finite, plot_err, PlotError, ELEMENTS_SIZE_PX, FIGURE_SIZE_PX};

/// One sample of a solved trajectory along the true anomaly (seed 002, Figs 7–9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectorySample {
    /// True anomaly ν, deg.
    pub nu_deg: f64,
    /// Switching parameter τ (0 = ECS off, 1 = on).
    pub tau: f64,
    /// Semimajor axis over its design value, a/a0 (–).
    pub a_over_a0: f64,
    /// Eccentricity over its design value, e/e0 (–).
    pub e_over_e0: f64,
    /// Argument of perigee ω, deg.
    pub omega_deg: f64,
    /// Earth–Sun direction angle δ, deg.
    pub delta_deg: f64,
    /// ω − δ, deg (Fig 9).
    pub omega_minus_delta_deg: f64,
    /// Switching function S_W = ∂H/∂τ (eq 19) (–).
    pub s_w: f64,
    /// The value S_W is compared with (1 for the minimum-on-time law, eq 26).
    pub threshold: f64,
}

/// A solved switching law ready to plot.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryPlot {
    /// Overall title of every figure (the design, e.g. "SPSD₁: n = 1.8, a_pmin = …").
    pub title: String,
    /// Samples, ν increasing over `[0, 360]` deg.
    pub samples: Vec<TrajectorySample>,
    /// ECS-on arcs `[ν_on, ν_off)`, deg, e.g. eq (27): `[119.6, 151.6)`, `[208.4, 240.4)`.
    pub on_arcs_deg: Vec<[f64; 2]>,
    /// The switching rule in words, e.g. "τ = 1 where S_W > 1".
    pub switch_rule: String,
}

/// File names written by [`trajectory_figures`], in order.
pub const TRAJECTORY_FILES: [&str; 5] = [
    "tau.png",
    "elements.png",
    "omega_delta.png",
    "omega_minus_delta.png",
    "switching.png",
];

impl TrajectoryPlot {
    fn validate(&self, path: &Path) -> Result<(), PlotError> {
        if self.samples.len() < 2 {
            return Err(plot_err(
                path,
                format!("need ≥ 2 trajectory samples, got {}", self.samples.len()),
            ));
        }
        for (i, s) in self.samples.iter().enumerate() {
            check_finite(
                path,
                &format!("samples[{i}]"),
                &[
                    s.nu_deg,
                    s.tau,
                    s.a_over_a0,
                    s.e_over_e0,
                    s.omega_deg,
                    s.delta_deg,
                    s.omega_minus_delta_deg,
                    s.s_w,
                    s.threshold,
                ],
            )?;
        }
        if let Some((i, a)) = self
            .on_arcs_deg
            .iter()
            .enumerate()
            .find(|(_, a)| !(a[0].is_finite() && a[1].is_finite() && a[0] < a[1]))
        {
            return Err(plot_err(
                path,
                format!("on_arcs_deg[{i}] = {a:?} is not an interval [on, off) with on < off"),
            ));
        }
        Ok(())
    }

    fn series(&self, name: &str, f: impl Fn(&TrajectorySample) -> f64, color: Rgb) -> Series {
        Series::line(
            name,
            self.samples.iter().map(|s| (s.nu_deg, f(s))).collect(),
            color,
        )
    }

    /// A ν-chart (0..360 deg, ticks every 60) with the on-arcs shaded over `y_range`.
    fn nu_chart(
        &self,
        title: &str,
        y_label: &str,
        y_range: (f64, f64),
        shade_label: &str,
    ) -> LineChart {
        let mut c = LineChart::new(title, "true anomaly ν [deg]", y_label);
        c.x_range = Some((0.0, 360.0));
        c.x_tick_step = Some(60.0);
        c.y_range = Some(y_range);
        c.bands = self
            .on_arcs_deg
            .iter()
            .enumerate()
            .map(|(k, a)| Band {
                name: if k == 0 {
                    shade_label.to_string()
                } else {
                    String::new()
                },
                points: vec![(a[0], y_range.0, y_range.1), (a[1], y_range.0, y_range.1)],
                color: palette::GREEN,
                opacity: 0.16,
            })
            .collect();
        c
    }

    /// Data extent of `f` over the samples, padded by `margin` below and `top` above.
    fn range_of(
        &self,
        fs: &[&dyn Fn(&TrajectorySample) -> f64],
        margin: f64,
        top: f64,
    ) -> (f64, f64) {
        let (lo, hi) = self
            .samples
            .iter()
            .flat_map(|s| fs.iter().map(move |f| f(s)))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(v), h.max(v))
            });
        let (lo, hi) = padded(lo, hi, 0.0);
        let span = hi - lo;
        (lo - margin * span, hi + top * span)
    }
}

/// The figures of a solved switching law (seed 002, Figs 7–9), without file access:
/// `[τ(ν), a/a0 and e/e0, ω and δ, ω − δ, S_W]`.
pub fn trajectory_charts(t: &TrajectoryPlot) -> [Figure; 5] {
    use palette::*;
    let on_label = "ECS on (τ = 1)";
    let titled = |mut f: Figure| {
        f.title = Some(t.title.clone());
        f
    };

    // Fig 7: τ(ν) as an exact step from the arcs, switch angles labelled.
    let mut tau = t.nu_chart(
        "Optimal switching law τ(ν)",
        "switching parameter τ [-]",
        (-0.08, 1.3),
        on_label,
    );
    let mut step = vec![(0.0, 0.0)];
    for a in &t.on_arcs_deg {
        step.push((a[0], 1.0));
        step.push((a[1], 0.0));
    }
    step.push((360.0, 0.0));
    tau.series.push(Series::line("τ(ν)", step, BLUE).step());
    // Arc starts labelled left of the switch, ends right; a label that would overlap the
    // one before it (a short gap between arcs) is lifted a line.
    let px_per_deg = 1030.0 / 360.0;
    let label_px = 70.0;
    let mut last: Option<(f64, i32)> = None; // right edge (px from ν = 0) and offset y
    for a in &t.on_arcs_deg {
        for (v, dx) in [(a[0], -74), (a[1], 8)] {
            let left = v * px_per_deg + dx as f64;
            let dy = match last {
                Some((right, y)) if left < right + 4.0 => y - 30,
                _ => -34,
            };
            last = Some((left + label_px, dy));
            tau.annotations.push(Annotation {
                at: (v, 1.0),
                text: format!("{v:.1}°"),
                offset_px: (dx, dy),
                color: BLACK,
            });
        }
    }
    let on_total: f64 = t.on_arcs_deg.iter().map(|a| a[1] - a[0]).sum();
    tau.labels.push(TextLabel::new(
        (180.0, 1.22),
        format!(
            "ECS on for {on_total:.1}° of 360° ({:.1} %), {} arc{}",
            100.0 * on_total / 360.0,
            t.on_arcs_deg.len(),
            if t.on_arcs_deg.len() == 1 { "" } else { "s" }
        ),
        22,
        BLACK,
    ));
    tau.legend = LegendPos::MiddleRight;

    // Fig 8: a/a0 and e/e0, one panel each.
    let fa = |s: &TrajectorySample| s.a_over_a0;
    let fe = |s: &TrajectorySample| s.e_over_e0;
    let mut a = t.nu_chart(
        "Semimajor axis",
        "a / a0 [-]",
        t.range_of(&[&fa], 0.08, 0.35),
        on_label,
    );
    a.series.push(t.series("a / a0", fa, BLUE));
    a.legend = LegendPos::UpperRight;
    let mut e = t.nu_chart(
        "Eccentricity",
        "e / e0 [-]",
        t.range_of(&[&fe], 0.08, 0.35),
        on_label,
    );
    e.series.push(t.series("e / e0", fe, ORANGE));
    e.legend = LegendPos::UpperRight;

    // Fig 8: ω and δ.
    let fw = |s: &TrajectorySample| s.omega_deg;
    let fd = |s: &TrajectorySample| s.delta_deg;
    let mut wd = t.nu_chart(
        "Argument of perigee ω and Earth–Sun angle δ",
        "angle [deg]",
        t.range_of(&[&fw, &fd], 0.06, 0.25),
        on_label,
    );
    wd.series.push(t.series("ω, argument of perigee", fw, BLUE));
    wd.series.push(
        t.series("δ, Earth–Sun direction", fd, RED)
            .dashed()
            .width(2),
    );

    // Fig 9: ω − δ with its extremum.
    let fwd = |s: &TrajectorySample| s.omega_minus_delta_deg;
    let mut wmd = t.nu_chart(
        "Apse line vs Earth–Sun direction: ω − δ",
        "ω − δ [deg]",
        t.range_of(&[&fwd, &|_| 0.0], 0.3, 0.3),
        on_label,
    );
    wmd.series.push(t.series("ω − δ", fwd, PURPLE));
    wmd.ref_lines.push(RefLine::horizontal(0.0, "", GREY));
    if let Some(peak) = t.samples.iter().max_by(|p, q| {
        p.omega_minus_delta_deg
            .abs()
            .total_cmp(&q.omega_minus_delta_deg.abs())
    }) {
        // The label sits beyond the extremum (above a maximum, below a minimum),
        // shifted inwards near the ends of the axis.
        let at = (peak.nu_deg, peak.omega_minus_delta_deg);
        let dx = (((180.0 - peak.nu_deg) / 180.0) * 120.0).round() as i32;
        let dy = if at.1 >= 0.0 { -36 } else { 36 };
        wmd.annotations.push(Annotation {
            at,
            text: String::new(),
            offset_px: (0, 0),
            color: BLACK,
        });
        wmd.labels.push(TextLabel {
            offset_px: (dx, dy),
            background: Some(Rgb(255, 255, 255)),
            ..TextLabel::new(
                at,
                format!("max |ω − δ| = {:.3} deg at ν = {:.1} deg", at.1.abs(), at.0),
                22,
                BLACK,
            )
        });
    }
    wmd.legend = LegendPos::UpperRight;

    // S_W(ν) against its threshold.
    let fs = |s: &TrajectorySample| s.s_w;
    let ft = |s: &TrajectorySample| s.threshold;
    let mut sw = t.nu_chart(
        "Switching function S_W(ν) and threshold",
        "S_W = ∂H/∂τ [-]",
        t.range_of(&[&fs, &ft], 0.08, 0.35),
        &format!("ECS on: {}", t.switch_rule),
    );
    sw.series.push(t.series("S_W(ν)", fs, BLUE));
    let thr = t.samples[0].threshold;
    if t.samples.iter().all(|s| s.threshold == thr) {
        sw.ref_lines.push(RefLine::horizontal(
            thr,
            format!("threshold S_W = {thr}"),
            RED,
        ));
    } else {
        sw.series
            .push(t.series("threshold", ft, RED).dashed().width(2));
    }
    sw.legend = LegendPos::UpperLeft;

    [
        titled(Figure::single(tau)),
        titled(Figure::stacked(vec![a, e], vec![1.0, 1.0])),
        titled(Figure::single(wd)),
        titled(Figure::single(wmd)),
        titled(Figure::single(sw)),
    ]
}

/// Draw the figures of a solved switching law (seed 002, Figs 7–9) into `out_dir`
/// (created if missing) and return the paths, in the order of [`TRAJECTORY_FILES`]:
/// `tau.png`, `elements.png`, `omega_delta.png`, `omega_minus_delta.png`,
/// `switching.png`.
///
/// # Errors
/// [`PlotError`] naming the file, if there are fewer than two samples, a non-finite
/// value, an on-arc with `on ≥ off`, or drawing or writing fails.
pub fn trajectory_figures(t: &TrajectoryPlot, out_dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(out_dir).map_err(|e| plot_err(out_dir, e.to_string()))?;
    t.validate(&out_dir.join(TRAJECTORY_FILES[0]))?;
    trajectory_charts(t)
        .iter()
        .zip(TRAJECTORY_FILES)
        .map(|(fig, name)| {
            let path = out_dir.join(name);
            let (w, h) = if name == "elements.png" {
                ELEMENTS_SIZE_PX
            } else {
                FIGURE_SIZE_PX
            };
            fig.render_png(&path, w, h)?;
            Ok(path)
        })
        .collect()
}

/// One sample of a steered-sail law for [`steered_figures`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeredPlotSample {
    pub nu_deg: f64,
    pub alpha_deg: f64,
    pub omega_minus_delta_deg: f64,
}

/// The steered sail's cone-angle law `α(ν)` (`alpha.png`) and `ω − δ`
/// (`omega_minus_delta.png`).
pub fn steered_figures(
    title: &str,
    samples: &[SteeredPlotSample],
    out_dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    use palette::*;
    let mut out = Vec::new();
    let mut a = LineChart::new(
        format!("Cone angle α(ν) — {title}"),
        "true anomaly ν [deg]",
        "cone angle α [deg] (from the Sun→sail line)",
    );
    a.series = vec![Series::line(
        "α(ν), locally optimal law on the costate primer vector",
        samples.iter().map(|s| (s.nu_deg, s.alpha_deg)).collect(),
        BLUE,
    )];
    a.x_range = Some((0.0, 360.0));
    a.x_tick_step = Some(60.0);
    a.legend = LegendPos::UpperRight;
    let p = out_dir.join("alpha.png");
    a.render_png(&p, FIGURE_SIZE_PX.0, FIGURE_SIZE_PX.1)?;
    out.push(p);
    let mut w = LineChart::new(
        format!("ω − δ — {title}"),
        "true anomaly ν [deg]",
        "ω − δ [deg]",
    );
    w.series = vec![Series::line(
        "ω − δ",
        samples
            .iter()
            .map(|s| (s.nu_deg, s.omega_minus_delta_deg))
            .collect(),
        RED,
    )];
    w.x_range = Some((0.0, 360.0));
    w.x_tick_step = Some(60.0);
    w.legend = LegendPos::UpperRight;
    let p = out_dir.join("omega_minus_delta.png");
    w.render_png(&p, FIGURE_SIZE_PX.0, FIGURE_SIZE_PX.1)?;
    out.push(p);
    Ok(out)
}
