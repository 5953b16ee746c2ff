//! Axis extents, padding and tick placement/labels for the panels.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;

use super::chart::*;

/// Data extent of a panel: (x_lo, x_hi, y_lo, y_hi).
pub(super) fn extent(c: &LineChart) -> (f64, f64, f64, f64) {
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
pub(super) fn padded(lo: f64, hi: f64, margin: f64) -> (f64, f64) {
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
pub(super) fn tick_decimals(span: f64) -> usize {
    let step = span / 8.0;
    if !(step.is_finite() && step > 0.0) {
        return 2;
    }
    (-step.log10().floor()).clamp(0.0, 8.0) as usize
}

/// Decimals needed to print multiples of `step` exactly (at most 8).
pub(super) fn step_decimals(step: f64) -> usize {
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
pub(super) struct TickedAxis {
    pub(super) inner: RangedCoordf64,
    pub(super) bold: Vec<f64>,
    pub(super) light: Vec<f64>,
}

impl TickedAxis {
    /// `[lo, hi]` with ticks from [`axis_ticks`].
    pub(super) fn new(lo: f64, hi: f64, step: Option<f64>, max_labels: usize) -> Self {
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
pub(super) fn axis_ticks(
    lo: f64,
    hi: f64,
    step: Option<f64>,
    max_labels: usize,
) -> (Vec<f64>, Vec<f64>) {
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
pub(super) fn tick_label(v: f64, dec: usize) -> String {
    let text = format!("{v:.dec$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}
