//! Past a fold of the shadow-depth walk ([`super::averaged_solve`]): where the extremals'
//! branch turns in the depth `d` (`dd/dL_f = 0`, the Jacobian in `(λ₀, ν, L_f)` singular,
//! the walk's steps shrinking to nothing at a constant crossing count), the Jacobian in
//! `(λ₀, ν, d)` at fixed `L_f` stays regular. So the walk goes on in `L_f` with `d` an
//! unknown ([`DepthAtLongitude`]; [`super::longitude_walk`], the walk [`super::arc`]
//! makes with the raise): `L_f` up from the fold, `d` falling and rising again along the
//! branch, until `d` reaches the target; the free-`L_f` problem is then solved there.

use std::time::Instant;

use super::cold::{budget_spent, DeorbitCase, Here, PathStep};
use super::deorbit::{ActiveSet, Targets};
use super::longitude_walk::{
    Ended, LongitudeParam, LongitudeWalk, Measured, ParamAtLongitude, Point, Recorded,
};
use super::ocp::GeoOcp;
use crate::error::Error;
use crate::shoot::{SolveStats, Status};

/// The deorbit at fixed `L_f` with the shadow's depth an unknown: a [`ParamAtLongitude`]
/// built by [`ParamAtLongitude::depth`].
///
/// Unknowns (scaled): `λ(L₀)·σ` (as [`super::deorbit::DeorbitShooting`]), `d`, `ν_e`,
/// `ν_r`; residuals: the nine of `DeorbitShooting` flown at depth `d` (the rest of the
/// model its `ocp`'s).
pub type DepthAtLongitude<'a> = ParamAtLongitude<'a>;

/// First, largest and smallest step of the walk, revolutions.
const STEP_REV: (f64, f64, f64) = (0.02, 0.2, 1e-3);
/// The walk gives up when `d` falls this far below where it started (the branch leads
/// away from the target).
const MAX_FALL: f64 = 0.5;

/// Where the walk stopped.
enum Depth {
    /// At or past the target.
    Reached,
    /// More than [`MAX_FALL`] below the start.
    Fell,
}

/// Walks `L_f` up from `start`, the converged extremal at depth `d0` of `ocp` (its other
/// settings kept), with `d` an unknown, until `d` reaches `target`; then solves the
/// free-`L_f` problem at `target` from the interpolated guess. Returns that extremal, or
/// the last converged one with its depth and the reason the walk stopped. Path steps
/// `name` (value: the depth).
#[allow(clippy::too_many_arguments)]
pub(super) fn walk_past_fold(
    case: &DeorbitCase,
    ocp: &GeoOcp,
    pair: (Targets, ActiveSet),
    start: Here,
    (d0, target): (f64, f64),
    name: &'static str,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
) -> Result<(Here, f64, Option<String>), Error> {
    let walk = LongitudeWalk {
        case,
        base: case.shooting(ocp, pair.0, pair.1),
        param: LongitudeParam::Depth,
        measured: Measured::Unknown,
        steps: STEP_REV,
        name,
        recorded: Recorded::Value,
        record_unconverged: true,
        back: false,
    };
    let rule = |_: &Point, (_, _, d): &Point| {
        if *d >= target {
            Some(Depth::Reached)
        } else {
            (*d < d0 - MAX_FALL).then_some(Depth::Fell)
        }
    };
    let walked = walk.run(start, d0, rule, path, stats, deadline);
    let (lf, _, d) = walked.last;
    let h_min = STEP_REV.2;
    Ok(match walked.ended {
        Ended::Spent => (walked.here, d, Some(budget_spent(case, name, d))),
        Ended::Stalled => (
            walked.here,
            d,
            Some(format!(
                "{name} stalled at depth {d:.6}, L_f {:.6} rev (step below {h_min} rev)",
                walk.revolutions(lf)
            )),
        ),
        Ended::Stopped(Depth::Fell) => (
            walked.here,
            d,
            Some(format!(
                "{name}: the depth fell to {d:.4} along the branch past the fold at {d0:.4}"
            )),
        ),
        Ended::Stopped(Depth::Reached) => {
            let h = walk.finish(&walked, target, name, path, stats)?;
            if h.status == Status::Converged {
                (h, target, None)
            } else {
                (
                    walked.here,
                    d,
                    Some(format!(
                        "{name}: the free-L_f solve at depth {target} did not converge from the walk (|r| = {:.3e})",
                        h.norm
                    )),
                )
            }
        }
    })
}
