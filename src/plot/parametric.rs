//! Seed 000's parametric figures (Figs 19–22): the change of an element after the run
//! against the initial altitude, one curve per characteristic acceleration, one panel per
//! (LTAN, solar activity); and the curves of one `a_c` overlaid.

use std::path::{Path, PathBuf};

use super::chart::{palette, ColorBar, Figure, LegendPos, LineChart, Marker, RefLine, Series};
use super::PlotError;

/// One curve: legend label, the value that picks its colour, `(h0 km, change)` points.
#[derive(Debug, Clone, PartialEq)]
pub struct ParametricCurve {
    pub label: String,
    pub shade: f64,
    pub points: Vec<(f64, f64)>,
}

/// One panel: title and curves.
#[derive(Debug, Clone, PartialEq)]
pub struct ParametricPanel {
    pub title: String,
    pub curves: Vec<ParametricCurve>,
}

/// Plot input: the grid figure's panels (row-major, two columns), the overlay panel,
/// the y label (with unit) and the file stem (`delta_a`, `delta_i`).
#[derive(Debug, Clone, PartialEq)]
pub struct ParametricPlot {
    pub title: String,
    pub y_label: String,
    pub stem: String,
    pub panels: Vec<ParametricPanel>,
    pub overlay: ParametricPanel,
    /// Colour-scale range of the curves' `shade` and its label (`a_c (mm/s²)`).
    pub shade_range: (f64, f64),
    /// The grid's altitude range (km), the x axis of every panel; `None`: the data's.
    pub h0_range_km: Option<(f64, f64)>,
    /// Legend position, above the curves (the y axis gets head room for it). A panel
    /// of more than four curves has a colour bar of `a_c` instead.
    pub legend: LegendPos,
}

/// Curves per panel up to which a legend names them; with more, a colour bar does.
const MAX_LEGEND_CURVES: usize = 4;
/// Share of the data's y span added above it so the legend sits clear of the curves.
const LEGEND_HEADROOM: f64 = 0.4;

fn panel(
    p: &ParametricPanel,
    y_label: &str,
    legend: LegendPos,
    color: &dyn Fn(usize, f64) -> super::chart::Rgb,
    bar: Option<&ColorBar>,
) -> LineChart {
    let mut c = LineChart::new(p.title.clone(), "initial altitude h0 (km)", y_label);
    for (k, curve) in p.curves.iter().enumerate() {
        c.series.push(
            Series::line(
                curve.label.clone(),
                curve.points.clone(),
                color(k, curve.shade),
            )
            .line_markers(Marker::Circle)
            .marker_size(3),
        );
    }
    c.ref_lines
        .push(RefLine::horizontal(0.0, "", palette::GREY));
    match bar {
        Some(b) if p.curves.len() > MAX_LEGEND_CURVES => {
            c.legend = LegendPos::None;
            c.color_bar = Some(b.clone());
        }
        _ => {
            c.legend = legend;
            c.y_range = headroom(p);
        }
    }
    c
}

/// The y range of a panel's points (and 0) with [`LEGEND_HEADROOM`] above and 6 % below;
/// `None` (the renderer's own) when there is nothing finite to span.
fn headroom(p: &ParametricPanel) -> Option<(f64, f64)> {
    let ys = p
        .curves
        .iter()
        .flat_map(|c| c.points.iter().map(|&(_, y)| y))
        .filter(|y| y.is_finite());
    let (lo, hi) = ys.fold((0.0_f64, 0.0_f64), |(lo, hi), y| (lo.min(y), hi.max(y)));
    let span = hi - lo;
    (span > 0.0).then_some((lo - 0.06 * span, hi + LEGEND_HEADROOM * span))
}

/// Viridis stopped at 85 % of its scale (its top is pale yellow and would not show on
/// white), stretched over the `a_c` range: the curves' colours and their colour bar.
fn shade_bar(lo: f64, hi: f64) -> ColorBar {
    let full = ColorBar::viridis("", 0.0, 1.0);
    let stops = (0..9)
        .map(|k| full.color_at(0.85 * f64::from(k) / 8.0))
        .collect();
    ColorBar {
        stops,
        ..ColorBar::viridis("a_c (mm/s²)", lo, hi)
    }
}

/// Draws `<stem>.png` (the grid of panels) and `<stem>_overlay.png` into `out_dir`.
///
/// # Errors
/// [`PlotError`] when a file cannot be drawn or written.
pub fn parametric_figures(p: &ParametricPlot, out_dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let (lo, hi) = p.shade_range;
    let bar = shade_bar(lo, hi);
    let by_shade = |_: usize, s: f64| bar.color_at(s);
    // A colour bar needs a range; one `a_c` has a legend instead.
    let grid_bar = (hi > lo).then_some(&bar);
    // One altitude axis for every panel (the grid's), so a panel whose low points
    // re-entered still lines up with its neighbours and shows where they are missing.
    let x_range = p
        .h0_range_km
        .filter(|(a, b)| a.is_finite() && b.is_finite() && a < b);
    let with_x = |mut c: LineChart| {
        c.x_range = x_range;
        c
    };
    let grid = Figure {
        title: Some(p.title.clone()),
        panels: p
            .panels
            .iter()
            .map(|q| with_x(panel(q, &p.y_label, p.legend, &by_shade, grid_bar)))
            .collect(),
        columns: 2,
        row_weights: Vec::new(),
    };
    let rows = p.panels.len().div_ceil(2).max(1) as u32;
    let main = out_dir.join(format!("{}.png", p.stem));
    grid.render_png(&main, 1600, 120 + 560 * rows)?;
    let fixed = [
        palette::BLUE,
        palette::RED,
        palette::GREEN,
        palette::ORANGE,
        palette::PURPLE,
        palette::BROWN,
    ];
    let by_index = |k: usize, _: f64| fixed[k % fixed.len()];
    let mut over = Figure::single(with_x(panel(
        &p.overlay, &p.y_label, p.legend, &by_index, None,
    )));
    over.title = Some(p.title.clone());
    let second = out_dir.join(format!("{}_overlay.png", p.stem));
    over.render_png(&second, 1100, 760)?;
    Ok(vec![main, second])
}
