//! Figures of a mission run (`smartdust mission --png DIR`): the apse-line error, the
//! elements and the on-time per revolution against days, and a polar view of the perigee
//! direction against the Sun direction over the run.

use std::path::{Path, PathBuf};

use super::chart::palette::*;
use super::chart::{Figure, LabelPlace, LegendPos, LineChart, Marker, RefLine, Series};
use super::{check_finite, plot_err, PlotError};

/// One revolution as the figures need it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MissionPlotRow {
    pub day: f64,
    pub apse_error_deg: f64,
    pub max_apse_error_in_revolution_deg: f64,
    pub a_km: f64,
    pub e: f64,
    pub i_ecliptic_deg: f64,
    pub on_fraction: f64,
    pub eclipse_minutes: f64,
    pub sun_lon_deg: f64,
    pub perigee_lon_deg: f64,
    /// The re-solve did not converge on this revolution.
    pub failed: bool,
}

/// Input of [`mission_figures`].
#[derive(Debug, Clone, PartialEq)]
pub struct MissionPlot {
    /// Overall title (case, sky, perturbations, loop).
    pub title: String,
    pub rows: Vec<MissionPlotRow>,
    /// Design semimajor axis (km) and eccentricity (reference lines).
    pub a0_km: f64,
    pub e0: f64,
    /// The apse-line tolerance drawn (deg).
    pub tolerance_deg: f64,
}

/// The files [`mission_figures`] writes, in order.
pub const MISSION_FILES: [&str; 4] = ["apse_error.png", "elements.png", "on_time.png", "polar.png"];

const SIZE_PX: (u32, u32) = (1200, 800);
const ELEMENTS_PX: (u32, u32) = (1200, 1100);
const POLAR_PX: (u32, u32) = (1000, 1000);
/// Degrees of apse error per unit of radius in the polar figure.
const POLAR_DEG_PER_UNIT: f64 = 5.0;

impl MissionPlot {
    fn validate(&self, path: &Path) -> Result<(), PlotError> {
        if self.rows.len() < 2 {
            return Err(plot_err(
                path,
                format!(
                    "{} revolution(s): at least two are needed to draw",
                    self.rows.len()
                ),
            ));
        }
        let col = |f: fn(&MissionPlotRow) -> f64| self.rows.iter().map(f).collect::<Vec<_>>();
        check_finite(path, "day", &col(|r| r.day))?;
        check_finite(path, "apse_error_deg", &col(|r| r.apse_error_deg))?;
        check_finite(path, "a_km", &col(|r| r.a_km))?;
        check_finite(path, "e", &col(|r| r.e))?;
        check_finite(path, "i_ecliptic_deg", &col(|r| r.i_ecliptic_deg))?;
        check_finite(path, "on_fraction", &col(|r| r.on_fraction))?;
        check_finite(path, "eclipse_minutes", &col(|r| r.eclipse_minutes))
    }

    fn series(&self, f: impl Fn(&MissionPlotRow) -> f64) -> Vec<(f64, f64)> {
        self.rows.iter().map(|r| (r.day, f(r))).collect()
    }

    fn failed(&self, f: impl Fn(&MissionPlotRow) -> f64) -> Vec<(f64, f64)> {
        self.rows
            .iter()
            .filter(|r| r.failed)
            .map(|r| (r.day, f(r)))
            .collect()
    }
}

fn day_chart(title: &str, y_label: &str) -> LineChart {
    let mut c = LineChart::new(title, "days since the epoch", y_label);
    c.legend = LegendPos::UpperRight;
    c
}

/// The four charts of [`mission_figures`].
pub fn mission_charts(p: &MissionPlot) -> [Figure; 4] {
    let titled = |mut f: Figure| {
        f.title = Some(p.title.clone());
        f
    };
    let mut apse = day_chart(
        "Apse line against the Sun direction (perigee longitude − Sun longitude)",
        "apse-line error [deg]",
    );
    // Closed-loop errors are mostly positive (perigee ahead of the Sun line): the legend
    // goes below them.
    apse.legend = LegendPos::LowerRight;
    apse.series.push(
        Series::line("at each perigee", p.series(|r| r.apse_error_deg), BLUE)
            .line_markers(Marker::Circle)
            .marker_size(3),
    );
    apse.series.push(
        Series::line(
            "largest |error| inside the revolution",
            p.series(|r| r.max_apse_error_in_revolution_deg),
            ORANGE,
        )
        .dashed(),
    );
    let failed = p.failed(|r| r.apse_error_deg);
    if !failed.is_empty() {
        apse.series.push(
            Series::line("re-solve failed", failed, RED)
                .markers(Marker::Cross)
                .marker_size(7),
        );
    }
    // Reference-line labels at the left end: the legend takes the upper right.
    let left = |mut l: RefLine| {
        l.label_place = LabelPlace::TopLeft;
        l
    };
    for s in [1.0, -1.0] {
        apse.ref_lines.push(left(RefLine::horizontal(
            s * p.tolerance_deg,
            if s > 0.0 {
                format!("±{} deg", p.tolerance_deg)
            } else {
                String::new()
            },
            GREY,
        )));
    }

    let mut a = day_chart("Semimajor axis at each perigee", "a [km]");
    a.legend = LegendPos::None; // one series, named by the axis
    a.series.push(
        Series::line("a", p.series(|r| r.a_km), BLUE)
            .line_markers(Marker::Circle)
            .marker_size(2),
    );
    a.ref_lines
        .push(left(RefLine::horizontal(p.a0_km, "a0", GREY)));
    let mut e = day_chart("Eccentricity at each perigee", "e [-]");
    e.legend = LegendPos::None; // one series, named by the axis
    e.series.push(
        Series::line("e", p.series(|r| r.e), ORANGE)
            .line_markers(Marker::Circle)
            .marker_size(2),
    );
    e.ref_lines
        .push(left(RefLine::horizontal(p.e0, "e0", GREY)));
    let mut inc = day_chart("Inclination to the ecliptic of J2000", "i [deg]");
    inc.legend = LegendPos::None; // one series, named by the axis
    inc.series.push(
        Series::line("i", p.series(|r| r.i_ecliptic_deg), GREEN)
            .line_markers(Marker::Circle)
            .marker_size(2),
    );

    let mut on = day_chart("ECS on-time per revolution", "on-fraction of ν [-]");
    on.series.push(
        Series::line("on-fraction", p.series(|r| r.on_fraction), BLUE)
            .line_markers(Marker::Circle)
            .marker_size(3),
    );
    let mean = p.rows.iter().map(|r| r.on_fraction).sum::<f64>() / p.rows.len() as f64;
    on.ref_lines.push(left(RefLine::horizontal(
        mean,
        format!("mean {mean:.4}"),
        GREY,
    )));
    let mut ecl = day_chart("Time in Earth's shadow per revolution", "eclipse [min]");
    ecl.series.push(
        Series::line("umbra + penumbra", p.series(|r| r.eclipse_minutes), PURPLE)
            .line_markers(Marker::Circle)
            .marker_size(2),
    );

    // Polar: the Sun direction on the unit circle; the perigee direction at radius
    // 1 + (apse error)/POLAR_DEG_PER_UNIT, so that a degree shows.
    let mut polar = LineChart::new(
        format!(
            "Perigee direction vs Sun direction over the run (radius 1 + apse error / {POLAR_DEG_PER_UNIT}°)"
        ),
        "x, ecliptic of J2000 (towards the equinox)",
        "y, ecliptic of J2000 (90° east of the equinox)",
    );
    let at = |lon_deg: f64, rad: f64| {
        let (s, c) = lon_deg.to_radians().sin_cos();
        (rad * c, rad * s)
    };
    polar.series.push(Series::line(
        "Sun direction (radius 1)",
        (0..=360).map(|d| at(f64::from(d), 1.0)).collect(),
        ORANGE,
    ));
    polar.series.push(
        Series::line(
            "perigee, at its apse error",
            p.rows
                .iter()
                .map(|r| {
                    at(
                        r.perigee_lon_deg,
                        1.0 + r.apse_error_deg / POLAR_DEG_PER_UNIT,
                    )
                })
                .collect(),
            BLUE,
        )
        .markers(Marker::Ring)
        .marker_size(4),
    );
    for (k, c) in [(1.0, GREY), (-1.0, GREY)] {
        polar.series.push(
            Series::line(
                if k > 0.0 { "±1° of apse error" } else { "" },
                (0..=360)
                    .map(|d| at(f64::from(d), 1.0 + k / POLAR_DEG_PER_UNIT))
                    .collect(),
                c,
            )
            .dashed(),
        );
    }
    if let Some(f) = p.rows.first() {
        polar.series.push(Series::line(
            "Sun at the start",
            vec![(0.0, 0.0), at(f.sun_lon_deg, 1.0)],
            GREEN,
        ));
    }
    polar.x_range = Some((-1.6, 1.6));
    polar.y_range = Some((-1.6, 1.6));
    polar.legend = LegendPos::UpperRight;

    [
        titled(Figure::single(apse)),
        titled(Figure::stacked(vec![a, e, inc], vec![1.0, 1.0, 1.0])),
        titled(Figure::stacked(vec![on, ecl], vec![1.0, 1.0])),
        titled(Figure::single(polar)),
    ]
}

/// Writes [`MISSION_FILES`] into `out_dir`.
///
/// # Errors
/// [`PlotError`] naming the file, if there are fewer than two revolutions, a non-finite
/// value, or drawing or writing fails.
pub fn mission_figures(p: &MissionPlot, out_dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(out_dir).map_err(|e| plot_err(out_dir, e.to_string()))?;
    p.validate(&out_dir.join(MISSION_FILES[0]))?;
    mission_charts(p)
        .iter()
        .zip(MISSION_FILES)
        .map(|(fig, name)| {
            let path = out_dir.join(name);
            let (w, h) = match name {
                "elements.png" => ELEMENTS_PX,
                "polar.png" => POLAR_PX,
                _ => SIZE_PX,
            };
            fig.render_png(&path, w, h)?;
            Ok(path)
        })
        .collect()
}
