//! PNG figures: the only drawing code in the crate.
//!
//! Pure functions from data to image files, built on plotters 0.3 (bitmap backend,
//! `ab_glyph` text). The font is the embedded `assets/DejaVuSans.ttf`, registered once
//! as `"sans-serif"`; system fonts are never looked up.
//!
//! The building blocks are general and reused by every figure of the crate:
//!
//! - [`Series`]: named points drawn as a line, dashed line, step line or markers;
//! - [`Band`]: a shaded region between two curves (e.g. the admissible `a_pmin` interval);
//! - [`RefLine`] and [`Annotation`]: reference lines and labelled points;
//! - [`LineChart`]: one panel (title, axis labels with units, legend);
//! - [`CellSet`] and [`ColorBar`]: heat-map cells (optionally outlined or crossed) and
//!   their colour scale; [`TextLabel`]: free text, optionally boxed;
//! - [`LineChart`]: one panel (title, axis labels with units, legend, optional fixed
//!   tick spacing);
//! - [`Figure`]: panels on a grid with optional row weights, rendered by
//!   [`Figure::render_png`].
//!
//! [`analytic_figures`] draws Figs 10–13 of seed 002 from an
//! [`AnalyticReport`](crate::analytic::AnalyticReport); [`region_figures`] (Figs 5–6
//! and the on-time map over S) and [`trajectory_figures`] (Figs 7–9) draw from plain
//! plot-input types ([`RegionCurves`], [`OnTimeCell`], [`TrajectoryPlot`]), so that
//! drawing never depends on solver internals.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle, RGBColor};
use thiserror::Error;

use crate::analytic::AnalyticReport;

/// A figure could not be drawn or written.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("cannot draw {}: {what}", path.display())]
pub struct PlotError {
    /// The file that was being written.
    pub path: PathBuf,
    /// What went wrong.
    pub what: String,
}

fn plot_err(path: &Path, what: impl Into<String>) -> PlotError {
    PlotError {
        path: path.to_path_buf(),
        what: what.into(),
    }
}

const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static FONT_REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();

/// Register the embedded DejaVu Sans as `"sans-serif"` (once per process).
fn ensure_font(path: &Path) -> Result<(), PlotError> {
    FONT_REGISTERED
        .get_or_init(|| {
            register_font(FONT, FontStyle::Normal, FONT_BYTES)
                .map_err(|_| "embedded font assets/DejaVuSans.ttf is not a valid font".to_string())
        })
        .clone()
        .map_err(|what| plot_err(path, what))
}

// ---------------------------------------------------------------------------------------
// Styles
// ---------------------------------------------------------------------------------------

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    fn color(self) -> RGBColor {
        RGBColor(self.0, self.1, self.2)
    }
}

/// A qualitative palette (the "tab10" colours), for consistent figures.
pub mod palette {
    use super::Rgb;
    /// Blue.
    pub const BLUE: Rgb = Rgb(31, 119, 180);
    /// Orange.
    pub const ORANGE: Rgb = Rgb(255, 127, 14);
    /// Green.
    pub const GREEN: Rgb = Rgb(44, 160, 44);
    /// Red.
    pub const RED: Rgb = Rgb(214, 39, 40);
    /// Purple.
    pub const PURPLE: Rgb = Rgb(148, 103, 189);
    /// Brown.
    pub const BROWN: Rgb = Rgb(140, 86, 75);
    /// Grey.
    pub const GREY: Rgb = Rgb(127, 127, 127);
    /// Black.
    pub const BLACK: Rgb = Rgb(0, 0, 0);
}

/// A point marker shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// Filled circle.
    Circle,
    /// Hollow circle.
    Ring,
    /// Filled square.
    Square,
    /// Filled triangle.
    Triangle,
    /// Cross (×).
    Cross,
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Draw {
    /// Straight segments through the points.
    Line,
    /// Dashed segments through the points.
    Dashed,
    /// Piecewise constant: each point's y holds until the next point's x (e.g. τ(ν)).
    Step,
    /// Markers only.
    Markers(Marker),
    /// Line and markers.
    LineMarkers(Marker),
}

/// Series appearance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeriesStyle {
    /// Colour.
    pub color: Rgb,
    /// Line width, px.
    pub width: u32,
    /// Drawing kind.
    pub draw: Draw,
    /// Marker radius, px.
    pub marker_size: u32,
}

/// A named set of `(x, y)` points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label (empty: not in the legend).
    pub name: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Appearance.
    pub style: SeriesStyle,
}

impl Series {
    /// A solid line, 3 px.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>, color: Rgb) -> Self {
        Self {
            name: name.into(),
            points,
            style: SeriesStyle {
                color,
                width: 3,
                draw: Draw::Line,
                marker_size: 5,
            },
        }
    }
    /// Draw as a dashed line.
    pub fn dashed(mut self) -> Self {
        self.style.draw = Draw::Dashed;
        self
    }
    /// Draw as a step line.
    pub fn step(mut self) -> Self {
        self.style.draw = Draw::Step;
        self
    }
    /// Draw markers only.
    pub fn markers(mut self, marker: Marker) -> Self {
        self.style.draw = Draw::Markers(marker);
        self
    }
    /// Draw line and markers.
    pub fn line_markers(mut self, marker: Marker) -> Self {
        self.style.draw = Draw::LineMarkers(marker);
        self
    }
    /// Set the line width, px.
    pub fn width(mut self, width: u32) -> Self {
        self.style.width = width;
        self
    }
    /// Set the marker radius, px.
    pub fn marker_size(mut self, size: u32) -> Self {
        self.style.marker_size = size;
        self
    }
}

/// A shaded region between `y_lo(x)` and `y_hi(x)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Legend label (empty: not in the legend).
    pub name: String,
    /// `(x, y_lo, y_hi)`, in drawing order.
    pub points: Vec<(f64, f64, f64)>,
    /// Fill colour.
    pub color: Rgb,
    /// Fill opacity in `[0, 1]`.
    pub opacity: f64,
}

/// Orientation of a reference line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Orientation {
    /// `x = value`.
    Vertical,
    /// `y = value`.
    Horizontal,
}

/// A dashed reference line across the plot, with an optional label at its end.
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    /// Vertical or horizontal.
    pub orientation: Orientation,
    /// Position in data coordinates.
    pub value: f64,
    /// Label drawn next to the line (empty: none).
    pub label: String,
    /// Where the label goes.
    pub label_place: LabelPlace,
    /// Colour.
    pub color: Rgb,
}

impl RefLine {
    /// A vertical line `x = value`, label at the top, right of the line.
    pub fn vertical(value: f64, label: impl Into<String>, color: Rgb) -> Self {
        Self {
            orientation: Orientation::Vertical,
            value,
            label: label.into(),
            label_place: LabelPlace::TopRight,
            color,
        }
    }
    /// A horizontal line `y = value`, label at the right end, above the line.
    pub fn horizontal(value: f64, label: impl Into<String>, color: Rgb) -> Self {
        Self {
            orientation: Orientation::Horizontal,
            value,
            label: label.into(),
            label_place: LabelPlace::TopRight,
            color,
        }
    }
    /// Move the label.
    pub fn place(mut self, place: LabelPlace) -> Self {
        self.label_place = place;
        self
    }
}

/// Where a reference-line label sits. For a vertical line: top or bottom end of the line,
/// text left or right of it. For a horizontal line: left or right end, text above
/// (`Top…`) or below (`Bottom…`) it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LabelPlace {
    /// Vertical: top end, left of the line. Horizontal: left end, above.
    TopLeft,
    /// Vertical: top end, right of the line. Horizontal: right end, above.
    TopRight,
    /// Vertical: bottom end, left of the line. Horizontal: left end, below.
    BottomLeft,
    /// Vertical: bottom end, right of the line. Horizontal: right end, below.
    BottomRight,
}

/// A marked point with a text label.
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    /// Position in data coordinates.
    pub at: (f64, f64),
    /// Label text.
    pub text: String,
    /// Label offset from the point, px (`+x` right, `+y` down).
    pub offset_px: (i32, i32),
    /// Colour of marker and text.
    pub color: Rgb,
}

/// A text label without a marker, centred at a point in data coordinates plus a pixel
/// offset, optionally on a filled box (to stay readable over heat-map cells).
#[derive(Debug, Clone, PartialEq)]
pub struct TextLabel {
    /// Anchor, data coordinates.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Font size, px.
    pub size: u32,
    /// Colour.
    pub color: Rgb,
    /// Offset of the text centre from the anchor, px (`+x` right, `+y` down).
    pub offset_px: (i32, i32),
    /// Fill of a box behind the text (`None`: no box).
    pub background: Option<Rgb>,
}

impl TextLabel {
    /// Centred text at `at`, no offset, no box.
    pub fn new(at: (f64, f64), text: impl Into<String>, size: u32, color: Rgb) -> Self {
        Self {
            at,
            text: text.into(),
            size,
            color,
            offset_px: (0, 0),
            background: None,
        }
    }
}

/// One axis-aligned coloured rectangle of a heat map, in data coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// `[x_lo, x_hi]`.
    pub x: [f64; 2],
    /// `[y_lo, y_hi]`.
    pub y: [f64; 2],
    /// Fill colour.
    pub fill: Rgb,
}

/// Heat-map cells sharing one legend entry and one look.
#[derive(Debug, Clone, PartialEq)]
pub struct CellSet {
    /// Legend label (empty: not in the legend; a [`ColorBar`] usually explains the fills).
    pub name: String,
    /// The cells.
    pub cells: Vec<Cell>,
    /// Colour of a 1 px outline around each cell (`None`: no outline).
    pub outline: Option<Rgb>,
    /// Colour of a diagonal cross drawn over each cell (`None`: no cross), e.g. to mark
    /// cells without a result.
    pub cross: Option<Rgb>,
}

/// A vertical colour bar: the colour scale of a heat map, with a labelled axis.
#[derive(Debug, Clone, PartialEq)]
pub struct ColorBar {
    /// Axis label, with unit.
    pub label: String,
    /// Value range `(lo, hi)` mapped onto the colour stops.
    pub range: (f64, f64),
    /// Colours equally spaced over `range` (at least two), interpolated linearly.
    pub stops: Vec<Rgb>,
    /// Tick spacing on the bar's axis (`None`: about 6 "nice" ticks).
    pub tick_step: Option<f64>,
}

impl ColorBar {
    /// The perceptually uniform "viridis" scale (matplotlib's, sampled at 9 stops).
    pub fn viridis(label: impl Into<String>, lo: f64, hi: f64) -> Self {
        Self {
            label: label.into(),
            range: (lo, hi),
            stops: vec![
                Rgb(68, 1, 84),
                Rgb(71, 44, 122),
                Rgb(59, 81, 139),
                Rgb(44, 113, 142),
                Rgb(33, 144, 141),
                Rgb(39, 173, 129),
                Rgb(92, 200, 99),
                Rgb(170, 220, 50),
                Rgb(253, 231, 37),
            ],
            tick_step: None,
        }
    }

    /// The colour of `value` (clamped to the range; the first stop if the bar is empty or
    /// the range degenerate).
    pub fn color_at(&self, value: f64) -> Rgb {
        let (lo, hi) = self.range;
        let Some(&first) = self.stops.first() else {
            return palette::GREY;
        };
        if self.stops.len() < 2 || hi <= lo || hi.is_nan() || lo.is_nan() || !value.is_finite() {
            return first;
        }
        let t = ((value - lo) / (hi - lo)).clamp(0.0, 1.0) * (self.stops.len() - 1) as f64;
        let i = (t.floor() as usize).min(self.stops.len() - 2);
        let f = t - i as f64;
        let (a, b) = (self.stops[i], self.stops[i + 1]);
        let mix = |u: u8, v: u8| (f64::from(u) + f * (f64::from(v) - f64::from(u))).round() as u8;
        Rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
    }
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendPos {
    /// Upper left corner of the plotting area.
    UpperLeft,
    /// Upper right.
    UpperRight,
    /// Lower left.
    LowerLeft,
    /// Lower right.
    LowerRight,
    /// Middle right.
    MiddleRight,
    /// No legend.
    None,
}

/// One panel: series, bands, reference lines and annotations on linear axes.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// Panel title.
    pub title: String,
    /// x-axis label, with unit.
    pub x_label: String,
    /// y-axis label, with unit.
    pub y_label: String,
    /// Curves and point sets.
    pub series: Vec<Series>,
    /// Shaded regions (drawn first, under the series).
    pub bands: Vec<Band>,
    /// Reference lines.
    pub ref_lines: Vec<RefLine>,
    /// Labelled points (drawn last).
    pub annotations: Vec<Annotation>,
    /// Fixed x range; `None`: the data extent.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range; `None`: the data extent plus 6 % margins.
    pub y_range: Option<(f64, f64)>,
    /// Legend position.
    pub legend: LegendPos,
    /// Fixed x tick spacing (ticks at its multiples); `None`: about 10 "nice" ticks.
    pub x_tick_step: Option<f64>,
    /// Fixed y tick spacing; `None`: about 8 "nice" ticks.
    pub y_tick_step: Option<f64>,
    /// Coloured rectangles (heat-map cells), drawn first, under everything else.
    pub cell_sets: Vec<CellSet>,
    /// Free text labels without a marker (drawn last).
    pub labels: Vec<TextLabel>,
    /// A colour bar right of the plotting area (for [`LineChart::cell_sets`]).
    pub color_bar: Option<ColorBar>,
}

impl LineChart {
    /// An empty panel with title and axis labels; legend upper left.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            bands: Vec::new(),
            ref_lines: Vec::new(),
            annotations: Vec::new(),
            x_range: None,
            y_range: None,
            legend: LegendPos::UpperLeft,
            x_tick_step: None,
            y_tick_step: None,
            cell_sets: Vec::new(),
            labels: Vec::new(),
            color_bar: None,
        }
    }

    /// Render this panel alone to a PNG of `width × height` px.
    ///
    /// # Errors
    /// See [`Figure::render_png`].
    pub fn render_png(&self, path: &Path, width: u32, height: u32) -> Result<(), PlotError> {
        Figure::single(self.clone()).render_png(path, width, height)
    }
}

/// Panels on a grid (row-major), with an optional overall title.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Overall title (`None`: none; panels keep their own titles).
    pub title: Option<String>,
    /// The panels, row-major.
    pub panels: Vec<LineChart>,
    /// Number of columns (≥ 1).
    pub columns: usize,
    /// Relative row heights (empty: equal rows); one weight per row.
    pub row_weights: Vec<f64>,
}

impl Figure {
    /// A figure with one panel.
    pub fn single(panel: LineChart) -> Self {
        Self {
            title: None,
            panels: vec![panel],
            columns: 1,
            row_weights: Vec::new(),
        }
    }

    /// Panels stacked vertically with the given relative heights.
    pub fn stacked(panels: Vec<LineChart>, row_weights: Vec<f64>) -> Self {
        Self {
            title: None,
            panels,
            columns: 1,
            row_weights,
        }
    }

    /// Render to a PNG of `width × height` px (each at least 300).
    ///
    /// # Errors
    /// [`PlotError`] naming the file, if the figure is empty or malformed (non-finite
    /// points, wrong number of row weights, a panel with no data), the font cannot be
    /// registered, or drawing or writing fails.
    pub fn render_png(&self, path: &Path, width: u32, height: u32) -> Result<(), PlotError> {
        ensure_font(path)?;
        if width < 300 || height < 300 {
            return Err(plot_err(
                path,
                format!("size {width}x{height} px is below 300x300"),
            ));
        }
        if self.panels.is_empty() || self.columns == 0 {
            return Err(plot_err(path, "figure has no panels or zero columns"));
        }
        let rows = self.panels.len().div_ceil(self.columns);
        if !self.row_weights.is_empty()
            && (self.row_weights.len() != rows
                || self
                    .row_weights
                    .iter()
                    .any(|w| !(w.is_finite() && *w > 0.0)))
        {
            return Err(plot_err(
                path,
                format!(
                    "row_weights {:?} must be {rows} positive numbers",
                    self.row_weights
                ),
            ));
        }
        for panel in &self.panels {
            validate_panel(panel).map_err(|what| plot_err(path, what))?;
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            if !dir.is_dir() {
                return Err(plot_err(
                    path,
                    format!("directory {} does not exist", dir.display()),
                ));
            }
        }

        let root = BitMapBackend::new(path, (width, height)).into_drawing_area();
        let de = |e: &dyn std::fmt::Display| plot_err(path, e.to_string());
        root.fill(&WHITE).map_err(|e| de(&e))?;
        let body = match &self.title {
            Some(t) => {
                // The largest size up to 32 px at which the title fits the width.
                let mut size = 32.0;
                while size > 12.0 {
                    let w = root
                        .estimate_text_size(t, &(FONT, size).into_text_style(&root))
                        .map_or(0, |(w, _)| w);
                    if w + 24 <= width {
                        break;
                    }
                    size -= 1.0;
                }
                root.titled(t, (FONT, size).into_font().color(&BLACK))
                    .map_err(|e| de(&e))?
            }
            None => root.clone(),
        };
        let (bw, bh) = body.dim_in_pixel();
        let weights: Vec<f64> = if self.row_weights.is_empty() {
            vec![1.0; rows]
        } else {
            self.row_weights.clone()
        };
        let total: f64 = weights.iter().sum();
        let mut ys = Vec::with_capacity(rows.saturating_sub(1));
        let mut acc = 0.0;
        for w in weights.iter().take(rows.saturating_sub(1)) {
            acc += w;
            ys.push((acc / total * bh as f64).round() as i32);
        }
        let xs: Vec<i32> = (1..self.columns)
            .map(|c| (c as f64 / self.columns as f64 * bw as f64).round() as i32)
            .collect();
        let cells = body.split_by_breakpoints(xs, ys);
        for (panel, cell) in self.panels.iter().zip(cells.iter()) {
            draw_panel(cell, panel, path)?;
        }
        root.present().map_err(|e| de(&e))?;
        Ok(())
    }
}

fn validate_panel(c: &LineChart) -> Result<(), String> {
    let mut n = 0usize;
    for s in &c.series {
        if let Some((i, p)) = s
            .points
            .iter()
            .enumerate()
            .find(|(_, p)| !(p.0.is_finite() && p.1.is_finite()))
        {
            return Err(format!(
                "panel '{}': series '{}' has a non-finite point {:?} at index {i}",
                c.title, s.name, p
            ));
        }
        n += s.points.len();
    }
    for b in &c.bands {
        if let Some((i, p)) = b
            .points
            .iter()
            .enumerate()
            .find(|(_, p)| !(p.0.is_finite() && p.1.is_finite() && p.2.is_finite()))
        {
            return Err(format!(
                "panel '{}': band '{}' has a non-finite point {:?} at index {i}",
                c.title, b.name, p
            ));
        }
        n += b.points.len();
    }
    for set in &c.cell_sets {
        if let Some((i, cell)) = set.cells.iter().enumerate().find(|(_, k)| {
            !(k.x.iter().chain(k.y.iter()).all(|v| v.is_finite())
                && k.x[0] < k.x[1]
                && k.y[0] < k.y[1])
        }) {
            return Err(format!(
                "panel '{}': cell set '{}' has a non-finite or empty cell {:?} at index {i}",
                c.title, set.name, cell
            ));
        }
        n += set.cells.len();
    }
    if n == 0 {
        return Err(format!("panel '{}' has no data", c.title));
    }
    for r in [c.x_range, c.y_range].into_iter().flatten() {
        if !(r.0.is_finite() && r.1.is_finite() && r.0 < r.1) {
            return Err(format!("panel '{}': invalid axis range {r:?}", c.title));
        }
    }
    let bar_steps = c.color_bar.as_ref().and_then(|b| b.tick_step);
    for step in [c.x_tick_step, c.y_tick_step, bar_steps]
        .into_iter()
        .flatten()
    {
        if !(step.is_finite() && step > 0.0) {
            return Err(format!(
                "panel '{}': tick step {step} is not positive",
                c.title
            ));
        }
    }
    if let Some(b) = &c.color_bar {
        if !(b.range.0.is_finite() && b.range.1.is_finite() && b.range.0 < b.range.1)
            || b.stops.len() < 2
        {
            return Err(format!(
                "panel '{}': colour bar needs a range lo < hi (got {:?}) and at least 2 \
                 stops (got {})",
                c.title,
                b.range,
                b.stops.len()
            ));
        }
    }
    Ok(())
}

/// Data extent of a panel: (x_lo, x_hi, y_lo, y_hi).
fn extent(c: &LineChart) -> (f64, f64, f64, f64) {
    let mut xs: Vec<f64> = Vec::new();
    let mut ys: Vec<f64> = Vec::new();
    for s in &c.series {
        xs.extend(s.points.iter().map(|p| p.0));
        ys.extend(s.points.iter().map(|p| p.1));
    }
    for b in &c.bands {
        xs.extend(b.points.iter().map(|p| p.0));
        ys.extend(b.points.iter().flat_map(|p| [p.1, p.2]));
    }
    for a in &c.annotations {
        xs.push(a.at.0);
        ys.push(a.at.1);
    }
    for k in c.cell_sets.iter().flat_map(|set| set.cells.iter()) {
        xs.extend(k.x);
        ys.extend(k.y);
    }
    for r in &c.ref_lines {
        if r.value.is_finite() {
            match r.orientation {
                Orientation::Vertical => xs.push(r.value),
                Orientation::Horizontal => ys.push(r.value),
            }
        }
    }
    let lo = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo(&xs), hi(&xs), lo(&ys), hi(&ys))
}

/// Widen a degenerate range and add a relative margin on both sides.
fn padded(lo: f64, hi: f64, margin: f64) -> (f64, f64) {
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        (lo - d, hi + d)
    };
    let m = margin * (hi - lo);
    (lo - m, hi + m)
}

/// Tick-label formatter with enough decimals for the tick spacing of `span`.
fn tick_decimals(span: f64) -> usize {
    let step = span / 8.0;
    if !(step.is_finite() && step > 0.0) {
        return 2;
    }
    (-step.log10().floor()).clamp(0.0, 8.0) as usize
}

/// Decimals needed to print multiples of `step` exactly (at most 8).
fn step_decimals(step: f64) -> usize {
    (0..8)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.abs().max(1.0)
        })
        .unwrap_or(8)
}

/// A linear f64 axis with given bold (labelled) and light (grid-only) tick positions.
///
/// plotters' own `WithKeyPoints<RangedCoordf64>` cannot draw a mesh in 0.3.7 (it has no
/// value formatter), hence this small wrapper; all mapping is `RangedCoordf64`'s.
struct TickedAxis {
    inner: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl TickedAxis {
    /// `[lo, hi]` with ticks from [`axis_ticks`].
    fn new(lo: f64, hi: f64, step: Option<f64>, max_labels: usize) -> Self {
        let (bold, light) = axis_ticks(lo, hi, step, max_labels);
        Self {
            inner: RangedCoordf64::from(lo..hi),
            bold,
            light,
        }
    }
}

impl Ranged for TickedAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// Bold (labelled) and light (grid-only) tick positions on `[lo, hi]`: multiples of
/// `step` (light lines at a quarter step) or plotters' own "nice" choice of about
/// `max_labels` ticks.
fn axis_ticks(lo: f64, hi: f64, step: Option<f64>, max_labels: usize) -> (Vec<f64>, Vec<f64>) {
    let multiples = |step: f64| -> Vec<f64> {
        let first = (lo / step - 1e-9).ceil() as i64;
        let last = (hi / step + 1e-9).floor() as i64;
        (first..=last).map(|k| k as f64 * step).collect()
    };
    match step {
        Some(step) => (multiples(step), multiples(step / 4.0)),
        None => {
            let range = RangedCoordf64::from(lo..hi);
            (
                range.key_points(max_labels),
                range.key_points(10 * max_labels),
            )
        }
    }
}

/// A tick label with `dec` decimals, never "-0.00".
fn tick_label(v: f64, dec: usize) -> String {
    let text = format!("{v:.dec$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

fn legend_pos(p: LegendPos) -> Option<SeriesLabelPosition> {
    match p {
        LegendPos::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
        LegendPos::UpperRight => Some(SeriesLabelPosition::UpperRight),
        LegendPos::LowerLeft => Some(SeriesLabelPosition::LowerLeft),
        LegendPos::LowerRight => Some(SeriesLabelPosition::LowerRight),
        LegendPos::MiddleRight => Some(SeriesLabelPosition::MiddleRight),
        LegendPos::None => None,
    }
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// Attach the legend glyph of a series (a 34 px line sample, a marker, or both) to a
/// series annotation. Each arm passes a closure returning a concrete element type
/// (plotters' `DynElement` would force a `'static` backend).
macro_rules! set_legend {
    ($anno:expr, $draw:expr, $size:expr, $col:expr, $line:expr) => {{
        let s = $size as i32;
        let col: RGBColor = $col;
        let line: ShapeStyle = $line;
        let filled = col.filled();
        let stroke = col.stroke_width(2);
        let sample = move || PathElement::new(vec![(0, 0), (34, 0)], line);
        let mid = (17, 0);
        let sq = [(17 - s, -s), (17 + s, s)];
        let at = EmptyElement::at;
        match $draw {
            Draw::Line | Draw::Step => $anno.legend(move |p| at(p) + sample()),
            Draw::Dashed => $anno.legend(move |p| {
                at(p) + DashedPathElement::new(vec![(0, 0), (34, 0)], 10, 5, line)
            }),
            Draw::Markers(Marker::Circle) => {
                $anno.legend(move |p| at(p) + Circle::new(mid, s, filled))
            }
            Draw::Markers(Marker::Ring) => {
                $anno.legend(move |p| at(p) + Circle::new(mid, s, stroke))
            }
            Draw::Markers(Marker::Square) => {
                $anno.legend(move |p| at(p) + Rectangle::new(sq, filled))
            }
            Draw::Markers(Marker::Triangle) => {
                $anno.legend(move |p| at(p) + TriangleMarker::new(mid, s + 1, filled))
            }
            Draw::Markers(Marker::Cross) => {
                $anno.legend(move |p| at(p) + Cross::new(mid, s, stroke))
            }
            Draw::LineMarkers(Marker::Circle) => {
                $anno.legend(move |p| at(p) + sample() + Circle::new(mid, s, filled))
            }
            Draw::LineMarkers(Marker::Ring) => {
                $anno.legend(move |p| at(p) + sample() + Circle::new(mid, s, stroke))
            }
            Draw::LineMarkers(Marker::Square) => {
                $anno.legend(move |p| at(p) + sample() + Rectangle::new(sq, filled))
            }
            Draw::LineMarkers(Marker::Triangle) => {
                $anno.legend(move |p| at(p) + sample() + TriangleMarker::new(mid, s + 1, filled))
            }
            Draw::LineMarkers(Marker::Cross) => {
                $anno.legend(move |p| at(p) + sample() + Cross::new(mid, s, stroke))
            }
        };
    }};
}

/// Draw `pts` as markers of one shape; every arm yields the same `Result` type.
macro_rules! draw_markers {
    ($chart:expr, $pts:expr, $m:expr, $size:expr, $col:expr) => {{
        let s = $size as i32;
        let col: RGBColor = $col;
        let filled = col.filled();
        let stroke = col.stroke_width(2);
        match $m {
            Marker::Circle => {
                $chart.draw_series($pts.into_iter().map(move |p| Circle::new(p, s, filled)))
            }
            Marker::Ring => {
                $chart.draw_series($pts.into_iter().map(move |p| Circle::new(p, s, stroke)))
            }
            Marker::Square => $chart
                .draw_series($pts.into_iter().map(move |p| {
                    EmptyElement::at(p) + Rectangle::new([(-s, -s), (s, s)], filled)
                })),
            Marker::Triangle => $chart.draw_series(
                $pts.into_iter()
                    .map(move |p| TriangleMarker::new(p, s + 1, filled)),
            ),
            Marker::Cross => {
                $chart.draw_series($pts.into_iter().map(move |p| Cross::new(p, s, stroke)))
            }
        }
    }};
}

fn draw_panel(area: &Area<'_>, c: &LineChart, path: &Path) -> Result<(), PlotError> {
    let de = |e: &dyn std::fmt::Display| plot_err(path, format!("panel '{}': {e}", c.title));
    let (x0, x1, y0, y1) = extent(c);
    let (x0, x1) = c.x_range.unwrap_or_else(|| padded(x0, x1, 0.0));
    let (y0, y1) = c.y_range.unwrap_or_else(|| padded(y0, y1, 0.06));
    let decimals = |step: Option<f64>, span: f64| step.map_or(tick_decimals(span), step_decimals);
    let (x_dec, y_dec) = (
        decimals(c.x_tick_step, x1 - x0),
        decimals(c.y_tick_step, y1 - y0),
    );
    let x_fmt = move |v: &f64| tick_label(*v, x_dec);
    let y_fmt = move |v: &f64| tick_label(*v, y_dec);
    let x_axis = TickedAxis::new(x0, x1, c.x_tick_step, 10);
    let y_axis = TickedAxis::new(y0, y1, c.y_tick_step, 8);

    let (area, bar_area) = match &c.color_bar {
        Some(_) => {
            let w = area.dim_in_pixel().0 as i32;
            let (main, bar) = area.split_horizontally(w - 190);
            (main, Some(bar))
        }
        None => (area.clone(), None),
    };
    let title_font = (FONT, 28).into_font().color(&BLACK);
    let mut chart = ChartBuilder::on(&area)
        .caption(&c.title, title_font.clone())
        .margin_top(10)
        .margin_left(15)
        .margin_right(if bar_area.is_some() { 10 } else { 40 })
        .margin_bottom(10)
        .x_label_area_size(75)
        .y_label_area_size(115)
        .build_cartesian_2d(x_axis, y_axis)
        .map_err(|e| de(&e))?;
    chart
        .configure_mesh()
        .x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .axis_desc_style((FONT, 24).into_font().color(&BLACK))
        .label_style((FONT, 20).into_font().color(&BLACK))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(0.04))
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(|e| de(&e))?;

    let mut labelled = false;
    for set in &c.cell_sets {
        let rect = |k: &Cell| [(k.x[0], k.y[1]), (k.x[1], k.y[0])];
        let anno = chart
            .draw_series(
                set.cells
                    .iter()
                    .map(|k| Rectangle::new(rect(k), k.fill.color().filled())),
            )
            .map_err(|e| de(&e))?;
        let legend_fill = set.cells.first().map_or(palette::GREY, |k| k.fill).color();
        let cross = set.cross.map(Rgb::color);
        if !set.name.is_empty() {
            labelled = true;
            anno.label(set.name.as_str()).legend(move |(x, y)| {
                let r = [(x + 5, y - 11), (x + 29, y + 11)];
                let stroke = cross.unwrap_or(legend_fill).stroke_width(2);
                EmptyElement::at((0, 0))
                    + Rectangle::new(r, legend_fill.filled())
                    + PathElement::new(vec![r[0], r[1]], stroke)
                    + PathElement::new(vec![(r[0].0, r[1].1), (r[1].0, r[0].1)], stroke)
            });
        }
        if let Some(outline) = set.outline {
            chart
                .draw_series(
                    set.cells
                        .iter()
                        .map(|k| Rectangle::new(rect(k), outline.color().stroke_width(1))),
                )
                .map_err(|e| de(&e))?;
        }
        if let Some(cross) = set.cross {
            let stroke = cross.color().stroke_width(2);
            chart
                .draw_series(set.cells.iter().flat_map(|k| {
                    [
                        PathElement::new(vec![(k.x[0], k.y[0]), (k.x[1], k.y[1])], stroke),
                        PathElement::new(vec![(k.x[0], k.y[1]), (k.x[1], k.y[0])], stroke),
                    ]
                }))
                .map_err(|e| de(&e))?;
        }
    }
    for b in &c.bands {
        let col = b.color.color();
        let alpha = b.opacity.clamp(0.0, 1.0);
        let mut poly: Vec<(f64, f64)> = b.points.iter().map(|p| (p.0, p.1)).collect();
        poly.extend(b.points.iter().rev().map(|p| (p.0, p.2)));
        let anno = chart
            .draw_series(std::iter::once(Polygon::new(poly, col.mix(alpha).filled())))
            .map_err(|e| de(&e))?;
        if !b.name.is_empty() {
            labelled = true;
            anno.label(b.name.as_str()).legend(move |(x, y)| {
                Rectangle::new([(x, y - 8), (x + 34, y + 8)], col.mix(alpha).filled())
            });
        }
    }

    for r in &c.ref_lines {
        let col = r.color.color();
        let pts = match r.orientation {
            Orientation::Vertical => vec![(r.value, y0), (r.value, y1)],
            Orientation::Horizontal => vec![(x0, r.value), (x1, r.value)],
        };
        chart
            .draw_series(DashedLineSeries::new(pts, 10, 6, col.stroke_width(2)))
            .map_err(|e| de(&e))?;
        if !r.label.is_empty() {
            let style = (FONT, 19).into_font().color(&col);
            use LabelPlace::*;
            let top = matches!(r.label_place, TopLeft | TopRight);
            let left = matches!(r.label_place, TopLeft | BottomLeft);
            let (pos, at, off) = match r.orientation {
                Orientation::Vertical => (
                    Pos::new(
                        if left { HPos::Right } else { HPos::Left },
                        if top { VPos::Top } else { VPos::Bottom },
                    ),
                    (r.value, if top { y1 } else { y0 }),
                    (if left { -6 } else { 6 }, if top { 6 } else { -6 }),
                ),
                Orientation::Horizontal => (
                    Pos::new(
                        if left { HPos::Left } else { HPos::Right },
                        if top { VPos::Bottom } else { VPos::Top },
                    ),
                    (if left { x0 } else { x1 }, r.value),
                    (if left { 6 } else { -6 }, if top { -4 } else { 4 }),
                ),
            };
            let text = r.label.clone();
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at(at) + Text::new(text, off, style.pos(pos)),
                ))
                .map_err(|e| de(&e))?;
        }
    }

    for s in &c.series {
        let col = s.style.color.color();
        let line = col.stroke_width(s.style.width.max(1));
        let msize = s.style.marker_size;
        let pts = s.points.clone();
        let anno = match s.style.draw {
            Draw::Line => chart.draw_series(LineSeries::new(pts, line)),
            Draw::Dashed => chart.draw_series(DashedLineSeries::new(pts, 14, 8, line)),
            Draw::Step => {
                let mut st = Vec::with_capacity(2 * pts.len());
                for w in pts.windows(2) {
                    st.push(w[0]);
                    st.push((w[1].0, w[0].1));
                }
                if let Some(&last) = pts.last() {
                    st.push(last);
                }
                chart.draw_series(LineSeries::new(st, line))
            }
            Draw::Markers(m) => draw_markers!(chart, pts, m, msize, col),
            Draw::LineMarkers(m) => {
                chart
                    .draw_series(LineSeries::new(pts.clone(), line))
                    .map_err(|e| de(&e))?;
                draw_markers!(chart, pts, m, msize, col)
            }
        }
        .map_err(|e| de(&e))?;
        if !s.name.is_empty() {
            labelled = true;
            let draw = s.style.draw;
            anno.label(s.name.as_str());
            set_legend!(anno, draw, msize, col, line);
        }
    }

    for a in &c.annotations {
        let col = a.color.color();
        let style = (FONT, 20).into_font().color(&col);
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(a.at)
                    + Circle::new((0, 0), 6, col.stroke_width(2))
                    + Text::new(a.text.clone(), a.offset_px, style),
            ))
            .map_err(|e| de(&e))?;
    }

    for l in &c.labels {
        let style = (FONT, l.size.max(8))
            .into_font()
            .color(&l.color.color())
            .pos(Pos::new(HPos::Center, VPos::Center));
        let (w, h) = area
            .estimate_text_size(&l.text, &style)
            .map_err(|e| de(&e))?;
        let (w, h) = (w as i32, h as i32);
        let (dx, dy) = l.offset_px;
        let pad = 5;
        let bg = l
            .background
            .map_or(TRANSPARENT.filled(), |b| b.color().filled());
        let frame = l.background.map_or(TRANSPARENT.stroke_width(1), |_| {
            BLACK.mix(0.5).stroke_width(1)
        });
        let corners = [
            (dx - w / 2 - pad, dy - h / 2 - pad),
            (dx + w / 2 + pad, dy + h / 2 + pad),
        ];
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(l.at)
                    + Rectangle::new(corners, bg)
                    + Rectangle::new(corners, frame)
                    + Text::new(l.text.clone(), (dx, dy), style),
            ))
            .map_err(|e| de(&e))?;
    }

    if let (Some(bar), Some(bar_area)) = (&c.color_bar, &bar_area) {
        draw_color_bar(bar_area, bar, &title_font, &c.title, &de)?;
    }

    if let (true, Some(pos)) = (labelled, legend_pos(c.legend)) {
        chart
            .configure_series_labels()
            .position(pos)
            .margin(14)
            .legend_area_size(44)
            .label_font((FONT, 20).into_font().color(&BLACK))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.5))
            .draw()
            .map_err(|e| de(&e))?;
    }
    Ok(())
}

/// The colour bar strip: a caption-high blank top (so the bar lines up with the plotting
/// area), 100 colour slices and a labelled value axis on the right.
fn draw_color_bar(
    area: &Area<'_>,
    bar: &ColorBar,
    title_font: &TextStyle<'_>,
    title: &str,
    de: &dyn Fn(&dyn std::fmt::Display) -> PlotError,
) -> Result<(), PlotError> {
    let (lo, hi) = bar.range;
    let dec = bar.tick_step.map_or(tick_decimals(hi - lo), step_decimals);
    let fmt = move |v: &f64| tick_label(*v, dec);
    // A blank caption of the panel's title height keeps the bar aligned with the panel.
    let blank: String = if title.is_empty() {
        String::new()
    } else {
        " ".into()
    };
    let mut chart = ChartBuilder::on(area)
        .caption(blank, title_font.clone())
        .margin_top(10)
        .margin_left(10)
        .margin_right(10)
        .margin_bottom(10)
        .x_label_area_size(75)
        .right_y_label_area_size(90)
        .build_cartesian_2d(
            TickedAxis {
                inner: RangedCoordf64::from(0.0..1.0),
                bold: Vec::new(),
                light: Vec::new(),
            },
            TickedAxis::new(lo, hi, bar.tick_step, 6),
        )
        .map_err(|e| de(&e))?;
    let slices = 100;
    chart
        .draw_series((0..slices).map(|i| {
            let a = lo + (hi - lo) * i as f64 / slices as f64;
            let b = lo + (hi - lo) * (i + 1) as f64 / slices as f64;
            let col = bar.color_at(0.5 * (a + b)).color();
            Rectangle::new([(0.0, b), (1.0, a)], col.filled())
        }))
        .map_err(|e| de(&e))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .y_desc(bar.label.as_str())
        .axis_desc_style((FONT, 24).into_font().color(&BLACK))
        .label_style((FONT, 20).into_font().color(&BLACK))
        .y_label_formatter(&fmt)
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(|e| de(&e))?;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(0.0, hi), (1.0, lo)],
            BLACK.stroke_width(1),
        )))
        .map_err(|e| de(&e))?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Seed 002, Figs 10–13
// ---------------------------------------------------------------------------------------

/// The four figures of Section 3 of seed 002.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnalyticFigure {
    /// Fig. 10: G(e0) exact, quadrature and fit (36), with the fit error below.
    GOfE0,
    /// Fig. 11: (39) and (41) against the apogee radius.
    RequirementsVsRa,
    /// Fig. 12: Δt_sp (43) against the apogee radius.
    DtspVsRa,
    /// Fig. 13: (39) and (41) against Δt_sp.
    RequirementsVsDtsp,
}

impl AnalyticFigure {
    /// All four, in paper order.
    pub const ALL: [AnalyticFigure; 4] = [
        AnalyticFigure::GOfE0,
        AnalyticFigure::RequirementsVsRa,
        AnalyticFigure::DtspVsRa,
        AnalyticFigure::RequirementsVsDtsp,
    ];

    /// The file name used by [`analytic_figures`].
    pub fn file_name(self) -> &'static str {
        match self {
            AnalyticFigure::GOfE0 => "g_e0.png",
            AnalyticFigure::RequirementsVsRa => "requirements_vs_ra.png",
            AnalyticFigure::DtspVsRa => "dtsp_vs_ra.png",
            AnalyticFigure::RequirementsVsDtsp => "requirements_vs_dtsp.png",
        }
    }

    /// Pixel size used by [`analytic_figures`].
    pub fn size_px(self) -> (u32, u32) {
        match self {
            AnalyticFigure::GOfE0 => (1200, 1100),
            _ => (1200, 800),
        }
    }
}

/// Build one of the Section 3 figures from a report (no file access).
pub fn analytic_figure(report: &AnalyticReport, which: AnalyticFigure) -> Figure {
    use palette::*;
    let n = report.case.n;
    let rp = report.case.rp_re;
    let rs = report.case.r_star_re;
    let nominal_ra = report.case.ra_re;
    let rows = &report.ra_sweep;
    let band_between_41_39 = |x: &dyn Fn(&crate::analytic::RaRow) -> f64| Band {
        name: format!("admissible a_pmin (n = {n})"),
        points: rows
            .iter()
            .map(|r| (x(r), r.a_pmin_min_eq41_mm_s2, r.a_pmin_max_eq39_mm_s2))
            .collect(),
        color: GREEN,
        opacity: 0.18,
    };
    let requirement_series = |x: &dyn Fn(&crate::analytic::RaRow) -> f64| {
        vec![
            Series::line(
                "a_pmin^(max), eq (39), exact G",
                rows.iter()
                    .map(|r| (x(r), r.a_pmin_max_eq39_mm_s2))
                    .collect(),
                BLUE,
            ),
            Series::line(
                "eq (39) with fitted G (36)",
                rows.iter()
                    .map(|r| (x(r), r.a_pmin_max_eq39_fit_mm_s2))
                    .collect(),
                ORANGE,
            )
            .dashed()
            .width(2),
            Series::line(
                format!("a_pmin^(min), eq (41), exact G, n = {n}"),
                rows.iter()
                    .map(|r| (x(r), r.a_pmin_min_eq41_mm_s2))
                    .collect(),
                RED,
            ),
            Series::line(
                "eq (41) with fitted G (36)",
                rows.iter()
                    .map(|r| (x(r), r.a_pmin_min_eq41_fit_mm_s2))
                    .collect(),
                PURPLE,
            )
            .dashed()
            .width(2),
        ]
    };

    match which {
        AnalyticFigure::GOfE0 => {
            let t = &report.g_table;
            let mut top = LineChart::new(
                "G(e0), eq (35): closed form 3π/(1 − e0²)^(3/2), quadrature and fit (36)",
                "orbit eccentricity e0 (–)",
                "G(e0) (–)",
            );
            top.series = vec![
                Series::line(
                    "exact: 3π/(1 − e0²)^(3/2)",
                    t.iter().map(|r| (r.e0, r.g_exact)).collect(),
                    BLUE,
                ),
                Series::line(
                    "adaptive Gauss–Kronrod quadrature",
                    t.iter()
                        .step_by(5)
                        .map(|r| (r.e0, r.g_quadrature))
                        .collect(),
                    BLACK,
                )
                .markers(Marker::Ring)
                .marker_size(7),
                Series::line(
                    "fit, eq (36)",
                    t.iter().map(|r| (r.e0, r.g_fit)).collect(),
                    ORANGE,
                )
                .dashed()
                .width(2),
            ];
            top.x_range = Some((0.0, report.case.g_table_e0_max));
            let mut bottom = LineChart::new(
                format!(
                    "fit error: max |G_fit − G| = {:.4} at e0 = {:.4} (paper claims < 0.1)",
                    report.g_fit_max_abs_error, report.g_fit_max_abs_error_at_e0
                ),
                "orbit eccentricity e0 (–)",
                "G_fit − G (–)",
            );
            // The table rows plus the refined extremum, so the curve passes through it.
            let mut err: Vec<(f64, f64)> = t.iter().map(|r| (r.e0, r.fit_error)).collect();
            let peak = (
                report.g_fit_max_abs_error_at_e0,
                report.g_fit_signed_error_at_max,
            );
            if let Some(i) = err.iter().position(|p| p.0 >= peak.0) {
                if err[i].0 != peak.0 {
                    err.insert(i, peak);
                }
            }
            // Head-room above the +0.1 line for the labels.
            let lo = err.iter().map(|p| p.1).fold(-0.1, f64::min);
            let hi = err.iter().map(|p| p.1).fold(0.1, f64::max);
            let span = hi - lo;
            bottom.y_range = Some((lo - 0.06 * span, hi + 0.16 * span));
            bottom.series = vec![Series::line("G_fit − G_exact", err, RED)];
            bottom.ref_lines = vec![
                RefLine::horizontal(0.1, "+0.1 (paper's claimed bound)", GREY)
                    .place(LabelPlace::TopLeft),
                RefLine::horizontal(-0.1, "−0.1", GREY).place(LabelPlace::BottomLeft),
            ];
            if let Some(e) = report.g_fit_error_reaches_0_1_at_e0 {
                bottom.ref_lines.push(
                    RefLine::vertical(e, format!("|error| = 0.1 at e0 = {e:.4}"), PURPLE)
                        .place(LabelPlace::TopLeft),
                );
            }
            bottom.annotations = vec![Annotation {
                at: (
                    report.g_fit_max_abs_error_at_e0,
                    report.g_fit_signed_error_at_max,
                ),
                text: format!(
                    "{:+.4} at e0 = {:.4}",
                    report.g_fit_signed_error_at_max, report.g_fit_max_abs_error_at_e0
                ),
                offset_px: (-440, -12),
                color: RED,
            }];
            bottom.x_range = Some((0.0, report.case.g_table_e0_max));
            bottom.legend = LegendPos::LowerLeft;
            // F(e0) of (34), infinite at e0 = 0: drawn from e0 = 0.15.
            let mut f = LineChart::new(
                format!(
                    "F(e0) = (1 − e0²)² G(e0) / e0, eq (34): F = {:.4} at the design e0 = {:.4}",
                    report.f_capital, report.e0
                ),
                "orbit eccentricity e0 (–)",
                "F(e0) (–)",
            );
            f.series = vec![
                Series::line(
                    "F(e0) with the exact G",
                    t.iter()
                        .filter(|r| r.e0 >= 0.15)
                        .filter_map(|r| r.f_capital.map(|v| (r.e0, v)))
                        .collect(),
                    BLUE,
                ),
                Series::line("design orbit", vec![(report.e0, report.f_capital)], BLACK)
                    .markers(Marker::Square)
                    .marker_size(7),
            ];
            f.x_range = Some((0.0, report.case.g_table_e0_max));
            f.legend = LegendPos::UpperRight;
            Figure::stacked(vec![top, bottom, f], vec![1.4, 1.0, 1.0])
        }
        AnalyticFigure::RequirementsVsRa => {
            let mut c = LineChart::new(
                format!(
                    "Fig 11: propulsive requirements vs apogee radius (r_p = {rp} R⊕, n = {n})"
                ),
                "apogee radius r_a (R⊕)",
                "a_pmin (mm/s²)",
            );
            c.bands = vec![band_between_41_39(&|r| r.ra_re)];
            c.series = requirement_series(&|r| r.ra_re);
            c.ref_lines =
                vec![
                    RefLine::vertical(nominal_ra, format!("design r_a = {nominal_ra} R⊕"), GREY)
                        .place(LabelPlace::BottomRight),
                ];
            c.annotations = vec![
                Annotation {
                    at: (nominal_ra, report.a_pmin_max_eq39_mm_s2),
                    text: format!("eq (39): {:.4} mm/s²", report.a_pmin_max_eq39_mm_s2),
                    offset_px: (14, 8),
                    color: BLUE,
                },
                Annotation {
                    at: (nominal_ra, report.a_pmin_min_eq41_mm_s2),
                    text: format!("eq (41): {:.4} mm/s²", report.a_pmin_min_eq41_mm_s2),
                    offset_px: (14, -44),
                    color: RED,
                },
            ];
            Figure::single(c)
        }
        AnalyticFigure::DtspVsRa => {
            let mut c = LineChart::new(
                format!("Fig 12: scientific phase per orbit (r > r* = {rs} R⊕, r_p = {rp} R⊕)"),
                "apogee radius r_a (R⊕)",
                "time (days)",
            );
            c.series = vec![
                Series::line(
                    "Δt_sp, eq (43)",
                    rows.iter().map(|r| (r.ra_re, r.delta_t_sp_days)).collect(),
                    BLUE,
                ),
                Series::line(
                    "orbital period, eq (37)",
                    rows.iter().map(|r| (r.ra_re, r.period_days)).collect(),
                    GREY,
                )
                .dashed()
                .width(2),
            ];
            c.ref_lines = vec![RefLine::vertical(
                nominal_ra,
                format!("design r_a = {nominal_ra} R⊕"),
                GREY,
            )];
            c.annotations = vec![
                Annotation {
                    at: (nominal_ra, report.delta_t_sp_days),
                    text: format!("Δt_sp = {:.3} days", report.delta_t_sp_days),
                    offset_px: (14, 4),
                    color: BLUE,
                },
                Annotation {
                    at: (nominal_ra, report.scientific_phase.period_days),
                    text: format!("period = {:.3} days", report.scientific_phase.period_days),
                    offset_px: (14, 4),
                    color: GREY,
                },
            ];
            c.legend = LegendPos::LowerRight;
            Figure::single(c)
        }
        AnalyticFigure::RequirementsVsDtsp => {
            let mut c = LineChart::new(
                format!(
                    "Fig 13: propulsive requirements vs Δt_sp (r_a = {}–{} R⊕, n = {n})",
                    report.case.ra_sweep_lo_re, report.case.ra_sweep_hi_re
                ),
                "scientific phase per orbit Δt_sp (days)",
                "a_pmin (mm/s²)",
            );
            c.bands = vec![band_between_41_39(&|r| r.delta_t_sp_days)];
            c.series = requirement_series(&|r| r.delta_t_sp_days);
            c.annotations = vec![Annotation {
                at: (report.delta_t_sp_days, report.a_pmin_max_eq39_mm_s2),
                text: format!(
                    "design r_a = {nominal_ra} R⊕: {:.4} mm/s² at {:.3} days",
                    report.a_pmin_max_eq39_mm_s2, report.delta_t_sp_days
                ),
                offset_px: (14, 8),
                color: BLUE,
            }];
            // Mark whole apogee radii along the lower curve, to read r_a off the x axis.
            // Labels sit below the curve, kept inside the plot at both ends.
            let marks: Vec<_> = rows
                .iter()
                .filter(|r| (r.ra_re - r.ra_re.round()).abs() < 1e-9)
                .filter(|r| (r.ra_re.round() as i64) % 2 == 0)
                .collect();
            let last = marks.len().saturating_sub(1);
            c.annotations
                .extend(marks.iter().enumerate().map(|(i, r)| Annotation {
                    at: (r.delta_t_sp_days, r.a_pmin_min_eq41_mm_s2),
                    text: format!("r_a = {} R⊕", r.ra_re.round()),
                    offset_px: match i {
                        0 => (12, 8),
                        i if i == last => (-130, 12),
                        _ => (-40, 12),
                    },
                    color: GREY,
                }));
            Figure::single(c)
        }
    }
}

/// Draw Figs 10–13 of seed 002 into `out_dir` (created if missing) and return the paths:
/// `g_e0.png`, `requirements_vs_ra.png`, `dtsp_vs_ra.png`, `requirements_vs_dtsp.png`.
///
/// # Errors
/// [`PlotError`] naming the directory or file that failed.
pub fn analytic_figures(
    report: &AnalyticReport,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(out_dir).map_err(|e| plot_err(out_dir, e.to_string()))?;
    AnalyticFigure::ALL
        .iter()
        .map(|&which| {
            let path = out_dir.join(which.file_name());
            let (w, h) = which.size_px();
            analytic_figure(report, which).render_png(&path, w, h)?;
            Ok(path)
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// Seed 002, Figs 5–9: admissible region, on-time map, a solved switching law
// ---------------------------------------------------------------------------------------

/// The boundaries of the admissible region S (seed 002, Figs 5–6) against the design
/// parameter `n = a_pmax / a_pmin` (eq 9), as plain numbers (no solver types).
#[derive(Debug, Clone, PartialEq)]
pub struct RegionCurves {
    /// Design parameter n (–), strictly increasing.
    pub n: Vec<f64>,
    /// Numerical a_pmin^(min)(n), τ ≡ 1 (Fig 5), mm/s².
    pub a_min_mm_s2: Vec<f64>,
    /// Numerical a_pmin^(max)(n), τ ≡ 0 (eq 22), mm/s².
    pub a_max_mm_s2: Vec<f64>,
    /// Analytic a_pmin^(min)(n), eq (41), mm/s².
    pub a_min_eq41_mm_s2: Vec<f64>,
    /// Analytic a_pmin^(max), eq (39) (independent of n), mm/s².
    pub a_max_eq39_mm_s2: Vec<f64>,
    /// A design to mark: `(n, a_pmin in mm/s², label)`, e.g. `(1.8, 0.0794, "SPSD₁")`.
    pub case_point: Option<(f64, f64, String)>,
    /// Figure title (the orbit, e.g. "a0 = 17 R⊕, e0 = 12/34").
    pub title: String,
}

/// One solved (or failed) point of the on-time map over S: the optimal fraction of the
/// revolution with the ECS on, `−J_ac / 2π` (eq 24).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OnTimeCell {
    /// Design parameter n (–).
    pub n: f64,
    /// Minimum propulsive acceleration, mm/s².
    pub a_pmin_mm_s2: f64,
    /// On-time fraction in `[0, 1]`; `None`: the solver did not converge.
    pub on_fraction: Option<f64>,
    /// Number of ECS-on arcs of the solved law.
    pub n_arcs: usize,
}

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

/// File names written by [`region_figures`], in order (the last only with an on-time map).
pub const REGION_FILES: [&str; 3] = ["amin_vs_n.png", "region.png", "on_time_map.png"];
/// File names written by [`trajectory_figures`], in order.
pub const TRAJECTORY_FILES: [&str; 5] = [
    "tau.png",
    "elements.png",
    "omega_delta.png",
    "omega_minus_delta.png",
    "switching.png",
];
/// Pixel size of every figure of [`region_figures`] and [`trajectory_figures`], except
/// `elements.png` (two panels, [`ELEMENTS_SIZE_PX`]).
pub const FIGURE_SIZE_PX: (u32, u32) = (1200, 800);
/// Pixel size of `elements.png`.
pub const ELEMENTS_SIZE_PX: (u32, u32) = (1200, 1000);

fn check_finite(path: &Path, what: &str, v: &[f64]) -> Result<(), PlotError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(plot_err(
            path,
            format!("{what}[{i}] = {} is not finite", v[i]),
        )),
        None => Ok(()),
    }
}

impl RegionCurves {
    fn validate(&self, path: &Path) -> Result<(), PlotError> {
        let len = self.n.len();
        if len < 2 {
            return Err(plot_err(
                path,
                format!("region curves need ≥ 2 values of n, got {len}"),
            ));
        }
        for (name, v) in [
            ("n", &self.n),
            ("a_min_mm_s2", &self.a_min_mm_s2),
            ("a_max_mm_s2", &self.a_max_mm_s2),
            ("a_min_eq41_mm_s2", &self.a_min_eq41_mm_s2),
            ("a_max_eq39_mm_s2", &self.a_max_eq39_mm_s2),
        ] {
            if v.len() != len {
                return Err(plot_err(
                    path,
                    format!("{name} has {} values, n has {len}", v.len()),
                ));
            }
            check_finite(path, name, v)?;
        }
        if let Some(i) = self.n.windows(2).position(|w| w[1] <= w[0]) {
            return Err(plot_err(
                path,
                format!(
                    "n must increase strictly: n[{i}] = {}, n[{}] = {}",
                    self.n[i],
                    i + 1,
                    self.n[i + 1]
                ),
            ));
        }
        if let Some((n, a, _)) = &self.case_point {
            check_finite(path, "case_point", &[*n, *a])?;
        }
        Ok(())
    }

    /// Linear interpolation of a numeric boundary at `n` (`None` outside the n range).
    fn interp(&self, ys: &[f64], n: f64) -> Option<f64> {
        let i = self.n.windows(2).position(|w| w[0] <= n && n <= w[1])?;
        let (n0, n1) = (self.n[i], self.n[i + 1]);
        Some(ys[i] + (ys[i + 1] - ys[i]) * (n - n0) / (n1 - n0))
    }

    /// Whether `(n, a)` lies in S (numeric boundaries, 10⁻⁹ relative tolerance).
    fn contains(&self, n: f64, a: f64) -> bool {
        let tol_n = 1e-9 * (self.n[self.n.len() - 1] - self.n[0]);
        let n = if (n - self.n[0]).abs() <= tol_n {
            self.n[0]
        } else if (n - self.n[self.n.len() - 1]).abs() <= tol_n {
            self.n[self.n.len() - 1]
        } else {
            n
        };
        match (
            self.interp(&self.a_min_mm_s2, n),
            self.interp(&self.a_max_mm_s2, n),
        ) {
            (Some(lo), Some(hi)) => {
                let tol = 1e-9 * hi.abs().max(lo.abs());
                lo - tol <= a && a <= hi + tol
            }
            _ => false,
        }
    }

    fn boundary_series(&self, analytic: bool) -> Vec<Series> {
        use palette::*;
        let pts = |ys: &[f64]| self.n.iter().copied().zip(ys.iter().copied()).collect();
        let mut v = vec![
            Series::line(
                "a_pmin^(max)(n), numerical (τ ≡ 0)",
                pts(&self.a_max_mm_s2),
                BLUE,
            ),
            Series::line(
                "a_pmin^(min)(n), numerical (τ ≡ 1)",
                pts(&self.a_min_mm_s2),
                RED,
            ),
        ];
        if analytic {
            v.push(
                Series::line(
                    "a_pmin^(max), analytic eq (39)",
                    pts(&self.a_max_eq39_mm_s2),
                    BLUE,
                )
                .dashed()
                .width(2),
            );
            v.push(
                Series::line(
                    "a_pmin^(min)(n), analytic eq (41)",
                    pts(&self.a_min_eq41_mm_s2),
                    RED,
                )
                .dashed()
                .width(2),
            );
        }
        v
    }

    /// y range covering every curve and the case point, with head-room for the legend.
    fn y_range(&self) -> (f64, f64) {
        let all = self
            .a_min_mm_s2
            .iter()
            .chain(&self.a_max_mm_s2)
            .chain(&self.a_min_eq41_mm_s2)
            .chain(&self.a_max_eq39_mm_s2)
            .copied()
            .chain(self.case_point.iter().map(|c| c.1));
        let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
        let (lo, hi) = padded(lo, hi, 0.0);
        let span = hi - lo;
        // Headroom above for the case marker's label, below for the legend.
        (lo - 0.45 * span, hi + 0.14 * span)
    }

    fn x_range(&self) -> (f64, f64) {
        let (lo, hi) = (self.n[0], self.n[self.n.len() - 1]);
        let m = 0.02 * (hi - lo);
        (lo - m, hi + m)
    }

    fn case_marks(&self, c: &mut LineChart) {
        if let Some((n, a, label)) = &self.case_point {
            c.series.push(
                Series::line(
                    format!("{label}: n = {n}, a_pmin = {a} mm/s²"),
                    vec![(*n, *a)],
                    palette::BLACK,
                )
                .markers(Marker::Square)
                .marker_size(7),
            );
            c.labels.push(TextLabel {
                offset_px: (0, -34),
                background: Some(Rgb(255, 255, 255)),
                ..TextLabel::new((*n, *a), label.clone(), 20, palette::BLACK)
            });
        }
    }
}

/// Fig 5 counterpart: the numerical a_pmin^(min)(n) (line and markers) against eq (41).
pub fn amin_vs_n_chart(curves: &RegionCurves) -> LineChart {
    use palette::*;
    let pts = |ys: &[f64]| curves.n.iter().copied().zip(ys.iter().copied()).collect();
    let mut c = LineChart::new(
        format!(
            "Minimum a_pmin for apse-line precession vs n — {}",
            curves.title
        ),
        "design parameter n = a_pmax / a_pmin [-]",
        "a_pmin^(min) [mm/s²]",
    );
    c.series = vec![
        Series::line(
            "a_pmin^(min)(n), numerical (τ ≡ 1)",
            pts(&curves.a_min_mm_s2),
            RED,
        )
        .line_markers(Marker::Circle),
        Series::line(
            "a_pmin^(min)(n), analytic eq (41)",
            pts(&curves.a_min_eq41_mm_s2),
            BLACK,
        )
        .dashed()
        .width(2),
    ];
    let (n0, a0) = (curves.n[0], curves.a_min_mm_s2[0]);
    c.annotations.push(Annotation {
        at: (n0, a0),
        text: format!("{a0:.4} mm/s² at n = {n0}"),
        offset_px: (16, -6),
        color: RED,
    });
    c.x_range = Some(curves.x_range());
    c.legend = LegendPos::UpperRight;
    c
}

/// Fig 6 counterpart: the admissible region S between a_pmin^(min)(n) and
/// a_pmin^(max)(n), numerical (solid) and analytic (dashed) boundaries, the case marked.
pub fn region_chart(curves: &RegionCurves) -> LineChart {
    let mut c = LineChart::new(
        format!("Admissible region S — {}", curves.title),
        "design parameter n = a_pmax / a_pmin [-]",
        "a_pmin [mm/s²]",
    );
    c.bands.push(Band {
        name: "admissible region S (numerical)".into(),
        points: curves
            .n
            .iter()
            .zip(curves.a_min_mm_s2.iter().zip(&curves.a_max_mm_s2))
            .map(|(&n, (&lo, &hi))| (n, lo, hi))
            .collect(),
        color: palette::GREEN,
        opacity: 0.22,
    });
    c.series = curves.boundary_series(true);
    // "S" inside the region, at 40 % of the n range, midway between the boundaries.
    let k = (curves.n.len() - 1) * 2 / 5;
    c.labels.push(TextLabel::new(
        (
            curves.n[k],
            0.5 * (curves.a_min_mm_s2[k] + curves.a_max_mm_s2[k]),
        ),
        "S",
        44,
        Rgb(20, 100, 20),
    ));
    curves.case_marks(&mut c);
    c.x_range = Some(curves.x_range());
    c.y_range = Some(curves.y_range());
    c.legend = LegendPos::LowerLeft;
    c
}

/// Cell rectangles of an on-time map: x edges halfway between the distinct n values, y
/// edges halfway between the a_pmin values of the same column (each grid column may
/// have its own a_pmin values). Returns `(cell index, x edges, y edges)`.
fn on_time_cell_edges(cells: &[OnTimeCell]) -> Vec<(usize, [f64; 2], [f64; 2])> {
    let mut ns: Vec<f64> = cells.iter().map(|c| c.n).collect();
    ns.sort_by(f64::total_cmp);
    ns.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(1.0));
    let edges = |vals: &[f64], i: usize| -> [f64; 2] {
        let half_gap = |j: usize, k: usize| 0.5 * (vals[k] - vals[j]);
        let m = vals.len();
        let fallback = 0.01 * vals[i].abs().max(1e-12);
        let lo = if i > 0 {
            half_gap(i - 1, i)
        } else if m > 1 {
            half_gap(0, 1)
        } else {
            fallback
        };
        let hi = if i + 1 < m {
            half_gap(i, i + 1)
        } else if m > 1 {
            half_gap(m - 2, m - 1)
        } else {
            fallback
        };
        [vals[i] - lo, vals[i] + hi]
    };
    let mut out = Vec::with_capacity(cells.len());
    for (col, &n) in ns.iter().enumerate() {
        let same = |c: &OnTimeCell| (c.n - n).abs() <= 1e-12 * n.abs().max(1.0);
        let mut idx: Vec<usize> = (0..cells.len()).filter(|&i| same(&cells[i])).collect();
        idx.sort_by(|&i, &j| cells[i].a_pmin_mm_s2.total_cmp(&cells[j].a_pmin_mm_s2));
        let ys: Vec<f64> = idx.iter().map(|&i| cells[i].a_pmin_mm_s2).collect();
        for (row, &i) in idx.iter().enumerate() {
            out.push((i, edges(&ns, col), edges(&ys, row)));
        }
    }
    out
}

/// The on-time map: cells of S coloured by the optimal on-time fraction (colour bar),
/// non-converged cells grey and crossed, markers by number of on-arcs, thick lines
/// where the number of on-arcs changes between neighbouring cells, and the boundaries
/// of S. Cells whose centre lies outside S (numerical boundaries) are left out.
pub fn on_time_chart(curves: &RegionCurves, cells: &[OnTimeCell]) -> LineChart {
    use palette::*;
    let mut c = LineChart::new(
        format!("Optimal on-time fraction over S — {}", curves.title),
        "design parameter n = a_pmax / a_pmin [-]",
        "a_pmin [mm/s²]",
    );
    let bar = ColorBar {
        tick_step: Some(0.2),
        ..ColorBar::viridis("on-time fraction [-]", 0.0, 1.0)
    };
    let inside: Vec<(usize, [f64; 2], [f64; 2])> = on_time_cell_edges(cells)
        .into_iter()
        .filter(|(i, _, _)| curves.contains(cells[*i].n, cells[*i].a_pmin_mm_s2))
        .collect();
    let mut solved = CellSet {
        name: String::new(),
        cells: Vec::new(),
        outline: Some(Rgb(255, 255, 255)),
        cross: None,
    };
    let mut failed = CellSet {
        name: "not converged".into(),
        cells: Vec::new(),
        outline: Some(Rgb(255, 255, 255)),
        cross: Some(Rgb(60, 60, 60)),
    };
    // A tile is a rectangle, but the lower boundary a*/n of S falls across its width: a
    // tile that reaches below the boundary is drawn as vertical slices, each cut at the
    // boundary's value at its left edge (the highest in the slice), so none spills out.
    let slices = |x: [f64; 2], y: [f64; 2]| -> Vec<([f64; 2], [f64; 2])> {
        let floor = |n: f64| {
            let n = n.clamp(curves.n[0], curves.n[curves.n.len() - 1]);
            curves.interp(&curves.a_min_mm_s2, n)
        };
        match floor(x[0]) {
            Some(f) if f > y[0] => {
                const PARTS: usize = 8;
                let w = (x[1] - x[0]) / PARTS as f64;
                (0..PARTS)
                    .filter_map(|k| {
                        let xs = [x[0] + w * k as f64, x[0] + w * (k + 1) as f64];
                        let bottom = floor(xs[0]).map_or(y[0], |f| f.max(y[0]));
                        (bottom < y[1]).then_some((xs, [bottom, y[1]]))
                    })
                    .collect()
            }
            _ => vec![(x, y)],
        }
    };
    // Sliced tiles go without outlines (an outline per slice would stripe them).
    let mut sliced = CellSet {
        name: String::new(),
        cells: Vec::new(),
        outline: None,
        cross: None,
    };
    for &(i, x, y) in &inside {
        let (set, fill) = match cells[i].on_fraction.filter(|f| f.is_finite()) {
            Some(f) => (&mut solved, bar.color_at(f)),
            None => (&mut failed, Rgb(200, 200, 200)),
        };
        match slices(x, y).as_slice() {
            [(x, y)] => set.cells.push(Cell { x: *x, y: *y, fill }),
            parts => {
                let target = if set.cross.is_some() {
                    set
                } else {
                    &mut sliced
                };
                for (x, y) in parts {
                    target.cells.push(Cell { x: *x, y: *y, fill });
                }
            }
        }
    }
    c.cell_sets.push(solved);
    if !sliced.cells.is_empty() {
        c.cell_sets.push(sliced);
    }
    if !failed.cells.is_empty() {
        c.cell_sets.push(failed);
    }

    // Structure changes: shared cell edges between converged neighbours whose number of
    // on-arcs differs. Vertical neighbours share a horizontal edge, horizontal
    // neighbours the overlap of their y intervals on a vertical edge.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-12);
    let mut changes: Vec<Vec<(f64, f64)>> = Vec::new();
    for (p, &(i, xi, yi)) in inside.iter().enumerate() {
        for &(j, xj, yj) in &inside[p + 1..] {
            let (ci, cj) = (&cells[i], &cells[j]);
            if ci.on_fraction.is_none() || cj.on_fraction.is_none() || ci.n_arcs == cj.n_arcs {
                continue;
            }
            if close(xi[0], xj[0]) && (close(yi[1], yj[0]) || close(yi[0], yj[1])) {
                let y = if close(yi[1], yj[0]) { yi[1] } else { yi[0] };
                changes.push(vec![(xi[0], y), (xi[1], y)]);
            } else if close(xi[1], xj[0]) || close(xi[0], xj[1]) {
                let x = if close(xi[1], xj[0]) { xi[1] } else { xi[0] };
                let (lo, hi) = (yi[0].max(yj[0]), yi[1].min(yj[1]));
                if hi > lo {
                    changes.push(vec![(x, lo), (x, hi)]);
                }
            }
        }
    }
    for (k, seg) in changes.into_iter().enumerate() {
        let name = if k == 0 {
            "number of on-arcs changes".to_string()
        } else {
            String::new()
        };
        c.series.push(Series::line(name, seg, RED).width(5));
    }

    // Markers by number of on-arcs (white halo under a black marker).
    let mut arcs: Vec<usize> = inside
        .iter()
        .filter(|(i, _, _)| cells[*i].on_fraction.is_some())
        .map(|(i, _, _)| cells[*i].n_arcs)
        .collect();
    arcs.sort_unstable();
    arcs.dedup();
    let shapes = [
        Marker::Circle,
        Marker::Triangle,
        Marker::Square,
        Marker::Ring,
    ];
    for (k, &m) in arcs.iter().enumerate() {
        let pts: Vec<(f64, f64)> = inside
            .iter()
            .map(|&(i, _, _)| &cells[i])
            .filter(|cell| cell.on_fraction.is_some() && cell.n_arcs == m)
            .map(|cell| (cell.n, cell.a_pmin_mm_s2))
            .collect();
        let shape = shapes[k % shapes.len()];
        c.series.push(
            Series::line("", pts.clone(), Rgb(255, 255, 255))
                .markers(shape)
                .marker_size(5),
        );
        let name = if m == 1 {
            "1 on-arc".to_string()
        } else {
            format!("{m} on-arcs")
        };
        c.series
            .push(Series::line(name, pts, BLACK).markers(shape).marker_size(3));
    }

    let mut bounds = curves.boundary_series(false);
    for s in &mut bounds {
        s.style.color = BLACK;
    }
    bounds[0].name = "a_pmin^(max)(n) and a_pmin^(min)(n), numerical".into();
    bounds[1].name = String::new();
    c.series.extend(bounds);
    curves.case_marks(&mut c);
    c.x_range = Some(curves.x_range());
    c.y_range = Some(curves.y_range());
    c.legend = LegendPos::LowerLeft;
    c.color_bar = Some(bar);
    c
}

/// Draw the region figures of seed 002 into `out_dir` (created if missing) and return
/// the paths: `amin_vs_n.png` (Fig 5), `region.png` (Fig 6) and, when `on_time` is
/// given, `on_time_map.png`; each [`FIGURE_SIZE_PX`].
///
/// # Errors
/// [`PlotError`] naming the file, if the curves are inconsistent (lengths differ, fewer
/// than two n, non-finite values, n not increasing), the on-time map has no cell inside
/// S, or drawing or writing fails.
///
/// # Example
/// ```
/// use smartdust::plot::{region_figures, RegionCurves};
/// let n: Vec<f64> = (0..=10).map(|i| 1.0 + 0.1 * i as f64).collect();
/// let curves = RegionCurves {
///     a_min_mm_s2: n.iter().map(|n| 0.0974 / n).collect(),
///     a_max_mm_s2: vec![0.0974; n.len()],
///     a_min_eq41_mm_s2: n.iter().map(|n| 0.0960 / n).collect(),
///     a_max_eq39_mm_s2: vec![0.0960; n.len()],
///     case_point: Some((1.8, 0.0794, "SPSD₁".into())),
///     title: "a0 = 17 R⊕, e0 = 12/34".into(),
///     n,
/// };
/// let dir = std::env::temp_dir().join(format!("smartdust_doc_region_{}", std::process::id()));
/// let paths = region_figures(&curves, None, &dir)?;
/// assert!(paths[1].ends_with("region.png"));
/// # std::fs::remove_dir_all(&dir).unwrap();
/// # Ok::<(), smartdust::plot::PlotError>(())
/// ```
pub fn region_figures(
    curves: &RegionCurves,
    on_time: Option<&[OnTimeCell]>,
    out_dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(out_dir).map_err(|e| plot_err(out_dir, e.to_string()))?;
    curves.validate(&out_dir.join(REGION_FILES[0]))?;
    let (w, h) = FIGURE_SIZE_PX;
    let mut charts = vec![amin_vs_n_chart(curves), region_chart(curves)];
    if let Some(cells) = on_time {
        let path = out_dir.join(REGION_FILES[2]);
        for (i, cell) in cells.iter().enumerate() {
            check_finite(
                &path,
                &format!("on_time[{i}].(n, a_pmin)"),
                &[cell.n, cell.a_pmin_mm_s2],
            )?;
        }
        let chart = on_time_chart(curves, cells);
        if chart.cell_sets.iter().all(|s| s.cells.is_empty()) {
            return Err(plot_err(
                &path,
                format!("none of the {} on-time cells lies inside S", cells.len()),
            ));
        }
        charts.push(chart);
    }
    charts
        .into_iter()
        .zip(REGION_FILES)
        .map(|(chart, name)| {
            let path = out_dir.join(name);
            chart.render_png(&path, w, h)?;
            Ok(path)
        })
        .collect()
}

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
