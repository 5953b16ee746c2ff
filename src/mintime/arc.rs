//! Continuation in the final true longitude `L_f` (the revolutions): the raise
//! `δ = p_f − r_GEO` becomes an unknown and `L_f` the parameter. Where the raise
//! continuation of [`super::cold`] meets a fold of its branch of extremals (`dδ/dL_f = 0`:
//! measured once per revolution, the Jacobian in `(λ₀, ν, L_f)` singular there), the
//! Jacobian in `(λ₀, ν, δ)` at fixed `L_f` stays regular, so walking `L_f` passes the fold
//! without a jump. Between two branches the path runs through extremals whose raise
//! *falls* with `L_f` (not minimum-time: more time for less raise, `ν_r` may turn
//! negative); the walk stops at the first `L_f` whose raise reaches the target, the
//! smallest transfer of the path that does (001's Algorithm 1 keeps the smallest
//! revolution count `N` for the same reason), and solves the free-`L_f` problem there.

use std::time::Instant;

use nalgebra::DVector;

use super::cold::{
    budget_spent, condition, gauss_newton, record, solve_at, DeorbitCase, Here, PathStep,
};
use super::deorbit::{
    flight_options, ActiveSet, DeorbitFlown, DeorbitShooting, Targets, Unknowns, RP_SCALE_KM,
};
use super::ocp::GeoOcp;
use crate::error::Error;
use crate::shoot::{solve_problem, ShootingProblem, Shot, SolveStats, Status};

/// The deorbit's free-`e` raise at fixed `L_f` with the raise `δ` an unknown.
///
/// Unknowns (scaled): `λ(L₀)·σ` (as [`DeorbitShooting`]), `ν_e`, `ν_r`, `δ/R`; residuals:
/// the nine of [`DeorbitShooting`] with `r_p,min = r₀ + δ` (`r₀` the initial `p`).
#[derive(Debug, Clone)]
pub struct RaiseAtLongitude<'a> {
    pub base: DeorbitShooting<'a>,
    pub l_f: f64,
}

impl RaiseAtLongitude<'_> {
    fn with_raise(&self, delta_km: f64) -> DeorbitShooting<'_> {
        DeorbitShooting {
            targets: Targets {
                rp_min_km: self.base.y0[0] + delta_km,
                ..self.base.targets
            },
            ..self.base.clone()
        }
    }

    /// Scaled unknowns of `x` (its `l_f` ignored) and the raise `delta_km`.
    pub fn scale(&self, x: &Unknowns, delta_km: f64) -> DVector<f64> {
        let mut u = self.base.scale_unknowns(x);
        u[6] = delta_km / RP_SCALE_KM;
        u
    }

    /// The unknowns of the free-`L_f` problem (with this `L_f`) and the raise, km.
    pub fn unscale(&self, u: &DVector<f64>) -> (Unknowns, f64) {
        let mut v = u.clone();
        v[6] = (self.l_f - self.base.l0) / std::f64::consts::TAU;
        (self.base.unscale(&v), u[6] * RP_SCALE_KM)
    }
}

impl ShootingProblem for RaiseAtLongitude<'_> {
    type Flown = DeorbitFlown;
    fn n_unknowns(&self) -> usize {
        9
    }
    fn flight(
        &self,
        u: &DVector<f64>,
        stats: &mut SolveStats,
    ) -> Result<Shot<DeorbitFlown>, Error> {
        let (x, delta) = self.unscale(u);
        let pb = self.with_raise(delta);
        pb.flight(&pb.scale_unknowns(&x), stats)
    }
    fn fd_steps(&self, u: &DVector<f64>, rel: f64) -> Vec<f64> {
        u.iter().map(|x| rel * x.abs().max(1.0)).collect()
    }
}

/// First step, largest step and smallest step of the `L_f` walk, revolutions.
pub const REV_STEP: (f64, f64, f64) = (0.05, 0.25, 1e-3);

/// Walks `L_f` up from the converged free-`L_f` extremal `start` (free `e`, `κ = 0`, at
/// `A/m` of `ocp`) until the raise reaches `delta_target_km`, then solves the free-`L_f`
/// problem at that raise; returns it, or the last converged extremal with the reason the
/// walk stopped.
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
    let tau = std::f64::consts::TAU;
    let l0 = case.l0_rad;
    let base = deorbit_shooting(case, ocp, targets, active);
    let at = |l_f: f64| RaiseAtLongitude {
        base: base.clone(),
        l_f,
    };
    let raise = |h: &Here| h.flown.y_f[0] - case.y0()[0];
    // Converged points (L_f, scaled unknowns, raise).
    let first = at(start.flown.l_f);
    let mut pts = vec![(
        start.flown.l_f,
        first.scale(&start.u, raise(&start)),
        raise(&start),
    )];
    let mut here = start;
    let (h0, h_max, h_min) = REV_STEP;
    let mut h = h0 * tau;
    loop {
        if Instant::now() > deadline {
            return Ok((
                here,
                Some(budget_spent(case, "revolutions", revs(&pts, l0))),
            ));
        }
        let (lf_b, ub, _) = pts.last().cloned().expect("a point");
        let lf = lf_b + h;
        let guess = match pts.len() {
            1 => ub.clone(),
            n => {
                let (lf_a, ua, _) = &pts[n - 2];
                &ub + (&ub - ua) * (h / (lf_b - lf_a))
            }
        };
        let pb = at(lf);
        let it0 = stats.iterations;
        let trial = solve_problem(&pb, guess, &gauss_newton(case), stats);
        let ok = match trial {
            Ok(s) => {
                let (u, _) = pb.unscale(&s.unknowns);
                let h_here = Here {
                    u,
                    flown: s.shot.flown,
                    residual: s.shot.residual,
                    norm: s.residual_norm,
                    status: s.status,
                    condition: condition(&s.rank.singular_values),
                };
                let converged = h_here.status == Status::Converged;
                record(
                    path,
                    "revolutions",
                    (lf - l0) / tau,
                    &h_here,
                    stats.iterations - it0,
                    0.0,
                    case,
                );
                if converged {
                    let d = raise(&h_here);
                    pts.push((lf, s.unknowns, d));
                    here = h_here;
                    if stats.iterations - it0 <= 5 {
                        h = (h * 1.5).min(h_max * tau);
                    }
                    if d >= delta_target_km {
                        return finish_at_target(
                            case,
                            ocp,
                            targets,
                            active,
                            &pts,
                            delta_target_km,
                            here,
                            path,
                            stats,
                        );
                    }
                }
                converged
            }
            Err(_) => false,
        };
        if !ok {
            h *= 0.5;
            if h < h_min * tau {
                return Ok((
                    here,
                    Some(format!(
                        "the L_f continuation stalled at {:.6} revolutions (step below {h_min} rev)",
                        revs(&pts, l0)
                    )),
                ));
            }
        }
    }
}

/// The deorbit shooting problem from `case`'s start, on which both walks vary `L_f`.
fn deorbit_shooting<'a>(
    case: &DeorbitCase,
    ocp: &'a GeoOcp,
    targets: Targets,
    active: ActiveSet,
) -> DeorbitShooting<'a> {
    DeorbitShooting {
        ocp,
        l0: case.l0_rad,
        y0: case.y0(),
        targets,
        active,
        ode: flight_options(case.rtol),
    }
}

fn revs(pts: &[(f64, DVector<f64>, f64)], l0: f64) -> f64 {
    pts.last()
        .map_or(0.0, |p| (p.0 - l0) / std::f64::consts::TAU)
}

/// The free-`L_f` extremal at the target raise, from the two points of the walk that
/// bracket it (linear interpolation in `L_f` and the unknowns).
#[allow(clippy::too_many_arguments)]
fn finish_at_target(
    case: &DeorbitCase,
    ocp: &GeoOcp,
    targets: Targets,
    active: ActiveSet,
    pts: &[(f64, DVector<f64>, f64)],
    delta_target_km: f64,
    last: Here,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
) -> Result<(Here, Option<String>), Error> {
    let n = pts.len();
    let (lf_b, ub, db) = &pts[n - 1];
    let guess_b = RaiseAtLongitude {
        base: DeorbitShooting {
            ocp,
            l0: case.l0_rad,
            y0: case.y0(),
            targets,
            active,
            ode: flight_options(case.rtol),
        },
        l_f: *lf_b,
    };
    let (mut g, _) = guess_b.unscale(ub);
    if n >= 2 {
        let (lf_a, ua, da) = &pts[n - 2];
        let w = ((delta_target_km - da) / (db - da)).clamp(0.0, 1.0);
        let lf = lf_a + w * (lf_b - lf_a);
        let u = ua + (ub - ua) * w;
        g = RaiseAtLongitude {
            l_f: lf,
            ..guess_b.clone()
        }
        .unscale(&u)
        .0;
    }
    let t = Targets {
        rp_min_km: case.y0()[0] + delta_target_km,
        ..targets
    };
    let it0 = stats.iterations;
    let h = solve_at(ocp, case, t, active, &g, stats)?;
    record(
        path,
        "delta_rp_km",
        delta_target_km,
        &h,
        stats.iterations - it0,
        0.0,
        case,
    );
    if h.status == Status::Converged {
        Ok((h, None))
    } else {
        Ok((
            last,
            Some(format!(
                "the raise target was passed at {:.6} revolutions, but the free-L_f solve there did not converge (|r| = {:.3e})",
                (lf_b - case.l0_rad) / std::f64::consts::TAU,
                h.norm
            )),
        ))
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

/// A guess on the next branch of the raise walk, found by walking `L_f` (the raise an
/// unknown) on from the extremal `fold` where the raise walk's branch ended: past the
/// fold the extremals at fixed `L_f` first *lower* the raise (their `δ(L_f)` turns back,
/// through negative values on the mirror branch that lowers `p`), and where they rise
/// above `value_km` again — at least [`BRIDGE_MIN_REV`] later — the unknowns there,
/// interpolated to `value_km`, are the guess for the free-`L_f` extremal at that raise.
/// `None` when no such extremal appears within [`BRIDGE_MAX_REV`] revolutions.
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
    let l0 = case.l0_rad;
    let r0 = case.y0()[0];
    let base = deorbit_shooting(case, ocp, targets, active);
    let at = |l_f: f64| RaiseAtLongitude {
        base: base.clone(),
        l_f,
    };
    let lf_fold = fold.flown.l_f;
    let d_fold = fold.flown.y_f[0] - r0;
    let mut pts = vec![(lf_fold, at(lf_fold).scale(&fold.u, d_fold), d_fold)];
    let (h0, h_max, h_min) = REV_STEP;
    let mut h = h0 * tau;
    while Instant::now() <= deadline {
        let (lf_b, ub, db) = pts.last().cloned().expect("a point");
        if lf_b - lf_fold > BRIDGE_MAX_REV * tau {
            return Ok(None);
        }
        let lf = lf_b + h;
        let guess = match pts.len() {
            1 => ub.clone(),
            n => {
                let (lf_a, ua, _) = &pts[n - 2];
                &ub + (&ub - ua) * (h / (lf_b - lf_a))
            }
        };
        let pb = at(lf);
        let it0 = stats.iterations;
        let ok = match solve_problem(&pb, guess, &gauss_newton(case), stats) {
            Ok(s) if s.status == Status::Converged => {
                let (u, d) = pb.unscale(&s.unknowns);
                let here = Here {
                    u,
                    flown: s.shot.flown,
                    residual: s.shot.residual,
                    norm: s.residual_norm,
                    status: s.status,
                    condition: condition(&s.rank.singular_values),
                };
                record(
                    path,
                    "bridge_revolutions",
                    (lf - l0) / tau,
                    &here,
                    stats.iterations - it0,
                    0.0,
                    case,
                );
                if d >= value_km && lf - lf_fold >= BRIDGE_MIN_REV * tau {
                    if db <= 0.0 {
                        if d < limit_km {
                            return Ok(Some(Bridged::Landed(Box::new(here), d)));
                        }
                        let (x, _) = at(lf).unscale(&s.unknowns);
                        return Ok(Some(Bridged::Guess(x)));
                    }
                    let w = if db < value_km {
                        ((value_km - db) / (d - db)).clamp(0.0, 1.0)
                    } else {
                        1.0
                    };
                    let lf_g = lf_b + w * (lf - lf_b);
                    let u_g = &ub + (&s.unknowns - &ub) * w;
                    let (x, _) = at(lf_g).unscale(&u_g);
                    return Ok(Some(Bridged::Guess(x)));
                }
                pts.push((lf, s.unknowns, d));
                if stats.iterations - it0 <= 5 {
                    h = (h * 1.5).min(h_max * tau);
                }
                true
            }
            _ => false,
        };
        if !ok {
            h *= 0.5;
            if h < h_min * tau {
                return Ok(None);
            }
        }
    }
    Ok(None)
}
