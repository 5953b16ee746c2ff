//! `smartdust fly --json` and `--csv`: the summary of a flown 3D case and its time history.
//!
//! JSON keys of the spec's "Interfaces" section: `status`, `terminal_reason`,
//! `initial_elements`, `final_elements` (each `a_km, e, i_deg, raan_deg, argp_deg,
//! nu_deg`), `delta_a_km`, `delta_e`, `delta_i_deg`, `delta_raan_deg`, `eclipses`
//! (`count`, `total_hours`, `longest_minutes`, `list` of `{entry, exit}`), `stats`
//! (`rhs_evals`, `steps`, `wall_ms`), and how it was obtained under `model`.

use serde::Serialize;

use crate::astro::time::{format_iso_utc, Epoch};
use crate::engine::run::{Eclipse, Sample, TerminalReason};
use crate::fly::build::elements_in_frame;
use crate::fly::{Flown, FlyCase};
use crate::model::kepler::Keplerian;

/// Osculating Keplerian elements in the case frame, degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Elements {
    pub a_km: f64,
    pub e: f64,
    pub i_deg: f64,
    pub raan_deg: f64,
    pub argp_deg: f64,
    pub nu_deg: f64,
}

impl From<&Keplerian> for Elements {
    fn from(k: &Keplerian) -> Self {
        Elements {
            a_km: k.a_km,
            e: k.e,
            i_deg: k.i_rad.to_degrees(),
            raan_deg: k.raan_rad.to_degrees(),
            argp_deg: k.argp_rad.to_degrees(),
            nu_deg: k.nu_rad.to_degrees(),
        }
    }
}

/// One eclipse, ISO UTC; `exit` is `null` when the run ended in the shadow.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EclipseRow {
    pub entry: String,
    pub exit: Option<String>,
    pub minutes: Option<f64>,
    /// The run started inside this shadow (its entry is the epoch).
    pub started_inside: bool,
}

/// Eclipse statistics of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Eclipses {
    /// Eclipses entered during the run (one in progress at the start counts too).
    pub count: usize,
    pub total_hours: f64,
    /// Longest complete eclipse, minutes (0 without one).
    pub longest_minutes: f64,
    pub list: Vec<EclipseRow>,
}

impl Eclipses {
    /// From the engine's list; an eclipse still open at the end closes at `end_s`.
    pub fn new(epoch: Epoch, list: &[Eclipse], end_s: f64) -> Self {
        let at = |t: f64| format_iso_utc(epoch + hifitime::Duration::from_seconds(t));
        let mut total = 0.0;
        let mut longest: f64 = 0.0;
        let rows = list
            .iter()
            .map(|e| {
                let exit = e.exit_s.unwrap_or(end_s);
                total += exit - e.entry_s;
                let minutes = e.exit_s.map(|x| (x - e.entry_s) / 60.0);
                if let (Some(m), false) = (minutes, e.started_inside) {
                    longest = longest.max(m);
                }
                EclipseRow {
                    entry: at(e.entry_s),
                    exit: e.exit_s.map(at),
                    minutes,
                    started_inside: e.started_inside,
                }
            })
            .collect();
        Eclipses {
            count: list.len(),
            total_hours: total / 3600.0,
            longest_minutes: longest,
            list: rows,
        }
    }
}

/// Work counts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlyStats {
    pub rhs_evals: usize,
    pub steps: usize,
    pub rejected_steps: usize,
    pub restarts: usize,
    pub events_located: usize,
    /// Steps flown again because the shadow check found a crossing inside a step.
    pub reflown_steps: usize,
    pub samples: usize,
    pub wall_ms: f64,
}

/// How the result was obtained.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlyModel {
    pub frame: &'static str,
    pub integration_frame: &'static str,
    pub elements: &'static str,
    pub state_form: &'static str,
    pub integrator: &'static str,
    pub rtol: f64,
    pub atol: f64,
    pub gravity: &'static str,
    pub third_bodies: Vec<&'static str>,
    pub ephemeris: &'static str,
    pub drag: &'static str,
    pub orbit_averaged_density: Option<[usize; 2]>,
    pub sail: &'static str,
    pub a_c_mm_s2: Option<f64>,
    pub area_to_mass_m2_kg: Option<f64>,
    pub distance_scaling: bool,
    pub shadow: &'static str,
    pub shadow_max_check_s: f64,
    pub attitude: String,
    pub terms: Vec<&'static str>,
    pub constants: crate::fly::presets::Constants,
    /// The smallest feasible rtol when the requested one was below round-off.
    pub roundoff_rtol_min: Option<f64>,
    /// The steering law's calls by regime and its fallbacks (laws that count them only).
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub law_counts: std::collections::BTreeMap<&'static str, u64>,
}

/// `smartdust fly --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlyReport {
    /// `ok`, or `interrupted` when the run was stopped before its end.
    pub status: &'static str,
    pub command: &'static str,
    pub name: String,
    pub epoch: String,
    pub end_epoch: String,
    pub days_requested: f64,
    pub days_flown: f64,
    pub terminal_reason: &'static str,
    pub initial_elements: Elements,
    pub final_elements: Elements,
    pub delta_a_km: f64,
    pub delta_e: f64,
    pub delta_i_deg: f64,
    /// Wrapped into (−180, 180].
    pub delta_raan_deg: f64,
    pub eclipses: Eclipses,
    pub stats: FlyStats,
    pub model: FlyModel,
    /// Said when something unusual decided the run (a target met at the start).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// `x` wrapped into (−180, 180].
pub fn wrap_180(x: f64) -> f64 {
    let y = (x + 180.0).rem_euclid(360.0) - 180.0;
    if y == -180.0 {
        180.0
    } else {
        y
    }
}

impl FlyReport {
    pub fn new(case: &FlyCase, f: &Flown) -> Self {
        let r = &f.result;
        let i = Elements::from(&f.initial);
        let l = Elements::from(&f.last);
        let mut third = Vec::new();
        if case.sun {
            third.push("sun");
        }
        if case.moon {
            third.push("moon");
        }
        let (a_c, am) = match case.sail {
            crate::fly::case::SailModel::IdealFlat { a_c_mm_s2 } => {
                (Some(a_c_mm_s2), case.area_to_mass_m2_kg)
            }
            _ => (None, case.area_to_mass_m2_kg),
        };
        let stats = r.stats;
        FlyReport {
            status: if r.reason == TerminalReason::Interrupted {
                "interrupted"
            } else if crate::fly::targets::unreached(case, f).is_some() {
                "target_not_reached"
            } else {
                "ok"
            },
            command: "fly",
            name: case.name.clone(),
            epoch: case.epoch_utc(),
            end_epoch: format_iso_utc(case.epoch + hifitime::Duration::from_seconds(r.last.t_s)),
            days_requested: f.days_requested,
            days_flown: r.last.t_s / 86_400.0,
            terminal_reason: r.reason.name(),
            initial_elements: i,
            final_elements: l,
            delta_a_km: l.a_km - i.a_km,
            delta_e: l.e - i.e,
            delta_i_deg: l.i_deg - i.i_deg,
            delta_raan_deg: wrap_180(l.raan_deg - i.raan_deg),
            eclipses: Eclipses::new(case.epoch, &r.eclipses, r.last.t_s),
            stats: FlyStats {
                rhs_evals: stats.rhs_evals,
                steps: r.steps,
                rejected_steps: stats.rejected_steps,
                restarts: stats.restarts,
                events_located: stats.events_located,
                reflown_steps: r.reflown_steps,
                samples: r.samples.len(),
                wall_ms: r.wall_ms,
            },
            model: FlyModel {
                frame: case.frame.name(),
                integration_frame: "eme2000",
                elements: "osculating",
                state_form: case.run.state_form.name(),
                integrator: case.run.integrator.name(),
                rtol: case.run.rtol,
                atol: case.run.atol,
                gravity: case.gravity.name(),
                third_bodies: third,
                ephemeris: match case.ephemeris {
                    crate::astro::ephem::SunEphemeris::Analytic => "analytic",
                    crate::astro::ephem::SunEphemeris::TwoBody => "two_body_sun",
                },
                drag: case.drag.as_ref().map_or("none", |d| d.name()),
                orbit_averaged_density: case
                    .drag
                    .as_ref()
                    .and_then(|d| d.averaging)
                    .map(|(a, b)| [a, b]),
                sail: case.sail.name(),
                a_c_mm_s2: a_c,
                area_to_mass_m2_kg: am,
                distance_scaling: case.distance_scaling,
                shadow: case.shadow.name(),
                shadow_max_check_s: case.max_check_s,
                attitude: case.control.describe(),
                terms: f.term_names.clone(),
                constants: case.constants.clone(),
                roundoff_rtol_min: f.roundoff_rtol_min,
                law_counts: f.law_counts.iter().copied().collect(),
            },
            note: f.target_met_at_start.then(|| {
                let t = case.control.target();
                format!(
                    "target already met at the start ({} = {}): nothing flown",
                    t.map_or("target", |t| t.key()),
                    t.map_or(f64::NAN, |t| t.value)
                )
            }),
        }
    }
}

/// CSV header of the time history: units in the column names; one `accel_<term>_km_s2`
/// column per force term.
pub fn csv_header(term_names: &[&str]) -> Vec<String> {
    let mut h: Vec<String> = [
        "epoch_utc",
        "t_days",
        "a_km",
        "e",
        "i_deg",
        "raan_deg",
        "argp_deg",
        "nu_deg",
        "r_km",
        "eclipse",
        "shadow_factor",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend(term_names.iter().map(|n| format!("accel_{n}_km_s2")));
    h
}

/// One CSV row of a sample.
pub fn csv_row(case: &FlyCase, s: &Sample) -> Vec<String> {
    let k = elements_in_frame(case, &s.r_km, &s.v_km_s);
    let el = Elements::from(&k);
    let r = crate::model::vec3::norm(&s.r_km);
    let mut row = vec![
        format_iso_utc(case.epoch + hifitime::Duration::from_seconds(s.t_s)),
        format!("{:.9}", s.t_s / 86_400.0),
        format!("{:.6}", el.a_km),
        format!("{:.10}", el.e),
        format!("{:.8}", el.i_deg),
        format!("{:.8}", el.raan_deg),
        format!("{:.8}", el.argp_deg),
        format!("{:.8}", el.nu_deg),
        format!("{r:.6}"),
        (s.eclipsed as u8).to_string(),
        format!("{:.6}", s.shadow_factor),
    ];
    row.extend(s.accel_km_s2.iter().map(|a| format!("{a:.6e}")));
    row
}
