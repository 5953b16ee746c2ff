//! `smartdust plot CASE --history FILE --out DIR` for a minimum-time GEO case: seed 001's
//! Figs 6–8 drawn from the control history `smartdust solve CASE --csv FILE` wrote (the
//! solve takes minutes; the figures are drawn from its output instead of solving again).

use std::path::Path;

use smartdust::error::CaseError;
use smartdust::fly::FlyCase;
use smartdust::mintime::case::deorbit_case;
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

pub fn run(case: &Path, history: &Path, out: &Path) -> Result<(), Failure> {
    let fc = FlyCase::from_path(case)?;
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

/// Reads the history CSV: a regular file of at most [`MAX_HISTORY_BYTES`] with the
/// [`REQUIRED`] columns (and optionally the [`ANGLES`]).
fn read_history(path: &Path) -> Result<Vec<TransferSample>, Failure> {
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
    let mut r = csv::Reader::from_path(path).map_err(|e| Failure::file("read", path, e))?;
    let header = r
        .headers()
        .map_err(|e| Failure::file("read", path, e))?
        .clone();
    let col = |name: &str| header.iter().position(|h| h == name);
    let req: Vec<usize> = REQUIRED
        .iter()
        .map(|&n| col(n).ok_or_else(|| bad(path, format!("has no column {n:?}"))))
        .collect::<Result<_, _>>()?;
    let ang: Option<Vec<usize>> = ANGLES.iter().map(|&n| col(n)).collect();
    let mut out = Vec::new();
    for (row, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| Failure::file("read", path, e))?;
        let num = |k: usize, name: &str| -> Result<f64, Failure> {
            let s = rec.get(k).unwrap_or("");
            s.trim().parse::<f64>().map_err(|_| {
                bad(
                    path,
                    format!("row {}: {name} = {s:?} is not a number", row + 1),
                )
            })
        };
        let v: Vec<f64> = req
            .iter()
            .zip(REQUIRED)
            .map(|(&k, n)| num(k, n))
            .collect::<Result<_, _>>()?;
        let angles_deg = match &ang {
            Some(a) => Some([
                num(a[0], ANGLES[0])?,
                num(a[1], ANGLES[1])?,
                num(a[2], ANGLES[2])?,
            ]),
            None => None,
        };
        out.push(TransferSample {
            t_days: v[0],
            p_km: v[1],
            e: v[2],
            rp_km: v[3],
            in_shadow: v[4] != 0.0,
            n_rtn: [v[5], v[6], v[7]],
            angles_deg,
        });
    }
    Ok(out)
}

fn bad(path: &Path, what: String) -> Failure {
    CaseError::Invalid {
        field: "--history".into(),
        what: format!("{}: {what}", path.display()),
    }
    .into()
}
