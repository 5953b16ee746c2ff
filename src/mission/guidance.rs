//! The guidance loop: at every perigee, re-solve the switching law from the osculating
//! state ([`super::resolve`]); fly it one revolution in the full model of
//! [`crate::engine`]; record the revolution; repeat.
//!
//! A law is flown as a clock schedule ([`Schedule`]): the ECS state from the start, the
//! switch times since the perigee epoch and the revolution's duration, all taken from the
//! re-solve's planar flight. The engine run stops at every switch, the thrust term is
//! replaced and the integrator restarted there (the thrust is discontinuous). The next
//! revolution starts where this one ends; its osculating true anomaly (near 0) is the
//! next re-solve's start anomaly, so timing errors do not accumulate.
//!
//! When a re-solve does not converge (no admissible law from that state, or the shooting
//! failed), the revolution is counted as failed and the loop flies the last schedule that
//! did converge ([`FailurePolicy::PreviousLaw`]); the row says so. The loop state after
//! every revolution is a [`Checkpoint`] (serde): a run resumed from its last checkpoint
//! continues bit for bit.

use crate::astro::time::format_iso_utc;
use crate::constants::DAY_S;
use crate::error::Error;
use crate::model::vec3::V3;
use crate::model::Dynamics;
use crate::propagate::Scaled;

use super::case::{MissionCase, Perturbations};
use super::flight::{fly_schedule, Schedule, World};
use super::resolve::{resolve, ResolveOptions, Revolution};
use super::sky::{ecliptic_orbit, sun_at, wrap_pi};

/// What the loop does when a re-solve finds no admissible law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailurePolicy {
    /// Fly the last schedule that converged (the first revolution's design law if none).
    PreviousLaw,
}

/// How a mission is run.
#[derive(Debug, Clone)]
pub struct MissionSettings {
    pub case: MissionCase,
    /// Which perturbations fly (the case's, or a command-line variant).
    pub perturbations: Perturbations,
    /// Revolutions are started while the time since the epoch is below this (days).
    pub days: f64,
    /// Fly the first revolution's schedule unchanged every revolution.
    pub open_loop: bool,
    pub failure: FailurePolicy,
    pub resolve: ResolveOptions,
    /// The targets tried at each perigee, in order, as `(k_ae, k_apse)`: the fraction of the
    /// way from the osculating `a, e` back to `a0, e0`, and of the apse-line error, that the
    /// revolution is to close. The first that converges is flown.
    pub targets: Vec<[f64; 2]>,
    /// Full-model correction passes per revolution: fly the planned law in the full model,
    /// take its terminal miss against the planar plan, and re-solve aiming that much short
    /// (0: the planar re-solve alone, blind to the perturbations).
    pub model_passes: usize,
    /// Which parts of the predicted miss `[a, e, apse line]` a correction pass aims off
    /// (all three by default). Aiming off only the apse line leaves the `a, e` targets
    /// where the planar model puts them, so a Moon-driven `e` miss beyond the law's
    /// authority does not make every target of the next re-solve unreachable.
    pub aim_off: [bool; 3],
}

/// Default [`MissionSettings::targets`]: eq (14) in full first; then less of the `a, e`
/// correction with the apse line still put on the Sun line; then less of the apse line.
pub const TARGETS: [[f64; 2]; 8] = [
    [1.0, 1.0],
    [0.5, 1.0],
    [0.25, 1.0],
    [0.0, 1.0],
    [0.0, 0.75],
    [0.0, 0.5],
    [0.0, 0.25],
    [0.0, 0.0],
];

impl MissionSettings {
    /// The case's own perturbations and duration, closed loop.
    pub fn new(case: MissionCase) -> Self {
        Self {
            perturbations: case.perturbations,
            days: case.days,
            open_loop: false,
            failure: FailurePolicy::PreviousLaw,
            resolve: ResolveOptions::default(),
            targets: TARGETS.to_vec(),
            model_passes: 0,
            aim_off: [true; 3],
            case,
        }
    }

    /// A one-line description of everything that decides the result: the checkpoint
    /// journal of a run is only resumed under the same key.
    pub fn key(&self) -> String {
        let c = &self.case;
        format!(
            "mission v1; epoch {}; rp {} ra {} Re; n {}; a_pmin {} mm/s2; sky {}; perturbations {}; open_loop {}; engine_tol {:e}; resolve_tol {:e}",
            c.epoch_utc,
            c.rp_re,
            c.ra_re,
            c.n,
            c.a_pmin_mm_s2,
            c.sky.name(),
            self.perturbations.label(),
            self.open_loop,
            c.engine_tol,
            self.resolve.tol_residual
        ) + &format!(
            "; targets {:?}; model_passes {}",
            self.targets, self.model_passes
        ) + &if self.aim_off == [true; 3] {
            String::new()
        } else {
            format!("; aim_off {:?}", self.aim_off)
        }
    }
}

/// One revolution of the mission, measured at its perigee epoch.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RevolutionRow {
    /// 1-based revolution number.
    pub revolution: usize,
    /// Start of the revolution (ISO UTC).
    pub perigee_epoch: String,
    /// Days since the case epoch.
    pub day: f64,
    /// Ecliptic longitude of the perigee minus the Sun's, at the start (deg, signed).
    pub apse_error_deg: f64,
    /// The same at the end of the revolution (the next perigee).
    pub apse_error_end_deg: f64,
    /// Largest `|apse error|` on samples every 30 min of the revolution (deg).
    pub max_apse_error_in_revolution_deg: f64,
    /// Ecliptic longitudes of the Sun and of the perigee at the start (deg, in [0, 360)).
    pub sun_lon_deg: f64,
    pub perigee_lon_deg: f64,
    /// Osculating semimajor axis at the start (km).
    pub a_km: f64,
    pub e: f64,
    /// Inclination to the ecliptic of J2000 at the start (deg).
    pub i_ecliptic_deg: f64,
    /// Osculating true anomaly at the start (deg): the re-solve's start anomaly.
    pub nu_start_deg: f64,
    /// ECS on-fraction of the law flown, over its anomaly span (eq 24).
    pub on_fraction: f64,
    /// ECS on-fraction of the law flown, over time.
    pub on_time_fraction: f64,
    /// Time in the Earth's shadow (umbra or penumbra) during the revolution (min).
    pub eclipse_minutes: f64,
    /// `converged`, `not_converged` (the loop then flew `law_flown`), or `open_loop`.
    pub status: String,
    /// What the re-solve settled for (a partial target) or why it failed.
    pub status_detail: Option<String>,
    /// Fraction of the way back to `a0, e0` and of the apse-line error the flown law aims
    /// to close in this revolution (1: eq 14 in full; `None` on a failed or open-loop
    /// revolution).
    pub correction_ae: Option<f64>,
    pub correction_apse: Option<f64>,
    /// Re-solves tried (one per target of [`MissionSettings::targets`] until one
    /// converges).
    pub solve_attempts: usize,
    /// Full-model correction passes used and the last predicted terminal miss of the
    /// planar plan `[Δa km, Δe, Δapse deg]` (see [`MissionSettings::model_passes`]).
    pub model_passes: usize,
    pub predicted_miss: Option<[f64; 3]>,
    /// Which law was flown: `solved` (this revolution's), `previous` (the last converged
    /// one, after a failed re-solve), `first` (open loop: revolution 1's).
    pub law_flown: String,
    pub switches_deg: Vec<f64>,
    pub duration_days: f64,
    /// Re-solve residual norm, Gauss–Newton iterations, RHS evaluations and wall time.
    pub solve_residual_norm: Option<f64>,
    pub solve_iterations: u64,
    pub solve_rhs_evals: usize,
    pub solve_ms: f64,
    /// The engine flight's work and wall time.
    pub engine_rhs_evals: usize,
    pub engine_steps: usize,
    pub engine_ms: f64,
    /// Sun's ecliptic-longitude rate (deg/day) and the thrust scale `(AU/r⊙)²` used.
    pub sun_rate_deg_day: f64,
    pub thrust_scale: f64,
}

/// The loop state after a revolution: enough to continue exactly from there.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Checkpoint {
    pub row: RevolutionRow,
    /// Time since the epoch at the end of the revolution (s) and the EME2000 state there.
    pub t_s: f64,
    pub r_km: V3,
    pub v_km_s: V3,
    /// Costates of the last converged re-solve (the next warm start).
    pub lambda0: [f64; 4],
    /// The last converged schedule (flown after a failure) and the first one (open loop).
    pub last_good: Option<Schedule>,
    pub first: Option<Schedule>,
}

/// The year's summary and every revolution.
#[derive(Debug, Clone, serde::Serialize)]
pub struct MissionReport {
    pub name: String,
    pub epoch: String,
    pub sky: String,
    pub perturbations: String,
    pub open_loop: bool,
    /// Full-model correction passes per revolution ([`MissionSettings::model_passes`]).
    pub model_passes: usize,
    pub dynamics: String,
    pub days: f64,
    pub n: f64,
    pub a_pmin_mm_s2: f64,
    pub revolutions: usize,
    /// Largest `|apse error|` at the perigees (deg), the last one included.
    pub max_apse_error_deg: f64,
    /// Largest `|apse error|` on the 30-min samples inside the revolutions (deg).
    pub max_apse_error_in_revolution_deg: f64,
    /// Mean of the per-revolution ECS on-fraction (eq 24).
    pub mean_on_fraction: f64,
    pub mean_on_time_fraction: f64,
    /// Revolutions whose re-solve did not converge.
    pub failed_revolutions: usize,
    /// What the loop flew on those.
    pub failure_policy: FailurePolicy,
    pub eclipse_hours: f64,
    /// Final osculating elements (ecliptic) and apse error.
    pub final_a_km: f64,
    pub final_e: f64,
    pub final_i_ecliptic_deg: f64,
    pub final_apse_error_deg: f64,
    /// Revolutions taken from a checkpoint journal rather than flown in this run.
    pub resumed_revolutions: usize,
    pub resolve_tol: f64,
    pub engine_tol: f64,
    pub engine_rhs_evals: usize,
    pub solve_rhs_evals: usize,
    pub wall_ms: f64,
    pub per_revolution: Vec<RevolutionRow>,
}

/// What the re-solves of one perigee did.
#[derive(Debug, Default)]
struct PlanInfo {
    /// Full-model correction passes whose re-solve converged.
    passes: usize,
    /// The last predicted miss `[Δa km, Δe, Δapse deg]`.
    predicted_miss: Option<[f64; 3]>,
    engine_rhs_evals: usize,
    attempts: usize,
    iterations: u64,
    rhs_evals: usize,
    ms: f64,
    residual_norm: Option<f64>,
    correction: [Option<f64>; 2],
    detail: Option<String>,
}

/// A converged re-solve: its costates, its schedule and the terminal
/// `[a/a0, e, ω − Ω t]` of its planar flight.
type Planned = ([f64; 4], Schedule, [f64; 3]);

impl PlanInfo {
    fn absorb(&mut self, o: &PlanInfo) {
        self.attempts += o.attempts;
        self.iterations += o.iterations;
        self.rhs_evals += o.rhs_evals;
        self.ms += o.ms;
        self.residual_norm = o.residual_norm.or(self.residual_norm);
    }
}

/// Re-solves `rev` for each target of `targets` in turn (each warm-started from
/// `lambda0`), aiming `bias` short of it (the full model's predicted miss, see
/// [`MissionSettings::model_passes`]), and returns the first that converges.
fn plan(
    rev: &Revolution,
    lambda0: [f64; 4],
    opts: &ResolveOptions,
    targets: &[[f64; 2]],
    bias: &[f64; 3],
    info: &mut PlanInfo,
) -> Option<Planned> {
    let units = rev.scaled.units;
    let design = rev.design_target();
    let here = [rev.x0[0], rev.x0[1], rev.x0[2]];
    let mut why = Vec::new();
    for &[k_ae, k_w] in targets {
        let mut r = *rev;
        // The aim point: the design, less the predicted miss, approached by k.
        let aim = |i: usize, k: f64| here[i] + k * (design[i] - bias[i] - here[i]);
        r.target = [aim(0, k_ae), aim(1, k_ae), aim(2, k_w)];
        info.attempts += 1;
        match resolve(&r, lambda0, opts) {
            Ok(s) => {
                info.iterations += s.iterations;
                info.rhs_evals += s.stats.rhs_evals;
                info.ms += s.stats.wall_ms;
                info.residual_norm = Some(s.residual_norm);
                if s.converged {
                    info.correction = [Some(k_ae), Some(k_w)];
                    if k_ae < 1.0 || k_w < 1.0 {
                        info.detail = Some(format!(
                            "aimed at {k_ae} of the way back to a0, e0 and {k_w} of the apse-line error (the fuller targets had no converged law: {})",
                            why.join("; ")
                        ));
                    }
                    let sched = Schedule {
                        tau0: s.law.tau0,
                        switch_s: s.law.switch_t.iter().map(|t| t * units.t_s).collect(),
                        duration_s: s.law.t_f() * units.t_s,
                        switches_deg: s.law.switches_rad.iter().map(|x| x.to_degrees()).collect(),
                        on_fraction: s.law.on_fraction(rev.nu0),
                    };
                    let y = &s.law.y_f;
                    let end = [y[0], y[1], y[2] - r.scaled.om * y[3]];
                    return Some((s.lambda0, sched, end));
                }
                why.push(format!("[{k_ae}, {k_w}]: residual {:.2e}", s.residual_norm));
            }
            Err(e) => why.push(format!("[{k_ae}, {k_w}]: {e}")),
        }
    }
    info.detail = Some(format!("no target converged: {}", why.join("; ")));
    info.correction = [None, None];
    None
}

/// [`plan`] from the warm start `lambda0`; when no target converges from there, [`plan`]
/// again from the design orbit's costates `design` (a warm start left by an unusual
/// revolution can be outside every target's basin, and is kept until a re-solve converges:
/// without this restart one bad warm start fails every later revolution).
#[allow(clippy::too_many_arguments)]
fn plan_or_restart(
    rev: &Revolution,
    lambda0: [f64; 4],
    design: [f64; 4],
    opts: &ResolveOptions,
    targets: &[[f64; 2]],
    bias: &[f64; 3],
    info: &mut PlanInfo,
) -> Option<Planned> {
    let planned = plan(rev, lambda0, opts, targets, bias, info);
    if planned.is_some() || lambda0 == design {
        return planned;
    }
    let mut again = PlanInfo::default();
    let planned = plan(rev, design, opts, targets, bias, &mut again);
    let warm = info.detail.take().unwrap_or_default();
    info.absorb(&again);
    info.correction = again.correction;
    info.detail = Some(match (&planned, again.detail) {
        (Some(_), None) => {
            format!("restarted from the design orbit's costates (from the warm start {warm})")
        }
        (Some(_), Some(d)) => {
            format!("restarted from the design orbit's costates (from the warm start {warm}); {d}")
        }
        (None, d) => format!(
            "from the warm start {warm}; from the design orbit's costates {}",
            d.unwrap_or_default()
        ),
    });
    planned
}

/// Runs the mission from the epoch, or from the last of `resume` (checkpoints of an earlier
/// run with the same [`MissionSettings::key`]). `on_revolution` is called with each new
/// checkpoint as soon as it exists (write it down: an interrupted run loses nothing);
/// an error it returns stops the run.
///
/// # Errors
/// [`Error::Ode`] when an engine flight fails, [`Error::Shoot`] when the design-orbit
/// solve cannot be flown; a re-solve that does not converge is not an error (see
/// [`FailurePolicy`]).
pub fn run(
    settings: &MissionSettings,
    resume: &[Checkpoint],
    on_revolution: &mut dyn FnMut(&Checkpoint) -> Result<(), Error>,
) -> Result<MissionReport, Error> {
    let started = std::time::Instant::now();
    let w = World::new(settings);
    let units = w.units();
    let design_lambda0 = w.design_solution()?.converged()?.lambda0;
    let mut rows: Vec<RevolutionRow> = resume.iter().map(|c| c.row.clone()).collect();
    let (mut t_s, mut r, mut v, mut lambda0, mut last_good, mut first) = match resume.last() {
        Some(c) => (
            c.t_s,
            c.r_km,
            c.v_km_s,
            c.lambda0,
            c.last_good.clone(),
            c.first.clone(),
        ),
        None => {
            let (r0, v0) = w.initial_state();
            (0.0, r0, v0, design_lambda0, None, None)
        }
    };
    let end_s = settings.days * DAY_S;
    while t_s < end_s {
        let index = rows.len() + 1;
        let sun = sun_at(&*w.eph, t_s);
        let orb = ecliptic_orbit(&r, &v, w.mu);
        let scale = w.thrust_scale(sun.distance_km);
        let apse0 = wrap_pi(orb.perigee_lon_rad - sun.lon_rad);
        let mut plan_info = PlanInfo::default();
        let (sched, status, law_flown) = match (&first, settings.open_loop) {
            (Some(f), true) => (f.clone(), "open_loop", "first"),
            _ => {
                let rev = Revolution {
                    scaled: Scaled {
                        dynamics: Dynamics::Exact,
                        e0: w.e0,
                        om: units.rate_from_rad_s(sun.rate_rad_s),
                        units,
                        day_s: DAY_S,
                    },
                    n: w.n,
                    a_pmin: units.accel_from_mm_s2(w.a_pmin_mm_s2 * scale),
                    nu0: orb.nu_rad,
                    x0: [orb.a_km / w.a0_km, orb.e, apse0, 0.0],
                    target: [1.0, w.e0, 0.0],
                };
                let mut planned = plan_or_restart(
                    &rev,
                    lambda0,
                    design_lambda0,
                    &settings.resolve,
                    &settings.targets,
                    &[0.0; 3],
                    &mut plan_info,
                );
                for _ in 0..settings.model_passes {
                    let Some((lam, sched, end)) = &planned else {
                        break;
                    };
                    // The full model's miss of this law, aimed off in the next re-solve.
                    let pred = fly_schedule(&w, t_s, &r, &v, sched)?;
                    let o = ecliptic_orbit(&pred.r, &pred.v, w.mu);
                    let apse = w.apse_error(t_s + sched.duration_s, &pred.r, &pred.v);
                    let miss = [o.a_km / w.a0_km - end[0], o.e - end[1], apse - end[2]];
                    plan_info.predicted_miss =
                        Some([miss[0] * w.a0_km, miss[1], miss[2].to_degrees()]);
                    let miss: [f64; 3] =
                        std::array::from_fn(|i| if settings.aim_off[i] { miss[i] } else { 0.0 });
                    plan_info.engine_rhs_evals += pred.stats.rhs_evals;
                    let mut info = PlanInfo::default();
                    let again = plan_or_restart(
                        &rev,
                        *lam,
                        design_lambda0,
                        &settings.resolve,
                        &settings.targets,
                        &miss,
                        &mut info,
                    );
                    plan_info.absorb(&info);
                    if again.is_some() {
                        planned = again;
                        plan_info.correction = info.correction;
                        plan_info.detail = info.detail;
                        plan_info.passes += 1;
                    }
                }
                match planned {
                    Some((lam, sched, _)) => {
                        lambda0 = lam;
                        last_good = Some(sched.clone());
                        if first.is_none() {
                            first = Some(sched.clone());
                        }
                        let status = if settings.open_loop {
                            "open_loop"
                        } else {
                            "converged"
                        };
                        (sched, status, "solved")
                    }
                    None => {
                        let fallback = match &last_good {
                            Some(g) => g.clone(),
                            None => {
                                return Err(crate::shoot::NotConverged {
                                    reason: format!(
                                        "revolution {index}: no re-solve converged ({}) and no earlier converged law exists to fly instead",
                                        plan_info.detail.clone().unwrap_or_default()
                                    ),
                                    residual_norm: plan_info.residual_norm.unwrap_or(f64::NAN),
                                }
                                .into());
                            }
                        };
                        (fallback, "not_converged", "previous")
                    }
                }
            }
        };
        let flown = fly_schedule(&w, t_s, &r, &v, &sched)?;
        let t_end = t_s + sched.duration_s;
        let apse_end = w.apse_error(t_end, &flown.r, &flown.v);
        let row = RevolutionRow {
            revolution: index,
            perigee_epoch: format_iso_utc(
                settings.case.epoch + hifitime::Duration::from_seconds(t_s),
            ),
            day: t_s / DAY_S,
            apse_error_deg: apse0.to_degrees(),
            apse_error_end_deg: apse_end.to_degrees(),
            max_apse_error_in_revolution_deg: flown.max_apse_error.to_degrees(),
            sun_lon_deg: crate::model::kepler::wrap_tau(sun.lon_rad).to_degrees(),
            perigee_lon_deg: crate::model::kepler::wrap_tau(orb.perigee_lon_rad).to_degrees(),
            a_km: orb.a_km,
            e: orb.e,
            i_ecliptic_deg: orb.i_rad.to_degrees(),
            nu_start_deg: orb.nu_rad.to_degrees(),
            on_fraction: sched.on_fraction,
            on_time_fraction: sched.on_time_fraction(),
            eclipse_minutes: flown.eclipse_s / 60.0,
            status: status.into(),
            status_detail: plan_info.detail,
            correction_ae: plan_info.correction[0],
            correction_apse: plan_info.correction[1],
            solve_attempts: plan_info.attempts,
            model_passes: plan_info.passes,
            predicted_miss: plan_info.predicted_miss,
            law_flown: law_flown.into(),
            switches_deg: sched.switches_deg.clone(),
            duration_days: sched.duration_s / DAY_S,
            solve_residual_norm: plan_info.residual_norm,
            solve_iterations: plan_info.iterations,
            solve_rhs_evals: plan_info.rhs_evals,
            solve_ms: plan_info.ms,
            engine_rhs_evals: flown.stats.rhs_evals + plan_info.engine_rhs_evals,
            engine_steps: flown.steps,
            engine_ms: flown.ms,
            sun_rate_deg_day: sun.rate_rad_s.to_degrees() * DAY_S,
            thrust_scale: scale,
        };
        t_s = t_end;
        r = flown.r;
        v = flown.v;
        let cp = Checkpoint {
            row: row.clone(),
            t_s,
            r_km: r,
            v_km_s: v,
            lambda0,
            last_good: last_good.clone(),
            first: first.clone(),
        };
        on_revolution(&cp)?;
        rows.push(row);
    }
    let fin = ecliptic_orbit(&r, &v, w.mu);
    let final_apse = w.apse_error(t_s, &r, &v).to_degrees();
    let n_rows = rows.len().max(1) as f64;
    let max_apse = rows
        .iter()
        .map(|r| r.apse_error_deg.abs())
        .fold(final_apse.abs(), f64::max);
    Ok(MissionReport {
        name: settings.case.name.clone(),
        epoch: settings.case.epoch_utc.clone(),
        sky: settings.case.sky.name().into(),
        perturbations: settings.perturbations.label(),
        open_loop: settings.open_loop,
        model_passes: settings.model_passes,
        dynamics: "exact".into(),
        days: settings.days,
        n: w.n,
        a_pmin_mm_s2: w.a_pmin_mm_s2,
        revolutions: rows.len(),
        max_apse_error_deg: max_apse,
        max_apse_error_in_revolution_deg: rows
            .iter()
            .map(|r| r.max_apse_error_in_revolution_deg)
            .fold(0.0, f64::max),
        mean_on_fraction: rows.iter().map(|r| r.on_fraction).sum::<f64>() / n_rows,
        mean_on_time_fraction: rows.iter().map(|r| r.on_time_fraction).sum::<f64>() / n_rows,
        failed_revolutions: rows.iter().filter(|r| r.status == "not_converged").count(),
        failure_policy: settings.failure,
        eclipse_hours: rows.iter().map(|r| r.eclipse_minutes).sum::<f64>() / 60.0,
        final_a_km: fin.a_km,
        final_e: fin.e,
        final_i_ecliptic_deg: fin.i_rad.to_degrees(),
        final_apse_error_deg: final_apse,
        resumed_revolutions: resume.len(),
        resolve_tol: settings.resolve.tol_residual,
        engine_tol: w.engine_tol,
        engine_rhs_evals: rows.iter().map(|r| r.engine_rhs_evals).sum(),
        solve_rhs_evals: rows.iter().map(|r| r.solve_rhs_evals).sum(),
        wall_ms: started.elapsed().as_secs_f64() * 1e3,
        per_revolution: rows,
    })
}
