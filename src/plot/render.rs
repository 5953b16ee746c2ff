//! Drawing a [`Figure`] with plotters: validation, panel layout, series, legends, cells
//! and the colour bar.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::RGBColor;

use super::axes::*;
use super::chart::*;
use super::{ensure_font, plot_err, PlotError, FONT};

impl Figure {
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
