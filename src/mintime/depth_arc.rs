//! Past a fold of the shadow-depth walk ([`super::averaged_solve`]): where the extremals'
//! branch turns in the depth `d` (`dd/dL_f = 0`, the Jacobian in `(λ₀, ν, L_f)` singular,
//! the walk's steps shrinking to nothing at a constant crossing count), the Jacobian in
//! `(λ₀, ν, d)` at fixed `L_f` stays regular. So the walk goes on in `L_f` with `d` an
//! unknown ([`DepthAtLongitude`], as [`super::arc`] does with the raise): `L_f` up from
//! the fold, `d` falling and rising again along the branch, until `d` reaches the
//! target; the free-`L_f` problem is then solved there.

use std::time::Instant;

use nalgebra::DVector;

use super::cold::{budget_spent, condition, gauss_newton, record, DeorbitCase, Here, PathStep};
use super::deorbit::{flight_options, ActiveSet, DeorbitFlown, DeorbitShooting, Targets};
use super::ocp::GeoOcp;
use crate::error::Error;
use crate::shoot::{solve_problem, ShootingProblem, Shot, SolveStats, Status};

/// The deorbit at fixed `L_f` with the shadow's depth an unknown.
///
/// Unknowns (scaled): `λ(L₀)·σ` (as [`DeorbitShooting`]), `d`, `ν_e`, `ν_r`; residuals:
/// the nine of [`DeorbitShooting`] flown at depth `d` (the rest of the model `ocp`'s).
pub struct DepthAtLongitude<'a> {
    pub ocp: &'a GeoOcp,
    pub case: &'a DeorbitCase,
    pub pair: (Targets, ActiveSet),
    pub l_f: f64,
}

impl DepthAtLongitude<'_> {
    fn shooting<'b>(&self, ocp: &'b GeoOcp) -> DeorbitShooting<'b> {
        DeorbitShooting {
            ocp,
            l0: self.case.l0_rad,
            y0: self.case.y0(),
            targets: self.pair.0,
            active: self.pair.1,
            ode: flight_options(self.case.rtol),
        }
    }

    /// The free-`L_f` problem's scaled unknowns with `u[6]` this `L_f`, and `d`.
    fn split(&self, u: &DVector<f64>) -> (DVector<f64>, f64) {
        let mut v = u.clone();
        v[6] = (self.l_f - self.case.l0_rad) / std::f64::consts::TAU;
        (v, u[6])
    }
}

impl ShootingProblem for DepthAtLongitude<'_> {
    type Flown = DeorbitFlown;
    fn n_unknowns(&self) -> usize {
        9
    }
    fn flight(
        &self,
        u: &DVector<f64>,
        stats: &mut SolveStats,
    ) -> Result<Shot<DeorbitFlown>, Error> {
        let (v, d) = self.split(u);
        let mut ocp = self.ocp.clone();
        ocp.model.shadow_depth = d;
        self.shooting(&ocp).flight(&v, stats)
    }
    fn fd_steps(&self, u: &DVector<f64>, rel: f64) -> Vec<f64> {
        u.iter().map(|x| rel * x.abs().max(1.0)).collect()
    }
}

/// First, largest and smallest step of the walk, revolutions.
const STEP_REV: (f64, f64, f64) = (0.02, 0.2, 1e-3);
/// The walk gives up when `d` falls this far below where it started (the branch leads
/// away from the target).
const MAX_FALL: f64 = 0.5;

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
    let tau = std::f64::consts::TAU;
    let at = |l_f: f64| DepthAtLongitude {
        ocp,
        case,
        pair,
        l_f,
    };
    let scaled = |p: &DepthAtLongitude, h: &Here, d: f64| {
        let mut u = p.shooting(ocp).scale_unknowns(&h.u);
        u[6] = d;
        u
    };
    let first = at(start.flown.l_f);
    let mut pts = vec![(start.flown.l_f, scaled(&first, &start, d0), d0)];
    let mut here = start;
    let (h0, h_max, h_min) = STEP_REV;
    let mut h = h0 * tau;
    loop {
        // `pts` starts with the fold's point and only grows.
        let Some((lf_b, ub, db)) = pts.last().cloned() else {
            return Ok((here, d0, Some(format!("{name}: no point to walk from"))));
        };
        if Instant::now() > deadline {
            return Ok((here, db, Some(budget_spent(case, name, db))));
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
        let mut ok = false;
        if let Ok(s) = solve_problem(&pb, guess, &gauss_newton(case), stats) {
            let (v, d) = pb.split(&s.unknowns);
            let h_here = Here {
                u: pb.shooting(ocp).unscale(&v),
                flown: s.shot.flown,
                residual: s.shot.residual,
                norm: s.residual_norm,
                status: s.status,
                condition: condition(&s.rank.singular_values),
            };
            record(path, name, d, &h_here, stats.iterations - it0, 0.0, case);
            if h_here.status == Status::Converged {
                ok = true;
                pts.push((lf, s.unknowns, d));
                here = h_here;
                if stats.iterations - it0 <= 5 {
                    h = (h * 1.5).min(h_max * tau);
                }
                if d >= target {
                    return finish_at_depth(case, ocp, pair, &pts, target, here, name, path, stats);
                }
                if d < d0 - MAX_FALL {
                    return Ok((
                        here,
                        d,
                        Some(format!(
                            "{name}: the depth fell to {d:.4} along the branch past the fold at {d0:.4}"
                        )),
                    ));
                }
            }
        }
        if !ok {
            h *= 0.5;
            if h < h_min * tau {
                let d = pts.last().map_or(d0, |p| p.2);
                return Ok((
                    here,
                    d,
                    Some(format!(
                        "{name} stalled at depth {d:.6}, L_f {:.6} rev (step below {h_min} rev)",
                        (pts.last().map_or(lf_b, |p| p.0) - case.l0_rad) / tau
                    )),
                ));
            }
        }
    }
}

/// The free-`L_f` extremal at depth `target` from the two walk points that bracket it.
#[allow(clippy::too_many_arguments)]
fn finish_at_depth(
    case: &DeorbitCase,
    ocp: &GeoOcp,
    pair: (Targets, ActiveSet),
    pts: &[(f64, DVector<f64>, f64)],
    target: f64,
    last: Here,
    name: &'static str,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
) -> Result<(Here, f64, Option<String>), Error> {
    let n = pts.len();
    let (lf_b, ub, db) = &pts[n - 1];
    let (lf, u) = match pts.get(n.wrapping_sub(2)) {
        Some((lf_a, ua, da)) if n >= 2 && (db - da).abs() > 0.0 => {
            let w = ((target - da) / (db - da)).clamp(0.0, 1.0);
            (lf_a + w * (lf_b - lf_a), ua + (ub - ua) * w)
        }
        _ => (*lf_b, ub.clone()),
    };
    let p = DepthAtLongitude {
        ocp,
        case,
        pair,
        l_f: lf,
    };
    let (v, _) = p.split(&u);
    let guess = p.shooting(ocp).unscale(&v);
    let mut at_target = ocp.clone();
    at_target.model.shadow_depth = target;
    let it0 = stats.iterations;
    let h = super::cold::solve_at(&at_target, case, pair.0, pair.1, &guess, stats)?;
    record(path, name, target, &h, stats.iterations - it0, 0.0, case);
    if h.status == Status::Converged {
        Ok((h, target, None))
    } else {
        Ok((
            last,
            *db,
            Some(format!(
                "{name}: the free-L_f solve at depth {target} did not converge from the walk (|r| = {:.3e})",
                h.norm
            )),
        ))
    }
}
