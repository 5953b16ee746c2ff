//! Seed 003's sweeps on [`crate::sweep`] (parallel, journalled and resumable, shardable):
//!
//! * [`seasonal`]: the round trip of a `[mission]` case for a list of start epochs (003
//!   §VI.A, Fig. 17: mission time against start date);
//! * [`trips`]: the same on a grid of start epochs × sail areas × SEP variants (003
//!   §VI.C, Fig. 20: round trip against sail area with and without SEP, averaged over
//!   start dates); [`area_means`] averages its rows per variant and area;
//! * [`escape`]: the Earth-escape check for a list of characteristic accelerations (003
//!   Appendix A.2, Fig. A.6).
//!
//! Each point is a complete `smartdust fly` of the case with one thing changed. A point
//! that fails (integrator, bad input) is a row with its `error` text and `NaN` times, not
//! a lost row; times are `NaN` where a leg did not reach its goal.

use hifitime::Epoch;
use serde::{Deserialize, Serialize};

use super::case::{DebrisMission, SepSpec};
use super::escape::fly_escape;
use super::mission::{fly_mission, LegKind};
use crate::astro::time::format_iso_utc;
use crate::engine::run::TerminalReason;
use crate::fly::case::SailModel;
use crate::fly::FlyCase;
use crate::steering::sep::SepDirection;
use crate::sweep::{self, SweepError, SweepOptions};

/// What SEP a trip of [`trips`] flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SepVariant {
    /// The case's `[sep]` as written (none if it has none).
    Case,
    /// No SEP, whatever the case says.
    Off,
    /// The case's `[sep]` engine pointed along the blended primer (003's derivation).
    Primer,
    /// The case's `[sep]` engine pointed along the sail normal (003's printed choice).
    SailNormal,
}

impl SepVariant {
    /// The CLI name (`--sep`).
    pub fn name(self) -> &'static str {
        match self {
            SepVariant::Case => "case",
            SepVariant::Off => "off",
            SepVariant::Primer => "primer",
            SepVariant::SailNormal => "sail_normal",
        }
    }

    /// # Errors
    /// [`crate::error::CaseError`] naming `--sep` for an unknown name.
    pub fn parse(s: &str) -> Result<Self, crate::error::CaseError> {
        match s {
            "case" => Ok(SepVariant::Case),
            "off" => Ok(SepVariant::Off),
            "primer" => Ok(SepVariant::Primer),
            "sail_normal" => Ok(SepVariant::SailNormal),
            _ => Err(crate::error::CaseError::invalid(
                "--sep",
                format!("unknown {s:?} (case, off, primer or sail_normal)"),
            )),
        }
    }

    /// The SEP a trip flies, from the case's.
    ///
    /// # Errors
    /// `--sep` when a direction is asked of a case without `[sep]`.
    pub fn apply(
        self,
        case_sep: Option<SepSpec>,
    ) -> Result<Option<SepSpec>, crate::error::CaseError> {
        let with = |direction: SepDirection| {
            let mut s = case_sep.ok_or_else(|| {
                crate::error::CaseError::invalid(
                    "--sep",
                    format!(
                        "{} needs a [sep] table in the case (thrust, I_sp, propellant)",
                        self.name()
                    ),
                )
            })?;
            s.sep.direction = direction;
            Ok(Some(s))
        };
        match self {
            SepVariant::Case => Ok(case_sep),
            SepVariant::Off => Ok(None),
            SepVariant::Primer => with(SepDirection::Primer),
            SepVariant::SailNormal => with(SepDirection::SailNormal),
        }
    }
}

/// The SEP a row flew: `none`, `primer` or `sail_normal`.
fn sep_name(sep: Option<SepSpec>) -> &'static str {
    match sep.map(|s| s.sep.direction) {
        None => "none",
        Some(SepDirection::Primer) => "primer",
        Some(SepDirection::SailNormal) => "sail_normal",
    }
}

/// One trip of [`trips`]: its start, sail area and SEP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TripPoint {
    pub epoch: Epoch,
    pub sail_area_m2: f64,
    pub sep: Option<SepSpec>,
}

/// The grid `areas × epochs × seps` (SEP variants fastest, so that an interrupted sweep
/// holds matched pairs), each SEP variant applied to the mission's `[sep]`; an empty
/// `areas` means the mission's own area, an empty `seps` the case's SEP.
///
/// # Errors
/// `--sail-area-m2` for an area that is not positive and finite (at most 1e7 m²), `--sep`
/// as [`SepVariant::apply`].
pub fn trip_grid(
    mission: &DebrisMission,
    epochs: &[Epoch],
    areas: &[f64],
    seps: &[SepVariant],
) -> Result<Vec<TripPoint>, crate::error::CaseError> {
    for &a in areas {
        if !(a.is_finite() && a > 0.0 && a <= 1e7) {
            return Err(crate::error::CaseError::bounds(
                "--sail-area-m2",
                a,
                "in (0, 1e7]",
            ));
        }
    }
    let areas = if areas.is_empty() {
        vec![mission.sail_area_m2]
    } else {
        areas.to_vec()
    };
    let seps = if seps.is_empty() {
        vec![SepVariant::Case]
    } else {
        seps.to_vec()
    };
    let seps = seps
        .iter()
        .map(|v| v.apply(mission.sep))
        .collect::<Result<Vec<_>, _>>()?;
    let mut points = Vec::new();
    for &sail_area_m2 in &areas {
        for &epoch in epochs {
            points.extend(seps.iter().map(|&sep| TripPoint {
                epoch,
                sail_area_m2,
                sep,
            }));
        }
    }
    Ok(points)
}

/// One start date of the seasonal sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeasonalRow {
    pub start_epoch_utc: String,
    pub sail_area_m2: f64,
    /// `none`, `primer` or `sail_normal`.
    pub sep: String,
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
    let points: Vec<TripPoint> = epochs
        .iter()
        .map(|&epoch| TripPoint {
            epoch,
            sail_area_m2: mission.sail_area_m2,
            sep: mission.sep,
        })
        .collect();
    trips(case, mission, &points, days, opts)
}

/// The round trip `mission` of `case` for each of `points` (its start, sail area and SEP
/// replacing the case's).
///
/// # Errors
/// As [`seasonal`].
pub fn trips(
    case: &FlyCase,
    mission: &DebrisMission,
    points: &[TripPoint],
    days: Option<f64>,
    opts: &SweepOptions,
) -> Result<Vec<(usize, SeasonalRow)>, SweepError> {
    sweep::run(points, opts, |_, p| {
        let epoch = p.epoch;
        let mut c = case.clone();
        c.epoch = epoch;
        let mission = &DebrisMission {
            sail_area_m2: p.sail_area_m2,
            sep: p.sep,
            ..mission.clone()
        };
        let start = format_iso_utc(epoch);
        let nan = f64::NAN;
        let mut row = SeasonalRow {
            start_epoch_utc: start,
            sail_area_m2: p.sail_area_m2,
            sep: sep_name(p.sep).into(),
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

/// One SEP variant and sail area of a [`trips`] sweep, averaged over its start dates.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AreaMean {
    pub sep: String,
    pub sail_area_m2: f64,
    /// Start dates with a complete round trip, and all of them.
    pub complete: usize,
    pub points: usize,
    /// Mean over the complete trips (NaN if none); `None`-free so it plots directly.
    pub mean_round_trip_days: f64,
    pub mean_outward_days: f64,
    pub mean_inward_days: f64,
}

/// The rows averaged per SEP variant and sail area, in the rows' first-seen order. A mean
/// over fewer than all its start dates says so in `complete < points`.
pub fn area_means(rows: &[(usize, SeasonalRow)]) -> Vec<AreaMean> {
    let mut keys: Vec<(String, f64)> = Vec::new();
    for (_, r) in rows {
        let k = (r.sep.clone(), r.sail_area_m2);
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(sep, area)| {
            let of: Vec<&SeasonalRow> = rows
                .iter()
                .map(|(_, r)| r)
                .filter(|r| r.sep == sep && r.sail_area_m2 == area)
                .collect();
            let done: Vec<&&SeasonalRow> = of.iter().filter(|r| r.complete).collect();
            let mean = |f: &dyn Fn(&SeasonalRow) -> f64| {
                if done.is_empty() {
                    f64::NAN
                } else {
                    done.iter().map(|r| f(r)).sum::<f64>() / done.len() as f64
                }
            };
            AreaMean {
                sail_area_m2: area,
                complete: done.len(),
                points: of.len(),
                mean_round_trip_days: mean(&|r| r.round_trip_days),
                mean_outward_days: mean(&|r| r.outward_days),
                mean_inward_days: mean(&|r| r.inward_days),
                sep,
            }
        })
        .collect()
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
