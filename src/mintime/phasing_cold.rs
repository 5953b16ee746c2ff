//! Cold start of the minimum-time rendezvous (001 eq 59): no user guess. Two walks in the
//! final true longitude `L_f` (the revolutions), each with a target as the unknown in
//! `L_f`'s place ([`Free`]), so that a fold of the minimum-time branch (a target that needs
//! one more thrust arc: measured on the deorbit once per revolution, [`super::arc`]) is
//! passed without a jump:
//!
//! 1. **Lowering**, `i`, `φ` free: from half a revolution (costates of "lower `p` as
//!    fast as possible", scaled so that `H = 0` where that law works best) `L_f` is
//!    walked up with `a*` the unknown until `a* ≤ r_GEO`, then the free-`L_f` problem is
//!    solved at `a* = r_GEO`. Its phase `Φ_free` is where the catch-up starts. At fixed
//!    `L_f` the raising extremals (`ν_a < 0`) solve the same conditions: a step that
//!    lands on one is refused and halved.
//! 2. **Catch-up**, `a_f = r_GEO`: `L_f` walked up from the free extremal in the
//!    phase-free problem at fixed `L_f` ([`Free::PhaseFree`]: minimum `t_f`, `ν_φ = 0`,
//!    no `H` row; at the free extremal it coincides with the free-`L_f` problem), the
//!    phase reached `Φ_f(L_f)` recorded per step, until it passes the goal
//!    `Φ* = 2π m − φ_tol` (the first multiple of 2π above `Φ_free`, approached from
//!    behind: the sail lowers its orbit to catch the slot up, as 001 says every case
//!    does). The crossing is bracketed, refined by secant in `L_f`, mapped to the true
//!    problem ([`Walker::true_guess`]) and **polished** there: free `L_f`, phase active at
//!    `Φ*`, `ν_φ > 0` required. When `e_f` passes `e_max` the eccentricity bound turns
//!    active (`ν_e = 0` there), when `ν_e < 0` it is released, and the step is solved again.
//!    Far from the goal the walk takes whole revolutions, near it tenths
//!    ([`catch_up_cap`]): `Φ_f(L_f)` oscillates once per revolution by about `±2e_f`
//!    (the true longitude's lead over the mean one) on a slow rise, so the first
//!    crossing is near a peak.
//!
//! **Why not walk `Φ*` with `L_f` free** (the first session's catch-up): every peak of
//! `Φ_f(L_f)` is a fold of that walk (`dΦ_f/dL_f = 0`, so `ν_φ ∝ dt_f/dΦ*` is
//! unbounded and the next solution is on the next rising part, about a revolution
//! later). The first peak is 0.06° above `Φ_free` at 2.67 revolutions (measured on the
//! 0° case: `Φ_f` = −4.921° at the free 2.641 revolutions, −4.859° at 2.666, −4.873°
//! at 2.713, then rising), where that walk stopped (condition 1e7 → 1e12, 0.055° on).
//! The walk in `L_f` passes the peaks as ordinary points (condition 1e5–2e6, 2–5
//! Gauss–Newton iterations a step); its only hard stretch is the first 0.1 revolution
//! after the free extremal (steps halved, up to 15 iterations), where the multipliers
//! fall a hundredfold (the free extremal is a corner of the fixed-`L_f` family:
//! `dt_f/dL_f` ≈ 1 day per revolution just past it, not 0).
//!
//! **Status:** 001's four cases converge (README "Phasing"), each to a local extremal
//! 12–40 % slower than Table 3's.
//!
//! A step that does not converge is halved; every step is warm-started by linear
//! extrapolation of the last two. The path is returned step by step.

use std::time::Instant;

use nalgebra::DVector;

use super::deorbit::{flight_options, COST_SCALE_S};
use super::forces::{seed001, GeoModel, Terms};
use super::ocp::{GeoOcp, Steering};
use super::phasing::{
    phase, wrap, Free, PhasingActive, PhasingFlown, PhasingShooting, PhasingTargets,
    PhasingUnknowns, A_SCALE_KM,
};
use crate::astro::time::Epoch;
use crate::error::Error;
use crate::shoot::{solve_problem, GaussNewton, JacobianKind, ShootError, SolveStats, Status};

/// First, largest and smallest `L_f` step of a walk, revolutions.
pub const REV_STEP: (f64, f64, f64) = (0.05, 1.0, 1e-3);

/// Largest `L_f` step of the catch-up walk near its goal, revolutions: `Φ_f(L_f)`
/// oscillates once per revolution (by about `±2e_f`, the true longitude's lead over the
/// mean one on the eccentric final orbit), so the first crossing of the goal is resolved
/// in tenths of a revolution.
pub const CATCH_UP_FINE_REV: f64 = 0.1;
/// Margin below the goal, rad, at which the catch-up walk takes fine steps: the
/// oscillation's peak-to-peak (1.3° measured at `e_f = e_max`) and some.
pub const CATCH_UP_FINE_MARGIN_RAD: f64 = 2.0 * std::f64::consts::PI / 180.0;

/// `L_f` of the first extremal, revolutions: half a revolution, so that its lowering arc
/// (where the sunlight opposes the velocity) is inside it wherever the start is.
pub const FIRST_REV: f64 = 0.5;

/// A rendezvous case (001 eq 59).
#[derive(Debug, Clone)]
pub struct PhasingCase {
    pub epoch: Epoch,
    pub area_to_mass_m2_kg: f64,
    pub terms: Terms,
    pub steering: Steering,
    pub l0_rad: f64,
    /// Initial circular radius, km (001 eq 61: `r_GEO + 250 km`).
    pub r0_km: f64,
    /// Initial phase `φ₀`, rad: the slot is placed so that `φ(t₀) = φ₀`.
    pub phi0_rad: f64,
    /// Final `a*`, km (`r_GEO`).
    pub a_km: f64,
    pub e_max: f64,
    pub i_max_rad: f64,
    pub phi_tol_rad: f64,
    pub rtol: f64,
    pub tol: f64,
    pub max_days: f64,
    pub max_wall_s: f64,
    /// Called with every step of the path as it is taken.
    pub progress: Option<fn(&PhasingStep)>,
}

impl PhasingCase {
    /// 001's rendezvous at `epoch` from `r_GEO + 250 km` with initial phase `φ₀`.
    pub fn seed001(epoch: Epoch, area_to_mass_m2_kg: f64, terms: Terms, phi0_rad: f64) -> Self {
        let r_geo = seed001::r_geo_km();
        PhasingCase {
            epoch,
            area_to_mass_m2_kg,
            terms,
            steering: Steering::InPlane,
            l0_rad: 0.0,
            r0_km: r_geo + 250.0,
            phi0_rad,
            a_km: r_geo,
            e_max: 200.0 / r_geo,
            i_max_rad: 15f64.to_radians(),
            phi_tol_rad: 1f64.to_radians(),
            rtol: 1e-11,
            tol: 1e-8,
            max_days: 150.0,
            max_wall_s: f64::INFINITY,
            progress: None,
        }
    }
    pub fn ocp(&self) -> GeoOcp {
        GeoOcp {
            model: GeoModel::seed001(
                self.epoch,
                self.area_to_mass_m2_kg,
                self.terms,
                self.max_days * 86_400.0,
            ),
            steering: self.steering,
        }
    }
    /// `[r₀, 0, 0, 0, 0, t = 0]` (001 eq 61).
    pub fn y0(&self) -> [f64; 6] {
        [self.r0_km, 0.0, 0.0, 0.0, 0.0, 0.0]
    }
    /// The slot's Earth-fixed longitude: `φ(t₀) = L₀ − θ₀ − λ_GEO = φ₀`.
    pub fn lambda_geo_rad(&self, ocp: &GeoOcp) -> f64 {
        self.l0_rad - ocp.model.theta0_rad - self.phi0_rad
    }
}

/// One step of the homotopy path: every solve is recorded, also a converged one the walk
/// refused (a raising extremal on the lowering walk, `ν_a ≤ 0`) and retried with a
/// shorter step.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PhasingStep {
    /// `lowering` (fixed `L_f`, `a*` unknown), `free_lf` (the free-`L_f` problem at
    /// `a* = r_GEO`), `catch_up` (fixed `L_f`, phase free, `Φ_f` reported) or `polish`
    /// (the true problem, free `L_f`, phase active).
    pub stage: &'static str,
    pub revolutions: f64,
    /// `a* − r₀` (km) on the lowering stage, `Φ*` (deg) on the others (the phase reached
    /// on `catch_up`).
    pub target: f64,
    pub converged: bool,
    pub iterations: u64,
    pub residual_norm: f64,
    pub t_f_days: f64,
    pub e_f: f64,
    pub e_active: bool,
    pub crossings: usize,
    pub jacobian_condition: f64,
    /// `ν_a, ν_e, ν_i, ν_φ` of the step.
    pub nu: [f64; 4],
    /// `H(L_f)` of the step (0 on a free-`L_f` solve without the phase active).
    pub hamiltonian: f64,
}

/// A converged (or best) rendezvous extremal.
#[derive(Debug, Clone)]
pub struct PhasingSolution {
    pub unknowns: PhasingUnknowns,
    pub flown: PhasingFlown,
    pub residual: DVector<f64>,
    pub residual_norm: f64,
    pub status: Status,
    pub active: PhasingActive,
    pub targets: PhasingTargets,
    pub lambda_geo_rad: f64,
    /// The free `Φ` of the lowering stage's extremal (where the catch-up starts), rad.
    pub phi_free_rad: f64,
    pub path: Vec<PhasingStep>,
    pub stats: SolveStats,
    pub stop_reason: Option<String>,
}

impl PhasingSolution {
    pub fn t_f_days(&self) -> f64 {
        self.flown.y_f[5] / COST_SCALE_S
    }
    pub fn revolutions(&self, l0: f64) -> f64 {
        (self.flown.l_f - l0) / std::f64::consts::TAU
    }
}

struct Point {
    u: PhasingUnknowns,
    flown: PhasingFlown,
    residual: DVector<f64>,
    norm: f64,
    status: Status,
    condition: f64,
}

/// A walk's end: what it reached, or the last converged point and why it stopped.
type Walked<T> = Result<T, (Point, String)>;

struct Walker<'a> {
    case: &'a PhasingCase,
    ocp: GeoOcp,
    lambda_geo: f64,
    stats: SolveStats,
    path: Vec<PhasingStep>,
    deadline: Instant,
}

fn condition(sv: &[f64]) -> f64 {
    let max = sv.iter().copied().fold(0.0, f64::max);
    let min = sv.iter().copied().fold(f64::INFINITY, f64::min);
    if min > 0.0 {
        max / min
    } else {
        f64::INFINITY
    }
}

fn lerp(a: &PhasingUnknowns, b: &PhasingUnknowns, w: f64) -> PhasingUnknowns {
    let m = |x: f64, y: f64| x + (y - x) * w;
    PhasingUnknowns {
        lam0: std::array::from_fn(|j| m(a.lam0[j], b.lam0[j])),
        l_f: m(a.l_f, b.l_f),
        a_target_km: m(a.a_target_km, b.a_target_km),
        phi_target_rad: m(a.phi_target_rad, b.phi_target_rad),
        nu: std::array::from_fn(|j| m(a.nu[j], b.nu[j])),
    }
}

impl Walker<'_> {
    fn problem(
        &self,
        targets: PhasingTargets,
        active: PhasingActive,
        free: Free,
    ) -> PhasingShooting<'_> {
        PhasingShooting {
            ocp: &self.ocp,
            l0: self.case.l0_rad,
            y0: self.case.y0(),
            lambda_geo_rad: self.lambda_geo,
            targets,
            active,
            free,
            ode: flight_options(self.case.rtol),
        }
    }

    fn solve(
        &mut self,
        stage: &'static str,
        targets: PhasingTargets,
        active: PhasingActive,
        free: Free,
        guess: &PhasingUnknowns,
    ) -> Result<Point, Error> {
        let gn = GaussNewton {
            tol: self.case.tol,
            rank_rtol: 1e-13,
            max_iterations: 15,
            jacobian: JacobianKind::Forward,
            fd_step: 1e-7,
        };
        let it0 = self.stats.iterations;
        let mut stats = std::mem::take(&mut self.stats);
        let out = {
            let pb = self.problem(targets, active, free);
            solve_problem(&pb, pb.scale(guess), &gn, &mut stats).map(|s| Point {
                u: pb.unscale(&s.unknowns),
                flown: s.shot.flown,
                residual: s.shot.residual,
                norm: s.residual_norm,
                status: s.status,
                condition: condition(&s.rank.singular_values),
            })
        };
        self.stats = stats;
        if let Ok(p) = &out {
            let step = PhasingStep {
                stage,
                revolutions: (p.flown.l_f - self.case.l0_rad) / std::f64::consts::TAU,
                target: if stage == "lowering" {
                    p.u.a_target_km - self.case.r0_km
                } else {
                    p.u.phi_target_rad.to_degrees()
                },
                converged: p.status == Status::Converged,
                iterations: self.stats.iterations - it0,
                residual_norm: p.norm,
                t_f_days: p.flown.y_f[5] / COST_SCALE_S,
                e_f: p.flown.y_f[1].hypot(p.flown.y_f[2]),
                e_active: active.e,
                crossings: p.flown.crossings.len(),
                jacobian_condition: p.condition,
                nu: p.u.nu,
                hamiltonian: p.flown.h_f,
            };
            if let Some(f) = self.case.progress {
                f(&step);
            }
            self.path.push(step);
        }
        out
    }

    /// Walks `L_f` up from `start` (converged at fixed `L_f` with the target of `pick`
    /// unknown) until `reached` says the target passed its goal; returns the last two
    /// converged points (before and after the goal) or the reason the walk stopped.
    #[allow(clippy::too_many_arguments)]
    fn walk(
        &mut self,
        stage: &'static str,
        targets: PhasingTargets,
        active: &mut PhasingActive,
        fixed: fn(f64) -> Free,
        start: Point,
        reached: &dyn Fn(&PhasingUnknowns) -> bool,
        valid: &dyn Fn(&PhasingUnknowns) -> bool,
        cap: &dyn Fn(Option<&PhasingUnknowns>, &PhasingUnknowns) -> f64,
    ) -> Result<Walked<(Point, Point)>, Error> {
        let tau = std::f64::consts::TAU;
        let (h0, _, h_min) = REV_STEP;
        let mut h = h0 * tau;
        let mut prev: Option<PhasingUnknowns> = None;
        let mut here = start;
        loop {
            if Instant::now() > self.deadline {
                let why = format!(
                    "wall-time budget of {} s spent on the {stage} walk at {:.3} revolutions",
                    self.case.max_wall_s,
                    (here.u.l_f - self.case.l0_rad) / tau
                );
                return Ok(Err((here, why)));
            }
            let l_f = here.u.l_f + h;
            let mut guess = match &prev {
                Some(p) => lerp(p, &here.u, 1.0 + h / (here.u.l_f - p.l_f)),
                None => here.u,
            };
            guess.l_f = l_f;
            let mut trial = self.solve(stage, targets, *active, fixed(l_f), &guess);
            if let Ok(p) = &trial {
                let e_f = p.flown.y_f[1].hypot(p.flown.y_f[2]);
                let pin = !active.e && e_f > targets.e_max;
                let release = active.e && p.u.nu[1] < 0.0;
                if p.status == Status::Converged && (pin || release) {
                    // The eccentricity bound turns active (or inactive) here: ν_e = 0
                    // at the switch.
                    active.e = pin;
                    let g = PhasingUnknowns {
                        nu: [p.u.nu[0], 0.0, p.u.nu[2], p.u.nu[3]],
                        ..p.u
                    };
                    trial = self.solve(stage, targets, *active, fixed(l_f), &g);
                }
            }
            match trial {
                Ok(p) if p.status == Status::Converged && valid(&p.u) => {
                    let done = reached(&p.u);
                    prev = Some(here.u);
                    if done {
                        return Ok(Ok((here, p)));
                    }
                    here = p;
                    h = (h * 1.5).min(cap(prev.as_ref(), &here.u) * tau);
                }
                _ => {
                    h *= 0.5;
                    if h < h_min * tau {
                        let why = format!(
                            "{stage} walk: the L_f step fell below {h_min} revolutions at {:.3} revolutions",
                            (here.u.l_f - self.case.l0_rad) / tau
                        );
                        return Ok(Err((here, why)));
                    }
                }
            }
        }
    }
}

impl Walker<'_> {
    /// Maps a converged phase-free extremal `d` at fixed `L_f` ([`Free::PhaseFree`]) to a
    /// guess of the true problem (free `L_f`, phase active at `Φ* = Φ_f(d)`). The adjoint
    /// is homogeneous of degree one in `λ` and the sail law of degree zero, so `κλ` flies
    /// the same trajectory with `κH`. The true conditions want
    /// `λ_t = −(1/T + γ ∂Φ/∂t)` and `H = γ ∂Φ/∂L` with `γ = ν_φ s/φ_tol`; from
    /// `λ_t(d) = −1/T` and `H(d) = H_d`: `κ = 1 + Tγ ∂Φ/∂t` and `κH_d = γ ∂Φ/∂L`, so
    /// `γ = H_d/(∂Φ/∂L − T H_d ∂Φ/∂t)`. `ν_a, ν_e, ν_i` scale with `κ`; the `ν_φ` parts of
    /// `λ_h, λ_k` (the node's `∂α/∂h, ∂α/∂k`, first order in the tiny inclination) are
    /// left to the polish.
    fn true_guess(&self, targets: &PhasingTargets, d: &Point) -> (PhasingUnknowns, f64) {
        let (_, dphi) = phase(&self.ocp, self.lambda_geo, &d.flown.y_f, d.flown.l_f);
        let h_d = d.flown.h_f;
        let gamma = h_d / (dphi[3] - COST_SCALE_S * h_d * dphi[2]);
        let kappa = 1.0 + COST_SCALE_S * gamma * dphi[2];
        let c = targets.side / targets.phi_tol_rad;
        let u = PhasingUnknowns {
            lam0: d.u.lam0.map(|v| kappa * v),
            l_f: d.flown.l_f,
            a_target_km: targets.a_km,
            phi_target_rad: d.flown.phi_f,
            nu: [
                kappa * d.u.nu[0],
                kappa * d.u.nu[1],
                kappa * d.u.nu[2],
                gamma / c,
            ],
        };
        (u, kappa)
    }

    /// Stage 2, the catch-up: walks `L_f` up from the free extremal `start` in the
    /// phase-free problem at fixed `L_f` until the phase reached passes `goal`, brackets
    /// and interpolates it there, and polishes the true problem (free `L_f`, phase active
    /// at `goal`, `ν_φ > 0`) from the mapped costates of [`Self::true_guess`].
    fn catch_up(
        &mut self,
        mut targets: PhasingTargets,
        active: &mut PhasingActive,
        start: Point,
        goal: f64,
    ) -> Result<Walked<Point>, Error> {
        let walked = self.walk(
            "catch_up",
            targets,
            active,
            Free::PhaseFree,
            start,
            &|u| u.phi_target_rad >= goal,
            &|_| true,
            &|prev, here| catch_up_cap(prev, here, goal),
        )?;
        let (mut before, mut after) = match walked {
            Ok(pair) => pair,
            Err(e) => return Ok(Err(e)),
        };
        // Regula falsi on L_f (Illinois: the end kept twice has its miss halved) for the
        // phase-free extremal that reaches `goal`; the bracket narrows on each trial.
        let mut d = None;
        let (mut fb, mut fa) = (
            before.u.phi_target_rad - goal,
            after.u.phi_target_rad - goal,
        );
        let mut side = 0i8;
        for _ in 0..8 {
            let w = (fb / (fb - fa)).clamp(0.0, 1.0);
            let mut g = lerp(&before.u, &after.u, w);
            g.phi_target_rad = goal;
            let p = self.solve("catch_up", targets, *active, Free::PhaseFree(g.l_f), &g)?;
            if p.status != Status::Converged {
                break;
            }
            let miss = p.u.phi_target_rad - goal;
            if miss.abs() <= 1e-6 * targets.phi_tol_rad {
                d = Some(p);
                break;
            }
            if miss < 0.0 {
                before = p;
                fb = miss;
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            } else {
                after = p;
                fa = miss;
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            }
        }
        let d = d.unwrap_or(after);
        let (mut g, _) = self.true_guess(&targets, &d);
        targets.phi_target_rad = goal;
        g.phi_target_rad = goal;
        active.phi = true;
        for _ in 0..3 {
            let p = self.solve("polish", targets, *active, Free::Longitude, &g)?;
            if p.status != Status::Converged {
                let why = format!(
                    "polish of the true problem at phase target {:.4} deg did not converge (|r| = {:.3e})",
                    goal.to_degrees(),
                    p.norm
                );
                return Ok(Err((p, why)));
            }
            // Active set of the eccentricity bound: ν_e < 0 releases it, e_f > e_max pins it.
            let e_f = p.flown.y_f[1].hypot(p.flown.y_f[2]);
            if active.e && p.u.nu[1] < 0.0 {
                active.e = false;
            } else if !active.e && e_f > targets.e_max {
                active.e = true;
            } else {
                return Ok(Ok(p));
            }
            g = PhasingUnknowns {
                nu: [p.u.nu[0], 0.0, p.u.nu[2], p.u.nu[3]],
                ..p.u
            };
        }
        let p = self.solve("polish", targets, *active, Free::Longitude, &g)?;
        Ok(Ok(p))
    }
}

/// Largest next step of the catch-up walk, revolutions: whole revolutions far from the
/// goal (the oscillation of `Φ_f` in `L_f` is then stepped over at the same orbital
/// position), [`CATCH_UP_FINE_REV`] once the goal is within the margin plus twice the
/// phase gained over the last step.
fn catch_up_cap(prev: Option<&PhasingUnknowns>, here: &PhasingUnknowns, goal: f64) -> f64 {
    let gain = prev.map_or(0.0, |p| (here.phi_target_rad - p.phi_target_rad).max(0.0));
    if here.phi_target_rad + 2.0 * gain + CATCH_UP_FINE_MARGIN_RAD >= goal {
        CATCH_UP_FINE_REV
    } else {
        REV_STEP.1
    }
}

/// The initial guess at `L_f = L₀ + ΔL`: costates of "lower `p`", `λ_t = −1/T`, `λ_p`
/// scaled so that `H = 0` where that law lowers `p` fastest on the initial orbit (at the
/// start the sunlight may be along the velocity, where the sail cannot lower it at all),
/// `a*` a tenth of that rate over `ΔL`.
fn lowering_guess(w: &Walker<'_>, dl: f64) -> Result<PhasingUnknowns, Error> {
    let case = w.case;
    let y0 = case.y0();
    let l0 = case.l0_rad;
    let dir = [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let n0 = (w.ocp.model.mu_km3_s2 / case.r0_km.powi(3)).sqrt();
    let mut best: Option<(f64, f64)> = None;
    for k in 0..32 {
        let l = l0 + std::f64::consts::TAU * k as f64 / 32.0;
        let mut y = y0;
        y[5] = (l - l0) / n0;
        let lit = !case.terms.shadow || w.ocp.model.shadow_function(&y, l) >= 0.0;
        if let Ok(e) = w.ocp.eval(l, &y, &dir, lit) {
            if e.f[0].is_finite() && best.is_none_or(|b| e.f[0] < b.0) {
                best = Some((e.f[0], e.f[5]));
            }
        }
    }
    let (dp_dl, dt_dl) = match best {
        Some(b) if b.0 < 0.0 => b,
        _ => {
            return Err(ShootError::Unphysical {
                what: "largest dp/dL of the p-lowering law on the initial orbit, km/rad",
                value: best.map_or(f64::NAN, |b| b.0),
            }
            .into())
        }
    };
    // H = λ_p dp/dL + λ_t dt/dL = 0 with λ_t = −1/T.
    let lam_p = dt_dl / (COST_SCALE_S * dp_dl);
    Ok(PhasingUnknowns {
        lam0: [lam_p, 0.0, 0.0, 0.0, 0.0, -1.0 / COST_SCALE_S],
        l_f: l0 + dl,
        a_target_km: case.r0_km + 0.1 * dp_dl * dl,
        phi_target_rad: 0.0,
        nu: [-lam_p * A_SCALE_KM, 0.0, 0.0, 0.0],
    })
}

/// Solves the rendezvous from a cold start (module docs).
///
/// # Errors
/// [`Error`] when the very first extremal cannot be flown.
pub fn solve_phasing_cold(case: &PhasingCase) -> Result<PhasingSolution, Error> {
    let t0 = Instant::now();
    let ocp = case.ocp();
    let lambda_geo = case.lambda_geo_rad(&ocp);
    let mut w = Walker {
        case,
        ocp,
        lambda_geo,
        stats: SolveStats::default(),
        path: Vec::new(),
        deadline: t0 + std::time::Duration::from_secs_f64(case.max_wall_s.clamp(0.0, 1e9)),
    };
    let tau = std::f64::consts::TAU;
    let mut targets = PhasingTargets {
        a_km: case.a_km,
        e_max: case.e_max,
        i_max_rad: case.i_max_rad,
        phi_tol_rad: case.phi_tol_rad,
        phi_target_rad: 0.0,
        side: -1.0,
    };
    let mut active = PhasingActive {
        e: false,
        i: false,
        phi: false,
    };
    let finish = |w: Walker<'_>,
                  p: Point,
                  active: PhasingActive,
                  targets: PhasingTargets,
                  phi_free: f64,
                  stop: Option<String>| {
        let mut stats = w.stats;
        stats.wall_ms = t0.elapsed().as_secs_f64() * 1e3;
        let stop = match stop {
            None if p.status != Status::Converged => {
                Some(format!("last solve not converged (|r| = {:.3e})", p.norm))
            }
            s => s,
        };
        let status = match &stop {
            None => Status::Converged,
            Some(why) => {
                Status::NotConverged(format!("the homotopy stopped before its target: {why}"))
            }
        };
        PhasingSolution {
            unknowns: p.u,
            flown: p.flown,
            residual: p.residual,
            residual_norm: p.norm,
            status,
            active,
            targets,
            lambda_geo_rad: w.lambda_geo,
            phi_free_rad: phi_free,
            path: w.path,
            stats,
            stop_reason: stop,
        }
    };
    // Stage 1: lowering at fixed L_f, a* unknown.
    let dl0 = FIRST_REV * tau;
    let g0 = lowering_guess(&w, dl0)?;
    let first = w.solve("lowering", targets, active, Free::ATarget(g0.l_f), &g0)?;
    if first.status != Status::Converged || first.u.nu[0] <= 0.0 {
        let why = (first.u.nu[0] <= 0.0).then(|| {
            format!(
                "the first extremal raises the orbit (nu_a = {:.3e}), not lowers it",
                first.u.nu[0]
            )
        });
        return Ok(finish(w, first, active, targets, f64::NAN, why));
    }
    let goal_a = case.a_km;
    let walked = w.walk(
        "lowering",
        targets,
        &mut active,
        Free::ATarget,
        first,
        &|u| u.a_target_km <= goal_a,
        &|u| u.nu[0] > 0.0,
        &|_, _| REV_STEP.1,
    )?;
    let (before, after) = match walked {
        Ok(pair) => pair,
        Err((p, why)) => return Ok(finish(w, p, active, targets, f64::NAN, Some(why))),
    };
    let wa = (goal_a - before.u.a_target_km) / (after.u.a_target_km - before.u.a_target_km);
    let mut g = lerp(&before.u, &after.u, wa);
    g.a_target_km = goal_a;
    let low = w.solve("free_lf", targets, active, Free::Longitude, &g)?;
    if low.status != Status::Converged {
        return Ok(finish(w, low, active, targets, f64::NAN, None));
    }
    let phi_free = low.flown.phi_f;
    if wrap(phi_free).abs() <= case.phi_tol_rad {
        // Already in the slot's window: the phase constraint is inactive.
        return Ok(finish(w, low, active, targets, phi_free, None));
    }
    // Stage 2: catch-up, L_f walked up in the phase-free problem at fixed L_f (it
    // coincides with the free-L_f problem at the free extremal), then the polish of the
    // true problem at the goal. Not the phase target walked with L_f free: each peak of
    // Φ_f(L_f) is a fold of that walk, the first 0.06° above Φ_free (module docs).
    let goal_phi = tau * (phi_free / tau).ceil() - case.phi_tol_rad;
    let start = Point {
        u: PhasingUnknowns {
            phi_target_rad: phi_free,
            ..low.u
        },
        ..low
    };
    let walked = w.catch_up(targets, &mut active, start, goal_phi)?;
    match walked {
        Ok(p) => {
            targets.phi_target_rad = goal_phi;
            let why = (p.u.nu[3] <= 0.0).then(|| {
                format!(
                    "the polished extremal has nu_phi = {:.3e} <= 0 (the phase bound is not what holds it)",
                    p.u.nu[3]
                )
            });
            Ok(finish(w, p, active, targets, phi_free, why))
        }
        Err((p, why)) => {
            targets.phi_target_rad = p.u.phi_target_rad;
            Ok(finish(w, p, active, targets, phi_free, Some(why)))
        }
    }
}
