//! 003's round trip flown leg by leg on the engine.
//!
//! 1. **Outward** (sail + debris, mass `m_sail + m_d`, eq 20): the AⁿD blend of raising
//!    `a` towards `r_p0 + Δr_p` (multiplier `M_W,o`) and lowering `e` towards the target
//!    `e` (multiplier 1), until the osculating perigee radius reaches `r_p0 + Δr_p`
//!    (event `target_rp`).
//! 2. **Release**: the debris mass leaves; the sail's acceleration doubles for 003's
//!    500 + 500 kg (its `a_c = 2 P A/m`, eqs 13–14).
//! 3. **Inward** (mass `m_sail` less the propellant used): the blend of `a` towards the
//!    target `a` (multiplier `M_W,i`) and `e` towards the target `e` (multiplier 1), until
//!    `|a − a_t| < tol_a` and `|e − e_t| < tol_e` (event `arrived`, 003 §V's 1 km and
//!    5e-4).
//!
//! `mission.outward` chooses other outward terms (`a` alone, or the `r_p` law alone) and
//! `mission.deficit` the signed reading of eq 35 ([`crate::steering::blending`]).
//!
//! 003 prints the inward targets (Table 1) but not the outward ones; the outward `a`
//! target here is where the leg would end on a circular orbit (`r_p0 + Δr_p`), one-sided
//! (`a` is only ever raised on this leg: once past the target the `a` term keeps its
//! direction with deficit 0, [`Goal::one_sided`]), and the blend drives `e` down because
//! lowering `e` raises `r_p` too (so the blend of the two approximates the `r_p` law,
//! which is what 003 §V.B.1 reports it matches).
//!
//! A leg that runs out of time (the case's `run.days` for the whole trip) ends the
//! mission incomplete: reported with its reason, never as arrived.

use std::sync::Arc;

use super::case::{DebrisMission, Legs, MissionLaw, OutwardTerms};
use super::law::{BlendedLaw, Goal};
use super::piecewise::PiecewiseLaw;
use crate::engine::run::{run_until, Eclipse, RunResult, TerminalReason};
use crate::engine::system::{Arrival, MassModel, Snapshot};
use crate::error::{CaseError, Error};
use crate::fly::build::{build, elements_in_frame};
use crate::fly::case::{FlyCase, Integrator, SailModel};
use crate::fly::Flown;
use crate::force::attitude::Attitude;
use crate::ode::{AnyStepper, Stepper};
use crate::steering::blending::Piecewise;
use crate::steering::names::Element;
use crate::steering::primers::elements;

/// Which leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LegKind {
    Outward,
    Inward,
}

impl LegKind {
    pub fn name(self) -> &'static str {
        match self {
            LegKind::Outward => "outward",
            LegKind::Inward => "inward",
        }
    }
}

/// One flown leg: times relative to its own start (`start_s` after the mission epoch).
#[derive(Debug, Clone)]
pub struct Leg {
    pub kind: LegKind,
    pub start_s: f64,
    pub flown: Flown,
    pub mass_start_kg: f64,
    pub mass_end_kg: f64,
    /// The sail's `a_c` at the leg's start mass, mm/s².
    pub a_c_mm_s2: f64,
    /// Outward: the perigee target (km). Inward: the `a` target (km).
    pub target_rp_km: Option<f64>,
    pub arrival: Option<Arrival>,
    /// Whether the leg reached its goal (`target_rp` or `arrived`).
    pub reached: bool,
    /// The goal held at the leg's start (flown for zero time).
    pub met_at_start: bool,
}

/// The whole trip.
#[derive(Debug, Clone)]
pub struct MissionFlown {
    pub legs: Vec<Leg>,
    /// All legs as one flight (times from the mission epoch), for the fly report.
    pub combined: Flown,
    /// Every leg flown reached its goal and no leg is missing.
    pub complete: bool,
}

/// Flies `mission` on `case` for at most `days` in all (the case's `run.days` if `None`).
/// `progress(fraction of days)` may return `false` to stop (the trip is then incomplete).
///
/// # Errors
/// [`Error::Case`] for a bad `days`; [`Error::Ode`] when the integrator fails.
pub fn fly_mission(
    case: &FlyCase,
    mission: &DebrisMission,
    days: Option<f64>,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<MissionFlown, Error> {
    let days = days.unwrap_or(case.run.days);
    if !(days.is_finite() && days > 0.0 && days <= 36_525.0) {
        return Err(CaseError::bounds("--days", days, "in (0, 36525]").into());
    }
    let total_s = days * 86_400.0;
    let c = &case.constants;
    let kinds: &[LegKind] = match mission.legs {
        Legs::Both => &[LegKind::Outward, LegKind::Inward],
        Legs::Outward => &[LegKind::Outward],
    };
    let mut legs: Vec<Leg> = Vec::new();
    let mut start_s = 0.0;
    let mut state: Option<Snapshot> = None;
    let mut propellant_left = mission.sep.map_or(0.0, |s| s.propellant_kg);
    let mut mass = mission.outward_mass_kg();
    let mut stopped = false;
    for &kind in kinds {
        if kind == LegKind::Inward {
            mass -= mission.debris_mass_kg;
        }
        let left_s = total_s - start_s;
        if left_s <= 0.0 || stopped {
            break;
        }
        let mut leg_case = case.clone();
        leg_case.epoch = case.epoch + hifitime::Duration::from_seconds(start_s);
        let am = mission.sail_area_m2 / mass;
        let a_c_mm_s2 = c.a_c_mm_s2_of_area_to_mass(am);
        leg_case.sail = SailModel::IdealFlat { a_c_mm_s2 };
        leg_case.area_to_mass_m2_kg = Some(am);
        // The leg's goal.
        let (r0, v0) = match &state {
            Some(s) => (s.r_km, s.v_km_s),
            None => {
                let setup = build(&leg_case, left_s / 86_400.0)?;
                (setup.r0_km, setup.v0_km_s)
            }
        };
        let (el0, _) = elements(&r0, &v0, c.mu_km3_s2)
            .map_err(|e| CaseError::invalid("orbit", format!("the leg cannot start: {e}")))?;
        let (goals, target_rp_km, arrival) = match kind {
            LegKind::Outward => {
                let rp_t = el0.rp + mission.delta_rp_km;
                let a_goal = Goal {
                    element: Element::SemiMajorAxis,
                    target: rp_t / (1.0 - mission.target_e),
                    multiplier: mission.multiplier_outward,
                    one_sided: true,
                    start_above: false,
                };
                let goals = match mission.outward {
                    OutwardTerms::AUpEDown => vec![
                        a_goal,
                        Goal {
                            element: Element::Eccentricity,
                            target: mission.target_e,
                            multiplier: 1.0,
                            one_sided: false,
                            start_above: false,
                        },
                    ],
                    // `a` raised until the leg's `r_p` event: no `a` target of its own
                    // (an infinite one, never met; a single term's weights do not matter).
                    OutwardTerms::AOnly => vec![Goal {
                        target: f64::INFINITY,
                        multiplier: 1.0,
                        one_sided: false,
                        ..a_goal
                    }],
                    OutwardTerms::Rp => vec![Goal {
                        element: Element::PerigeeRadius,
                        target: rp_t,
                        multiplier: 1.0,
                        one_sided: true,
                        start_above: false,
                    }],
                };
                (goals, Some(rp_t), None)
            }
            LegKind::Inward => {
                let arr = Arrival {
                    a_km: mission.target_a_km,
                    tol_a_km: mission.tolerance_a_km,
                    e: mission.target_e,
                    tol_e: mission.tolerance_e,
                };
                (
                    vec![
                        Goal {
                            element: Element::SemiMajorAxis,
                            target: mission.target_a_km,
                            multiplier: mission.multiplier_inward,
                            one_sided: false,
                            start_above: false,
                        },
                        Goal {
                            element: Element::Eccentricity,
                            target: mission.target_e,
                            multiplier: 1.0,
                            one_sided: false,
                            start_above: false,
                        },
                    ],
                    None,
                    Some(arr),
                )
            }
        };
        let met_at_start = match (target_rp_km, arrival) {
            (Some(rp_t), _) => el0.rp >= rp_t,
            (_, Some(arr)) => arr.function(el0.a, el0.e) < 0.0,
            _ => false,
        };
        leg_case.run.terminal.target_rp_km = target_rp_km;
        leg_case.run.terminal.arrival = arrival;
        // A goal met at the start is flown for (next to) no time: one second.
        let leg_days = if met_at_start {
            1.0 / 86_400.0
        } else {
            left_s / 86_400.0
        };
        let mut setup = build(&leg_case, leg_days)?;
        setup.r0_km = r0;
        setup.v0_km_s = v0;
        let sep_direction = mission
            .sep
            .map_or(crate::steering::sep::SepDirection::Primer, |s| {
                s.sep.direction
            });
        setup.system.attitude = match mission.law {
            MissionLaw::And => Attitude::Law(Arc::new(BlendedLaw {
                goals,
                mu_km3_s2: c.mu_km3_s2,
                a_c_km_s2: a_c_mm_s2 * 1e-6,
                distance_exponent: if leg_case.distance_scaling { 2 } else { 0 },
                au_km: c.au_km,
                parallel_rays: leg_case.parallel_rays,
                sep_direction,
                reading: mission.deficit,
            })),
            MissionLaw::Piecewise(tol) => {
                // The same targets as the blend's goals: a first, then e.
                let a_t = goals[0].target;
                let e_t = goals.get(1).map_or(mission.target_e, |g| g.target);
                let ctl = Piecewise::new(tol, a_t, e_t, el0.a, el0.e)?;
                Attitude::Law(Arc::new(PiecewiseLaw::new(ctl, c.mu_km3_s2, sep_direction)))
            }
        };
        setup.system.control_hold_s = Some(mission.control_hold_s);
        setup.system.add_mass(MassModel {
            reference_kg: mass,
            initial_kg: mass,
            dry_kg: mass - propellant_left,
            sep: if met_at_start {
                None
            } else {
                mission.sep.map(|s| s.sep)
            },
        });
        let dop = leg_case.run.integrator == Integrator::Dop853;
        let mut stepper = AnyStepper::new(dop, setup.options.clone())?;
        let term_names = setup.system.terms.iter().map(|t| t.name()).collect();
        let mut leg_progress =
            |f: f64| progress(((start_s + f * leg_days * 86_400.0) / total_s).min(1.0));
        let result = run_until(
            &mut stepper,
            &mut setup.system,
            &r0,
            &v0,
            &setup.settings,
            &mut leg_progress,
        )?;
        let initial = elements_in_frame(&leg_case, &result.initial.r_km, &result.initial.v_km_s);
        let last = elements_in_frame(&leg_case, &result.last.r_km, &result.last.v_km_s);
        let mass_end = result.last.mass_kg.unwrap_or(mass);
        propellant_left -= mass - mass_end;
        let reached = met_at_start
            || matches!(
                result.reason,
                TerminalReason::TargetRp | TerminalReason::Arrived
            );
        stopped = !reached;
        let leg_s = result.last.t_s;
        state = Some(result.last);
        legs.push(Leg {
            kind,
            start_s,
            mass_start_kg: mass,
            mass_end_kg: mass_end,
            a_c_mm_s2,
            target_rp_km,
            arrival,
            reached,
            met_at_start,
            flown: Flown {
                term_names,
                days_requested: leg_days,
                initial,
                last,
                roundoff_rtol_min: stepper.roundoff_limit().map(|l| l.rtol_min),
                target_met_at_start: met_at_start,
                law_counts: setup.system.attitude.counts(),
                result,
            },
        });
        start_s += leg_s;
        mass = mass_end;
    }
    let complete = legs.len() == kinds.len() && legs.iter().all(|l| l.reached);
    let combined = combine(&legs, days);
    Ok(MissionFlown {
        legs,
        combined,
        complete,
    })
}

/// The legs as one flight from the mission epoch.
fn combine(legs: &[Leg], days: f64) -> Flown {
    let first = &legs[0].flown;
    let last_leg = &legs[legs.len() - 1];
    let shift = |s: &Snapshot, by: f64| Snapshot {
        t_s: s.t_s + by,
        ..*s
    };
    let mut samples = Vec::new();
    let mut eclipses: Vec<Eclipse> = Vec::new();
    let mut stats = first.result.stats;
    let mut steps = 0;
    let mut reflown = 0;
    let mut wall = 0.0;
    let mut propellant_out_s = None;
    for (k, l) in legs.iter().enumerate() {
        let r = &l.flown.result;
        for s in &r.samples {
            let mut s = s.clone();
            s.t_s += l.start_s;
            samples.push(s);
        }
        for e in &r.eclipses {
            if e.started_inside && k > 0 {
                // The previous leg ended in this shadow: one eclipse, not two.
                if let Some(open) = eclipses.last_mut().filter(|x| x.exit_s.is_none()) {
                    open.exit_s = e.exit_s.map(|x| x + l.start_s);
                    continue;
                }
            }
            eclipses.push(Eclipse {
                entry_s: e.entry_s + l.start_s,
                exit_s: e.exit_s.map(|x| x + l.start_s),
                started_inside: e.started_inside && k == 0,
            });
        }
        if k > 0 {
            stats += r.stats;
        }
        steps += r.steps;
        reflown += r.reflown_steps;
        wall += r.wall_ms;
        if propellant_out_s.is_none() {
            propellant_out_s = r.propellant_out_s.map(|t| t + l.start_s);
        }
    }
    Flown {
        term_names: first.term_names.clone(),
        days_requested: days,
        initial: first.initial,
        last: last_leg.flown.last,
        roundoff_rtol_min: legs.iter().find_map(|l| l.flown.roundoff_rtol_min),
        target_met_at_start: legs.iter().all(|l| l.met_at_start),
        law_counts: Vec::new(),
        result: RunResult {
            reason: last_leg.flown.result.reason,
            initial: first.result.initial,
            last: shift(&last_leg.flown.result.last, last_leg.start_s),
            eclipses,
            samples,
            stats,
            steps,
            reflown_steps: reflown,
            propellant_out_s,
            wall_ms: wall,
        },
    }
}
