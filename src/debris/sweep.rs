//! Seed 003's sweeps on [`crate::sweep`] (parallel, journalled and resumable, shardable):
//!
//! * [`seasonal`]: the round trip of a `[mission]` case for a list of start epochs (003
//!   §VI.A, Fig. 17: mission time against start date);
//! * [`escape`]: the Earth-escape check for a list of characteristic accelerations (003
//!   Appendix A.2, Fig. A.6).
//!
//! Each point is a complete `smartdust fly` of the case with one thing changed. A point
//! that fails (integrator, bad input) is a row with its `error` text and `NaN` times, not
//! a lost row; times are `NaN` where a leg did not reach its goal.

use hifitime::Epoch;
use serde::{Deserialize, Serialize};

use super::case::DebrisMission;
use super::escape::fly_escape;
use super::mission::{fly_mission, LegKind};
use crate::astro::time::format_iso_utc;
use crate::engine::run::TerminalReason;
use crate::fly::case::SailModel;
use crate::fly::FlyCase;
use crate::sweep::{self, SweepError, SweepOptions};

/// One start date of the seasonal sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeasonalRow {
    pub start_epoch_utc: String,
    /// Days since January 1st 00:00 UTC of the start's year.
    pub start_day_of_year_days: f64,
    pub outward_days: f64,
    pub inward_days: f64,
    pub round_trip_days: f64,
    pub complete: bool,
    pub terminal_reason: String,
    /// Largest `a − a0` and `e − e0` over the trip (003 Table 5's "Max Δa", "Max Δe").
    pub max_delta_a_km: f64,
    pub max_delta_e: f64,
    pub propellant_used_kg: f64,
    pub eclipse_count: usize,
    pub eclipse_hours: f64,
    pub rhs_evals: usize,
    pub wall_ms: f64,
    /// Empty when the flight ran; the error otherwise.
    pub error: String,
}

/// One characteristic acceleration of the escape sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EscapeRow {
    pub a_c_mm_s2: f64,
    pub escape_days: f64,
    pub escaped: bool,
    pub terminal_reason: String,
    pub rhs_evals: usize,
    pub wall_ms: f64,
    pub error: String,
}

/// Start epochs from `from` every `step_days` up to and including `to`.
///
/// # Errors
/// [`crate::error::CaseError`] naming `--step-days` (`> 0`) or `--to` (after `--from`,
/// at most 1000 points).
pub fn start_epochs(
    from: Epoch,
    to: Epoch,
    step_days: f64,
) -> Result<Vec<Epoch>, crate::error::CaseError> {
    use crate::error::CaseError;
    if !(step_days.is_finite() && step_days > 0.0) {
        return Err(CaseError::bounds(
            "--step-days",
            step_days,
            "> 0 and finite",
        ));
    }
    let span = (to - from).to_seconds() / 86_400.0;
    if span.is_nan() || span < 0.0 {
        return Err(CaseError::invalid("--to", "must not be before --from"));
    }
    let n = (span / step_days + 1e-9).floor() as usize + 1;
    if n > 1000 {
        return Err(CaseError::bounds(
            "--step-days",
            step_days,
            format!(">= {} (at most 1000 start dates)", span / 999.0),
        ));
    }
    Ok((0..n)
        .map(|k| from + hifitime::Duration::from_seconds(k as f64 * step_days * 86_400.0))
        .collect())
}

fn day_of_year(e: Epoch) -> f64 {
    let (y, ..) = e.to_gregorian_utc();
    let jan1 = Epoch::from_gregorian_utc_at_midnight(y, 1, 1);
    (e - jan1).to_seconds() / 86_400.0
}

/// The round trip `mission` of `case` from each of `epochs`.
///
/// # Errors
/// [`SweepError`] from the sweep machinery (files, journal, shard).
pub fn seasonal(
    case: &FlyCase,
    mission: &DebrisMission,
    epochs: &[Epoch],
    days: Option<f64>,
    opts: &SweepOptions,
) -> Result<Vec<(usize, SeasonalRow)>, SweepError> {
    sweep::run(epochs, opts, |_, &epoch| {
        let mut c = case.clone();
        c.epoch = epoch;
        let start = format_iso_utc(epoch);
        let nan = f64::NAN;
        let mut row = SeasonalRow {
            start_epoch_utc: start,
            start_day_of_year_days: day_of_year(epoch),
            outward_days: nan,
            inward_days: nan,
            round_trip_days: nan,
            complete: false,
            terminal_reason: String::new(),
            max_delta_a_km: nan,
            max_delta_e: nan,
            propellant_used_kg: nan,
            eclipse_count: 0,
            eclipse_hours: nan,
            rhs_evals: 0,
            wall_ms: nan,
            error: String::new(),
        };
        match fly_mission(&c, mission, days, &mut |_| true) {
            Err(e) => row.error = e.to_string(),
            Ok(m) => {
                let leg_days = |k: LegKind| {
                    m.legs
                        .iter()
                        .find(|l| l.kind == k && l.reached)
                        .map_or(nan, |l| l.flown.result.last.t_s / 86_400.0)
                };
                row.outward_days = leg_days(LegKind::Outward);
                row.inward_days = leg_days(LegKind::Inward);
                row.complete = m.complete;
                if m.complete {
                    row.round_trip_days = m.combined.result.last.t_s / 86_400.0;
                }
                let r = &m.combined.result;
                row.terminal_reason = r.reason.name().into();
                let mu = c.constants.mu_km3_s2;
                let k0 =
                    crate::model::kepler::from_cartesian(&r.initial.r_km, &r.initial.v_km_s, mu);
                let (mut da, mut de) = (0.0f64, 0.0f64);
                for s in &r.samples {
                    let k = crate::model::kepler::from_cartesian(&s.r_km, &s.v_km_s, mu);
                    da = da.max(k.a_km - k0.a_km);
                    de = de.max(k.e - k0.e);
                }
                row.max_delta_a_km = da;
                row.max_delta_e = de;
                row.propellant_used_kg =
                    m.legs.iter().map(|l| l.mass_start_kg - l.mass_end_kg).sum();
                row.eclipse_count = r.eclipses.len();
                row.eclipse_hours = r
                    .eclipses
                    .iter()
                    .map(|e| e.exit_s.unwrap_or(r.last.t_s) - e.entry_s)
                    .sum::<f64>()
                    / 3600.0;
                row.rhs_evals = r.stats.rhs_evals;
                row.wall_ms = r.wall_ms;
            }
        }
        row
    })
}

/// The Earth-escape check (the case's model, [`super::escape::EscapeBlend`]) for each of
/// `a_c_mm_s2`.
///
/// # Errors
/// As [`seasonal`].
pub fn escape(
    case: &FlyCase,
    a_c_mm_s2: &[f64],
    days: Option<f64>,
    opts: &SweepOptions,
) -> Result<Vec<(usize, EscapeRow)>, SweepError> {
    sweep::run(a_c_mm_s2, opts, |_, &a_c| {
        let mut c = case.clone();
        c.sail = SailModel::IdealFlat { a_c_mm_s2: a_c };
        let mut row = EscapeRow {
            a_c_mm_s2: a_c,
            escape_days: f64::NAN,
            escaped: false,
            terminal_reason: String::new(),
            rhs_evals: 0,
            wall_ms: f64::NAN,
            error: String::new(),
        };
        match fly_escape(&c, days, &mut |_| true) {
            Err(e) => row.error = e.to_string(),
            Ok(f) => {
                let r = &f.result;
                row.escaped = r.reason == TerminalReason::Escape;
                if row.escaped {
                    row.escape_days = r.last.t_s / 86_400.0;
                }
                row.terminal_reason = r.reason.name().into();
                row.rhs_evals = r.stats.rhs_evals;
                row.wall_ms = r.wall_ms;
            }
        }
        row
    })
}
