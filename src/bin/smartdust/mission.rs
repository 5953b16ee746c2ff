//! `smartdust mission`: a year of smart-dust guidance in the Earth-orbit engine (re-solve
//! at every perigee, fly in the full model), with a per-revolution journal to resume from.

use std::io::Write;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use smartdust::error::{CaseError, Error};
use smartdust::mission::{self, Checkpoint, MissionCase, MissionReport, MissionSettings};

use smartdust::plot::mission::{mission_figures, MissionPlot, MissionPlotRow};

use crate::common::{print_json, Failure};

#[derive(clap::Args)]
pub struct Args {
    /// Mission case file (TOML): smart dust, design orbit, epoch, sky, perturbations.
    case: PathBuf,
    /// Start revolutions until this many days after the epoch (default: the case's run.days).
    #[arg(long)]
    days: Option<f64>,
    /// Which perturbations fly, replacing the case's [perturbations]: none, all, or a
    /// comma-separated list of shadow, j2, sun, moon, distance_scaling.
    #[arg(long)]
    perturbations: Option<String>,
    /// Fly the first revolution's law (as a clock schedule) unchanged every revolution.
    #[arg(long)]
    open_loop: bool,
    /// Full-model correction passes per revolution (0 to 3): fly the planned law in the full
    /// model, and re-solve aiming off by its terminal miss. 0: seed 002's model alone.
    #[arg(long, default_value_t = 0)]
    model_passes: usize,
    /// Which parts of the predicted miss a correction pass aims off: a comma-separated
    /// list of `a`, `e`, `apse` (default all three; only with --model-passes ≥ 1).
    #[arg(long)]
    aim_off: Option<String>,
    /// Per-revolution rows as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Directory for the figures (apse error, elements, on-time, polar).
    #[arg(long)]
    png: Option<PathBuf>,
    /// Checkpoint journal (JSON lines, one per revolution): resumed when it exists and was
    /// written by the same settings, refused (exit 2) when it was not.
    #[arg(long)]
    journal: Option<PathBuf>,
    /// No progress bar on stderr.
    #[arg(long)]
    quiet: bool,
    #[arg(long)]
    pub json: bool,
}

/// First line of a journal.
#[derive(serde::Serialize, serde::Deserialize)]
struct JournalHeader {
    journal: String,
    key: String,
}

const JOURNAL_KIND: &str = "smartdust mission checkpoints";

/// The checkpoints of an existing journal written under `key` (a last line cut short by
/// an interruption is dropped), or none if the file does not exist or is empty.
fn read_journal(path: &Path, key: &str) -> Result<Vec<Checkpoint>, Failure> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(Failure::file("read", path, e)),
    };
    let mut lines = text.lines();
    let Some(head) = lines.next() else {
        return Ok(Vec::new());
    };
    let bad = |what: String| {
        Failure::from(CaseError::invalid(
            "--journal",
            format!("{}: {what}", path.display()),
        ))
    };
    let h: JournalHeader = serde_json::from_str(head)
        .map_err(|_| bad("not a smartdust mission journal (first line)".into()))?;
    if h.journal != JOURNAL_KIND {
        return Err(bad("not a smartdust mission journal".into()));
    }
    if h.key != key {
        return Err(bad(format!(
            "written by other settings ({}), not these ({key}): use another file",
            h.key
        )));
    }
    let body: Vec<&str> = lines.collect();
    let mut out = Vec::with_capacity(body.len());
    for (i, l) in body.iter().enumerate() {
        match serde_json::from_str::<Checkpoint>(l) {
            Ok(c) => out.push(c),
            Err(_) if i + 1 == body.len() => break, // interrupted mid-write
            Err(e) => return Err(bad(format!("line {}: {e}", i + 2))),
        }
    }
    Ok(out)
}

/// Opens the journal for appending, rewriting it from the valid checkpoints (so a cut
/// last line is gone) with the header first.
fn open_journal(path: &Path, key: &str, kept: &[Checkpoint]) -> Result<std::fs::File, Failure> {
    let mut text = serde_json::to_string(&JournalHeader {
        journal: JOURNAL_KIND.into(),
        key: key.into(),
    })?;
    text.push('\n');
    for c in kept {
        text.push_str(&serde_json::to_string(c)?);
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| Failure::file("write", path, e))?;
    std::fs::OpenOptions::new()
        .append(true)
        .open(path)
        .map_err(|e| Failure::file("open", path, e))
}

fn write_csv(path: &Path, rep: &MissionReport) -> Result<(), Failure> {
    let mut w = csv::Writer::from_path(path).map_err(|e| Failure::file("create", path, e))?;
    w.write_record([
        "revolution",
        "perigee_epoch",
        "day",
        "apse_error_deg",
        "apse_error_end_deg",
        "max_apse_error_in_revolution_deg",
        "sun_lon_deg",
        "perigee_lon_deg",
        "a_km",
        "e",
        "i_ecliptic_deg",
        "nu_start_deg",
        "on_fraction",
        "on_time_fraction",
        "eclipse_minutes",
        "status",
        "law_flown",
        "switches_deg",
        "duration_days",
        "solve_residual_norm",
        "solve_iterations",
        "solve_ms",
        "engine_rhs_evals",
        "engine_ms",
    ])
    .map_err(|e| Failure::file("write", path, e))?;
    for r in &rep.per_revolution {
        let sw: Vec<String> = r.switches_deg.iter().map(|s| format!("{s:.6}")).collect();
        w.write_record([
            r.revolution.to_string(),
            r.perigee_epoch.clone(),
            format!("{:.6}", r.day),
            format!("{:.9}", r.apse_error_deg),
            format!("{:.9}", r.apse_error_end_deg),
            format!("{:.9}", r.max_apse_error_in_revolution_deg),
            format!("{:.6}", r.sun_lon_deg),
            format!("{:.6}", r.perigee_lon_deg),
            format!("{:.6}", r.a_km),
            format!("{:.9}", r.e),
            format!("{:.9}", r.i_ecliptic_deg),
            format!("{:.6}", r.nu_start_deg),
            format!("{:.9}", r.on_fraction),
            format!("{:.9}", r.on_time_fraction),
            format!("{:.3}", r.eclipse_minutes),
            r.status.clone(),
            r.law_flown.clone(),
            sw.join(" "),
            format!("{:.9}", r.duration_days),
            r.solve_residual_norm
                .map_or(String::new(), |x| format!("{x:.3e}")),
            r.solve_iterations.to_string(),
            format!("{:.3}", r.solve_ms),
            r.engine_rhs_evals.to_string(),
            format!("{:.3}", r.engine_ms),
        ])
        .map_err(|e| Failure::file("write", path, e))?;
    }
    w.flush().map_err(|e| Failure::file("write", path, e))
}

fn print_text(rep: &MissionReport) {
    println!(
        "mission {} from {} ({} sky, perturbations: {}, {}; dynamics {} re-solve)",
        rep.name,
        rep.epoch,
        rep.sky,
        rep.perturbations,
        if rep.open_loop {
            "open loop: revolution 1's schedule repeated".to_string()
        } else {
            format!(
                "closed loop: re-solved at every perigee, {} full-model correction pass(es)",
                rep.model_passes
            )
        },
        rep.dynamics
    );
    println!(
        "  smart dust n = {}, a_pmin = {} mm/s²; {} revolutions in {} days ({} resumed from the journal)",
        rep.n, rep.a_pmin_mm_s2, rep.revolutions, rep.days, rep.resumed_revolutions
    );
    println!(
        "  apse line vs Sun direction: max {:.4} deg at perigees, {:.4} deg inside revolutions; final {:.4} deg",
        rep.max_apse_error_deg, rep.max_apse_error_in_revolution_deg, rep.final_apse_error_deg
    );
    println!(
        "  on-time: mean {:.4} of ν ({:.4} of time); eclipses {:.2} h in total",
        rep.mean_on_fraction, rep.mean_on_time_fraction, rep.eclipse_hours
    );
    println!(
        "  failed revolutions (re-solve not converged): {} — the loop then flew the previous converged law",
        rep.failed_revolutions
    );
    println!(
        "  final orbit: a = {:.3} km, e = {:.6}, i to the ecliptic = {:.4} deg",
        rep.final_a_km, rep.final_e, rep.final_i_ecliptic_deg
    );
    println!(
        "  work: engine {} RHS, re-solves {} RHS; tolerances engine {:e}, re-solve residual {:e}; wall {:.0} ms",
        rep.engine_rhs_evals, rep.solve_rhs_evals, rep.engine_tol, rep.resolve_tol, rep.wall_ms
    );
}

fn plot_input(s: &MissionSettings, rep: &MissionReport) -> MissionPlot {
    let (a0_km, e0) = s.case.design();
    MissionPlot {
        title: format!(
            "{}: {} sky, perturbations {}, {}",
            rep.name,
            rep.sky,
            rep.perturbations,
            if rep.open_loop {
                "open loop"
            } else {
                "re-solved at every perigee"
            }
        ),
        rows: rep
            .per_revolution
            .iter()
            .map(|r| MissionPlotRow {
                day: r.day,
                apse_error_deg: r.apse_error_deg,
                max_apse_error_in_revolution_deg: r.max_apse_error_in_revolution_deg,
                a_km: r.a_km,
                e: r.e,
                i_ecliptic_deg: r.i_ecliptic_deg,
                on_fraction: r.on_fraction,
                eclipse_minutes: r.eclipse_minutes,
                sun_lon_deg: r.sun_lon_deg,
                perigee_lon_deg: r.perigee_lon_deg,
                failed: r.status == "not_converged",
            })
            .collect(),
        a0_km,
        e0,
        tolerance_deg: 1.0,
    }
}

pub fn run(a: Args) -> Result<(), Failure> {
    let case = MissionCase::from_path(&a.case)?;
    let settings = MissionSettings::new(case).with_overrides(&mission::Overrides {
        days: a.days,
        perturbations: a.perturbations.as_deref(),
        open_loop: a.open_loop,
        model_passes: a.model_passes,
        aim_off: a.aim_off.as_deref(),
    })?;
    let key = settings.key();
    let resume = match &a.journal {
        Some(p) => read_journal(p, &key)?,
        None => Vec::new(),
    };
    let mut journal = match &a.journal {
        Some(p) => Some((open_journal(p, &key, &resume)?, p.clone())),
        None => None,
    };
    let bar = if a.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::with_draw_target(
            Some(settings.days.ceil() as u64),
            ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] day {pos}/{len}, {msg}, eta {eta}",
        ) {
            b.set_style(style.progress_chars("=> "));
        }
        b
    };
    let mut write_err: Option<Failure> = None;
    let report = mission::run(&settings, &resume, &mut |cp: &Checkpoint| {
        bar.set_position((cp.t_s / 86400.0).floor() as u64);
        bar.set_message(format!(
            "rev {} apse {:+.3}°",
            cp.row.revolution, cp.row.apse_error_end_deg
        ));
        if let Some((f, p)) = journal.as_mut() {
            let line = serde_json::to_string(cp).map_err(|e| Error::Other(e.to_string()))?;
            if let Err(e) = writeln!(f, "{line}").and_then(|()| f.flush()) {
                write_err = Some(Failure::file("write", p, &e));
                return Err(Error::Other(format!("journal {}: {e}", p.display())));
            }
        }
        Ok(())
    });
    bar.finish_and_clear();
    if let Some(f) = write_err {
        return Err(f);
    }
    let report = report?;
    if let Some(p) = &a.csv {
        write_csv(p, &report)?;
    }
    if let Some(dir) = &a.png {
        let plot = plot_input(&settings, &report);
        let files = mission_figures(&plot, dir)?;
        if !a.quiet {
            for f in files {
                eprintln!("wrote {}", f.display());
            }
        }
    }
    if a.json {
        print_json(&report)?;
    } else {
        print_text(&report);
    }
    if report.failed_revolutions > 0 {
        return Err(Failure::reported(
            3,
            format!(
                "{} of {} revolutions had no converged re-solve (the loop flew the previous law on them)",
                report.failed_revolutions, report.revolutions
            ),
        ));
    }
    Ok(())
}
