//! `smartdust sweep003`: seed 003's sweeps — the round trip against its start date
//! (a `debris_removal` case, 003 Fig. 17) or the escape time against `a_c` (an
//! `earth_escape` case, 003 Fig. A.6) — on the parallel, resumable, shardable sweep
//! machinery.

use std::path::{Path, PathBuf};

use smartdust::astro::time::parse_epoch_utc;
use smartdust::debris::sweep::{self as dsweep, EscapeRow, SeasonalRow};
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
            let desc = format!(
                "sweep003 seasonal: {:?} days {:?} epochs {:?}\n{case_text}",
                a.case, days, epochs
            );
            let rows = dsweep::seasonal(&case, &m, &epochs, days, &opts(desc))
                .map_err(|e| Failure::new(e.exit_code(), e.to_string()))?;
            finish_seasonal(&a, &case, &rows)
        }
        Some(Mission::EarthEscape) => {
            if !a.epochs.is_empty() || a.from.is_some() || a.to.is_some() || a.step_days.is_some() {
                return Err(Failure::new(
                    2,
                    "--epochs/--from/--to/--step-days: only with a debris_removal case",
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

fn finish_seasonal(a: &Args, case: &FlyCase, rows: &[(usize, SeasonalRow)]) -> Result<(), Failure> {
    let failed = rows.iter().filter(|(_, r)| !r.error.is_empty()).count();
    let incomplete = rows
        .iter()
        .filter(|(_, r)| r.error.is_empty() && !r.complete)
        .count();
    let trips: Vec<f64> = rows.iter().map(|(_, r)| r.round_trip_days).collect();
    let (min, max, mean, spread) = stats(&trips);
    if let Some(png) = &a.png {
        if a.shard.is_some() {
            eprintln!("note: --png skipped for a shard (run the sweep unsharded to plot it)");
        } else {
            draw_seasonal(png, case, rows)?;
        }
    }
    if a.json {
        print_json(&Report {
            case: &case.name,
            kind: "seasonal",
            shard: a.shard.clone(),
            rows: rows.iter().map(|(_, r)| r).collect(),
            points: rows.len(),
            failed,
            incomplete,
            min_days: min,
            max_days: max,
            mean_days: mean,
            spread_percent: spread,
        })?;
    } else {
        println!(
            "smartdust sweep003 — {} (round trip against start date)",
            case.name
        );
        println!("  start (UTC)               outward (d)  inward (d)  round trip (d)  max Δa (km)  max Δe     stop");
        for (_, r) in rows {
            println!(
                "  {:<25} {:>11.3} {:>11.3} {:>15.3} {:>12.1} {:>10.3e}  {}{}",
                r.start_epoch_utc,
                r.outward_days,
                r.inward_days,
                r.round_trip_days,
                r.max_delta_a_km,
                r.max_delta_e,
                r.terminal_reason,
                if r.error.is_empty() {
                    String::new()
                } else {
                    format!(" ERROR {}", r.error)
                }
            );
        }
        if let (Some(min), Some(max), Some(mean), Some(s)) = (min, max, mean, spread) {
            println!("  round trip: min {min:.2} d, max {max:.2} d, mean {mean:.2} d, spread (max−min)/mean {s:.1} %");
        }
        print_files(a.csv.as_deref(), a.png.as_deref());
    }
    exit_for(failed, incomplete)
}

fn finish_escape(a: &Args, case: &FlyCase, rows: &[(usize, EscapeRow)]) -> Result<(), Failure> {
    let failed = rows.iter().filter(|(_, r)| !r.error.is_empty()).count();
    let incomplete = rows
        .iter()
        .filter(|(_, r)| r.error.is_empty() && !r.escaped)
        .count();
    let t: Vec<f64> = rows.iter().map(|(_, r)| r.escape_days).collect();
    let (min, max, mean, spread) = stats(&t);
    if let Some(png) = &a.png {
        if a.shard.is_some() {
            eprintln!("note: --png skipped for a shard (run the sweep unsharded to plot it)");
        } else {
            draw_escape(png, case, rows)?;
        }
    }
    if a.json {
        print_json(&Report {
            case: &case.name,
            kind: "escape",
            shard: a.shard.clone(),
            rows: rows.iter().map(|(_, r)| r).collect(),
            points: rows.len(),
            failed,
            incomplete,
            min_days: min,
            max_days: max,
            mean_days: mean,
            spread_percent: spread,
        })?;
    } else {
        println!(
            "smartdust sweep003 — {} (escape time against a_c)",
            case.name
        );
        println!("  a_c (mm/s²)  escape (d)  stop        rhs evals");
        for (_, r) in rows {
            println!(
                "  {:>11.4} {:>11.3}  {:<10} {:>10}{}",
                r.a_c_mm_s2,
                r.escape_days,
                r.terminal_reason,
                r.rhs_evals,
                if r.error.is_empty() {
                    String::new()
                } else {
                    format!(" ERROR {}", r.error)
                }
            );
        }
        print_files(a.csv.as_deref(), a.png.as_deref());
    }
    exit_for(failed, incomplete)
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
    parent_dir(png)?;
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
    // The year's equinoxes and solstices (2000-2030: within a day of these days of year).
    for (day, label) in [
        (79.5, "Mar equinox"),
        (172.0, "Jun solstice"),
        (265.5, "Sep equinox"),
        (355.5, "Dec solstice"),
    ] {
        // The December label goes left of its line: right of it is the plot's edge.
        let place = if day > 300.0 {
            LabelPlace::BottomLeft
        } else {
            LabelPlace::BottomRight
        };
        c.ref_lines
            .push(RefLine::vertical(day, label, palette::GREY).place(place));
    }
    c.legend = LegendPos::UpperRight;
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

fn draw_escape(png: &Path, _case: &FlyCase, rows: &[(usize, EscapeRow)]) -> Result<(), Failure> {
    parent_dir(png)?;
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

/// A case name cut to fit a panel title.
fn short(name: &str) -> String {
    let n: Vec<char> = name.chars().collect();
    if n.len() <= 40 {
        name.to_string()
    } else {
        n[..39].iter().collect::<String>() + "…"
    }
}
