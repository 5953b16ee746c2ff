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
//! [`transfer::transfer_figures`] draws seed 001's Figs 6–8 from a minimum-time
//! transfer's control history.
//!
//! [`analytic_figures`] draws Figs 10–13 of seed 002 from an
//! [`AnalyticReport`](crate::analytic::AnalyticReport); [`region_figures`] (Figs 5–6
//! and the on-time map over S) and [`trajectory_figures`] (Figs 7–9) draw from plain
//! plot-input types ([`RegionCurves`], [`OnTimeCell`], [`TrajectoryPlot`]), so that
//! drawing never depends on solver internals.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::style::{register_font, FontStyle};
use thiserror::Error;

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
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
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

mod analytic;
mod axes;
mod chart;
pub mod mission;
pub mod parametric;
pub mod phasing;
mod region;
mod render;
mod trajectory;
pub mod transfer;

pub use analytic::{analytic_figure, analytic_figures, AnalyticFigure};
pub use chart::*;
pub use region::{
    amin_vs_n_chart, on_time_chart, region_chart, region_figures, OnTimeCell, RegionCurves,
    REGION_FILES,
};
pub use trajectory::{
    steered_figures, trajectory_charts, trajectory_figures, SteeredPlotSample, TrajectoryPlot,
    TrajectorySample, TRAJECTORY_FILES,
};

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
