//! One parameter of a minimum-time deorbit homotopy walked from one value to another.
//!
//! **Folds.** Each parameter's branch of extremals can end at a fold: the measured case is
//! the free-`e` raise at A/m = 1 m²/kg, whose branch folds at δ ≈ 9.21 km after 0.60
//! revolutions (the condition number of the shooting Jacobian climbs from ~1e3 through
//! 1e7 to 1e13 while the steps halve towards the fold), and the `e_max` walk at
//! A/m = 30 m²/kg, which stalls at `e_max` = 0.004695 (0.65 revolutions) with `ν_e` and
//! `λ(L₀)` growing without bound. No local continuation passes a fold; the walk detects
//! it ([`FOLD_CONDITION`], or [`MAX_HALVINGS`] / [`MAX_FAILURES`]) and looks for the
//! neighbouring branch at the same parameter value: first with the change the last jump
//! made, then beside the final eclipse when the flight ends in one
//! ([`super::deorbit::DeorbitFlown::beside_final_eclipse`]), then (on the raise walk) by a
//! bridge in `L_f` from the fold to the next branch
//! ([`super::arc::bridge_fold`]), then with the final longitude's guess moved
//! on by [`BRANCH_JUMPS_REV`] revolutions (001's Algorithm 1 searches its revolution count
//! `N` for the same reason). The path, with each step's condition number, crossings and
//! jumps, is returned step by step.

use std::time::Instant;

use super::arc::{bridge_fold, Bridged};
use super::cold::{budget_spent, record, solve_at, DeorbitCase, Here, PathStep};
use super::deorbit::{ActiveSet, Targets, Unknowns};
use super::ocp::GeoOcp;
use super::stepper::Stepper;
use crate::error::Error;
use crate::shoot::{SolveStats, Status};

/// Halvings of a continuation step before the walk looks for another branch.
pub const MAX_HALVINGS: usize = 6;
/// Failed steps of one walk before it looks for another branch.
pub const MAX_FAILURES: usize = 12;
/// Jacobian condition number above which the last extremal is taken to sit at a fold of
/// the path (measured: 1e1–1e5 along a regular path, rising through 1e7 to 1e13 at its folds).
pub const FOLD_CONDITION: f64 = 1e7;
/// Revolutions added to the final longitude when looking for the next branch.
pub const BRANCH_JUMPS_REV: [f64; 4] = [0.4, 0.5, 0.25, 1.0];

/// Walks one parameter from `from` to `to` in at most `steps` equal steps, halving a
/// failed step; `make` builds (ocp, targets, active) at a parameter value, `guess`
/// adjusts the last unknowns to the new value.
#[allow(clippy::too_many_arguments)]
pub(super) fn walk(
    case: &DeorbitCase,
    name: &'static str,
    from: f64,
    to: f64,
    steps: usize,
    start: Here,
    make: &dyn Fn(f64) -> (GeoOcp, Targets, ActiveSet),
    guess: &dyn Fn(&Unknowns, f64, f64) -> Unknowns,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
) -> Result<(Here, f64, Option<String>), Error> {
    let mut here = start;
    let mut at = from;
    let mut stepper = Stepper::new((to - from) / steps.max(1) as f64);
    let mut failures = 0;
    // The change of the unknowns the last branch jump made: folds recur about once per
    // revolution at the same orbital phase, so the next jump is tried with it first.
    let mut learned: Option<Unknowns> = None;
    while (to - at).abs() > 1e-12 * to.abs().max(1.0) {
        if Instant::now() > deadline {
            return Ok((here, at, Some(budget_spent(case, name, at))));
        }
        let next = stepper.next(at, to);
        let (ocp, targets, active) = make(next);
        let g = guess(&here.u, at, next);
        let it0 = stats.iterations;
        let trial = solve_at(&ocp, case, targets, active, &g, stats);
        match trial {
            Ok(h) if h.status == Status::Converged => {
                record(path, name, next, &h, stats.iterations - it0, 0.0, case);
                here = h;
                at = next;
                stepper.accept();
            }
            other => {
                if let Ok(h) = &other {
                    record(path, name, next, h, stats.iterations - it0, 0.0, case);
                }
                let halvings = stepper.halve();
                failures += 1;
                let fold = here.condition > FOLD_CONDITION;
                if fold || halvings > MAX_HALVINGS || failures > MAX_FAILURES {
                    // A fold (or a step that will not shrink through): this branch of
                    // extremals ends near `at`. Look for the neighbouring branch at the
                    // same parameter value, one more part of a revolution later.
                    let jumped = jump_branch(
                        case,
                        name,
                        next,
                        (&ocp, targets, active),
                        &g,
                        (&here, to),
                        learned.as_ref(),
                        path,
                        stats,
                        deadline,
                    )?;
                    match jumped {
                        Some((h, landed)) => {
                            learned = Some(difference(&h.u, &here.u));
                            here = h;
                            at = landed;
                            stepper.restart(0.25);
                            failures = 0;
                            continue;
                        }
                        None if Instant::now() > deadline => {
                            return Ok((here, at, Some(budget_spent(case, name, at))));
                        }
                        None => {
                            return Ok((
                                here,
                                at,
                                Some(format!(
                                    "{name} stalled at {at} (fold or step limit; no neighbouring branch converged)"
                                )),
                            ))
                        }
                    }
                }
            }
        }
    }
    Ok((here, at, None))
}
fn difference(a: &Unknowns, b: &Unknowns) -> Unknowns {
    Unknowns {
        lam0: std::array::from_fn(|j| a.lam0[j] - b.lam0[j]),
        l_f: a.l_f - b.l_f,
        nu_e: a.nu_e - b.nu_e,
        nu_rp: a.nu_rp - b.nu_rp,
    }
}

/// Tries the extremals at the parameter value `value` that end later than `g`: first
/// `g` moved by the change `learned` of the last jump, then `g` with the final longitude
/// moved on by each of [`BRANCH_JUMPS_REV`]; returns the first that converges.
#[allow(clippy::too_many_arguments)]
fn jump_branch(
    case: &DeorbitCase,
    name: &'static str,
    value: f64,
    problem: (&GeoOcp, Targets, ActiveSet),
    g: &Unknowns,
    (fold, limit): (&Here, f64),
    learned: Option<&Unknowns>,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
) -> Result<Option<(Here, f64)>, Error> {
    let (ocp, targets, active) = problem;
    let mut guesses: Vec<Unknowns> = Vec::new();
    if let Some(d) = learned {
        guesses.push(Unknowns {
            lam0: std::array::from_fn(|j| g.lam0[j] + d.lam0[j]),
            l_f: g.l_f + d.l_f,
            nu_e: g.nu_e + d.nu_e,
            nu_rp: g.nu_rp + d.nu_rp,
        });
    }
    // The raise walk's fold: a bridge in L_f from the fold to the next branch.
    let bridge = name == "delta_rp_km" && active.rp && !active.e && targets.kappa == 0.0;
    let fixed: Vec<Unknowns> = BRANCH_JUMPS_REV
        .iter()
        .map(|dn| Unknowns {
            l_f: g.l_f + dn * std::f64::consts::TAU,
            ..*g
        })
        .collect();
    let value_km = targets.rp_min_km - case.y0()[0];
    let past: Vec<Unknowns> = fold
        .flown
        .beside_final_eclipse()
        .into_iter()
        .map(|l_f| Unknowns { l_f, ..*g })
        .collect();
    guesses.extend(past);
    let n_learned = guesses.len();
    guesses.extend(fixed);
    for (k, guess) in guesses.into_iter().enumerate() {
        if Instant::now() > deadline {
            break;
        }
        let guess = if bridge && k == n_learned {
            // Before the fixed guesses: the bridge.
            let limit_km = limit;
            match bridge_fold(
                case, ocp, targets, active, fold, value_km, limit_km, path, stats, deadline,
            )? {
                Some(Bridged::Landed(h, d)) => {
                    let dn = (h.flown.l_f - g.l_f) / std::f64::consts::TAU;
                    record(path, name, d, &h, 0, dn.max(1e-9), case);
                    return Ok(Some((*h, d)));
                }
                Some(Bridged::Guess(b)) => {
                    let it0 = stats.iterations;
                    if let Ok(h) = solve_at(ocp, case, targets, active, &b, stats) {
                        let dn = (b.l_f - g.l_f) / std::f64::consts::TAU;
                        record(
                            path,
                            name,
                            value,
                            &h,
                            stats.iterations - it0,
                            dn.max(1e-9),
                            case,
                        );
                        if h.status == Status::Converged {
                            return Ok(Some((h, value)));
                        }
                    }
                    guess
                }
                None => guess,
            }
        } else {
            guess
        };
        let dn = (guess.l_f - g.l_f) / std::f64::consts::TAU;
        let it0 = stats.iterations;
        if let Ok(h) = solve_at(ocp, case, targets, active, &guess, stats) {
            record(path, name, value, &h, stats.iterations - it0, dn, case);
            if h.status == Status::Converged {
                return Ok(Some((h, value)));
            }
        }
    }
    Ok(None)
}
