//! `smartdust plot CASE --history FILE --out DIR` for a minimum-time GEO case: seed 001's
//! Figs 6–8 (a deorbit) or Figs 9–10 (a rendezvous, `min_time_phasing`) drawn from the
//! control history `smartdust solve CASE --csv FILE` wrote (the solve takes minutes; the
//! figures are drawn from its output instead of solving again).

use std::path::Path;

use smartdust::error::CaseError;
use smartdust::fly::FlyCase;
use smartdust::mintime::case::{deorbit_case, min_time_kind, phasing_case};
use smartdust::plot::phasing::{phasing_figures, PhasingPlot, PhasingSample};
use smartdust::plot::transfer::{transfer_figures, TransferPlot, TransferSample};

use crate::common::Failure;

/// Largest history read, bytes (2° of L over 400 revolutions is ~4 MB).
const MAX_HISTORY_BYTES: u64 = 64 << 20;

/// Columns every history must have.
const REQUIRED: [&str; 8] = [
    "t_days",
    "p_km",
    "e",
    "rp_km",
    "in_shadow",
    "n_r",
    "n_t",
    "n_n",
];
/// Columns drawn in `elements.png` when all are present.
const ANGLES: [&str; 3] = ["i_deg", "raan_deg", "argp_deg"];

/// Columns a rendezvous history must have (`smartdust solve` on `min_time_phasing`).
const PHASING: [&str; 9] = [
    "t_days",
    "a_km",
    "e",
    "i_deg",
    "phi_deg",
    "in_shadow",
    "u_r",
    "u_s",
    "u_w",
];

pub fn run(case: &Path, history: &Path, out: &Path) -> Result<(), Failure> {
    let fc = FlyCase::from_path(case)?;
    if min_time_kind(&fc).as_deref() == Some("min_time_phasing") {
        return run_phasing(&fc, history, out);
    }
    let dc = deorbit_case(&fc)?;
    let samples = read_history(history)?;
    let r_ref_km = dc.y0()[0];
    let plot = TransferPlot {
        title: format!(
            "{}: control history, {} samples over {:.4} days",
            fc.name,
            samples.len(),
            samples.last().map_or(0.0, |s| s.t_days)
        ),
        samples,
        r_ref_km,
        rp_target_above_km: Some(dc.targets.rp_min_km - r_ref_km),
        e_max: Some(dc.targets.e_max),
    };
    for w in transfer_figures(&plot, out)? {
        println!("wrote {}", w.display());
    }
    Ok(())
}

fn run_phasing(fc: &FlyCase, history: &Path, out: &Path) -> Result<(), Failure> {
    let pc = phasing_case(fc)?;
    let (rows, _) = read_columns(history, &PHASING, &[])?;
    let samples: Vec<PhasingSample> = rows
        .iter()
        .map(|v| PhasingSample {
            t_days: v[0],
            a_km: v[1],
            e: v[2],
            i_deg: v[3],
            phi_deg: v[4],
            in_shadow: v[5] != 0.0,
            u_rtn: [v[6], v[7], v[8]],
        })
        .collect();
    let plot = PhasingPlot {
        title: format!(
            "{}: control history, {} samples over {:.4} days",
            fc.name,
            samples.len(),
            samples.last().map_or(0.0, |s| s.t_days)
        ),
        samples,
        a_target_km: pc.a_km,
        e_max: pc.e_max,
        phi_tol_deg: pc.phi_tol_rad.to_degrees(),
    };
    for w in phasing_figures(&plot, out)? {
        println!("wrote {}", w.display());
    }
    Ok(())
}

/// The history CSV at `path`, a regular file of at most [`MAX_HISTORY_BYTES`].
fn open_history(path: &Path) -> Result<csv::Reader<std::fs::File>, Failure> {
    let meta = std::fs::metadata(path).map_err(|e| Failure::file("read", path, e))?;
    if !meta.is_file() {
        return Err(bad(path, "is not a regular file".into()));
    }
    if meta.len() > MAX_HISTORY_BYTES {
        return Err(bad(
            path,
            format!(
                "{} bytes exceed the limit of {MAX_HISTORY_BYTES} bytes",
                meta.len()
            ),
        ));
    }
    csv::Reader::from_path(path).map_err(|e| Failure::file("read", path, e))
}

/// Reads the numeric columns `names` of the history CSV at `path` ([`open_history`]), one
/// row per record, followed by the columns `optional` when the header has all of them
/// (the second value says whether it had).
fn read_columns(
    path: &Path,
    names: &[&str],
    optional: &[&str],
) -> Result<(Vec<Vec<f64>>, bool), Failure> {
    let mut r = open_history(path)?;
    let header = r
        .headers()
        .map_err(|e| Failure::file("read", path, e))?
        .clone();
    let col = |name: &str| header.iter().position(|h| h == name);
    let mut cols: Vec<(usize, &str)> = names
        .iter()
        .map(|&n| {
            col(n)
                .map(|k| (k, n))
                .ok_or_else(|| bad(path, format!("has no column {n:?}")))
        })
        .collect::<Result<_, _>>()?;
    let extra: Option<Vec<(usize, &str)>> =
        optional.iter().map(|&n| col(n).map(|k| (k, n))).collect();
    let has_optional = extra.is_some();
    cols.extend(extra.unwrap_or_default());
    let mut out = Vec::new();
    for (row, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| Failure::file("read", path, e))?;
        let v: Vec<f64> = cols
            .iter()
            .map(|&(k, n)| {
                let s = rec.get(k).unwrap_or("");
                s.trim().parse::<f64>().map_err(|_| {
                    bad(
                        path,
                        format!("row {}: {n} = {s:?} is not a number", row + 1),
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        out.push(v);
    }
    Ok((out, has_optional))
}

/// Reads the history CSV: a regular file of at most [`MAX_HISTORY_BYTES`] with the
/// [`REQUIRED`] columns (and optionally the [`ANGLES`]).
fn read_history(path: &Path) -> Result<Vec<TransferSample>, Failure> {
    let (rows, angles) = read_columns(path, &REQUIRED, &ANGLES)?;
    Ok(rows
        .iter()
        .map(|v| TransferSample {
            t_days: v[0],
            p_km: v[1],
            e: v[2],
            rp_km: v[3],
            in_shadow: v[4] != 0.0,
            n_rtn: [v[5], v[6], v[7]],
            angles_deg: angles.then(|| [v[8], v[9], v[10]]),
        })
        .collect())
}

fn bad(path: &Path, what: String) -> Failure {
    CaseError::Invalid {
        field: "--history".into(),
        what: format!("{}: {what}", path.display()),
    }
    .into()
}
