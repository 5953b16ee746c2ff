//! Continuation in the final true longitude `L_f` (the revolutions): the raise
//! `δ = p_f − r_GEO` becomes an unknown and `L_f` the parameter
//! ([`super::longitude_walk`] with [`LongitudeParam::Raise`]). Where the raise
//! continuation of [`super::cold`] meets a fold of its branch of extremals (`dδ/dL_f = 0`:
//! measured once per revolution, the Jacobian in `(λ₀, ν, L_f)` singular there), the
//! Jacobian in `(λ₀, ν, δ)` at fixed `L_f` stays regular, so walking `L_f` passes the fold
//! without a jump. Between two branches the path runs through extremals whose raise
//! *falls* with `L_f` (not minimum-time: more time for less raise, `ν_r` may turn
//! negative); the walk stops at the first `L_f` whose raise reaches the target, the
//! smallest transfer of the path that does (001's Algorithm 1 keeps the smallest
//! revolution count `N` for the same reason), and solves the free-`L_f` problem there.
//! The same walk, stopped by other rules, bridges a fold of the raise continuation
//! ([`bridge_fold`]).

use std::time::Instant;

use super::cold::{budget_spent, DeorbitCase, Here, PathStep};
use super::deorbit::{ActiveSet, Targets, Unknowns};
use super::longitude_walk::{Ended, LongitudeParam, LongitudeWalk, Measured, Point, Recorded};
use super::ocp::GeoOcp;
use crate::error::Error;
use crate::shoot::{SolveStats, Status};

/// First step, largest step and smallest step of the `L_f` walk, revolutions.
pub const REV_STEP: (f64, f64, f64) = (0.05, 0.25, 1e-3);

/// The raise walk in `L_f` of [`walk_revolutions`] on the problem of `ocp`, `targets`
/// and `active` from `case`'s start: its points carry the raise flown to, its path steps
/// (`revolutions`, value: the revolutions) the unconverged solves too.
fn revolutions_walk<'a>(
    case: &'a DeorbitCase,
    ocp: &'a GeoOcp,
    targets: Targets,
    active: ActiveSet,
) -> LongitudeWalk<'a> {
    LongitudeWalk {
        case,
        base: case.shooting(ocp, targets, active),
        param: LongitudeParam::Raise,
        measured: Measured::FlownRaise,
        steps: REV_STEP,
        name: "revolutions",
        recorded: Recorded::Revolutions,
        record_unconverged: true,
        back: false,
    }
}

/// The raise `p_f − r₀` of `h`, km.
fn raise(case: &DeorbitCase, h: &Here) -> f64 {
    h.flown.y_f[0] - case.y0()[0]
}

/// Walks `L_f` up from the converged free-`L_f` extremal `start` (free `e`, `κ = 0`, at
/// `A/m` of `ocp`) until the raise reaches `delta_target_km`, then solves the free-`L_f`
/// problem at that raise; returns it, or the last converged extremal with the reason the
/// walk stopped. Path steps `revolutions` (value: the revolutions) and, for the final
/// solve, `delta_rp_km`.
#[allow(clippy::too_many_arguments)]
pub(super) fn walk_revolutions(
    case: &DeorbitCase,
    ocp: &GeoOcp,
    targets: Targets,
    active: ActiveSet,
    start: Here,
    delta_target_km: f64,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
) -> Result<(Here, Option<String>), Error> {
    let walk = revolutions_walk(case, ocp, targets, active);
    let d0 = raise(case, &start);
    let reached = |_: &Point, (_, _, d): &Point| (*d >= delta_target_km).then_some(());
    let walked = walk.run(start, d0, reached, path, stats, deadline);
    let revs = walk.revolutions(walked.last.0);
    let h_min = REV_STEP.2;
    match walked.ended {
        Ended::Spent => Ok((walked.here, Some(budget_spent(case, "revolutions", revs)))),
        Ended::Stalled => Ok((
            walked.here,
            Some(format!(
                "the L_f continuation stalled at {revs:.6} revolutions (step below {h_min} rev)"
            )),
        )),
        Ended::Stopped(()) => {
            let h = walk.finish(&walked, delta_target_km, "delta_rp_km", path, stats)?;
            if h.status == Status::Converged {
                Ok((h, None))
            } else {
                Ok((
                    walked.here,
                    Some(format!(
                        "the raise target was passed at {revs:.6} revolutions, but the free-L_f solve there did not converge (|r| = {:.3e})",
                        h.norm
                    )),
                ))
            }
        }
    }
}

/// What a bridge over a fold found.
pub(super) enum Bridged {
    /// A guess for the free-`L_f` extremal at the raise asked for.
    Guess(Unknowns),
    /// A converged free-`L_f` extremal of the next branch at a larger raise (km).
    Landed(Box<Here>, f64),
}

/// Revolutions past the fold before a bridge accepts an extremal of the next branch.
pub const BRIDGE_MIN_REV: f64 = 0.1;
/// Revolutions past the fold after which a bridge gives up.
pub const BRIDGE_MAX_REV: f64 = 1.5;

/// Where a bridge's walk stopped.
enum Bridge {
    /// [`Bridged::Landed`] on the walk's last extremal, of this raise.
    Landed(f64),
    /// [`Bridged::Guess`].
    Guess(Unknowns),
    /// More than [`BRIDGE_MAX_REV`] past the fold.
    TooFar,
}

/// A guess on the next branch of the raise walk, found by walking `L_f` (the raise an
/// unknown) on from the extremal `fold` where the raise walk's branch ended: past the
/// fold the extremals at fixed `L_f` first *lower* the raise (their `δ(L_f)` turns back,
/// through negative values on the mirror branch that lowers `p`), and where they rise
/// above `value_km` again — at least [`BRIDGE_MIN_REV`] later — the unknowns there,
/// interpolated to `value_km`, are the guess for the free-`L_f` extremal at that raise.
/// `None` when no such extremal appears within [`BRIDGE_MAX_REV`] revolutions (or the
/// walk stalls or the budget is spent). Path steps `bridge_revolutions` (value: the
/// revolutions; converged steps only).
///
/// When the step that rises above `value_km` comes from the mirror branch (a raise below
/// zero before it) there is nothing to interpolate: the extremal reached is itself a
/// free-`L_f` extremal at its own raise, and the walk can resume there
/// ([`Bridged::Landed`]) if that raise is still below `limit_km`.
#[allow(clippy::too_many_arguments)]
pub(super) fn bridge_fold(
    case: &DeorbitCase,
    ocp: &GeoOcp,
    targets: Targets,
    active: ActiveSet,
    fold: &Here,
    value_km: f64,
    limit_km: f64,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
) -> Result<Option<Bridged>, Error> {
    let tau = std::f64::consts::TAU;
    // The walk of `walk_revolutions`, but for its points' raise (the unknown) and its
    // path steps (converged ones only).
    let walk = LongitudeWalk {
        measured: Measured::Unknown,
        name: "bridge_revolutions",
        record_unconverged: false,
        back: false,
        ..revolutions_walk(case, ocp, targets, active)
    };
    let lf_fold = fold.flown.l_f;
    let rule = |(lf_b, ub, db): &Point, (lf, u, d): &Point| {
        let (lf_b, lf, db, d) = (*lf_b, *lf, *db, *d);
        if d >= value_km && lf - lf_fold >= BRIDGE_MIN_REV * tau {
            if db <= 0.0 {
                if d < limit_km {
                    return Some(Bridge::Landed(d));
                }
                return Some(Bridge::Guess(walk.at(lf).unscale(u).0));
            }
            let w = if db < value_km {
                ((value_km - db) / (d - db)).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let lf_g = lf_b + w * (lf - lf_b);
            let u_g = ub + (u - ub) * w;
            return Some(Bridge::Guess(walk.at(lf_g).unscale(&u_g).0));
        }
        (lf - lf_fold > BRIDGE_MAX_REV * tau).then_some(Bridge::TooFar)
    };
    let walked = walk.run(fold.clone(), raise(case, fold), rule, path, stats, deadline);
    Ok(match walked.ended {
        Ended::Stopped(Bridge::Landed(d)) => Some(Bridged::Landed(Box::new(walked.here), d)),
        Ended::Stopped(Bridge::Guess(x)) => Some(Bridged::Guess(x)),
        Ended::Stopped(Bridge::TooFar) | Ended::Spent | Ended::Stalled => None,
    })
}
