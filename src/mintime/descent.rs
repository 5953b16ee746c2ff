//! The revolution descent that ends every converged deorbit of the averaged route: a
//! many-revolution minimum-time transfer has an extremal for each of a range of
//! revolution counts, and the continuation lands on one of them, not always the fastest
//! (001's Algorithm 1 searches its revolution count `N` for the same reason). From the
//! converged extremal the full shooting is re-solved with the final longitude's guess
//! moved by each of [`DESCENT_REV`] revolutions, the costates kept; the first guess
//! that converges to a shorter transfer becomes the extremal and the search starts again
//! from it, until no guess improves (or [`MAX_DESCENTS`], or the budget). Each accepted
//! step is a path step `descend_revolutions` whose value is the revolutions it moved.
//!
//! Measured on the 2018 vernal case with `raise_bound = "semi_latus_rectum"` (README,
//! seed 001): the averaged route's extremal at 56.18 d was followed by ones at 55.54 d and
//! 54.66 d, where every guess of fewer revolutions fell short of the raise.

use std::time::Instant;

use super::cold::{record, solve_at, DeorbitCase, Here, PathStep};
use super::deorbit::{ActiveSet, Targets, Unknowns};
use crate::error::Error;
use crate::shoot::{SolveStats, Status};

/// Revolutions the final longitude's guess is moved by, in the order tried (a guess half
/// a revolution later has converged to a shorter transfer: the 56.18 → 55.54 d step
/// below).
pub const DESCENT_REV: [f64; 6] = [-1.0, -0.5, 0.5, -1.5, -2.0, 1.0];
/// Most accepted descents of one solve.
pub const MAX_DESCENTS: usize = 12;
/// Shortest improvement accepted, days.
const MIN_GAIN_DAYS: f64 = 1e-6;

/// Descends from the converged `here` of `case` at A/m `am` with `pair` fixed (module
/// docs); returns the fastest extremal found (`here` itself when no guess improves).
///
/// # Errors
/// [`Error`] only when a guess cannot be set up; a guess whose flight fails is skipped.
pub fn descend(
    case: &DeorbitCase,
    am: f64,
    pair: (Targets, ActiveSet),
    here: Here,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
) -> Result<Here, Error> {
    if here.status != Status::Converged {
        return Ok(here);
    }
    let ocp = case.ocp(am);
    let mut best = here;
    for _ in 0..MAX_DESCENTS {
        let mut improved = None;
        for dn in DESCENT_REV {
            if Instant::now() > deadline {
                return Ok(best);
            }
            let guess = Unknowns {
                l_f: best.u.l_f + dn * std::f64::consts::TAU,
                ..best.u
            };
            if guess.l_f <= case.l0_rad + 0.25 * std::f64::consts::TAU {
                continue;
            }
            let it0 = stats.iterations;
            let Ok(h) = solve_at(&ocp, case, pair.0, pair.1, &guess, stats) else {
                continue;
            };
            let gain_days = (best.flown.y_f[5] - h.flown.y_f[5]) / 86400.0;
            let forward = h.u.l_f > case.l0_rad && h.flown.y_f[5] > 0.0;
            if h.status == Status::Converged && forward && gain_days > MIN_GAIN_DAYS {
                let moved = (h.u.l_f - best.u.l_f) / std::f64::consts::TAU;
                record(
                    path,
                    "descend_revolutions",
                    moved,
                    &h,
                    stats.iterations - it0,
                    moved,
                    case,
                );
                improved = Some(h);
                break;
            }
        }
        match improved {
            Some(h) => best = h,
            None => break,
        }
    }
    Ok(best)
}
