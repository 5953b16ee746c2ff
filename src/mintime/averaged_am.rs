//! The averaged deorbit walked down in the area-to-mass ratio: the continuation's last
//! stage when the case starts it at a larger A/m (`start_area_to_mass_m2_kg`).
//!
//! At A/m 1 the `e_max` stage is slow: from the free `e_f` ≈ 0.0051 (26.4 revolutions) the
//! averaged solves need more iterations per step as `e_max` falls (4 a step down to
//! 0.0046, 7–13 from 0.0045 at 28.5 revolutions on, the Jacobian's condition growing from
//! 5e3 to 8e4), while at A/m 30 the same stages reach 001's targets in under a minute
//! (5.84 revolutions). The averaged problem has no windows in `L_f`, so the extremal at
//! the full targets can be carried from A/m 30 down to the case's A/m: each step is a
//! factor in A/m (the first [`AM_FACTOR`]`.0`), the guess the secant through the last two
//! extremals in `ln(A/m)` (the first step scales the revolutions by the A/m ratio: the
//! transfer time goes roughly as 1/(A/m)), a step that converges within [`AM_GROW_ITERATIONS`]
//! Gauss–Newton iterations lets the next factor grow (`f^1.3`, at most [`AM_FACTOR`]`.1`), a failed
//! step takes its square root.

use std::time::Instant;

use super::averaged_cold::{solve_averaged_at, AveragedRoute};
use super::cold::{budget_spent, record, DeorbitCase, Here, PathStep};
use super::deorbit::{ActiveSet, Targets, Unknowns};
use crate::error::Error;
use crate::shoot::{SolveStats, Status};

/// The first A/m factor per step and the smallest (largest stride) allowed.
pub const AM_FACTOR: (f64, f64) = (0.8, 0.5);
/// Iterations within which a converged step lets the next factor grow. At 4 the walk
/// (vernal, no eclipses, A/m 30 → 1) kept factors of 0.91–0.96 from A/m 6 on, where most
/// steps took 5–7 iterations (30 → 2.29 in 1815 s); at 5 its factors stayed near 0.69.
pub const AM_GROW_ITERATIONS: u64 = 5;
/// A step factor closer to 1 than this ends the walk as stalled.
pub const AM_FACTOR_MIN_STEP: f64 = 0.99;
/// Residual tolerance of the walk's averaged solves, at least: the longer averaged flights
/// do not get much below it (A/m 1 vernal, no eclipses, route tol 1e-7: Gauss–Newton ended
/// at 1.2e-7 and 1.5e-7 after 8 and 14 iterations at A/m 4.27 and 4.21, 35 days; at tol
/// 1e-6 the step to A/m 1.323, 84 days, ended at 1.05e-6 after 15 iterations and was
/// thrown away), and the walk's extremals are only guesses (the full shooting after it is
/// held to the case's `tol_residual`).
pub const AM_WALK_TOL: f64 = 3e-6;

/// The unknowns extrapolated from `(x_b, x)` at `(s_b, s)` to `s_next` (linear in `s`).
pub fn secant(xb: &Unknowns, sb: f64, x: &Unknowns, s: f64, s_next: f64) -> Unknowns {
    let w = (s_next - s) / (s - sb);
    let m = |a: f64, b: f64| b + w * (b - a);
    Unknowns {
        lam0: std::array::from_fn(|j| m(xb.lam0[j], x.lam0[j])),
        l_f: m(xb.l_f, x.l_f),
        nu_e: m(xb.nu_e, x.nu_e),
        nu_rp: m(xb.nu_rp, x.nu_rp),
    }
}

/// The A/m walk's state after a converged step: what it needs to go on.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AmWalk {
    /// The A/m and unknowns of the step before (the secant's other point).
    pub previous: Option<(f64, Unknowns)>,
    /// The A/m factor of the next step.
    pub factor: f64,
}

/// The walk's state at its start: no secant yet, the first factor.
pub fn first_walk() -> AmWalk {
    AmWalk {
        previous: None,
        factor: AM_FACTOR.0,
    }
}

/// A converged extremal of the A/m walk and what the walk needs to go on from it.
pub struct WalkPoint<'a> {
    pub area_to_mass_m2_kg: f64,
    pub here: &'a Here,
    pub walk: AmWalk,
    pub targets: Targets,
    pub active: ActiveSet,
}

/// Called after every converged step with the point, the path and the work counts (the
/// checkpoint's writer); an error ends the walk.
pub type OnStep<'a> = dyn FnMut(&WalkPoint, &[PathStep], &SolveStats) -> Result<(), Error> + 'a;

/// An [`OnStep`] that keeps nothing (no checkpoint).
pub fn no_checkpoint(_: &WalkPoint, _: &[PathStep], _: &SolveStats) -> Result<(), Error> {
    Ok(())
}

/// Walks the averaged extremal `start` (converged at `targets`, `active`, A/m `am_from`,
/// the walk in state `walk`: [`first_walk`] or a checkpoint's) down to A/m `am_to`
/// (module docs). Path steps are named `avg_area_to_mass_m2_kg`. Returns the last
/// converged extremal, its A/m and why the walk stopped short (`None`: it reached
/// `am_to`). A step whose guess cannot be flown counts as a failed step.
///
/// # Errors
/// What `on_step` returns.
#[allow(clippy::too_many_arguments)]
pub fn walk_area_to_mass(
    case: &DeorbitCase,
    route: &AveragedRoute,
    (targets, active): (Targets, ActiveSet),
    start: Here,
    (am_from, am_to): (f64, f64),
    walk: AmWalk,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
    on_step: &mut OnStep,
) -> Result<(Here, f64, Option<String>), Error> {
    let l0 = case.l0_rad;
    let route = walk_route(route);
    let factor_max = AM_FACTOR.1;
    let mut factor = walk.factor;
    let mut am = am_from;
    let mut here = start;
    let mut prev = walk.previous;
    while am > am_to * (1.0 + 1e-12) {
        if Instant::now() > deadline {
            let why = budget_spent(case, "avg_area_to_mass_m2_kg", am);
            return Ok((here, am, Some(why)));
        }
        let next = (am * factor).max(am_to);
        let guess = match &prev {
            Some((pa, ua)) => secant(ua, pa.ln(), &here.u, am.ln(), next.ln()),
            None => Unknowns {
                l_f: l0 + (here.u.l_f - l0) * am / next,
                ..here.u
            },
        };
        let ocp = case.ocp(next);
        let it0 = stats.iterations;
        let trial = solve_averaged_at(&ocp, case, &route, targets, active, &guess, stats);
        let it = stats.iterations - it0;
        match trial {
            Ok(h) if h.status == Status::Converged => {
                record(path, "avg_area_to_mass_m2_kg", next, &h, it, 0.0, case);
                prev = Some((am, here.u));
                here = h;
                am = next;
                if it <= AM_GROW_ITERATIONS {
                    factor = factor.powf(1.3).max(factor_max);
                }
                let point = WalkPoint {
                    area_to_mass_m2_kg: am,
                    here: &here,
                    walk: AmWalk {
                        previous: prev,
                        factor,
                    },
                    targets,
                    active,
                };
                on_step(&point, path, stats)?;
            }
            other => {
                if let Ok(h) = &other {
                    record(path, "avg_area_to_mass_m2_kg", next, h, it, 0.0, case);
                }
                factor = factor.sqrt();
                if factor > AM_FACTOR_MIN_STEP {
                    let why = format!(
                        "the averaged A/m walk stalled at {am} m²/kg (step factor above {AM_FACTOR_MIN_STEP})"
                    );
                    return Ok((here, am, Some(why)));
                }
            }
        }
    }
    Ok((here, am, None))
}

/// The route of the walk's solves: the case's, its tolerance at least [`AM_WALK_TOL`].
pub fn walk_route(route: &AveragedRoute) -> AveragedRoute {
    AveragedRoute {
        tol: route.tol.max(AM_WALK_TOL),
        ..*route
    }
}
