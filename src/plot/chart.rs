//! The chart model: styles, series, bands, reference lines, labels, heat-map cells, panels
//! and figures — plain data, no drawing.

use std::path::Path;

use plotters::style::RGBColor;

use super::PlotError;

// ---------------------------------------------------------------------------------------
// Styles
// ---------------------------------------------------------------------------------------

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    pub(super) fn color(self) -> RGBColor {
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
}
