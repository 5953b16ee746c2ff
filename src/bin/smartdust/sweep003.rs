//! `smartdust sweep003`: seed 003's sweeps — the round trip against its start date
//! (a `debris_removal` case, 003 Fig. 17), optionally also against the sail area and the
//! SEP (003 Fig. 20: `--sail-area-m2`, `--sep`), or the escape time against `a_c` (an
//! `earth_escape` case, 003 Fig. A.6) — on the parallel, resumable, shardable sweep
//! machinery.

use std::path::{Path, PathBuf};

use smartdust::astro::time::parse_epoch_utc;
use smartdust::debris::sweep::{self as dsweep, AreaMean, EscapeRow, SeasonalRow, SepVariant};
use smartdust::debris::Mission;
use smartdust::fly::FlyCase;
use smartdust::plot::{palette, LabelPlace, LegendPos, LineChart, Marker, RefLine, Series};
use smartdust::sweep::{Shard, SweepError, SweepOptions};

use crate::common::{parse_f64, print_json, Failure};

#[derive(clap::Args)]
pub struct Args {
    /// A `[mission]` case: kind = "debris_removal" (start dates) or "earth_escape" (a_c).
    case: PathBuf,
    /// First start date (ISO UTC), with --to and --step-days.
    #[arg(long)]
    from: Option<String>,
    /// Last start date (ISO UTC, included when on the grid).
    #[arg(long)]
    to: Option<String>,
    /// Days between start dates.
    #[arg(long)]
    step_days: Option<String>,
    /// Explicit start dates instead, comma-separated ISO UTC.
    #[arg(long, value_delimiter = ',')]
    epochs: Vec<String>,
    /// Sail areas (m², comma-separated) for a debris_removal case: each start date is flown
    /// at each area (003 Fig. 20).
    #[arg(long, value_delimiter = ',')]
    sail_area_m2: Vec<String>,
    /// SEP variants (comma-separated: case, off, primer, sail_normal) for a debris_removal
    /// case; primer and sail_normal point the case's [sep] engine that way.
    #[arg(long, value_delimiter = ',')]
    sep: Vec<String>,
    /// Characteristic accelerations (mm/s², comma-separated) for an earth_escape case.
    #[arg(long, value_delimiter = ',')]
    a_c_mm_s2: Vec<String>,
    /// Days each flight may take (default: the case's run.days).
    #[arg(long)]
    days: Option<String>,
    /// Rows as CSV (resumable: rerun to continue an interrupted sweep).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// The figure (PNG).
    #[arg(long)]
    png: Option<PathBuf>,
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

#[derive(serde::Serialize)]
struct Report<'a, R> {
    case: &'a str,
    kind: &'static str,
    shard: Option<String>,
    rows: Vec<&'a R>,
    points: usize,
    failed: usize,
    incomplete: usize,
    min_days: Option<f64>,
    max_days: Option<f64>,
    mean_days: Option<f64>,
    /// (max − min) / mean, percent.
    spread_percent: Option<f64>,
    /// Seasonal: the mean round trip per SEP variant and sail area.
    #[serde(skip_serializing_if = "Option::is_none")]
    area_means: Option<Vec<AreaMean>>,
}

fn stats(v: &[f64]) -> (Option<f64>, Option<f64>, Option<f64>, Option<f64>) {
    let v: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return (None, None, None, None);
    }
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (
        Some(min),
        Some(max),
        Some(mean),
        Some(100.0 * (max - min) / mean),
    )
}

pub fn run(a: Args) -> Result<(), Failure> {
    let case = FlyCase::from_path(&a.case)?;
    let shard: Option<Shard> = match &a.shard {
        Some(s) => Some(
            s.parse()
                .map_err(|e: SweepError| Failure::new(2, e.to_string()))?,
        ),
        None => None,
    };
    let days = match &a.days {
        Some(s) => Some(parse_f64("--days", s)?),
        None => None,
    };
    let opts = |what: String| SweepOptions {
        shard,
        out_csv: a.csv.clone(),
        progress: !a.quiet,
        threads: a.threads,
        description: what,
        ..SweepOptions::default()
    };
    let case_text = std::fs::read_to_string(&a.case).unwrap_or_default();
    match case.mission.clone() {
        Some(Mission::DebrisRemoval(m)) => {
            if !a.a_c_mm_s2.is_empty() {
                return Err(Failure::new(
                    2,
                    "--a-c-mm-s2: only with a [mission] kind = \"earth_escape\" case",
                ));
            }
            let epochs = if !a.epochs.is_empty() {
                if a.from.is_some() || a.to.is_some() || a.step_days.is_some() {
                    return Err(Failure::new(2, "--epochs: give it or --from/--to/--step-days, not both"));
                }
                a.epochs
                    .iter()
                    .map(|s| parse_epoch_utc("--epochs", s.trim()))
                    .collect::<Result<Vec<_>, _>>()?
            } else {
                let need = |v: &Option<String>, f: &str| {
                    v.clone().ok_or_else(|| Failure::new(2, format!("{f}: required (or --epochs)")))
                };
                let from = parse_epoch_utc("--from", &need(&a.from, "--from")?)?;
                let to = parse_epoch_utc("--to", &need(&a.to, "--to")?)?;
                let step = parse_f64("--step-days", &need(&a.step_days, "--step-days")?)?;
                dsweep::start_epochs(from, to, step)?
            };
            let areas = a
                .sail_area_m2
                .iter()
                .map(|s| parse_f64("--sail-area-m2", s.trim()))
                .collect::<Result<Vec<_>, _>>()?;
            let seps = a
                .sep
                .iter()
                .map(|s| SepVariant::parse(s.trim()))
                .collect::<Result<Vec<_>, _>>()?;
            let points = dsweep::trip_grid(&m, &epochs, &areas, &seps)?;
            let desc = format!(
                "sweep003 seasonal: {:?} days {:?} epochs {:?} areas {:?} sep {:?}\n{case_text}",
                a.case, days, epochs, areas, a.sep
            );
            let rows = dsweep::trips(&case, &m, &points, days, &opts(desc))
                .map_err(|e| Failure::new(e.exit_code(), e.to_string()))?;
            finish_seasonal(&a, &case, &rows, areas.len() > 1)
        }
        Some(Mission::EarthEscape) => {
            if !a.epochs.is_empty()
                || a.from.is_some()
                || a.to.is_some()
                || a.step_days.is_some()
                || !a.sail_area_m2.is_empty()
                || !a.sep.is_empty()
            {
                return Err(Failure::new(
                    2,
                    "--epochs/--from/--to/--step-days/--sail-area-m2/--sep: only with a debris_removal case",
                ));
            }
            if a.a_c_mm_s2.is_empty() {
                return Err(Failure::new(2, "--a-c-mm-s2: required for an earth_escape case"));
            }
            let mut acs = Vec::new();
            for s in &a.a_c_mm_s2 {
                let v = parse_f64("--a-c-mm-s2", s.trim())?;
                if !(v.is_finite() && v > 0.0 && v <= 100.0) {
                    return Err(Failure::new(2, format!("--a-c-mm-s2: {v} is out of bounds (0, 100]")));
                }
                acs.push(v);
            }
            let desc = format!("sweep003 escape: {:?} days {:?} a_c {:?}\n{case_text}", a.case, days, acs);
            let rows = dsweep::escape(&case, &acs, days, &opts(desc))
                .map_err(|e| Failure::new(e.exit_code(), e.to_string()))?;
            finish_escape(&a, &case, &rows)
        }
        None => Err(Failure::new(
            2,
            "mission: sweep003 needs a [mission] case (kind = \"debris_removal\" or \"earth_escape\")",
        )),
    }
}

fn exit_for(failed: usize, incomplete: usize) -> Result<(), Failure> {
    if failed > 0 {
        return Err(Failure::reported(
            4,
            format!("{failed} point(s) failed (see the error column)"),
        ));
    }
    if incomplete > 0 {
        return Err(Failure::reported(
            3,
            format!("{incomplete} point(s) did not reach the goal in the days given"),
        ));
    }
    Ok(())
}

/// What [`finish`] needs to know of a sweep's row type.
struct RowKind<R> {
    kind: &'static str,
    /// What the text report's first line says the sweep is.
    what: &'static str,
    header: &'static str,
    line: fn(&R) -> String,
    /// The row's time (NaN where the goal was not reached).
    days: fn(&R) -> f64,
    error: fn(&R) -> &str,
    /// The flight reached its goal.
    reached: fn(&R) -> bool,
}

/// The common end of both sweeps: counts, the figure, the JSON or text report and the
/// exit code (4 when a point failed, 3 when one did not reach its goal).
fn finish<R: serde::Serialize>(
    a: &Args,
    case: &FlyCase,
    rows: &[(usize, R)],
    k: &RowKind<R>,
    draw: &dyn Fn(&Path) -> Result<(), Failure>,
    area_means: Option<Vec<AreaMean>>,
) -> Result<(), Failure> {
    let failed = rows
        .iter()
        .filter(|(_, r)| !(k.error)(r).is_empty())
        .count();
    let incomplete = rows
        .iter()
        .filter(|(_, r)| (k.error)(r).is_empty() && !(k.reached)(r))
        .count();
    let t: Vec<f64> = rows.iter().map(|(_, r)| (k.days)(r)).collect();
    let (min, max, mean, spread) = stats(&t);
    let mut drawn = false;
    if let Some(png) = &a.png {
        if a.shard.is_some() {
            eprintln!("note: --png skipped for a shard (run the sweep unsharded to plot it)");
        } else if t.iter().any(|x| x.is_finite()) {
            parent_dir(png)?;
            draw(png)?;
            drawn = true;
        } else {
            eprintln!("note: --png skipped: no point reached its goal, nothing to plot");
        }
    }
    if a.json {
        print_json(&Report {
            case: &case.name,
            kind: k.kind,
            shard: a.shard.clone(),
            rows: rows.iter().map(|(_, r)| r).collect(),
            points: rows.len(),
            failed,
            incomplete,
            min_days: min,
            max_days: max,
            mean_days: mean,
            spread_percent: spread,
            area_means,
        })?;
        return exit_for(failed, incomplete);
    }
    println!("smartdust sweep003 — {} ({})", case.name, k.what);
    println!("{}", k.header);
    for (_, r) in rows {
        let err = (k.error)(r);
        let tail = if err.is_empty() {
            String::new()
        } else {
            format!(" ERROR {err}")
        };
        println!("{}{tail}", (k.line)(r));
    }
    if let (Some(min), Some(max), Some(mean), Some(s)) = (min, max, mean, spread) {
        println!("  {}: min {min:.2} d, max {max:.2} d, mean {mean:.2} d, spread (max−min)/mean {s:.1} %", k.kind);
    }
    if let Some(means) = &area_means {
        println!("  mean over start dates:   SEP          sail area (m²)  complete  outward (d)  inward (d)  round trip (d)");
        for m in means {
            println!(
                "                           {:<12} {:>14.1} {:>5}/{:<3} {:>11.3} {:>11.3} {:>15.3}",
                m.sep,
                m.sail_area_m2,
                m.complete,
                m.points,
                m.mean_outward_days,
                m.mean_inward_days,
                m.mean_round_trip_days
            );
        }
    }
    print_files(a.csv.as_deref(), a.png.as_deref().filter(|_| drawn));
    exit_for(failed, incomplete)
}

fn finish_seasonal(
    a: &Args,
    case: &FlyCase,
    rows: &[(usize, SeasonalRow)],
    by_area: bool,
) -> Result<(), Failure> {
    let variants = {
        let mut v: Vec<&str> = rows.iter().map(|(_, r)| r.sep.as_str()).collect();
        v.sort_unstable();
        v.dedup();
        v.len()
    };
    let means = (by_area || variants > 1).then(|| dsweep::area_means(rows));
    let kind = RowKind {
        kind: "seasonal",
        what: if by_area {
            "round trip against start date, sail area and SEP"
        } else {
            "round trip against start date"
        },
        header: "  start (UTC)               area (m²)  SEP          outward (d)  inward (d)  round trip (d)  max Δa (km)  max Δe     stop",
        line: |r: &SeasonalRow| {
            format!(
                "  {:<25} {:>9.1}  {:<12} {:>11.3} {:>11.3} {:>15.3} {:>12.1} {:>10.3e}  {}",
                r.start_epoch_utc,
                r.sail_area_m2,
                r.sep,
                r.outward_days,
                r.inward_days,
                r.round_trip_days,
                r.max_delta_a_km,
                r.max_delta_e,
                r.terminal_reason
            )
        },
        days: |r| r.round_trip_days,
        error: |r| &r.error,
        reached: |r| r.complete,
    };
    let draw = |png: &Path| match &means {
        Some(m) if by_area => draw_area(png, case, m),
        _ => draw_seasonal(png, case, rows),
    };
    finish(a, case, rows, &kind, &draw, means.clone())
}

fn finish_escape(a: &Args, case: &FlyCase, rows: &[(usize, EscapeRow)]) -> Result<(), Failure> {
    let kind = RowKind {
        kind: "escape",
        what: "escape time against a_c",
        header: "  a_c (mm/s²)  escape (d)  stop        rhs evals",
        line: |r: &EscapeRow| {
            format!(
                "  {:>11.4} {:>11.3}  {:<10} {:>10}",
                r.a_c_mm_s2, r.escape_days, r.terminal_reason, r.rhs_evals
            )
        },
        days: |r| r.escape_days,
        error: |r| &r.error,
        reached: |r| r.escaped,
    };
    finish(
        a,
        case,
        rows,
        &kind,
        &|png: &Path| draw_escape(png, rows),
        None,
    )
}

fn print_files(csv: Option<&Path>, png: Option<&Path>) {
    if let Some(c) = csv {
        println!("  csv          : {}", c.display());
    }
    if let Some(p) = png {
        println!("  png          : {}", p.display());
    }
}

fn parent_dir(path: &Path) -> Result<(), Failure> {
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Failure::file("create", dir, e))?;
    }
    Ok(())
}

fn draw_seasonal(png: &Path, case: &FlyCase, rows: &[(usize, SeasonalRow)]) -> Result<(), Failure> {
    let pick = |f: &dyn Fn(&SeasonalRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|(_, r)| (r.start_day_of_year_days, f(r)))
            .filter(|(_, y)| y.is_finite())
            .collect()
    };
    let mut c = LineChart::new(
        format!(
            "Round trip against start date (003 Fig. 17 set-up), {}",
            short(&case.name)
        ),
        "start date (days since Jan 1st, UTC)",
        "time (days)",
    );
    let seps = unique(rows.iter().map(|(_, r)| r.sep.as_str()));
    if seps.len() > 1 {
        // One round-trip line per SEP variant (the legs would crowd the panel).
        let colors = [palette::BLUE, palette::ORANGE, palette::GREEN];
        for (k, sep) in seps.iter().enumerate() {
            let pts = pick(&|r| {
                if r.sep == *sep {
                    r.round_trip_days
                } else {
                    f64::NAN
                }
            });
            c.series.push(
                Series::line(
                    format!("round trip, SEP {sep}"),
                    pts,
                    colors[k % colors.len()],
                )
                .line_markers(Marker::Circle),
            );
        }
    } else {
        c.series.push(
            Series::line("round trip", pick(&|r| r.round_trip_days), palette::BLUE)
                .line_markers(Marker::Circle),
        );
        c.series.push(
            Series::line("outward leg", pick(&|r| r.outward_days), palette::ORANGE)
                .line_markers(Marker::Square),
        );
        c.series.push(
            Series::line("inward leg", pick(&|r| r.inward_days), palette::GREEN)
                .line_markers(Marker::Triangle),
        );
    }
    // The year's equinoxes and solstices (2000-2030: within a day of these days of year).
    for (day, label) in [
        (79.5, "Mar equinox"),
        (172.0, "Jun solstice"),
        (265.5, "Sep equinox"),
        (355.5, "Dec solstice"),
    ] {
        // Labels at the top, in the head room above the round trips (at the bottom the
        // outward leg's markers ran through them); the December one left of its line:
        // right of it is the plot's edge.
        let place = if day > 300.0 {
            LabelPlace::TopLeft
        } else {
            LabelPlace::TopRight
        };
        c.ref_lines
            .push(RefLine::vertical(day, label, palette::GREY).place(place));
    }
    // Upper left, in the head room above the round trips, clear of the first label (the
    // March equinox, day 79.5).
    c.legend = LegendPos::UpperLeft;
    let lo = pick(&|r| r.outward_days)
        .iter()
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min);
    let hi = pick(&|r| r.round_trip_days)
        .iter()
        .map(|p| p.1)
        .fold(0.0, f64::max);
    if lo.is_finite() && hi > 0.0 {
        c.y_range = Some((0.0, hi * 1.25));
    }
    c.render_png(png, 1200, 700)?;
    Ok(())
}

fn draw_escape(png: &Path, rows: &[(usize, EscapeRow)]) -> Result<(), Failure> {
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .map(|(_, r)| (r.a_c_mm_s2, r.escape_days))
        .filter(|(_, y)| y.is_finite())
        .collect();
    let mut c = LineChart::new(
        "Earth escape from GEO, Macdonald (2005) blend (003 App. A.2)",
        "characteristic acceleration a_c (mm/s²)",
        "escape time from GEO (days)",
    );
    c.series
        .push(Series::line("this work", pts, palette::BLUE).line_markers(Marker::Circle));
    c.legend = LegendPos::UpperRight;
    c.render_png(png, 1200, 700)?;
    Ok(())
}

/// 003 Fig. 20's view: the round trip against the sail area, averaged over the start
/// dates, one line per SEP variant.
fn draw_area(png: &Path, case: &FlyCase, means: &[AreaMean]) -> Result<(), Failure> {
    let mut c = LineChart::new(
        // The case name would push the title past the figure's edges (it was clipped).
        format!(
            "Round trip against sail area (003 Fig. 20), {}",
            short(&case.name)
        ),
        "sail area (m²)",
        "round trip, mean over start dates (days)",
    );
    let styles = [
        (palette::BLUE, Marker::Circle),
        (palette::ORANGE, Marker::Square),
        (palette::GREEN, Marker::Triangle),
    ];
    let seps = unique(means.iter().map(|m| m.sep.as_str()));
    let mut hi = 0.0f64;
    for (k, sep) in seps.iter().enumerate() {
        let pts: Vec<(f64, f64)> = means
            .iter()
            .filter(|m| m.sep == *sep && m.mean_round_trip_days.is_finite())
            .map(|m| (m.sail_area_m2, m.mean_round_trip_days))
            .collect();
        hi = pts.iter().map(|p| p.1).fold(hi, f64::max);
        let label = match *sep {
            "none" => "sail only".to_string(),
            "primer" => "sail + SEP along the primer".to_string(),
            "sail_normal" => "sail + SEP along the sail normal".to_string(),
            other => other.to_string(),
        };
        let (color, marker) = styles[k % styles.len()];
        c.series
            .push(Series::line(label, pts, color).line_markers(marker));
    }
    c.legend = LegendPos::UpperRight;
    if hi > 0.0 {
        c.y_range = Some((0.0, hi * 1.3));
    }
    c.render_png(png, 1200, 700)?;
    Ok(())
}

/// The distinct items, in first-seen order.
fn unique<'a>(items: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut v: Vec<&str> = Vec::new();
    for s in items {
        if !v.contains(&s) {
            v.push(s);
        }
    }
    v
}

/// A case name cut to fit a panel title.
fn short(name: &str) -> String {
    let n: Vec<char> = name.chars().collect();
    if n.len() <= 40 {
        name.to_string()
    } else {
        n[..39].iter().collect::<String>() + "…"
    }
}
