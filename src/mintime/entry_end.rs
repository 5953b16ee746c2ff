//! Past a shadow entry that a walk's final point runs into. As the shadow darkens
//! (the depth walk of [`super::averaged_solve`]), a transfer that ends lit just before
//! a shadow entry must end later, but its branch of free-`L_f` extremals cannot follow:
//! the final point meets the boundary, where `H(L_f) = 0` changes form, and every
//! formulation tried at the boundary itself stalls there (2018 winter, eq 43e, at depth
//! 0.534: README, seed 001). What does converge, well conditioned, is the transfer that
//! ends *on* one of the next few entries at the target depth ([`ActiveSet::entry`]: the
//! final point on `S(y_f, L_f) = 0` with a multiplier `μ`). Such a transfer usually ends
//! later than it needs to (`μ`'s sign says it would rather end earlier:
//! [`DeorbitFlown::corner_holds`] is false), so from it the final longitude is walked
//! back with the raise an unknown ([`LongitudeParam::Raise`]: at a fixed `L_f` the extremal's
//! raise is the largest that `L_f` affords) until that raise falls to the target, and the
//! free-`L_f` problem is solved there.
//!
//! [`DeorbitFlown::corner_holds`]: super::deorbit::DeorbitFlown::corner_holds

use std::time::Instant;

use super::cold::{record, solve_at, DeorbitCase, Here, PathStep};
use super::deorbit::{ActiveSet, Targets, Unknowns};
use super::longitude_walk::{Ended, LongitudeParam, LongitudeWalk, Measured, Recorded};
use super::ocp::GeoOcp;
use crate::error::Error;
use crate::shoot::{SolveStats, Status};

/// How many of the entries after the final point are tried as the end.
pub const ENTRIES_AHEAD: u32 = 3;
/// First, largest and smallest step of the walk back, revolutions.
const BACK_STEP_REV: (f64, f64, f64) = (0.015, 0.06, 1e-3);
/// How far back from the entry the walk goes before it gives up, revolutions.
const BACK_MAX_REV: f64 = 1.0;
/// The raise the entry end enters the walk back with, km (see [`walk_back`]).
const UNBOUNDED_KM: f64 = 1e12;

/// From the extremal `from` (at some depth, its flight ending lit after `entries`
/// shadow entries), the free-`L_f` extremal of `ocp` (the target depth) found through a
/// transfer that ends on a later entry (module docs); `None` when no entry end converges
/// or no walk back from one reaches the target. Path steps `shadow_entry_end` (value: the
/// entry's number), `entry_back_revolutions` (value: the revolutions) and
/// `entry_back_free` (value: the target raise, km).
///
/// # Errors
/// [`Error`] only when a solve cannot be set up.
#[allow(clippy::too_many_arguments)]
pub fn end_before_entry(
    case: &DeorbitCase,
    ocp: &GeoOcp,
    (targets, active): (Targets, ActiveSet),
    from: &Unknowns,
    entries: u32,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
) -> Result<Option<Here>, Error> {
    let tau = std::f64::consts::TAU;
    for j in 0..ENTRIES_AHEAD {
        if Instant::now() > deadline {
            return Ok(None);
        }
        let k = entries + 1 + j;
        let at_entry = ActiveSet {
            entry: Some(k),
            ..active
        };
        let guess = Unknowns {
            l_f: from.l_f + f64::from(j) * tau,
            ..*from
        };
        let it0 = stats.iterations;
        let Ok(end) = solve_at(ocp, case, targets, at_entry, &guess, stats) else {
            continue;
        };
        record(
            path,
            "shadow_entry_end",
            f64::from(k),
            &end,
            stats.iterations - it0,
            0.0,
            case,
        );
        if end.status != Status::Converged {
            continue;
        }
        let back = walk_back(case, ocp, (targets, active), end, path, stats, deadline)?;
        if back.is_some() {
            return Ok(back);
        }
    }
    Ok(None)
}

/// The walk back in `L_f` from the entry end `end` with the raise an unknown, then the
/// free-`L_f` solve where the raise falls to the target (module docs).
fn walk_back(
    case: &DeorbitCase,
    ocp: &GeoOcp,
    (targets, active): (Targets, ActiveSet),
    end: Here,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
) -> Result<Option<Here>, Error> {
    let target_km = targets.rp_min_km - case.y0()[0];
    let walk = LongitudeWalk {
        case,
        base: case.shooting(ocp, targets, active),
        param: LongitudeParam::Raise,
        measured: Measured::Unknown,
        steps: BACK_STEP_REV,
        name: "entry_back_revolutions",
        recorded: Recorded::Revolutions,
        record_unconverged: true,
        back: true,
    };
    let lf_end = end.flown.l_f;
    let too_far = BACK_MAX_REV * std::f64::consts::TAU;
    // The entry end is no extremal at a fixed L_f and has no raise of its own: it
    // enters as if its raise were unbounded, so the first point at or below the target
    // is the guess as it is.
    let walked = walk.run(
        end,
        UNBOUNDED_KM,
        |_, p| {
            if p.2 <= target_km {
                Some(true)
            } else {
                (lf_end - p.0 > too_far).then_some(false)
            }
        },
        path,
        stats,
        deadline,
    );
    if !matches!(walked.ended, Ended::Stopped(true)) {
        return Ok(None);
    }
    let h = walk.finish(&walked, target_km, "entry_back_free", path, stats)?;
    Ok((h.status == Status::Converged).then_some(h))
}
