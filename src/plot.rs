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
//! - [`Figure`]: panels on a grid with optional row weights, rendered by
//!   [`Figure::render_png`].
//!
//! [`analytic_figures`] draws Figs 10–13 of seed 002 from an
//! [`AnalyticReport`](crate::analytic::AnalyticReport).

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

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
            Some(t) => root
                .titled(t, (FONT, 32).into_font().color(&BLACK))
                .map_err(|e| de(&e))?,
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
    if n == 0 {
        return Err(format!("panel '{}' has no data", c.title));
    }
    for r in [c.x_range, c.y_range].into_iter().flatten() {
        if !(r.0.is_finite() && r.1.is_finite() && r.0 < r.1) {
            return Err(format!("panel '{}': invalid axis range {r:?}", c.title));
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
    let (x_dec, y_dec) = (tick_decimals(x1 - x0), tick_decimals(y1 - y0));
    let x_fmt = move |v: &f64| tick_label(*v, x_dec);
    let y_fmt = move |v: &f64| tick_label(*v, y_dec);

    let mut chart = ChartBuilder::on(area)
        .caption(&c.title, (FONT, 28).into_font().color(&BLACK))
        .margin_top(10)
        .margin_left(15)
        .margin_right(40)
        .margin_bottom(10)
        .x_label_area_size(75)
        .y_label_area_size(115)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| de(&e))?;
    chart
        .configure_mesh()
        .x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .axis_desc_style((FONT, 24).into_font().color(&BLACK))
        .label_style((FONT, 20).into_font().color(&BLACK))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_labels(10)
        .y_labels(8)
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(0.04))
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(|e| de(&e))?;

    let mut labelled = false;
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
            Figure::stacked(vec![top, bottom], vec![1.4, 1.0])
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
