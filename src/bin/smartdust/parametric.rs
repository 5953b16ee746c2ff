//! `smartdust parametric`: seed 000 §5's sweep — a locally optimal law flown from circular
//! Sun-synchronous orbits over altitude × `a_c` × LTAN × solar activity (Figs 19–22).

use std::path::PathBuf;
use std::time::Instant;

use serde::Serialize;

use smartdust::parametric::report::{change, thresholds, totals, Threshold, Totals};
use smartdust::parametric::{parse_values, Activity, Grid, Row, Sweep};
use smartdust::plot::parametric::{
    parametric_figures, ParametricCurve, ParametricPanel, ParametricPlot,
};
use smartdust::steering::names::Element;
use smartdust::sweep::{self, Shard, SweepOptions};

use crate::common::{place_figures, print_json, Failure};

#[derive(clap::Args)]
pub struct Args {
    /// Base case (TOML, `attitude = "locally_optimal"`, ideal flat sail): forces, law,
    /// tolerances. Its orbit, epoch, a_c and NRLMSISE-00 inputs are replaced per point.
    case: PathBuf,
    /// Initial altitudes (km): start:stop:step or a comma list (000: 300 to 1000).
    #[arg(long, default_value = "300:1000:50")]
    h_km: String,
    /// Characteristic accelerations (mm/s²): start:stop:step or a comma list.
    #[arg(long, default_value = "0.01:0.1:0.01")]
    a_c_mm_s2: String,
    /// Local times of the ascending node (h), comma list (000: 06:00 and 12:00).
    #[arg(long, default_value = "6,12")]
    ltan_h: String,
    /// Solar-activity levels to fly: min, max or both (comma list).
    #[arg(long, default_value = "min,max")]
    activity: String,
    /// Solar minimum: start epoch (000: September 23, 2030).
    #[arg(long, default_value = "2030-09-23T12:00:00Z")]
    min_epoch: String,
    /// Solar minimum: F10.7 = F10.7A (sfu) and Ap (assumed; 000 does not print its values).
    #[arg(long, default_value_t = 70.0)]
    min_f107: f64,
    #[arg(long, default_value_t = 4.0)]
    min_ap: f64,
    /// Solar maximum: start epoch (000: September 23, 2023).
    #[arg(long, default_value = "2023-09-23T12:00:00Z")]
    max_epoch: String,
    /// Solar maximum: F10.7 = F10.7A (sfu) and Ap (assumed).
    #[arg(long, default_value_t = 150.0)]
    max_f107: f64,
    #[arg(long, default_value_t = 15.0)]
    max_ap: f64,
    /// Days to fly each point (default: the case's run.days; 000: 10).
    #[arg(long)]
    days: Option<f64>,
    /// Rows as CSV (resumable: rerun to continue an interrupted sweep).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Grid figure (Fig 19/21); the overlay of one a_c (Fig 20/22) is written beside it.
    #[arg(long)]
    png: Option<PathBuf>,
    /// a_c (mm/s²) of the overlay figure (default: the grid value nearest 0.05).
    #[arg(long)]
    overlay_a_c_mm_s2: Option<f64>,
    /// Evaluate only shard i of N (0 ≤ i < N); join shard CSVs with `smartdust merge`.
    #[arg(long)]
    shard: Option<String>,
    /// Worker threads (default: all cores; at most 256).
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar on stderr.
    #[arg(long)]
    quiet: bool,
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Report<'a> {
    command: &'static str,
    case: String,
    law: String,
    element: &'static str,
    days: f64,
    points: usize,
    shard: Option<String>,
    wall_ms: f64,
    totals: Totals,
    thresholds: Vec<Threshold>,
    rows: Vec<&'a Row>,
}

fn activities(a: &Args) -> Result<Vec<Activity>, Failure> {
    let mut out = Vec::new();
    for name in a.activity.split(',').map(str::trim) {
        let (epoch, f107, ap) = match name {
            "min" => (&a.min_epoch, a.min_f107, a.min_ap),
            "max" => (&a.max_epoch, a.max_f107, a.max_ap),
            other => {
                return Err(smartdust::error::CaseError::invalid(
                    "--activity",
                    format!("unknown level {other:?}: must be min | max"),
                )
                .into())
            }
        };
        out.push(Activity {
            name: name.to_string(),
            epoch: epoch.clone(),
            f107,
            f107a: f107,
            ap,
        });
    }
    Ok(out)
}

pub fn run(a: Args) -> Result<(), Failure> {
    let grid = Grid {
        h0_km: parse_values("--h-km", &a.h_km)?,
        a_c_mm_s2: parse_values("--a-c-mm-s2", &a.a_c_mm_s2)?,
        ltan_h: parse_values("--ltan-h", &a.ltan_h)?,
        activities: activities(&a)?,
    };
    let text = std::fs::read_to_string(&a.case)
        .map_err(|e| Failure::new(2, format!("cannot read {}: {e}", a.case.display())))?;
    let label = a.case.display().to_string();
    let sweep = Sweep::new(&text, &label, grid, a.days)?;
    let inclination = match &sweep.case.control {
        smartdust::fly::control::Control::LocallyOptimal(lo) => {
            lo.primer.element == Element::Inclination
        }
        _ => false,
    };
    let shard: Option<Shard> = match &a.shard {
        Some(s) => Some(
            s.parse()
                .map_err(|e: sweep::SweepError| Failure::new(2, e.to_string()))?,
        ),
        None => None,
    };
    let opts = SweepOptions {
        shard,
        out_csv: a.csv.clone(),
        progress: !a.quiet,
        description: sweep.description(),
        threads: a.threads,
        ..SweepOptions::default()
    };
    let points = sweep.grid.points();
    let t0 = Instant::now();
    let rows = sweep::run(&points, &opts, |_, p| sweep.evaluate(p))?;
    let wall_ms = t0.elapsed().as_secs_f64() * 1e3;
    let refs: Vec<&Row> = rows.iter().map(|(_, r)| r).collect();
    let th = thresholds(&refs, inclination);
    let tot = totals(&refs);
    if let Some(png) = &a.png {
        if shard.is_some() {
            eprintln!("note: --png skipped for a shard (run unsharded on the merged CSV's grid)");
        } else {
            let plot = figure(&sweep, &refs, inclination, a.overlay_a_c_mm_s2);
            for w in place_figures(png, &format!("{}.png", plot.stem), |dir| {
                parametric_figures(&plot, dir)
            })? {
                eprintln!("wrote {}", w.display());
            }
        }
    }
    let law = sweep.case.control.describe();
    let element = if inclination { "i" } else { "a" };
    if a.json {
        print_json(&Report {
            command: "parametric",
            case: label,
            law,
            element,
            days: sweep.days,
            points: points.len(),
            shard: a.shard.clone(),
            wall_ms,
            totals: tot.clone(),
            thresholds: th,
            rows: refs.clone(),
        })?;
    } else {
        print_summary(&sweep, &law, inclination, &th, &tot, wall_ms);
    }
    if tot.failed > 0 {
        let first = refs
            .iter()
            .find(|r| !r.ok())
            .map(|r| r.error.clone())
            .unwrap_or_default();
        return Err(Failure::reported(
            4,
            format!(
                "{} of {} points failed; first: {first}",
                tot.failed, tot.points
            ),
        ));
    }
    Ok(())
}

fn print_summary(
    sweep: &Sweep,
    law: &str,
    inclination: bool,
    th: &[Threshold],
    t: &Totals,
    wall_ms: f64,
) {
    let q = if inclination { "Δi" } else { "Δa" };
    println!(
        "smartdust parametric — {} ({} days per point)",
        sweep.case.name, sweep.days
    );
    println!("  law        : {law}");
    println!(
        "  grid       : h0 [{}] km × a_c [{}] mm/s² × LTAN [{}] h × activity {:?}",
        grid_list(&sweep.grid.h0_km),
        grid_list(&sweep.grid.a_c_mm_s2),
        grid_list(&sweep.grid.ltan_h),
        sweep
            .grid
            .activities
            .iter()
            .map(|a| format!(
                "{} ({}, F10.7 {} sfu, Ap {})",
                a.name, a.epoch, a.f107, a.ap
            ))
            .collect::<Vec<_>>()
    );
    println!(
        "  points     : {} ({} ok, {} failed, {} re-entered below the stop altitude)",
        t.points, t.ok, t.failed, t.reentered
    );
    println!(
        "  work       : {} rhs evaluations, {} law calls, {} POINT lookups outside the table; integration {:.1} s summed, wall {:.1} s",
        t.rhs_evals,
        t.law_calls,
        t.law_point_fallbacks,
        t.integration_ms / 1e3,
        wall_ms / 1e3
    );
    let floor = if inclination { "1e-5°" } else { "1 m" };
    println!("  lowest h0 from which {q} > {floor} at every grid altitude above (bracket; linear zero of {q} inside it):");
    println!(
        "  {:>8} {:>6} {:>12} {:>12} {:>12} {:>12}",
        "activity", "LTAN h", "a_c mm/s²", "≤0 at km", ">0 from km", "zero ≈ km"
    );
    let show = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.1}"));
    for r in th {
        println!(
            "  {:>8} {:>6} {:>12} {:>12} {:>12} {:>12}",
            r.activity,
            r.ltan_h,
            grid_value(r.a_c_mm_s2),
            show(r.below_km),
            show(r.above_km),
            show(r.estimate_km)
        );
    }
}

/// A grid value as text, rounded to 12 significant digits: `0.01:0.1:0.01` makes
/// `0.060000000000000005`, which is 0.06 to every digit a reader wants.
fn grid_value(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let scale = 10f64.powi(11 - x.abs().log10().floor() as i32);
    ((x * scale).round() / scale).to_string()
}

fn grid_list(xs: &[f64]) -> String {
    xs.iter()
        .map(|&x| grid_value(x))
        .collect::<Vec<_>>()
        .join(", ")
}

fn figure(
    sweep: &Sweep,
    rows: &[&Row],
    inclination: bool,
    overlay_ac: Option<f64>,
) -> ParametricPlot {
    let g = &sweep.grid;
    let (y_label, stem) = if inclination {
        (format!("Δi after {} days (deg)", sweep.days), "delta_i")
    } else {
        (format!("Δa after {} days (km)", sweep.days), "delta_a")
    };
    let curve = |act: &str, ltan: f64, a_c: f64| -> Vec<(f64, f64)> {
        let mut pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| {
                r.activity == act && r.ltan_h == ltan && r.a_c_mm_s2 == a_c && r.completed()
            })
            .map(|r| (r.h0_km, change(r, inclination)))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts
    };
    let ltan_name = |l: f64| {
        format!(
            "LTAN {:02}:{:02}",
            l.floor() as u32,
            ((l - l.floor()) * 60.0).round() as u32
        )
    };
    let mut panels = Vec::new();
    for act in &g.activities {
        for &ltan in &g.ltan_h {
            panels.push(ParametricPanel {
                title: format!(
                    "{}, solar {} (F10.7 {} sfu, Ap {})",
                    ltan_name(ltan),
                    act.name,
                    act.f107,
                    act.ap
                ),
                curves: g
                    .a_c_mm_s2
                    .iter()
                    .map(|&a_c| ParametricCurve {
                        label: format!("a_c {} mm/s²", grid_value(a_c)),
                        shade: a_c,
                        points: curve(&act.name, ltan, a_c),
                    })
                    .collect(),
            });
        }
    }
    let target = overlay_ac.unwrap_or(0.05);
    let pick = g
        .a_c_mm_s2
        .iter()
        .copied()
        .min_by(|a, b| (a - target).abs().total_cmp(&(b - target).abs()))
        .unwrap_or(target);
    let mut overlay = Vec::new();
    for act in &g.activities {
        for &ltan in &g.ltan_h {
            overlay.push(ParametricCurve {
                label: format!("{}, solar {}", ltan_name(ltan), act.name),
                shade: 0.0,
                points: curve(&act.name, ltan, pick),
            });
        }
    }
    let lo = g.a_c_mm_s2.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = g
        .a_c_mm_s2
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    ParametricPlot {
        title: format!(
            "{} — runs that re-entered below the stop altitude are not drawn",
            sweep.case.control.describe()
        ),
        y_label,
        stem: stem.into(),
        panels,
        overlay: ParametricPanel {
            title: format!("a_c = {} mm/s²", grid_value(pick)),
            curves: overlay,
        },
        shade_range: (lo, hi),
        h0_range_km: g
            .h0_km
            .iter()
            .copied()
            .reduce(f64::min)
            .zip(g.h0_km.iter().copied().reduce(f64::max)),
        legend: if inclination {
            smartdust::plot::LegendPos::UpperRight
        } else {
            smartdust::plot::LegendPos::UpperLeft
        },
    }
}
