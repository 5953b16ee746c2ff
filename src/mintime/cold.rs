//! Cold start of the minimum-time deorbit: no user guess. A homotopy in the raise
//! `δ = r_p,min − r_GEO` of the semi-latus rectum (001 eq 48, `κ = 0`) from a few km (where
//! the extremal is a fraction of a revolution and the costates are those of "raise `p` as
//! fast as possible", scaled so that `H = 0`) up to the target, the eccentricity constraint
//! free; then, optionally, the sail's `A/m` from the large value solved first down to the
//! case's; then, when the free solution ends with `e_f > e_max`, `e_max` is walked down
//! from that `e_f` (where the constraint is active with `ν_e = 0`) to its target; then `κ`
//! from 0 to the case's (1: the perigee `p/(1 + e)` of eq 43e). Every step is warm-started
//! from the last converged one; a step that does not converge is halved, and at a fold
//! the walk looks for the neighbouring branch ([`super::parameter_walk`]).

use std::time::Instant;

use nalgebra::DVector;

use super::arc::walk_revolutions;
use super::deorbit::{
    flight_options, ActiveSet, DeorbitFlown, DeorbitShooting, Targets, Unknowns, COST_SCALE_S,
    RP_SCALE_KM,
};
use super::forces::{seed001, GeoModel, Terms};
use super::ocp::{GeoOcp, Steering};
use super::parameter_walk::walk;
use super::route::EclipseRoute;
use crate::astro::time::Epoch;
use crate::error::Error;
use crate::shoot::{solve_problem, GaussNewton, JacobianKind, SolveStats, Solved, Status};

/// The parameter of the homotopy's first stage (free `e`, `κ = 0`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FirstStage {
    /// The raise `δ` walked up, `L_f` free, branch jumps at folds.
    Raise,
    /// `L_f` walked up with the raise an unknown ([`super::arc`]), no folds to jump.
    Revolutions,
    /// The whole continuation on the averaged dynamics ([`super::averaged_cold`]) to the
    /// case's targets, then the full problem from the averaged extremal.
    Averaged,
}

/// A deorbit case (001 eq 43).
#[derive(Debug, Clone)]
pub struct DeorbitCase {
    pub epoch: Epoch,
    pub area_to_mass_m2_kg: f64,
    /// `A/m` the homotopy starts from (≥ the case's; equal: no `A/m` stage).
    pub start_area_to_mass_m2_kg: f64,
    pub terms: Terms,
    pub steering: Steering,
    pub l0_rad: f64,
    pub targets: Targets,
    /// Integration tolerance of every flight.
    pub rtol: f64,
    /// Residual tolerance of every Gauss–Newton solve (scaled residual norm).
    pub tol: f64,
    /// Longest transfer the ephemeris table covers, days.
    pub max_days: f64,
    /// How the first stage raises the target from the small start.
    pub first_stage: FirstStage,
    /// How the averaged route brings the eclipses in ([`EclipseRoute`]).
    pub eclipse_route: EclipseRoute,
    /// A warm re-solve from a converged checkpoint also runs the revolution descent.
    pub descend_warm: bool,
    /// Wall-time budget of the whole continuation, s: when it is spent the walk stops
    /// and returns the last converged extremal as not converged, with the path reached.
    pub max_wall_s: f64,
    /// Called with every step of the path as it is taken (progress on a terminal).
    pub progress: Option<fn(&PathStep)>,
    /// The averaged route's checkpoint file ([`super::checkpoint`]): resumed from when it
    /// exists, written as the route goes.
    pub checkpoint: Option<std::path::PathBuf>,
}

impl DeorbitCase {
    /// 001's deorbit from GEO at `epoch`: `e_f ≤ 0.003`, `r_p ≥ r_GEO + 250 km`.
    pub fn seed001(epoch: Epoch, area_to_mass_m2_kg: f64, terms: Terms, l0_rad: f64) -> Self {
        DeorbitCase {
            epoch,
            area_to_mass_m2_kg,
            start_area_to_mass_m2_kg: area_to_mass_m2_kg,
            terms,
            steering: Steering::InPlane,
            l0_rad,
            targets: Targets {
                e_max: 0.003,
                rp_min_km: seed001::r_geo_km() + 250.0,
                kappa: 1.0,
            },
            rtol: 1e-11,
            tol: 1e-8,
            max_days: 150.0,
            max_wall_s: f64::INFINITY,
            first_stage: FirstStage::Revolutions,
            eclipse_route: EclipseRoute::Auto,
            descend_warm: false,
            progress: None,
            checkpoint: None,
        }
    }
    /// The OCP of this case at `area_to_mass` m²/kg.
    pub fn ocp(&self, area_to_mass: f64) -> GeoOcp {
        GeoOcp {
            model: GeoModel::seed001(
                self.epoch,
                area_to_mass,
                self.terms,
                self.max_days * 86_400.0,
            ),
            steering: self.steering,
        }
    }
    /// 001's initial state `[r_GEO, 0, 0, 0, 0, t = 0]`.
    pub fn y0(&self) -> [f64; 6] {
        [seed001::r_geo_km(), 0.0, 0.0, 0.0, 0.0, 0.0]
    }
    /// The deorbit shooting problem of `ocp`, `targets` and `active` from this case's start.
    pub fn shooting<'a>(
        &self,
        ocp: &'a GeoOcp,
        targets: Targets,
        active: ActiveSet,
    ) -> DeorbitShooting<'a> {
        DeorbitShooting {
            ocp,
            l0: self.l0_rad,
            y0: self.y0(),
            targets,
            active,
            ode: flight_options(self.rtol),
        }
    }
}

/// One step of the homotopy path.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PathStep {
    /// `delta_rp_km`, `e_max`, `avg_area_to_mass_m2_kg`, … (owned when read back from a
    /// checkpoint).
    pub parameter: std::borrow::Cow<'static, str>,
    pub value: f64,
    pub converged: bool,
    pub iterations: u64,
    pub residual_norm: f64,
    pub t_f_days: f64,
    pub revolutions: f64,
    /// Condition number `σ_max/σ_min` of the last Jacobian of the (scaled) shooting
    /// function: it grows without bound at a fold of the path.
    pub jacobian_condition: f64,
    /// Shadow boundaries crossed by the extremal.
    pub crossings: usize,
    /// Revolutions added to the final longitude's guess when this step jumped from a
    /// fold to a neighbouring branch (0: an ordinary step).
    pub branch_jump_revs: f64,
    /// `p_f − r_GEO` of the step's extremal, km.
    pub p_raise_km: f64,
}

/// A converged (or best) deorbit extremal.
#[derive(Debug, Clone)]
pub struct DeorbitSolution {
    /// The force terms the extremal is of: the case's, or without the shadow when an
    /// eclipse case stopped before its shadow walk.
    pub terms: Terms,
    pub unknowns: Unknowns,
    pub flown: DeorbitFlown,
    pub residual: DVector<f64>,
    pub residual_norm: f64,
    pub status: Status,
    pub active: ActiveSet,
    pub targets: Targets,
    pub area_to_mass_m2_kg: f64,
    pub path: Vec<PathStep>,
    pub stats: SolveStats,
    /// Why the continuation stopped short of the case (`None`: it reached it).
    pub stop_reason: Option<String>,
}

impl DeorbitSolution {
    pub fn t_f_days(&self) -> f64 {
        self.flown.y_f[5] / COST_SCALE_S
    }
    pub fn revolutions(&self, l0: f64) -> f64 {
        (self.flown.l_f - l0) / std::f64::consts::TAU
    }
    /// The OCP the extremal is of: `case`'s at the solved A/m, with [`Self::terms`].
    pub fn ocp(&self, case: &DeorbitCase) -> GeoOcp {
        let mut ocp = case.ocp(self.area_to_mass_m2_kg);
        ocp.model.terms = self.terms;
        ocp
    }
}

/// One converged (or best) extremal of a continuation step.
#[derive(Debug, Clone)]
pub struct Here {
    pub u: Unknowns,
    pub flown: DeorbitFlown,
    pub residual: DVector<f64>,
    pub norm: f64,
    pub status: Status,
    /// Condition number of the last shooting Jacobian.
    pub condition: f64,
}

impl Here {
    /// What the solve `s` left, its unknowns `u` unscaled by the caller (the scaling is
    /// the problem's).
    pub(super) fn from_solved(u: Unknowns, s: Solved<DeorbitFlown>) -> Here {
        Here {
            u,
            flown: s.shot.flown,
            residual: s.shot.residual,
            norm: s.residual_norm,
            status: s.status,
            condition: condition(&s.rank.singular_values),
        }
    }
}

#[allow(clippy::too_many_arguments)]
pub(super) fn solve_at(
    ocp: &GeoOcp,
    case: &DeorbitCase,
    targets: Targets,
    active: ActiveSet,
    guess: &Unknowns,
    stats: &mut SolveStats,
) -> Result<Here, Error> {
    let pb = case.shooting(ocp, targets, active);
    let s = solve_problem(&pb, pb.scale_unknowns(guess), &gauss_newton(case), stats)?;
    Ok(Here::from_solved(pb.unscale(&s.unknowns), s))
}

/// The Gauss–Newton settings of every solve of the path.
pub(super) fn gauss_newton(case: &DeorbitCase) -> GaussNewton {
    GaussNewton {
        tol: case.tol,
        rank_rtol: 1e-13,
        max_iterations: 15,
        jacobian: JacobianKind::Forward,
        fd_step: 1e-7,
    }
}

/// The initial guess at a small perigee raise `delta_km`: costates of "maximise `p`"
/// scaled so that `H(L₀) = 0`, `λ_t = −1/T`, the final longitude from the initial `dp/dL`.
fn small_raise_guess(ocp: &GeoOcp, case: &DeorbitCase, delta_km: f64) -> Result<Unknowns, Error> {
    let y0 = case.y0();
    let l0 = case.l0_rad;
    let dir = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let lit = !case.terms.shadow || ocp.model.shadow_function(&y0, l0) >= 0.0;
    let e = ocp
        .eval(l0, &y0, &dir, lit)
        .map_err(|_| crate::shoot::ShootError::Unphysical {
            what: "initial sail primer",
            value: 0.0,
        })?;
    let dp_dl = e.f[0];
    if dp_dl.is_nan() || dp_dl <= 0.0 {
        return Err(crate::shoot::ShootError::Unphysical {
            what: "initial dp/dL of the p-raising law (start in shadow?), km/rad",
            value: dp_dl,
        }
        .into());
    }
    // H = s·dp/dL + λ_t·dt/dL = 0.
    let s = e.f[5] / (COST_SCALE_S * dp_dl);
    Ok(Unknowns {
        lam0: [s, 0.0, 0.0, 0.0, 0.0, -1.0 / COST_SCALE_S],
        l_f: l0 + 1.2 * delta_km / dp_dl,
        nu_e: 0.0,
        nu_rp: s * RP_SCALE_KM,
    })
}

pub(super) fn condition(sv: &[f64]) -> f64 {
    let max = sv.iter().copied().fold(0.0, f64::max);
    let min = sv.iter().copied().fold(f64::INFINITY, f64::min);
    if min > 0.0 {
        max / min
    } else {
        f64::INFINITY
    }
}

pub(super) fn record(
    path: &mut Vec<PathStep>,
    parameter: &'static str,
    value: f64,
    h: &Here,
    it: u64,
    branch_jump_revs: f64,
    case: &DeorbitCase,
) {
    let l0 = case.l0_rad;
    let step = PathStep {
        parameter: parameter.into(),
        value,
        converged: h.status == Status::Converged,
        iterations: it,
        residual_norm: h.norm,
        t_f_days: h.flown.y_f[5] / COST_SCALE_S,
        revolutions: (h.flown.l_f - l0) / std::f64::consts::TAU,
        jacobian_condition: h.condition,
        crossings: h.flown.crossings.len(),
        branch_jump_revs,
        p_raise_km: h.flown.y_f[0] - case.y0()[0],
    };
    if let Some(f) = case.progress {
        f(&step);
    }
    path.push(step);
}

pub(super) fn budget_spent(case: &DeorbitCase, name: &str, at: f64) -> String {
    format!(
        "wall-time budget of {} s spent with {name} at {at}",
        case.max_wall_s
    )
}

/// Solves the deorbit of `case` from a cold start (see the module docs).
///
/// # Errors
/// [`Error`] when the first small-raise solve cannot even be flown; a walk that stops
/// returns the last converged extremal with [`Status::NotConverged`].
pub fn solve_deorbit_cold(case: &DeorbitCase) -> Result<DeorbitSolution, Error> {
    if case.first_stage == FirstStage::Averaged {
        return super::averaged_solve::solve_deorbit_averaged(case);
    }
    let t0 = Instant::now();
    let deadline = t0 + std::time::Duration::from_secs_f64(case.max_wall_s.clamp(0.0, 1e9));
    let mut stats = SolveStats::default();
    let mut path = Vec::new();
    let am0 = case.start_area_to_mass_m2_kg.max(case.area_to_mass_m2_kg);
    let r_geo = seed001::r_geo_km();
    let delta_target = case.targets.rp_min_km - r_geo;
    let free_e = ActiveSet {
        e: false,
        ..ActiveSet::BOTH
    };
    let big = 1e3;
    let targets_at = |d: f64| Targets {
        e_max: big,
        rp_min_km: r_geo + d,
        kappa: 0.0,
    };
    let ocp0 = case.ocp(am0);
    let delta0 = delta_target.min(2.0);
    let g0 = small_raise_guess(&ocp0, case, delta0)?;
    let it0 = stats.iterations;
    let first = solve_at(&ocp0, case, targets_at(delta0), free_e, &g0, &mut stats)?;
    record(
        &mut path,
        "delta_rp_km",
        delta0,
        &first,
        stats.iterations - it0,
        0.0,
        case,
    );
    let finish = |here: Here, active, targets, am, path, stats, stop: Option<String>| {
        let wall = t0.elapsed().as_secs_f64() * 1e3;
        finish(
            case.terms,
            here,
            (targets, active),
            am,
            path,
            stats,
            wall,
            stop,
        )
    };
    if first.status != Status::Converged {
        return Ok(finish(
            first,
            free_e,
            targets_at(delta0),
            am0,
            path,
            stats,
            None,
        ));
    }
    // Stage 1: the perigee raise, e free. L_f scales with δ.
    let l0 = case.l0_rad;
    let scale_lf = move |u: &Unknowns, a: f64, b: f64| Unknowns {
        l_f: l0 + (u.l_f - l0) * b / a,
        ..*u
    };
    let make1 = |d: f64| (case.ocp(am0), targets_at(d), free_e);
    let (here, at, stop) = match case.first_stage {
        // Handled at the top (the averaged route has its own stages).
        FirstStage::Raise | FirstStage::Averaged => {
            let steps = ((delta_target / delta0).log2().ceil() as usize).max(1) * 2;
            walk(
                case,
                "delta_rp_km",
                delta0,
                delta_target,
                steps,
                first,
                &make1,
                &scale_lf,
                &mut path,
                &mut stats,
                deadline,
            )?
        }
        FirstStage::Revolutions => {
            let (h, stop) = walk_revolutions(
                case,
                &ocp0,
                targets_at(delta_target),
                free_e,
                first,
                delta_target,
                &mut path,
                &mut stats,
                deadline,
            )?;
            let at = h.flown.y_f[0] - case.y0()[0];
            (h, if stop.is_some() { at } else { delta_target }, stop)
        }
    };
    if stop.is_some() {
        return Ok(finish(here, free_e, targets_at(at), am0, path, stats, stop));
    }
    // Stage 2: A/m down to the case's (more revolutions), e still free. Before the
    // eccentricity walk, not after it: at a few revolutions the bound e_f ≤ e_max meets a
    // fold of the path (at A/m = 30 the walk stalls at e_max = 0.004695 with the Jacobian's
    // condition growing without bound: a smaller e_f needs another revolution, a jump in
    // L_f no local continuation makes), while at many revolutions the reachable e_f varies
    // smoothly with the time allowed.
    let mut am = am0;
    let mut here = here;
    if case.area_to_mass_m2_kg < am0 {
        let t3 = targets_at(delta_target);
        let a3 = free_e;
        let make3 = |a: f64| (case.ocp(a), t3, a3);
        // Transfer time ~ 1/a_c: costates and L_f scale with A/m⁻¹.
        let scale_am = move |u: &Unknowns, a: f64, b: f64| Unknowns {
            l_f: l0 + (u.l_f - l0) * a / b,
            lam0: [
                u.lam0[0] * a / b,
                u.lam0[1] * a / b,
                u.lam0[2] * a / b,
                u.lam0[3] * a / b,
                u.lam0[4] * a / b,
                u.lam0[5],
            ],
            nu_e: u.nu_e * a / b,
            nu_rp: u.nu_rp * a / b,
        };
        let steps = ((am0 / case.area_to_mass_m2_kg).log2().ceil() as usize).max(1) * 2;
        let (h, at, stop) = walk(
            case,
            "area_to_mass_m2_kg",
            am0,
            case.area_to_mass_m2_kg,
            steps,
            here,
            &make3,
            &scale_am,
            &mut path,
            &mut stats,
            deadline,
        )?;
        here = h;
        am = at;
        if stop.is_some() {
            return Ok(finish(
                here,
                free_e,
                targets_at(delta_target),
                am,
                path,
                stats,
                stop,
            ));
        }
    }
    let keep = |u: &Unknowns, _: f64, _: f64| *u;
    // Stage 3: the eccentricity bound, walked down from the free e_f.
    let e_free = here.flown.y_f[1].hypot(here.flown.y_f[2]);
    let mut active = free_e;
    let mut targets = Targets {
        e_max: case.targets.e_max.max(e_free),
        rp_min_km: case.targets.rp_min_km,
        kappa: 0.0,
    };
    if e_free > case.targets.e_max {
        active = ActiveSet::BOTH;
        let both = active;
        let make2 = |em: f64| {
            (
                case.ocp(am),
                Targets {
                    e_max: em,
                    rp_min_km: case.targets.rp_min_km,
                    kappa: 0.0,
                },
                both,
            )
        };
        let (h, at, stop) = walk(
            case,
            "e_max",
            e_free,
            case.targets.e_max,
            4,
            here,
            &make2,
            &keep,
            &mut path,
            &mut stats,
            deadline,
        )?;
        targets.e_max = at;
        here = h;
        if stop.is_some() {
            return Ok(finish(here, active, targets, am, path, stats, stop));
        }
    }
    // Stage 4: from the semi-latus rectum to the perigee, κ: 0 → 1 (with e_f pinned at
    // e_max this only moves the p target by the factor 1 + κ e_max).
    let (t2, a2) = (targets, active);
    let make2b = move |k: f64| (case.ocp(am), Targets { kappa: k, ..t2 }, a2);
    if case.targets.kappa > 0.0 {
        let (h, at, stop) = walk(
            case,
            "kappa",
            0.0,
            case.targets.kappa,
            2,
            here,
            &make2b,
            &keep,
            &mut path,
            &mut stats,
            deadline,
        )?;
        here = h;
        targets.kappa = at;
        if stop.is_some() {
            return Ok(finish(here, active, targets, am, path, stats, stop));
        }
    }
    Ok(finish(here, active, targets, am, path, stats, None))
}

/// The solution at `here`, its status from `stop` and the last solve.
#[allow(clippy::too_many_arguments)]
pub(super) fn finish(
    terms: Terms,
    here: Here,
    (targets, active): (Targets, ActiveSet),
    area_to_mass_m2_kg: f64,
    path: Vec<PathStep>,
    mut stats: SolveStats,
    wall_ms: f64,
    stop: Option<String>,
) -> DeorbitSolution {
    stats.wall_ms = wall_ms;
    let stop = match stop {
        None if here.status != Status::Converged => Some(format!(
            "last solve not converged (|r| = {:.3e})",
            here.norm
        )),
        s => s,
    };
    let status = match &stop {
        None => Status::Converged,
        Some(why) => Status::NotConverged(format!("the homotopy stopped before its target: {why}")),
    };
    DeorbitSolution {
        terms,
        unknowns: here.u,
        flown: here.flown,
        residual: here.residual,
        residual_norm: here.norm,
        status,
        active,
        targets,
        area_to_mass_m2_kg,
        path,
        stats,
        stop_reason: stop,
    }
}
