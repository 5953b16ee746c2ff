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
    /// Legend position (Δa rises to the right: upper left is free; Δi is flat: middle).
    pub legend: LegendPos,
}

fn panel(
    p: &ParametricPanel,
    y_label: &str,
    legend: LegendPos,
    color: &dyn Fn(usize, f64) -> super::chart::Rgb,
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
    c.legend = legend;
    c
}

/// Draws `<stem>.png` (the grid of panels) and `<stem>_overlay.png` into `out_dir`.
///
/// # Errors
/// [`PlotError`] when a file cannot be drawn or written.
pub fn parametric_figures(p: &ParametricPlot, out_dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let scale = ColorBar::viridis("", p.shade_range.0, p.shade_range.1);
    // Viridis' top is pale yellow: stop at 85 % of the scale so every curve shows on white.
    let (lo, hi) = p.shade_range;
    let by_shade = |_: usize, s: f64| {
        let u = if hi > lo { (s - lo) / (hi - lo) } else { 0.0 };
        scale.color_at(lo + 0.85 * u * (hi - lo))
    };
    let grid = Figure {
        title: Some(p.title.clone()),
        panels: p
            .panels
            .iter()
            .map(|q| panel(q, &p.y_label, p.legend, &by_shade))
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
    let mut over = Figure::single(panel(&p.overlay, &p.y_label, p.legend, &by_index));
    over.title = Some(p.title.clone());
    let second = out_dir.join(format!("{}_overlay.png", p.stem));
    over.render_png(&second, 1100, 760)?;
    Ok(vec![main, second])
}
