//! The averaged deorbit's `e_max` stage as a walk in the revolutions: at fixed `L_f` the
//! averaged problem with both constraints active and `e_max` an unknown (in the place of
//! `L_f`), walked up in `L_f` with a secant predictor until `e_max` falls to the case's;
//! then one solve of the ordinary averaged problem (`e_max` fixed, `L_f` free) from the
//! guess interpolated there.
//!
//! Walking `e_max` down at free `L_f` is steep near the case's target (`t_f` grows from 26
//! to 89 days at A/m 1 while `e_max` falls from ≈ 0.005 to 0.003); at fixed `L_f` the
//! reachable `e_max` is a smooth function of the revolutions (the averaged `H` has no
//! windows), so the steps can be large. Not at the free-`e` end itself: there `ν_e = 0 =
//! dt_f/de_max`, so `dL_f/de_max = 0` and the fixed-`L_f` problem is singular (measured:
//! Jacobian condition 1.7e6 and no convergence on the first step from it, A/m 1). The walk
//! therefore starts from an extremal a little way down `e_max` at free `L_f`
//! ([`START_FRACTION`] of the way, where `dL_f/de_max` is large).

use std::time::Instant;

use nalgebra::DVector;

use super::average::AveragedShooting;
use super::averaged_cold::{averaged_problem, solve_averaged_at, AveragedRoute};
use super::cold::{budget_spent, gauss_newton, record, DeorbitCase, Here, PathStep};
use super::deorbit::{ActiveSet, DeorbitFlown, Targets, Unknowns};
use super::ocp::GeoOcp;
use crate::error::Error;
use crate::shoot::Status;
use crate::shoot::{solve_problem, GaussNewton, ShootError, ShootingProblem, Shot, SolveStats};

/// Scale of the `e_max` unknown.
pub const E_SCALE: f64 = 3e-3;
/// Fraction of the way from the free `e_f` to the target that `e_max` is walked at free
/// `L_f` before the walk in `L_f` takes over.
pub const START_FRACTION: f64 = 0.1;
/// First step, largest step and smallest step of the walk, revolutions.
pub const AVG_REV_STEP: (f64, f64, f64) = (0.5, 8.0, 0.01);

/// The averaged deorbit at fixed `L_f` with `e_max` an unknown, both constraints active.
///
/// Unknowns (scaled): `λ(L₀)·σ`, `e_max/E_SCALE`, `ν_e`, `ν_r`; residuals: the nine of
/// [`super::deorbit::DeorbitShooting`], flown with the averaged dynamics.
#[derive(Debug, Clone)]
pub struct EmaxAtLongitude<'a> {
    pub avg: AveragedShooting<'a>,
    pub l_f: f64,
}

impl EmaxAtLongitude<'_> {
    fn with_e_max(&self, e_max: f64) -> AveragedShooting<'_> {
        let mut pb = self.avg.clone();
        pb.base.targets.e_max = e_max;
        pb
    }

    /// Scaled unknowns of `x` (its `l_f` ignored) and `e_max`.
    pub fn scale(&self, x: &Unknowns, e_max: f64) -> DVector<f64> {
        let mut u = self.avg.base.scale_unknowns(x);
        u[6] = e_max / E_SCALE;
        u
    }

    /// The unknowns of the free-`L_f` problem (with this `L_f`) and `e_max`.
    pub fn unscale(&self, u: &DVector<f64>) -> (Unknowns, f64) {
        let mut v = u.clone();
        v[6] = (self.l_f - self.avg.base.l0) / std::f64::consts::TAU;
        (self.avg.base.unscale(&v), u[6] * E_SCALE)
    }
}

impl ShootingProblem for EmaxAtLongitude<'_> {
    type Flown = DeorbitFlown;
    fn n_unknowns(&self) -> usize {
        9
    }
    fn flight(
        &self,
        u: &DVector<f64>,
        stats: &mut SolveStats,
    ) -> Result<Shot<DeorbitFlown>, Error> {
        let (x, e_max) = self.unscale(u);
        if e_max.is_nan() || e_max <= 0.0 {
            return Err(ShootError::Unphysical {
                what: "e_max unknown of the averaged L_f walk",
                value: e_max,
            }
            .into());
        }
        let pb = self.with_e_max(e_max);
        pb.flight(&pb.base.scale_unknowns(&x), stats)
    }
    fn fd_steps(&self, u: &DVector<f64>, rel: f64) -> Vec<f64> {
        u.iter().map(|x| rel * x.abs().max(1.0)).collect()
    }
}

/// One converged point of the walk: `L_f`, scaled unknowns, `e_max`.
type Point = (f64, DVector<f64>, f64);

/// Walks `L_f` up from the converged averaged extremal `start` (at `targets`, both
/// constraints active, `e_max` above `e_target` and away from the free `e_f`: module
/// docs) until the reachable `e_max` falls to `e_target`, then solves the
/// averaged problem at `e_max = e_target` with `L_f` free. Path steps are named
/// `avg_lf_e_max` (value: the `e_max` reached at that `L_f`) and `avg_e_max` (the polish).
/// Returns the last extremal, its targets and why the walk stopped short (`None`: it
/// reached `e_target`).
///
/// # Errors
/// [`Error`] when the polish cannot be flown.
#[allow(clippy::too_many_arguments)]
pub fn walk_e_max_in_revolutions(
    ocp: &GeoOcp,
    case: &DeorbitCase,
    route: &AveragedRoute,
    targets: Targets,
    start: Here,
    e_target: f64,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
) -> Result<(Here, Targets, Option<String>), Error> {
    let tau = std::f64::consts::TAU;
    let l0 = case.l0_rad;
    let both = ActiveSet::BOTH;
    let e_start = targets.e_max;
    let at = |l_f: f64| EmaxAtLongitude {
        avg: averaged_problem(ocp, case, route, targets, both),
        l_f,
    };
    let gn = GaussNewton {
        tol: route.tol,
        fd_step: route.fd_step,
        ..gauss_newton(case)
    };
    let mut pts: Vec<Point> = vec![(
        start.flown.l_f,
        at(start.flown.l_f).scale(&start.u, e_start),
        e_start,
    )];
    let mut here = start;
    let (h0, h_max, h_min) = AVG_REV_STEP;
    let mut h = h0 * tau;
    let e_targets = |em: f64| Targets {
        e_max: em,
        ..targets
    };
    loop {
        let (lf_b, ub, e_b) = pts.last().cloned().expect("a point");
        if Instant::now() > deadline {
            let why = budget_spent(case, "avg_lf_e_max", (lf_b - l0) / tau);
            return Ok((here, e_targets(e_b), Some(why)));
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
        let ok = match solve_problem(&pb, guess, &gn, stats) {
            Ok(s) => {
                let (u, e_max) = pb.unscale(&s.unknowns);
                let unknowns = s.unknowns.clone();
                let hh = Here::from_solved(u, s);
                let it = stats.iterations - it0;
                record(path, "avg_lf_e_max", e_max, &hh, it, 0.0, case);
                let converged = hh.status == Status::Converged && e_max < e_b;
                if converged {
                    pts.push((lf, unknowns, e_max));
                    here = hh;
                    if it <= 4 {
                        h = (h * 1.5).min(h_max * tau);
                    }
                    if e_max <= e_target {
                        return polish(
                            ocp, case, route, targets, &pts, e_target, here, path, stats,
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
                let why = format!(
                    "the averaged L_f walk stalled at {:.6} revolutions, e_max {e_b:.6} (step below {h_min} rev)",
                    (lf_b - l0) / tau
                );
                return Ok((here, e_targets(e_b), Some(why)));
            }
        }
    }
}

/// The averaged problem at `e_max = e_target`, `L_f` free, from the unknowns interpolated
/// linearly in `e_max` between the walk's last two points (which bracket `e_target`).
#[allow(clippy::too_many_arguments)]
fn polish(
    ocp: &GeoOcp,
    case: &DeorbitCase,
    route: &AveragedRoute,
    targets: Targets,
    pts: &[Point],
    e_target: f64,
    last: Here,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
) -> Result<(Here, Targets, Option<String>), Error> {
    let both = ActiveSet::BOTH;
    let n = pts.len();
    let (lf_b, ub, e_b) = &pts[n - 1];
    let (lf_a, ua, e_a) = &pts[n - 2];
    let w = (e_target - e_b) / (e_a - e_b);
    let u = ub + (ua - ub) * w;
    let pb = averaged_problem(ocp, case, route, targets, both);
    let mut x = pb.base.unscale(&u);
    x.l_f = lf_b + (lf_a - lf_b) * w;
    let t = Targets {
        e_max: e_target,
        ..targets
    };
    let it0 = stats.iterations;
    let h = solve_averaged_at(ocp, case, route, t, both, &x, stats)?;
    record(
        path,
        "avg_e_max",
        e_target,
        &h,
        stats.iterations - it0,
        0.0,
        case,
    );
    if h.status == Status::Converged {
        Ok((h, t, None))
    } else {
        let why = format!(
            "the averaged polish at e_max {e_target} did not converge (|r| = {:.3e})",
            h.norm
        );
        Ok((
            last,
            Targets {
                e_max: *e_b,
                ..targets
            },
            Some(why),
        ))
    }
}
