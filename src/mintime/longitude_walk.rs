//! Continuation in the final true longitude `L_f` with a parameter of the problem an
//! unknown in place of `L_f`. Where a continuation in a parameter `q` meets a fold of its
//! branch of extremals (`dq/dL_f = 0`: the shooting Jacobian in `(λ₀, ν, L_f)` singular
//! there), the Jacobian in `(λ₀, ν, q)` at fixed `L_f` stays regular, so walking `L_f`
//! passes the fold without a jump. The parameters walked so ([`LongitudeParam`]): the
//! raise `δ = r_p,min − r₀` ([`super::arc`]) and the shadow's depth `d`
//! ([`super::depth_arc`]).
//!
//! The walk ([`LongitudeWalk::run`]) steps `L_f` up (or down) from a converged extremal,
//! each guess the secant through the last two converged points in `L_f` and the scaled
//! unknowns (the first: the start's unknowns); a step that converges within
//! [`GROW_ITERATIONS`] iterations lets the next grow by 1.5 (up to the largest step), a
//! step that does not converge is halved, and the walk stalls below the smallest step.
//! After each converged step the caller's rule says whether to stop; where `q` has
//! reached its target, [`LongitudeWalk::finish`] interpolates the last two points
//! linearly to it and solves the free-`L_f` problem there.

use std::borrow::Cow;
use std::time::Instant;

use nalgebra::DVector;

use super::cold::{gauss_newton, record, solve_at, DeorbitCase, Here, PathStep};
use super::deorbit::{DeorbitFlown, DeorbitShooting, Targets, Unknowns, RP_SCALE_KM};
use super::ocp::GeoOcp;
use crate::error::Error;
use crate::shoot::{solve_problem, ShootingProblem, Shot, SolveStats, Status};

/// Iterations within which a converged step lets the next step grow.
pub const GROW_ITERATIONS: u64 = 5;

/// The parameter that takes the place of the revolutions `(L_f − L₀)/2π` among the
/// unknowns (`u[6]`), and how it enters the problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LongitudeParam {
    /// The raise `δ` (km), scaled by [`RP_SCALE_KM`]: `r_p,min = r₀ + δ` (`r₀` the
    /// initial `p`).
    Raise,
    /// The shadow's depth `d` of the model, unscaled.
    Depth,
}

impl LongitudeParam {
    fn scaled(self, value: f64) -> f64 {
        match self {
            LongitudeParam::Raise => value / RP_SCALE_KM,
            LongitudeParam::Depth => value,
        }
    }

    fn unscaled(self, u6: f64) -> f64 {
        match self {
            LongitudeParam::Raise => u6 * RP_SCALE_KM,
            LongitudeParam::Depth => u6,
        }
    }

    /// The OCP and targets of `base` with the parameter at `value` (the OCP copied only
    /// when the parameter is of its model).
    fn apply<'o>(self, base: &DeorbitShooting<'o>, value: f64) -> (Cow<'o, GeoOcp>, Targets) {
        match self {
            LongitudeParam::Raise => (
                Cow::Borrowed(base.ocp),
                Targets {
                    rp_min_km: base.y0[0] + value,
                    ..base.targets
                },
            ),
            LongitudeParam::Depth => {
                let mut ocp = base.ocp.clone();
                ocp.model.shadow_depth = value;
                (Cow::Owned(ocp), base.targets)
            }
        }
    }
}

/// The deorbit at fixed `L_f` with `param` an unknown.
///
/// Unknowns (scaled): `λ(L₀)·σ` (as [`DeorbitShooting`]), the parameter (`u[6]`), `ν_e`,
/// `ν_r`; residuals: the nine of [`DeorbitShooting`] (`base`) with the parameter at that
/// value.
#[derive(Debug, Clone)]
pub struct ParamAtLongitude<'a> {
    pub base: DeorbitShooting<'a>,
    pub param: LongitudeParam,
    pub l_f: f64,
}

impl<'a> ParamAtLongitude<'a> {
    /// `base` at `l_f` with the shadow's depth an unknown (the rest of the model
    /// `base.ocp`'s).
    pub fn depth(base: DeorbitShooting<'a>, l_f: f64) -> Self {
        ParamAtLongitude {
            base,
            param: LongitudeParam::Depth,
            l_f,
        }
    }

    /// Scaled unknowns of `x` (its `l_f` ignored) and the parameter `value`.
    pub fn scale(&self, x: &Unknowns, value: f64) -> DVector<f64> {
        let mut u = self.base.scale_unknowns(x);
        u[6] = self.param.scaled(value);
        u
    }

    /// The free-`L_f` problem's scaled unknowns with `u[6]` this `L_f`, and the parameter.
    fn split(&self, u: &DVector<f64>) -> (DVector<f64>, f64) {
        let mut v = u.clone();
        v[6] = (self.l_f - self.base.l0) / std::f64::consts::TAU;
        (v, self.param.unscaled(u[6]))
    }

    /// The unknowns of the free-`L_f` problem (with this `L_f`) and the parameter.
    pub fn unscale(&self, u: &DVector<f64>) -> (Unknowns, f64) {
        let (v, value) = self.split(u);
        (self.base.unscale(&v), value)
    }
}

impl ShootingProblem for ParamAtLongitude<'_> {
    type Flown = DeorbitFlown;
    fn n_unknowns(&self) -> usize {
        9
    }
    fn flight(
        &self,
        u: &DVector<f64>,
        stats: &mut SolveStats,
    ) -> Result<Shot<DeorbitFlown>, Error> {
        let (v, value) = self.split(u);
        let (ocp, targets) = self.param.apply(&self.base, value);
        let pb = DeorbitShooting {
            ocp: &ocp,
            targets,
            ..self.base.clone()
        };
        match self.param {
            // The raise flies its unknowns unscaled and scaled again, as its walks always
            // have (the same flights to the last bit).
            LongitudeParam::Raise => pb.flight(&pb.scale_unknowns(&pb.unscale(&v)), stats),
            LongitudeParam::Depth => pb.flight(&v, stats),
        }
    }
}

/// A converged point of a walk: `L_f`, the scaled unknowns and the value
/// ([`Measured`]).
pub(super) type Point = (f64, DVector<f64>, f64);

/// The value a walk's path steps carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Recorded {
    /// The step's revolutions `(L_f − L₀)/2π`.
    Revolutions,
    /// The parameter's value at the step.
    Value,
}

/// The value a walk's converged point carries, which its stop rule and
/// [`LongitudeWalk::finish`]'s interpolation read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Measured {
    /// The parameter's unknown.
    Unknown,
    /// The raise the extremal flies to, `p_f − r₀` (the raise unknown but for the
    /// residual).
    FlownRaise,
}

/// A walk in `L_f` (module docs) and what it records.
#[derive(Debug, Clone)]
pub(super) struct LongitudeWalk<'a> {
    pub case: &'a DeorbitCase,
    /// The free-`L_f` problem walked (its targets and OCP those of the start).
    pub base: DeorbitShooting<'a>,
    pub param: LongitudeParam,
    pub measured: Measured,
    /// First step, largest step and smallest step, revolutions.
    pub steps: (f64, f64, f64),
    /// The path steps' name.
    pub name: &'static str,
    pub recorded: Recorded,
    /// Whether solves that end unconverged are recorded too (else only converged steps).
    pub record_unconverged: bool,
    /// Walk `L_f` down instead of up ([`super::entry_end`]).
    pub back: bool,
}

/// Why a walk ended.
pub(super) enum Ended<T> {
    /// The caller's rule stopped it after a converged step, with this verdict.
    Stopped(T),
    /// The wall-time budget was spent.
    Spent,
    /// A step failed below the smallest step.
    Stalled,
}

/// How a walk ended, its last converged extremal (the start when none) and its last two
/// converged points (`before` is `None` when no step converged).
pub(super) struct Walked<T> {
    pub ended: Ended<T>,
    pub here: Here,
    pub last: Point,
    pub before: Option<Point>,
}

impl LongitudeWalk<'_> {
    /// The problem at `l_f`.
    pub fn at(&self, l_f: f64) -> ParamAtLongitude<'_> {
        ParamAtLongitude {
            base: self.base.clone(),
            param: self.param,
            l_f,
        }
    }

    /// The revolutions `(L_f − L₀)/2π` of `l_f`.
    pub fn revolutions(&self, l_f: f64) -> f64 {
        (l_f - self.case.l0_rad) / std::f64::consts::TAU
    }

    /// Walks `L_f` up (down when [`LongitudeWalk::back`]) from the converged free-`L_f`
    /// extremal `start`, of value `value`
    /// ([`Measured`]; module docs). After each converged step `stop` is asked with the point
    /// before it and its own; the walk ends at its first verdict, when the budget is
    /// spent at `deadline`, or when it stalls.
    pub fn run<T>(
        &self,
        start: Here,
        value: f64,
        mut stop: impl FnMut(&Point, &Point) -> Option<T>,
        path: &mut Vec<PathStep>,
        stats: &mut SolveStats,
        deadline: Instant,
    ) -> Walked<T> {
        let tau = std::f64::consts::TAU;
        let (h0, h_max, h_min) = self.steps;
        let mut walked = Walked {
            ended: Ended::Spent,
            last: (
                start.flown.l_f,
                self.at(start.flown.l_f).scale(&start.u, value),
                value,
            ),
            before: None,
            here: start,
        };
        let mut h = h0 * tau;
        loop {
            if Instant::now() > deadline {
                return walked;
            }
            let (lf_b, ub, _) = &walked.last;
            let step = if self.back { -h } else { h };
            let lf = lf_b + step;
            let guess = match &walked.before {
                None => ub.clone(),
                Some((lf_a, ua, _)) => ub + (ub - ua) * (step / (lf_b - lf_a)),
            };
            let pb = self.at(lf);
            let it0 = stats.iterations;
            let mut ok = false;
            if let Ok(s) = solve_problem(&pb, guess, &gauss_newton(self.case), stats) {
                let converged = s.status == Status::Converged;
                let (u, v) = pb.unscale(&s.unknowns);
                let unknowns = s.unknowns.clone();
                let here = Here::from_solved(u, s);
                let it = stats.iterations - it0;
                if converged || self.record_unconverged {
                    let value = match self.recorded {
                        Recorded::Revolutions => self.revolutions(lf),
                        Recorded::Value => v,
                    };
                    record(path, self.name, value, &here, it, 0.0, self.case);
                }
                if converged {
                    ok = true;
                    let value = match self.measured {
                        Measured::Unknown => v,
                        Measured::FlownRaise => here.flown.y_f[0] - self.base.y0[0],
                    };
                    let point = (lf, unknowns, value);
                    let verdict = stop(&walked.last, &point);
                    walked.before = Some(std::mem::replace(&mut walked.last, point));
                    walked.here = here;
                    if it <= GROW_ITERATIONS {
                        h = (h * 1.5).min(h_max * tau);
                    }
                    if let Some(t) = verdict {
                        walked.ended = Ended::Stopped(t);
                        return walked;
                    }
                }
            }
            if !ok {
                h *= 0.5;
                if h < h_min * tau {
                    walked.ended = Ended::Stalled;
                    return walked;
                }
            }
        }
    }

    /// The free-`L_f` extremal at the parameter value `target`, from the last two points
    /// of `walked` (linear interpolation in `L_f` and the unknowns to `target`; the last
    /// point alone when there is no other or both have the same value); recorded as a
    /// path step `name` of value `target`.
    ///
    /// # Errors
    /// [`Error`] when the interpolated guess cannot be flown.
    pub fn finish<T>(
        &self,
        walked: &Walked<T>,
        target: f64,
        name: &'static str,
        path: &mut Vec<PathStep>,
        stats: &mut SolveStats,
    ) -> Result<Here, Error> {
        let (lf_b, ub, db) = &walked.last;
        let (lf, u) = match &walked.before {
            Some((lf_a, ua, da)) if (db - da).abs() > 0.0 => {
                let w = ((target - da) / (db - da)).clamp(0.0, 1.0);
                (lf_a + w * (lf_b - lf_a), ua + (ub - ua) * w)
            }
            _ => (*lf_b, ub.clone()),
        };
        let (guess, _) = self.at(lf).unscale(&u);
        let (ocp, targets) = self.param.apply(&self.base, target);
        let it0 = stats.iterations;
        let h = solve_at(&ocp, self.case, targets, self.base.active, &guess, stats)?;
        record(
            path,
            name,
            target,
            &h,
            stats.iterations - it0,
            0.0,
            self.case,
        );
        Ok(h)
    }
}
