//! `[run] target_rp_km` with `target_e_max`: a run that ends when the perigee radius is at
//! or above its target **and** the eccentricity at or below its bound (001 eq 43d–e, the
//! deorbit's targets), the first instant both hold.
//!
//! The engine stops at either crossing (its `target_rp` and `target_e` events, located on
//! the dense output); where the other condition does not hold there, the run goes on from
//! that state in a new segment (same model, the epoch moved on, the shadow latched again
//! from the geometry). The first instant both hold is one of those crossings, so the run
//! ends exactly there. The segments' histories, eclipses and work are joined into one
//! result.

use super::build::{build, elements_in_frame};
use super::case::{FlyCase, Integrator};
use super::Flown;
use crate::engine::run::{run_until, RunResult, TerminalReason};
use crate::error::{CaseError, Error};
use crate::ode::{AnyStepper, Stepper};

/// Most segments one run may take (each a crossing where the other condition fails).
pub const MAX_SEGMENTS: usize = 100_000;
/// Slack on the two conditions at a located crossing (the root's accuracy), km and 1.
pub const RP_SLACK_KM: f64 = 1e-6;
pub const E_SLACK: f64 = 1e-12;

fn joined(acc: &mut RunResult, seg: RunResult, offset_s: f64) {
    let shift = |t: f64| t + offset_s;
    let mut eclipses: Vec<_> = seg
        .eclipses
        .into_iter()
        .map(|mut e| {
            e.entry_s = shift(e.entry_s);
            e.exit_s = e.exit_s.map(shift);
            e
        })
        .collect();
    // A segment that starts in the shadow continues the eclipse the last one ended in.
    if let (Some(last), Some(first)) = (acc.eclipses.last_mut(), eclipses.first()) {
        if last.exit_s.is_none() && first.started_inside {
            last.exit_s = first.exit_s;
            eclipses.remove(0);
        }
    }
    acc.eclipses.extend(eclipses);
    acc.samples
        .extend(seg.samples.into_iter().skip(1).map(|mut s| {
            s.t_s = shift(s.t_s);
            s
        }));
    acc.stats += seg.stats;
    acc.steps += seg.steps;
    acc.reflown_steps += seg.reflown_steps;
    acc.wall_ms += seg.wall_ms;
    acc.reason = seg.reason;
    acc.last = seg.last;
    acc.last.t_s = shift(seg.last.t_s);
}

/// Flies `case` for at most `days` until `r_p ≥ target_rp_km` and `e ≤ e_max` (module
/// docs).
///
/// # Errors
/// As [`super::fly`].
pub fn fly_to_both(
    case: &FlyCase,
    days: f64,
    rp_target_km: f64,
    e_max: f64,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Flown, Error> {
    let mut seg = case.clone();
    seg.run.terminal.target_rp_km = Some(rp_target_km);
    seg.run.terminal.target_e = Some(e_max);
    let dop = case.run.integrator == Integrator::Dop853;
    let total_s = days * 86_400.0;
    let mut offset_s = 0.0;
    let mut acc: Option<RunResult> = None;
    let mut law_counts = Vec::new();
    let mut roundoff = None;
    for _ in 0..MAX_SEGMENTS {
        let left_days = (total_s - offset_s) / 86_400.0;
        let mut setup = build(&seg, left_days)?;
        let term_names: Vec<&'static str> = setup.system.terms.iter().map(|t| t.name()).collect();
        let mut stepper = AnyStepper::new(dop, setup.options.clone())?;
        let done_s = offset_s;
        let res = run_until(
            &mut stepper,
            &mut setup.system,
            &setup.r0_km,
            &setup.v0_km_s,
            &setup.settings,
            &mut |f| progress((done_s + f * (total_s - done_s)) / total_s),
        )?;
        roundoff = roundoff.or(stepper.roundoff_limit().map(|l| l.rtol_min));
        for (name, n) in setup.system.attitude.counts() {
            match law_counts.iter_mut().find(|(k, _)| *k == name) {
                Some((_, m)) => *m += n,
                None => law_counts.push((name, n)),
            }
        }
        let k = elements_in_frame(&seg, &res.last.r_km, &res.last.v_km_s);
        // At a located root the crossing's own condition holds to the root's accuracy.
        let met = k.a_km * (1.0 - k.e) >= rp_target_km - RP_SLACK_KM && k.e <= e_max + E_SLACK;
        let crossing = matches!(
            res.reason,
            TerminalReason::TargetRp | TerminalReason::TargetE
        );
        let seg_s = res.last.t_s;
        match acc.as_mut() {
            None => acc = Some(res),
            Some(a) => joined(a, res, offset_s),
        }
        offset_s += seg_s;
        if met || !crossing || offset_s >= total_s {
            let result = acc.expect("a segment was flown");
            let initial = elements_in_frame(case, &result.initial.r_km, &result.initial.v_km_s);
            let last = elements_in_frame(case, &result.last.r_km, &result.last.v_km_s);
            return Ok(Flown {
                result,
                term_names,
                days_requested: days,
                initial,
                last,
                roundoff_rtol_min: roundoff,
                target_met_at_start: false,
                law_counts,
            });
        }
        seg.epoch = case.epoch + hifitime::Unit::Second * offset_s;
        seg.elements = k;
    }
    Err(CaseError::invalid(
        "run.target_e_max",
        format!("more than {MAX_SEGMENTS} crossings of r_p or e without both targets met"),
    )
    .into())
}

/// The `[run]` targets a flight was asked to reach and did not: `Some("run.target_a_km,
/// …")` when the case sets any of `target_a_km`, `target_e`, `target_rp_km` (with
/// `target_e_max`) and the run ended by its duration instead, `None` otherwise.
pub fn unreached(case: &FlyCase, flown: &Flown) -> Option<String> {
    let t = &case.run.terminal;
    let mut keys = Vec::new();
    if t.target_a_km.is_some() {
        keys.push("run.target_a_km");
    }
    if t.target_e.is_some() {
        keys.push("run.target_e");
    }
    if t.target_rp_km.is_some() {
        keys.push("run.target_rp_km");
    }
    if case.run.target_e_max.is_some() {
        keys.push("run.target_e_max");
    }
    let ended_by_duration = flown.result.reason == TerminalReason::Duration;
    (!keys.is_empty() && ended_by_duration && !flown.target_met_at_start).then(|| keys.join(", "))
}
