//! Cold start through the averaged dynamics ([`super::average`]): the averaged deorbit is
//! solved by a continuation with no user guess (the raise `δ` from 2 km to the target
//! with `e` free and `κ = 0`, then `e_max` down from the free `e_f`, then `κ → 1`, each
//! step warm-started, a failed step halved; all at the case's `start_area_to_mass_m2_kg`,
//! then A/m down to the sail's by [`super::averaged_am`]), and its `λ̄(L₀)`, `L̄_f`, `ν̄` are the guess for
//! the full problem's shooting ([`super::deorbit::DeorbitShooting`]). The averaged extremal has no windows
//! in `L_f`, so the full solve is tried at `L̄_f` and then at `L̄_f` moved by
//! [`LF_SCAN_REV`] revolutions, nearest first (001's Algorithm 1 keeps the smallest
//! revolution count that converges; here the first that converges is kept and the others
//! are not tried).

use std::time::Instant;

use super::average::{averaged_options, AveragedDynamics, AveragedShooting};
use super::averaged_am::{first_walk, secant, walk_area_to_mass, OnStep, WalkPoint};
use super::averaged_walk::{walk_e_max_in_revolutions, START_FRACTION};
use super::cold::{gauss_newton, record, solve_at, DeorbitCase, Here, PathStep};
use super::deorbit::{ActiveSet, Targets, Unknowns, COST_SCALE_S, RP_SCALE_KM};
use super::forces::seed001;
use super::ocp::GeoOcp;
use super::stepper::Stepper;
use crate::error::Error;
use crate::shoot::{solve_problem, ShootError, SolveStats, Status};

/// Offsets of `L_f` from the averaged `L̄_f` tried by the full solve, revolutions.
pub const LF_SCAN_REV: [f64; 11] = [0.0, 0.1, -0.1, 0.2, -0.2, 0.3, -0.3, 0.4, -0.4, 0.5, -0.5];

/// Settings of the averaged route.
#[derive(Debug, Clone, Copy)]
pub struct AveragedRoute {
    /// Gauss–Legendre nodes per arc of the averages.
    pub nodes: usize,
    /// Integration tolerance of the averaged flights.
    pub rtol: f64,
    /// Residual tolerance of the averaged solves: above the averaged flight's noise floor
    /// (measured at A/m 10, 3 revolutions, rtol 1e-10: Gauss–Newton stalls at 1.3e-8 to
    /// 2.1e-8); the averaged extremal is only the full shooting's guess.
    pub tol: f64,
    /// Relative forward-difference step of the averaged Jacobians (1e-7, the full
    /// problem's, divides that noise into the Jacobian: 6–15 iterations a step).
    pub fd_step: f64,
}

impl Default for AveragedRoute {
    fn default() -> Self {
        AveragedRoute {
            nodes: super::average::DEFAULT_NODES,
            rtol: 1e-10,
            tol: 1e-7,
            fd_step: 1e-5,
        }
    }
}

/// The averaged extremal at the case's targets and the path that reached it.
pub struct AveragedStart {
    pub here: Here,
    pub targets: Targets,
    pub active: ActiveSet,
    /// The A/m the extremal is at (the case's unless the A/m stage stopped short).
    pub area_to_mass_m2_kg: f64,
    /// Why the averaged continuation stopped short (`None`: it reached the targets).
    pub stop: Option<String>,
}

impl AveragedStart {
    pub fn unknowns(&self) -> Unknowns {
        self.here.u
    }
}

pub(super) fn averaged_problem<'a>(
    ocp: &'a GeoOcp,
    case: &DeorbitCase,
    route: &AveragedRoute,
    targets: Targets,
    active: ActiveSet,
) -> AveragedShooting<'a> {
    AveragedShooting {
        base: case.shooting(ocp, targets, active),
        avg: AveragedDynamics::new(ocp, route.nodes),
        ode: averaged_options(route.rtol),
    }
}

/// One averaged solve from `guess`.
///
/// # Errors
/// [`Error`] when the guess cannot be flown.
pub fn solve_averaged_at(
    ocp: &GeoOcp,
    case: &DeorbitCase,
    route: &AveragedRoute,
    targets: Targets,
    active: ActiveSet,
    guess: &Unknowns,
    stats: &mut SolveStats,
) -> Result<Here, Error> {
    let pb = averaged_problem(ocp, case, route, targets, active);
    let gn = crate::shoot::GaussNewton {
        tol: route.tol,
        fd_step: route.fd_step,
        ..gauss_newton(case)
    };
    let s = solve_problem(&pb, pb.base.scale_unknowns(guess), &gn, stats)?;
    Ok(Here::from_solved(pb.base.unscale(&s.unknowns), s))
}

/// The averaged guess at a small raise: costates of "maximise `p`" scaled so that the
/// averaged `H` vanishes, `λ_t = −1/T`, `L_f` from the averaged `dp/dL`.
fn small_raise_guess(
    ocp: &GeoOcp,
    case: &DeorbitCase,
    route: &AveragedRoute,
    delta_km: f64,
) -> Result<Unknowns, Error> {
    let avg = AveragedDynamics::new(ocp, route.nodes);
    let r = avg
        .rates(case.l0_rad, &case.y0(), &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        .map_err(|_| ShootError::Unphysical {
            what: "averaged sail primer",
            value: 0.0,
        })?;
    if r.f[0].is_nan() || r.f[0] <= 0.0 {
        return Err(ShootError::Unphysical {
            what: "averaged dp/dL of the p-raising law, km/rad",
            value: r.f[0],
        }
        .into());
    }
    let s = r.f[5] / (COST_SCALE_S * r.f[0]);
    Ok(Unknowns {
        lam0: [s, 0.0, 0.0, 0.0, 0.0, -1.0 / COST_SCALE_S],
        l_f: case.l0_rad + delta_km / r.f[0],
        nu_e: 0.0,
        nu_rp: s * RP_SCALE_KM,
    })
}

/// The averaged continuation's context: what every stage reads and the path and work
/// counts it adds to.
struct Walker<'a> {
    ocp: &'a GeoOcp,
    case: &'a DeorbitCase,
    route: &'a AveragedRoute,
    path: &'a mut Vec<PathStep>,
    stats: &'a mut SolveStats,
    deadline: Instant,
}

impl Walker<'_> {
    /// Walks one parameter of the averaged problem from `from` to `to` in `steps` equal
    /// steps (halving a failed step up to six times, a secant predictor after the first
    /// step); returns the last extremal, the parameter value it reached and why it
    /// stopped short (`None`: it reached `to`).
    fn walk(
        &mut self,
        name: &'static str,
        (from, to, steps): (f64, f64, usize),
        mut here: Here,
        make: &dyn Fn(f64) -> (Targets, ActiveSet),
        guess: &dyn Fn(&Unknowns, f64, f64) -> Unknowns,
    ) -> Result<(Here, f64, Option<String>), Error> {
        let mut stepper = Stepper::new((to - from) / steps.max(1) as f64);
        let mut at = from;
        // The previous converged point (parameter, unknowns) for the secant predictor.
        let mut prev: Option<(f64, Unknowns)> = None;
        while (to - at).abs() > 1e-12 * to.abs().max(1.0) {
            if Instant::now() > self.deadline {
                let why = format!("wall-time budget spent with averaged {name} at {at}");
                return Ok((here, at, Some(why)));
            }
            let next = stepper.next(at, to);
            let (t, a) = make(next);
            let g = match &prev {
                // Secant: the unknowns extrapolated along the last step.
                Some((pa, ua)) => secant(ua, *pa, &here.u, at, next),
                None => guess(&here.u, at, next),
            };
            let it0 = self.stats.iterations;
            let trial = solve_averaged_at(self.ocp, self.case, self.route, t, a, &g, self.stats);
            let it = self.stats.iterations - it0;
            match trial {
                Ok(h) if h.status == Status::Converged => {
                    record(self.path, name, next, &h, it, 0.0, self.case);
                    prev = Some((at, here.u));
                    here = h;
                    at = next;
                    stepper.accept();
                }
                other => {
                    if let Ok(h) = &other {
                        record(self.path, name, next, h, it, 0.0, self.case);
                    }
                    if stepper.halve() > 6 {
                        let why = format!("averaged {name} stalled at {at} (six halvings)");
                        return Ok((here, at, Some(why)));
                    }
                }
            }
        }
        Ok((here, at, None))
    }
}

/// The extremal a stage ended at, as the continuation's result.
fn ended(
    here: Here,
    targets: Targets,
    active: ActiveSet,
    area_to_mass_m2_kg: f64,
    stop: Option<String>,
) -> AveragedStart {
    AveragedStart {
        here,
        targets,
        active,
        area_to_mass_m2_kg,
        stop,
    }
}

/// The averaged deorbit of `case` from a cold start (module docs), path steps named
/// `avg_delta_rp_km`, `avg_lf_e_max` and `avg_e_max` ([`walk_e_max_in_revolutions`]),
/// `avg_kappa`, `avg_area_to_mass_m2_kg` ([`walk_area_to_mass`]). `on_step` is called
/// with the extremal at the targets at the starting A/m and after every step of the A/m
/// walk ([`super::averaged_am::no_checkpoint`]: keep nothing).
///
/// # Errors
/// [`Error`] when the first averaged solve cannot be flown, or what `on_step` returns.
pub fn solve_averaged_cold(
    case: &DeorbitCase,
    route: &AveragedRoute,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
    on_step: &mut OnStep,
) -> Result<AveragedStart, Error> {
    let am0 = case.start_area_to_mass_m2_kg.max(case.area_to_mass_m2_kg);
    let ocp = case.ocp(am0);
    let r_geo = seed001::r_geo_km();
    let delta_target = case.targets.rp_min_km - r_geo;
    let free_e = ActiveSet {
        e: false,
        ..ActiveSet::BOTH
    };
    let targets_at = |d: f64| Targets {
        e_max: 1e3,
        rp_min_km: r_geo + d,
        kappa: 0.0,
    };
    let delta0 = delta_target.min(2.0);
    let g0 = small_raise_guess(&ocp, case, route, delta0)?;
    let it0 = stats.iterations;
    let first = solve_averaged_at(&ocp, case, route, targets_at(delta0), free_e, &g0, stats)?;
    let it = stats.iterations - it0;
    record(path, "avg_delta_rp_km", delta0, &first, it, 0.0, case);
    if first.status != Status::Converged {
        let why = Some("the first averaged solve did not converge".into());
        return Ok(ended(first, targets_at(delta0), free_e, am0, why));
    }
    let mut w = Walker {
        ocp: &ocp,
        case,
        route,
        path,
        stats,
        deadline,
    };
    let l0 = case.l0_rad;
    // Stage 1: the raise, geometric steps (L_f ∝ δ).
    let mut here = first;
    let mut lo = delta0;
    while lo < delta_target {
        let hi = (lo * 2.0).min(delta_target);
        let scale = move |u: &Unknowns, a: f64, b: f64| Unknowns {
            l_f: l0 + (u.l_f - l0) * b / a,
            ..*u
        };
        let make = |d: f64| (targets_at(d), free_e);
        let (h, at, stop) = w.walk("avg_delta_rp_km", (lo, hi, 1), here, &make, &scale)?;
        if stop.is_some() {
            return Ok(ended(h, targets_at(at), free_e, am0, stop));
        }
        here = h;
        lo = hi;
    }
    // Stage 2: e_max down from the free e_f, walking L_f with e_max an unknown.
    let e_free = here.flown.y_f[1].hypot(here.flown.y_f[2]);
    let mut targets = Targets {
        e_max: case.targets.e_max.max(e_free),
        rp_min_km: case.targets.rp_min_km,
        kappa: 0.0,
    };
    let mut active = free_e;
    if e_free > case.targets.e_max {
        active = ActiveSet::BOTH;
        let both = active;
        let e_start = e_free - START_FRACTION * (e_free - case.targets.e_max);
        let make = |em: f64| {
            (
                Targets {
                    e_max: em,
                    ..targets
                },
                both,
            )
        };
        let keep = |u: &Unknowns, _: f64, _: f64| *u;
        let (h, at, stop) = w.walk("avg_e_max", (e_free, e_start, 2), here, &make, &keep)?;
        targets.e_max = at;
        if stop.is_some() {
            return Ok(ended(h, targets, active, am0, stop));
        }
        let (h, t, stop) = walk_e_max_in_revolutions(
            &ocp,
            case,
            route,
            targets,
            h,
            case.targets.e_max,
            w.path,
            w.stats,
            deadline,
        )?;
        if stop.is_some() {
            return Ok(ended(h, t, active, am0, stop));
        }
        here = h;
        targets = t;
    }
    // Stage 3: κ 0 → the case's.
    if case.targets.kappa > 0.0 {
        let (t2, a2) = (targets, active);
        let make = move |k: f64| (Targets { kappa: k, ..t2 }, a2);
        let keep = |u: &Unknowns, _: f64, _: f64| *u;
        let (h, at, stop) = w.walk(
            "avg_kappa",
            (0.0, case.targets.kappa, 2),
            here,
            &make,
            &keep,
        )?;
        here = h;
        targets.kappa = at;
        if stop.is_some() {
            return Ok(ended(here, targets, active, am0, stop));
        }
    }
    // Stage 4: A/m down to the case's, at the targets reached.
    if am0 > case.area_to_mass_m2_kg {
        let walk = first_walk();
        let point = WalkPoint {
            area_to_mass_m2_kg: am0,
            here: &here,
            walk,
            targets,
            active,
        };
        on_step(&point, w.path, w.stats)?;
        let (h, am, stop) = walk_area_to_mass(
            case,
            route,
            (targets, active),
            here,
            (am0, case.area_to_mass_m2_kg),
            walk,
            w.path,
            w.stats,
            deadline,
            on_step,
        )?;
        return Ok(ended(h, targets, active, am, stop));
    }
    Ok(ended(here, targets, active, am0, None))
}

/// The full problem at `targets` from the averaged extremal `start`: tried at `L̄_f` and at
/// the [`LF_SCAN_REV`] offsets, nearest first, while the budget lasts (`L̄_f` itself
/// always); returns the first that converges, or the best residual with `None` for the
/// offset.
///
/// # Errors
/// [`Error`] when no guess could be flown at all.
#[allow(clippy::too_many_arguments)]
pub fn full_from_averaged(
    ocp: &GeoOcp,
    case: &DeorbitCase,
    targets: Targets,
    active: ActiveSet,
    start: &Unknowns,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
) -> Result<(Here, Option<f64>), Error> {
    let mut best: Option<Here> = None;
    let mut last_err = None;
    for (k, dn) in LF_SCAN_REV.into_iter().enumerate() {
        // The first offset is always tried, so that a spent budget still returns a full
        // extremal (not converged) rather than none.
        if k > 0 && Instant::now() > deadline {
            break;
        }
        let g = Unknowns {
            l_f: start.l_f + dn * std::f64::consts::TAU,
            ..*start
        };
        let it0 = stats.iterations;
        match solve_at(ocp, case, targets, active, &g, stats) {
            Ok(h) => {
                record(
                    path,
                    "full_from_averaged",
                    dn,
                    &h,
                    stats.iterations - it0,
                    dn,
                    case,
                );
                if h.status == Status::Converged {
                    return Ok((h, Some(dn)));
                }
                if best.as_ref().is_none_or(|b| h.norm < b.norm) {
                    best = Some(h);
                }
            }
            Err(e) => last_err = Some(e),
        }
    }
    match (best, last_err) {
        (Some(b), _) => Ok((b, None)),
        (None, Some(e)) => Err(e),
        (None, None) => Err(ShootError::Unphysical {
            what: "wall-time budget before the first full solve, s",
            value: case.max_wall_s,
        }
        .into()),
    }
}
