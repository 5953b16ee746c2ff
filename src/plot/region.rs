//! Seed 002, Figs 5–6: the admissible region S, a*/n, and the on-time map over S.

use std::path::{Path, PathBuf};

use super::axes::*;
use super::chart::*;
use super::{check_finite, plot_err, PlotError, FIGURE_SIZE_PX};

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

/// File names written by [`region_figures`], in order (the last only with an on-time map).
pub const REGION_FILES: [&str; 3] = ["amin_vs_n.png", "region.png", "on_time_map.png"];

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
