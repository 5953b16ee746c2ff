//! `smartdust fly --json` for a `[mission]` case: the fly report of the whole trip (all
//! the spec's keys, times from the mission epoch, `terminal_reason` the last leg's) with
//! a `mission` summary and one `legs` row per leg flown.

use serde::Serialize;

use super::case::DebrisMission;
use super::mission::MissionFlown;
use super::requirements::badhwar_area_m2;
use crate::astro::time::format_iso_utc;
use crate::fly::FlyCase;
use crate::report::fly::{Eclipses, Elements, FlyReport};

/// One leg.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegReport {
    pub leg: &'static str,
    pub terminal_reason: &'static str,
    /// The leg's goal was reached (`target_rp` outward, `arrived` inward).
    pub reached: bool,
    /// The goal held at the start: flown for (next to) no time.
    pub met_at_start: bool,
    pub start_epoch: String,
    pub end_epoch: String,
    pub start_day: f64,
    pub days: f64,
    pub mass_start_kg: f64,
    pub mass_end_kg: f64,
    pub propellant_used_kg: f64,
    /// When the propellant ran out, if it did on this leg.
    pub propellant_out_epoch: Option<String>,
    pub a_c_mm_s2: f64,
    pub target_rp_km: Option<f64>,
    pub target_a_km: Option<f64>,
    pub target_e: Option<f64>,
    pub tolerance_a_km: Option<f64>,
    pub tolerance_e: Option<f64>,
    pub initial_elements: Elements,
    pub final_elements: Elements,
    pub rp_start_km: f64,
    pub rp_end_km: f64,
    pub eclipse_count: usize,
    pub eclipse_hours: f64,
    pub rhs_evals: usize,
    pub steps: usize,
    pub wall_ms: f64,
}

/// The trip in numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissionSummary {
    pub kind: &'static str,
    pub complete: bool,
    pub legs_flown: usize,
    pub sail_area_m2: f64,
    pub sailcraft_mass_kg: f64,
    pub debris_mass_kg: f64,
    /// Badhwar's mean area of the debris (eq 2), m².
    pub debris_area_m2: f64,
    pub delta_rp_km: f64,
    pub delta_rp_source: &'static str,
    pub weight_multiplier_outward: f64,
    pub weight_multiplier_inward: f64,
    pub sep_thrust_mn: f64,
    pub sep_direction: Option<&'static str>,
    /// The outward blend's terms and eq 35's reading ([`super::case::OutwardTerms`]).
    pub outward_terms: &'static str,
    pub deficit_reading: &'static str,
    /// Largest `a − a0` (km) and `e` over the trip's samples and leg ends (003 Table 5's
    /// "Max Δa", "Max Δe" from `e0 = 0`).
    pub max_delta_a_km: f64,
    pub max_e: f64,
    pub outward_days: Option<f64>,
    pub inward_days: Option<f64>,
    /// Outward + inward when both reached their goals.
    pub round_trip_days: Option<f64>,
    pub propellant_used_kg: f64,
}

/// The report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissionReport {
    #[serde(flatten)]
    pub fly: FlyReport,
    pub mission: MissionSummary,
    pub legs: Vec<LegReport>,
}

impl MissionReport {
    pub fn new(case: &FlyCase, m: &DebrisMission, f: &MissionFlown) -> Self {
        let mut fly = FlyReport::new(case, &f.combined);
        if fly.status == "ok" && !f.complete {
            fly.status = "incomplete";
        }
        fly.model.attitude = match m.law {
            super::case::MissionLaw::And => "blended (AnD, 003 eqs 29-35)".into(),
            super::case::MissionLaw::Piecewise(t) => format!(
                "piecewise a/e (003 IV.C; inner {} km / {:e}, outer {} km / {:e})",
                t.inner_a_km, t.inner_e, t.outer_a_km, t.outer_e
            ),
        };
        fly.model.a_c_mm_s2 = f.legs.first().map(|l| l.a_c_mm_s2);
        let rp = |e: &Elements| e.a_km * (1.0 - e.e);
        let legs: Vec<LegReport> = f
            .legs
            .iter()
            .map(|l| {
                let r = &l.flown.result;
                let epoch0 = case.epoch + hifitime::Duration::from_seconds(l.start_s);
                let at = |t: f64| format_iso_utc(epoch0 + hifitime::Duration::from_seconds(t));
                let i = Elements::from(&l.flown.initial);
                let e = Elements::from(&l.flown.last);
                let ecl = Eclipses::new(epoch0, &r.eclipses, r.last.t_s);
                LegReport {
                    leg: l.kind.name(),
                    terminal_reason: r.reason.name(),
                    reached: l.reached,
                    met_at_start: l.met_at_start,
                    start_epoch: format_iso_utc(epoch0),
                    end_epoch: at(r.last.t_s),
                    start_day: l.start_s / 86_400.0,
                    days: r.last.t_s / 86_400.0,
                    mass_start_kg: l.mass_start_kg,
                    mass_end_kg: l.mass_end_kg,
                    propellant_used_kg: l.mass_start_kg - l.mass_end_kg,
                    propellant_out_epoch: r.propellant_out_s.map(at),
                    a_c_mm_s2: l.a_c_mm_s2,
                    target_rp_km: l.target_rp_km,
                    target_a_km: l.arrival.map(|a| a.a_km),
                    target_e: l.arrival.map(|a| a.e),
                    tolerance_a_km: l.arrival.map(|a| a.tol_a_km),
                    tolerance_e: l.arrival.map(|a| a.tol_e),
                    rp_start_km: rp(&i),
                    rp_end_km: rp(&e),
                    initial_elements: i,
                    final_elements: e,
                    eclipse_count: ecl.count,
                    eclipse_hours: ecl.total_hours,
                    rhs_evals: r.stats.rhs_evals,
                    steps: r.steps,
                    wall_ms: r.wall_ms,
                }
            })
            .collect();
        let days_of = |name: &str| {
            legs.iter()
                .find(|l| l.leg == name && l.reached)
                .map(|l| l.days)
        };
        let outward_days = days_of("outward");
        let inward_days = days_of("inward");
        let round_trip_days = match (f.complete, outward_days, inward_days) {
            (true, Some(o), Some(i)) => Some(o + i),
            _ => None,
        };
        let a0 = f.combined.initial.a_km;
        let (mut max_a, mut max_e) = (f64::NEG_INFINITY, 0.0_f64);
        let mu = case.constants.mu_km3_s2;
        let samples = f.combined.result.samples.iter().map(|s| (s.r_km, s.v_km_s));
        let ends = f.legs.iter().map(|l| {
            let s = &l.flown.result.last;
            (s.r_km, s.v_km_s)
        });
        for (r, v) in samples.chain(ends) {
            if let Ok((el, _)) = crate::steering::primers::elements(&r, &v, mu) {
                max_a = max_a.max(el.a);
                max_e = max_e.max(el.e);
            }
        }
        let mission = MissionSummary {
            kind: "debris_removal",
            complete: f.complete,
            legs_flown: legs.len(),
            sail_area_m2: m.sail_area_m2,
            sailcraft_mass_kg: m.sailcraft_mass_kg,
            debris_mass_kg: m.debris_mass_kg,
            debris_area_m2: badhwar_area_m2(m.debris_mass_kg),
            delta_rp_km: m.delta_rp_km,
            delta_rp_source: m.delta_rp_source,
            weight_multiplier_outward: m.multiplier_outward,
            weight_multiplier_inward: m.multiplier_inward,
            sep_thrust_mn: m.sep.map_or(0.0, |s| s.thrust_mn),
            sep_direction: m.sep.map(|s| match s.sep.direction {
                crate::steering::sep::SepDirection::Primer => "primer",
                crate::steering::sep::SepDirection::SailNormal => "sail_normal",
            }),
            outward_terms: m.outward.name(),
            deficit_reading: m.deficit.name(),
            max_delta_a_km: max_a - a0,
            max_e,
            outward_days,
            inward_days,
            round_trip_days,
            propellant_used_kg: legs.iter().map(|l| l.propellant_used_kg).sum(),
        };
        MissionReport { fly, mission, legs }
    }
}

/// The Earth-escape check in numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EscapeSummary {
    pub kind: &'static str,
    pub escaped: bool,
    /// Days to `C3 = 0`, when reached.
    pub escape_days: Option<f64>,
    pub a_c_mm_s2: Option<f64>,
    /// The weights' `r_p` unit (003 prints none; see [`super::escape`]).
    pub weights: &'static str,
}

/// `smartdust fly --json` for `kind = "earth_escape"`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EscapeReport {
    #[serde(flatten)]
    pub fly: FlyReport,
    pub escape: EscapeSummary,
}

impl EscapeReport {
    pub fn new(case: &FlyCase, f: &crate::fly::Flown) -> Self {
        let mut fly = FlyReport::new(case, f);
        fly.model.attitude = "escape_blend (Macdonald 2005, 003 eqs A.1-A.4)".into();
        let escaped = f.result.reason == crate::engine::run::TerminalReason::Escape;
        if fly.status == "ok" && !escaped {
            fly.status = "incomplete";
        }
        let escape = EscapeSummary {
            kind: "earth_escape",
            escaped,
            escape_days: escaped.then(|| f.result.last.t_s / 86_400.0),
            a_c_mm_s2: fly.model.a_c_mm_s2,
            weights: "W_f = r_p[m]/1e6 - 2.5, W_a = exp(W_f/10), W_rp = 2500/exp(W_f)",
        };
        EscapeReport { fly, escape }
    }
}
