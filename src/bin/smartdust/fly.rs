//! `smartdust fly`: propagate a 3D Earth-orbit case with the engine.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use smartdust::debris::Mission;
use smartdust::engine::run::TerminalReason;
use smartdust::fly::{fly, Flown, FlyCase};
use smartdust::plot::{palette, Figure, LineChart, Series};
use smartdust::report::fly::{csv_header, csv_row, wrap_180, FlyReport};

use crate::common::{parse_f64, print_json, Failure};

#[derive(clap::Args)]
pub struct Args {
    /// Case file (TOML, spec EARTH_ORBIT.md "Interfaces").
    case: PathBuf,
    /// Days to fly (overrides run.days).
    #[arg(long, allow_hyphen_values = true)]
    days: Option<String>,
    /// Write the time history (CSV, units in the column names) to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write elements.png (elements against time) into this directory.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Shadow model (overrides shadow.model): none | conical | conical_penumbra_as_umbra |
    /// cylindrical | segment.
    #[arg(long)]
    shadow: Option<String>,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Exit code of a run stopped by Ctrl-C (128 + SIGINT), after writing what was flown.
const EXIT_INTERRUPTED: u8 = 130;

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

#[cfg(unix)]
extern "C" fn on_sigint(_: libc::c_int) {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Ctrl-C sets a flag the run polls after every step (a second Ctrl-C is the default
/// action again: the process ends).
fn catch_interrupt() {
    #[cfg(unix)]
    // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
    unsafe {
        libc::signal(
            libc::SIGINT,
            on_sigint as extern "C" fn(libc::c_int) as libc::sighandler_t,
        );
    }
}

pub fn run(a: Args) -> Result<(), Failure> {
    let mut case = FlyCase::from_path(&a.case)?;
    if let Some(s) = &a.shadow {
        case.shadow = smartdust::fly::case::parse_shadow("--shadow", s)?;
    }
    let days = match &a.days {
        Some(s) => Some(parse_f64("--days", s)?),
        None => None,
    };
    catch_interrupt();
    let started = Instant::now();
    let bar = ProgressBar::hidden();
    if let Ok(style) = ProgressStyle::with_template(
        "{elapsed_precise} [{bar:40}] {percent:>3}% of the flight, eta {eta}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_length(1000);
    let mut shown = false;
    let mut progress = |f: f64| {
        if !a.quiet && !shown && started.elapsed() > Duration::from_secs(1) {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            shown = true;
        }
        bar.set_position((f * 1000.0) as u64);
        !INTERRUPTED.load(Ordering::SeqCst)
    };
    match case.mission.clone() {
        Some(Mission::DebrisRemoval(mission)) => {
            let m = smartdust::debris::fly_mission(&case, &mission, days, &mut progress)?;
            bar.finish_and_clear();
            return finish_mission(&a, &case, &mission, &m);
        }
        Some(Mission::EarthEscape) => {
            let f = smartdust::debris::escape::fly_escape(&case, days, &mut progress)?;
            bar.finish_and_clear();
            return finish_escape(&a, &case, &f);
        }
        None => {}
    }
    let flown = fly(&case, days, &mut progress)?;
    bar.finish_and_clear();
    if let Some(path) = &a.csv {
        write_csv(path, &case, &flown)?;
    }
    if let Some(dir) = &a.png {
        write_png(dir, &case, &flown)?;
    }
    let report = FlyReport::new(&case, &flown);
    if a.json {
        print_json(&report)?;
    } else {
        print_summary(&report, a.csv.as_deref(), a.png.as_deref());
    }
    if flown.result.reason == TerminalReason::Interrupted {
        return Err(Failure::reported(
            EXIT_INTERRUPTED,
            format!(
                "interrupted after {:.3} of {} days; what was flown is reported",
                report.days_flown, report.days_requested
            ),
        ));
    }
    if let Some(keys) = smartdust::fly::targets::unreached(&case, &flown) {
        return Err(Failure::reported(
            3,
            format!(
                "{keys}: not reached in {} days (the run stopped at its duration); what was flown is reported",
                report.days_requested
            ),
        ));
    }
    Ok(())
}

/// Output of an Earth-escape check: the fly report with the escape time; exit 3 when the
/// sail did not escape in the days given.
fn finish_escape(a: &Args, case: &FlyCase, flown: &smartdust::fly::Flown) -> Result<(), Failure> {
    if let Some(path) = &a.csv {
        write_csv(path, case, flown)?;
    }
    if let Some(dir) = &a.png {
        write_png(dir, case, flown)?;
    }
    let report = smartdust::debris::report::EscapeReport::new(case, flown);
    if a.json {
        print_json(&report)?;
    } else {
        print_summary(&report.fly, a.csv.as_deref(), a.png.as_deref());
        match report.escape.escape_days {
            Some(d) => println!(
                "  escape       : C3 = 0 after {d:.4} days (Macdonald 2005 blend, 003 eqs A.1-A.4)"
            ),
            None => println!("  escape       : not reached"),
        }
    }
    if flown.result.reason == TerminalReason::Interrupted {
        return Err(Failure::reported(
            EXIT_INTERRUPTED,
            format!(
                "interrupted after {:.3} of {} days; what was flown is reported",
                report.fly.days_flown, report.fly.days_requested
            ),
        ));
    }
    if report.escape.escape_days.is_none() {
        return Err(Failure::reported(
            3,
            format!(
                "the sail did not escape in {} days (stopped at {})",
                report.fly.days_requested, report.fly.terminal_reason
            ),
        ));
    }
    Ok(())
}

/// Output of a `[mission]` case: the legs in the summary and the JSON; exit 3 when a leg
/// did not reach its goal in the days given.
fn finish_mission(
    a: &Args,
    case: &FlyCase,
    mission: &smartdust::debris::DebrisMission,
    m: &smartdust::debris::MissionFlown,
) -> Result<(), Failure> {
    let flown = &m.combined;
    if let Some(path) = &a.csv {
        write_csv(path, case, flown)?;
    }
    if let Some(dir) = &a.png {
        write_png(dir, case, flown)?;
        write_mission_png(dir, case, mission, m)?;
    }
    let report = smartdust::debris::report::MissionReport::new(case, mission, m);
    if a.json {
        print_json(&report)?;
    } else {
        print_summary(&report.fly, a.csv.as_deref(), a.png.as_deref());
        let s = &report.mission;
        println!(
            "  mission      : debris removal, Δr_p {:.3} km ({}), A {} m², {} + {} kg, M_W {} out / {} in, SEP {} mN",
            s.delta_rp_km,
            s.delta_rp_source,
            s.sail_area_m2,
            s.sailcraft_mass_kg,
            s.debris_mass_kg,
            s.weight_multiplier_outward,
            s.weight_multiplier_inward,
            s.sep_thrust_mn
        );
        println!(
            "  readings     : outward terms {}, deficit {}; max Δa {:.3} km, max e {:.4e} (trip samples and leg ends)",
            s.outward_terms, s.deficit_reading, s.max_delta_a_km, s.max_e
        );
        for l in &report.legs {
            println!(
                "  leg {:<8} : {:.4} days from day {:.4}, stop {}{}, r_p {:.3} → {:.3} km, a {:.3} km, e {:.3e}, mass {:.4} → {:.4} kg",
                l.leg,
                l.days,
                l.start_day,
                l.terminal_reason,
                if l.reached { " (reached)" } else { " (NOT reached)" },
                l.rp_start_km,
                l.rp_end_km,
                l.final_elements.a_km,
                l.final_elements.e,
                l.mass_start_kg,
                l.mass_end_kg
            );
        }
        match s.round_trip_days {
            Some(d) => println!("  round trip   : {d:.4} days"),
            None => println!("  round trip   : not completed"),
        }
    }
    if flown.result.reason == TerminalReason::Interrupted {
        return Err(Failure::reported(
            EXIT_INTERRUPTED,
            format!(
                "interrupted after {:.3} of {} days; what was flown is reported",
                report.fly.days_flown, report.fly.days_requested
            ),
        ));
    }
    if !m.complete {
        return Err(Failure::reported(
            3,
            format!(
                "the mission did not complete in {} days: last leg {} stopped at {}",
                report.fly.days_requested,
                report.legs.last().map_or("?", |l| l.leg),
                report.fly.terminal_reason
            ),
        ));
    }
    Ok(())
}

fn write_csv(path: &Path, case: &FlyCase, f: &Flown) -> Result<(), Failure> {
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Failure::file("create", dir, e))?;
    }
    let mut w = csv::Writer::from_path(path).map_err(|e| Failure::file("create", path, e))?;
    w.write_record(csv_header(&f.term_names))
        .map_err(|e| Failure::file("write", path, e))?;
    for s in &f.result.samples {
        w.write_record(csv_row(case, s))
            .map_err(|e| Failure::file("write", path, e))?;
    }
    w.flush().map_err(|e| Failure::file("write", path, e))
}

fn write_png(dir: &Path, case: &FlyCase, f: &Flown) -> Result<(), Failure> {
    std::fs::create_dir_all(dir).map_err(|e| Failure::file("create", dir, e))?;
    let rows: Vec<(f64, smartdust::report::fly::Elements)> = f
        .result
        .samples
        .iter()
        .map(|s| {
            let k = smartdust::fly::build::elements_in_frame(case, &s.r_km, &s.v_km_s);
            (s.t_s / 86_400.0, (&k).into())
        })
        .collect();
    let raan0 = rows.first().map_or(0.0, |r| r.1.raan_deg);
    let panel = |title: &str,
                 y: &str,
                 name: &str,
                 pick: &dyn Fn(&smartdust::report::fly::Elements) -> f64| {
        let mut c = LineChart::new(title, "time since epoch (days)", y);
        c.series.push(Series::line(
            name,
            rows.iter().map(|(t, e)| (*t, pick(e))).collect(),
            palette::BLUE,
        ));
        c
    };
    let frame = case.frame.name();
    let mut fig = Figure::stacked(
        vec![
            panel("semi-major axis (osculating)", "a (km)", "a", &|e| e.a_km),
            panel("eccentricity (osculating)", "e", "e", &|e| e.e),
            panel(&format!("inclination ({frame})"), "i (deg)", "i", &|e| {
                e.i_deg
            }),
            panel(
                &format!("RAAN change ({frame})"),
                "Ω − Ω0 (deg)",
                "Ω − Ω0",
                &|e| wrap_180(e.raan_deg - raan0),
            ),
        ],
        vec![1.0; 4],
    );
    fig.title = Some(format!(
        "{} — elements from {}",
        case.name,
        case.epoch_utc()
    ));
    let path = dir.join("elements.png");
    fig.render_png(&path, 1200, 1400)?;
    Ok(())
}

/// 003 Fig. 10's view of a round trip: `a(t)` and `e(t)` with the release (end of the
/// outward leg), the inward targets and the arrival box (`mission.png`).
fn write_mission_png(
    dir: &Path,
    case: &FlyCase,
    mission: &smartdust::debris::DebrisMission,
    m: &smartdust::debris::MissionFlown,
) -> Result<(), Failure> {
    use smartdust::plot::{LabelPlace, RefLine};
    let rows: Vec<(f64, f64, f64)> = m
        .combined
        .result
        .samples
        .iter()
        .map(|s| {
            let k = smartdust::fly::build::elements_in_frame(case, &s.r_km, &s.v_km_s);
            (s.t_s / 86_400.0, k.a_km, k.e)
        })
        .collect();
    let release = m
        .legs
        .iter()
        .find(|l| l.kind == smartdust::debris::mission::LegKind::Outward)
        .map(|l| l.flown.result.last.t_s / 86_400.0);
    let end = m.combined.result.last.t_s / 86_400.0;
    let mut a = LineChart::new("semi-major axis", "time since start (days)", "a (km)");
    a.series.push(Series::line(
        "a (osculating)",
        rows.iter().map(|r| (r.0, r.1)).collect(),
        palette::BLUE,
    ));
    let mut e = LineChart::new("eccentricity", "time since start (days)", "e (-)");
    e.series.push(Series::line(
        "e (osculating)",
        rows.iter().map(|r| (r.0, r.2)).collect(),
        palette::BLUE,
    ));
    let ta = mission.target_a_km;
    a.ref_lines.push(
        RefLine::horizontal(
            ta,
            format!("target a {ta} km (±{} km)", mission.tolerance_a_km),
            palette::GREY,
        )
        .place(LabelPlace::BottomRight),
    );
    e.ref_lines.push(
        RefLine::horizontal(
            mission.target_e + mission.tolerance_e,
            format!(
                "target e + tolerance {:.1e}",
                mission.target_e + mission.tolerance_e
            ),
            palette::GREY,
        )
        .place(LabelPlace::TopRight),
    );
    // Head room above the curves for the release and arrival labels (the release label
    // at the bottom sat on the target line and on the e curve), a margin below the
    // target lines for their labels.
    let span = |lo: f64, hi: f64| (lo - 0.08 * (hi - lo), hi + 0.15 * (hi - lo));
    let (a_lo, a_hi) = rows
        .iter()
        .fold((ta - mission.tolerance_a_km, ta), |(l, h), r| {
            (l.min(r.1), h.max(r.1))
        });
    let (e_lo, e_hi) = rows.iter().fold(
        (0.0f64, mission.target_e + mission.tolerance_e),
        |(l, h), r| (l.min(r.2), h.max(r.2)),
    );
    if a_hi > a_lo {
        a.y_range = Some(span(a_lo, a_hi));
    }
    if e_hi > e_lo {
        e.y_range = Some(span(e_lo, e_hi));
    }
    for c in [&mut a, &mut e] {
        // One curve per panel, named by the axis: the legend would hide the release label.
        c.legend = smartdust::plot::LegendPos::None;
        if let Some(t) = release {
            c.ref_lines.push(
                RefLine::vertical(t, format!("release, day {t:.1}"), palette::RED)
                    .place(LabelPlace::TopRight),
            );
        }
        if m.complete {
            c.ref_lines.push(
                RefLine::vertical(end, format!("arrival, day {end:.1}"), palette::GREEN)
                    .place(LabelPlace::TopLeft),
            );
        }
    }
    let mut fig = Figure::stacked(vec![a, e], vec![1.0; 2]);
    fig.title = Some(format!(
        "{} — outward terms {}, deficit {}",
        case.name,
        mission.outward.name(),
        mission.deficit.name()
    ));
    fig.render_png(&dir.join("mission.png"), 1200, 900)?;
    Ok(())
}

fn print_summary(r: &FlyReport, csv: Option<&Path>, png: Option<&Path>) {
    let m = &r.model;
    println!("smartdust fly — {}", r.name);
    println!(
        "  epoch        : {} → {} ({:.6} of {} days, stop: {})",
        r.epoch, r.end_epoch, r.days_flown, r.days_requested, r.terminal_reason
    );
    println!(
        "  model        : gravity {}, third bodies [{}], drag {}, sail {}{}, shadow {}, attitude {}",
        m.gravity,
        m.third_bodies.join(", "),
        m.drag,
        m.sail,
        m.a_c_mm_s2
            .map(|a| format!(" (a_c {a:.6} mm/s²{})", if m.distance_scaling { ", (AU/r)²" } else { "" }))
            .unwrap_or_default(),
        m.shadow,
        m.attitude
    );
    println!(
        "  integration  : {} in {} (EME2000), rtol {:e}, atol {:e}, constants {}",
        m.integrator, m.state_form, m.rtol, m.atol, m.constants.preset
    );
    let e = |k: &smartdust::report::fly::Elements| {
        format!(
            "a {:.4} km, e {:.8}, i {:.6}°, Ω {:.6}°, ω {:.6}°, ν {:.6}°",
            k.a_km, k.e, k.i_deg, k.raan_deg, k.argp_deg, k.nu_deg
        )
    };
    println!("  initial ({})  : {}", m.frame, e(&r.initial_elements));
    println!("  final ({})    : {}", m.frame, e(&r.final_elements));
    println!(
        "  change       : Δa {:+.6} km, Δe {:+.3e}, Δi {:+.6}°, ΔΩ {:+.6}° (osculating)",
        r.delta_a_km, r.delta_e, r.delta_i_deg, r.delta_raan_deg
    );
    println!(
        "  eclipses     : {} ({:.4} h in all, longest {:.3} min)",
        r.eclipses.count, r.eclipses.total_hours, r.eclipses.longest_minutes
    );
    let s = &r.stats;
    println!(
        "  work         : {} rhs evaluations, {} steps ({} rejected), {} restarts, {} events, {:.1} ms",
        s.rhs_evals, s.steps, s.rejected_steps, s.restarts, s.events_located, s.wall_ms
    );
    if !m.law_counts.is_empty() {
        let c: Vec<String> = m
            .law_counts
            .iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect();
        println!("  law          : {}", c.join(", "));
    }
    if let Some(n) = &r.note {
        println!("  note         : {n}");
    }
    if let Some(p) = csv {
        println!("  csv          : {} ({} rows)", p.display(), s.samples);
    }
    if let Some(p) = png {
        println!("  png          : {}", p.join("elements.png").display());
    }
}
