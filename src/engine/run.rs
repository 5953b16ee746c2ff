//! The propagation: one run of the trajectory driver ([`drive_observed`]) with the
//! engine as its observer — shadow events (latch, log, restart), the duration or a
//! terminal event, the time history sampled on the dense output, and 000's orbit-averaged
//! density when asked.

use super::system::{EngineSystem, EventKind, Snapshot, StateForm};
use crate::error::Error;
use crate::force::drag::Drag;
use crate::force::shadow;
use crate::model::kepler;
use crate::model::vec3::{dot, norm, V3};
use crate::ode::{
    drive_observed, Action, DenseOutput, Observer, OdeSystem, Stats, StepView, Stepper,
    Termination, Verdict,
};

/// 000 §2.2.2.1: the density held constant over each of `segments_per_orbit` segments
/// of the osculating period, the mean of `nodes_per_segment` evaluations along the
/// osculating orbit over the segment; the local density instead once the osculating
/// perigee is below the re-entry altitude or the orbit is not elliptic
/// ([`segment_density`] states the rule).
#[derive(Debug, Clone)]
pub struct Averaging {
    pub drag: Drag,
    pub segments_per_orbit: usize,
    pub nodes_per_segment: usize,
}

/// How a run is driven.
pub struct RunSettings {
    /// Duration in s.
    pub duration_s: f64,
    /// Sampling interval of the time history: s in the time forms, rad of `L` in the `L`
    /// form.
    pub sample_every: f64,
    pub averaging: Option<Averaging>,
    /// Largest spacing (s) at which the shadow functions are checked on the dense output of
    /// every step (Orekit's `maxCheckInterval`): a whole eclipse inside one step, longer than
    /// this, cannot be missed. In the `L` form it is converted with the fastest rate of `L`.
    /// `f64::INFINITY` turns the check off: do that for DOP853, whose dense output here is
    /// a cubic Hermite interpolant too coarse to check on, and cap its step
    /// (`Options::h_max`) at the interval instead.
    pub shadow_max_check_s: f64,
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TerminalReason {
    Duration,
    Reentry,
    Escape,
    TargetA,
    TargetE,
    /// The perigee radius reached its target (003's outward leg).
    TargetRp,
    /// `a` and `e` within their tolerances of the targets (003's inward leg).
    Arrived,
    /// The caller asked to stop (Ctrl-C): what was flown up to there.
    Interrupted,
}

impl TerminalReason {
    pub fn name(self) -> &'static str {
        match self {
            TerminalReason::Duration => "duration",
            TerminalReason::Reentry => "reentry",
            TerminalReason::Escape => "escape",
            TerminalReason::TargetA => "target_a",
            TerminalReason::TargetE => "target_e",
            TerminalReason::TargetRp => "target_rp",
            TerminalReason::Arrived => "arrived",
            TerminalReason::Interrupted => "interrupted",
        }
    }
}

/// One eclipse: entry and exit times (s after the epoch); `exit_s` is `None` when the run
/// ended inside the shadow.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Eclipse {
    pub entry_s: f64,
    pub exit_s: Option<f64>,
    /// Whether the run started inside this shadow (its entry is the start).
    pub started_inside: bool,
}

/// One row of the time history.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub t_s: f64,
    pub r_km: V3,
    pub v_km_s: V3,
    pub eclipsed: bool,
    pub shadow_factor: f64,
    /// Acceleration magnitude of each force term (km/s²), in the order of the terms.
    pub accel_km_s2: Vec<f64>,
}

/// What came out of a run.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub reason: TerminalReason,
    pub initial: Snapshot,
    pub last: Snapshot,
    pub eclipses: Vec<Eclipse>,
    pub samples: Vec<Sample>,
    pub stats: Stats,
    /// Independent-variable end of every accepted step (work measure; not sampled).
    pub steps: usize,
    /// Steps flown again because the shadow check on the dense output found a crossing
    /// the step's own event search had not reported.
    pub reflown_steps: usize,
    /// When the propellant ran out (s after the epoch), with a mass state.
    pub propellant_out_s: Option<f64>,
    pub wall_ms: f64,
}

fn sample(sys: &EngineSystem, x: f64, y: &[f64]) -> Sample {
    let s = sys.snapshot(x, y);
    let env = sys.environment(&s);
    Sample {
        t_s: s.t_s,
        r_km: s.r_km,
        v_km_s: s.v_km_s,
        eclipsed: shadow::eclipsed(sys.shadow, &sys.inside),
        shadow_factor: env.shadow_factor,
        accel_km_s2: sys.term_magnitudes(&s),
    }
}

/// Mean density over the osculating orbit from `(r, v)` at `t_s` for `dt_s` (000 steps c–d).
fn averaged_density(av: &Averaging, mu: f64, t_s: f64, r: &V3, v: &V3, dt_s: f64) -> f64 {
    let k = kepler::from_cartesian(r, v, mu);
    let n = kepler::mean_motion(k.a_km, mu);
    let m0 = kepler::mean_from_true(k.e, k.nu_rad);
    let nodes = av.nodes_per_segment.max(2);
    let mut sum = 0.0;
    for j in 0..nodes {
        let dt = dt_s * j as f64 / (nodes - 1) as f64;
        let kj = kepler::Keplerian {
            nu_rad: kepler::true_from_mean(k.e, m0 + n * dt),
            ..k
        };
        let (rj, _) = kepler::to_cartesian(&kj, mu);
        sum += av.drag.density_kg_m3(t_s + dt, &rj);
    }
    sum / nodes as f64
}

/// The density held over the averaging segment that starts at `t_s` in `(r, v)`, and the
/// segment's length (s): `(Some(mean), period / segments_per_orbit)` by 000 §2.2.2.1, or
/// `None` for the local density at every right-hand side.
///
/// **Rule (ours; 000 states none):** the mean along the osculating Kepler orbit is used
/// only while that orbit is an ellipse (`0 ≤ e < 1`, `a > 0`, finite) whose perigee
/// altitude `a(1 − e) − R⊕` is at or above `floor_altitude_km` (the run's re-entry
/// altitude; the surface when the run has none). Otherwise the orbit has collapsed: the
/// osculating arc ahead dives below the re-entry altitude (or is no orbit at all), its
/// density samples are those of the lower atmosphere, and holding their mean stops the
/// sail in seconds and leaves the integrator crawling (000 §5 sweep at a_c = 0.1 mm/s²,
/// 350 km, LTAN 06:00, solar minimum: 6.4e-4 kg/m³ held at 107.7 km). There the segment
/// falls back to the local density, so the descent is flown with the atmosphere the
/// spacecraft is in until the re-entry event stops it, within one revolution. The test is
/// repeated at every segment start (one `period / segments_per_orbit` later); a
/// non-elliptic state keeps the local density for the rest of the run.
pub fn segment_density(
    av: &Averaging,
    mu: f64,
    r_earth_km: f64,
    floor_altitude_km: f64,
    t_s: f64,
    r: &V3,
    v: &V3,
) -> (Option<f64>, f64) {
    let k = kepler::from_cartesian(r, v, mu);
    let elliptic =
        k.a_km.is_finite() && k.a_km > 0.0 && k.e.is_finite() && (0.0..1.0).contains(&k.e);
    if !elliptic {
        return (None, f64::INFINITY);
    }
    let period = std::f64::consts::TAU / kepler::mean_motion(k.a_km, mu);
    let dt = period / av.segments_per_orbit.max(1) as f64;
    if k.a_km * (1.0 - k.e) - r_earth_km < floor_altitude_km {
        return (None, dt);
    }
    (Some(averaged_density(av, mu, t_s, r, v, dt)), dt)
}

/// The first sample of the step `[a, b]` held by `dense`, taken every `max_check`, at
/// which a shadow function is on the other side from its latched flag: returns the sample
/// before it and that sample. The step is then flown again from `a` landing on both, so
/// the driver's event location brackets the root between them.
fn scan_shadow(
    dense: &DenseOutput,
    sys: &EngineSystem,
    a: f64,
    b: f64,
    max_check: f64,
    buf: &mut [f64],
) -> Option<(f64, f64)> {
    let nf = sys.shadow.n_functions();
    if nf == 0 || b <= a || !max_check.is_finite() {
        return None;
    }
    let m = (((b - a) / max_check).ceil() as usize).max(1);
    let mut prev = a;
    for j in 1..=m {
        let x = if j == m {
            b
        } else {
            a + (b - a) * j as f64 / m as f64
        };
        dense.eval_last(x, buf);
        for k in 0..nf {
            let g = sys.event(k, x, buf);
            if (sys.inside[k] && g > 0.0) || (!sys.inside[k] && g < 0.0) {
                return Some((prev, x));
            }
        }
        prev = x;
    }
    None
}

/// The engine's side of the trajectory driver ([`Observer`]): the averaging segments and
/// the control hold as run-time breakpoints, the shadow re-flight, the time history,
/// progress and stop requests, and what each event means.
struct Flight<'a> {
    settings: &'a RunSettings,
    progress: &'a mut dyn FnMut(f64) -> bool,
    duration: f64,
    max_check: f64,
    /// End of the current density-averaging segment (`∞`: no averaging).
    segment_end: f64,
    /// The control hold and the end of the current one.
    hold: Option<f64>,
    hold_end: f64,
    samples: Vec<Sample>,
    next_sample: f64,
    eclipses: Vec<Eclipse>,
    propellant_out_s: Option<f64>,
    reason: Option<TerminalReason>,
    /// The `x_after` of the last re-flown step (a step is flown again once).
    last_refly: Option<f64>,
    reflown: usize,
    /// Roots located by the driver's event scan (not those the shadow check supplied).
    located: usize,
    injected: bool,
    buf: Vec<f64>,
}

impl Flight<'_> {
    /// Starts an averaging segment at `(t, y)`: sets its density, returns its end.
    fn start_segment(&self, sys: &mut EngineSystem, t: f64, y: &[f64]) -> f64 {
        let Some(av) = &self.settings.averaging else {
            return f64::INFINITY;
        };
        let s = sys.snapshot(t, y);
        let floor = sys.terminal.reentry_altitude_km.unwrap_or(0.0);
        let (rho, dt) = segment_density(
            av,
            sys.mu_km3_s2,
            sys.r_earth_km,
            floor,
            s.t_s,
            &s.r_km,
            &s.v_km_s,
        );
        sys.density_override_kg_m3 = rho;
        t + dt
    }

    /// A crossing the step's own event scan did not report, between the two samples the
    /// shadow check found (a root the scan masks at a restart point): located on the step's
    /// dense output by bisection, as (shadow function, point past the crossing).
    fn bisect(
        &mut self,
        sys: &EngineSystem,
        dense: &DenseOutput,
        x_before: f64,
        x_after: f64,
    ) -> Option<(usize, f64)> {
        let buf = &mut self.buf;
        let mut wrong = |k: usize, x: f64| {
            dense.eval_last(x, buf);
            let g = sys.event(k, x, buf);
            (sys.inside[k] && g > 0.0) || (!sys.inside[k] && g < 0.0)
        };
        let k = (0..sys.shadow.n_functions()).find(|&k| wrong(k, x_after))?;
        let (mut lo, mut hi) = (x_before, x_after);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if wrong(k, mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some((k, hi))
    }
}

impl Observer<EngineSystem> for Flight<'_> {
    /// None: DOP853 runs the engine with its step capped at the shadow-check interval
    /// ([`RunSettings::shadow_max_check_s`]), so every root shows as a sign change at the
    /// step ends, where the stepper ends its run ahead anyway; a cap would only split its
    /// runs (and change its step sequence from the one before the driver).
    fn lookahead(&self) -> Option<usize> {
        None
    }

    fn next_break(&mut self, _sys: &EngineSystem, _t: f64) -> Option<f64> {
        let b = self.segment_end.min(self.hold_end);
        b.is_finite().then_some(b)
    }

    /// The end of an averaging segment (a new density) and/or of a control hold (the law
    /// decides again): a restart, so the right-hand side is smooth inside each step.
    fn on_break(&mut self, sys: &mut EngineSystem, t: f64, y: &mut [f64]) -> Action {
        if t >= self.segment_end {
            self.segment_end = self.start_segment(sys, t, y);
        }
        if let (Some(h), true) = (self.hold, t >= self.hold_end) {
            sys.refresh_hold(t, y);
            self.hold_end = t + h;
        }
        Action::Jump
    }

    fn check(&mut self, sys: &EngineSystem, step: &StepView<'_>) -> Verdict {
        let shadow_stop = step
            .root
            .is_some_and(|i| matches!(sys.event_kind(i), EventKind::Shadow(_)));
        let mut root = None;
        if let Some((x_before, x_after)) = scan_shadow(
            step.dense,
            sys,
            step.ta,
            step.upto,
            self.max_check,
            &mut self.buf,
        ) {
            if !(shadow_stop && x_after == step.upto) {
                if self.last_refly != Some(x_after) {
                    // A crossing the event scan did not report (a whole eclipse inside
                    // one step, or one behind another terminal root): fly the step again
                    // from its start, landing on the two samples that bracket it.
                    self.last_refly = Some(x_after);
                    self.reflown += 1;
                    let mut points = Vec::with_capacity(2);
                    if x_before > step.ta {
                        points.push(x_before);
                    }
                    points.push(x_after);
                    return Verdict::Refly(points);
                }
                // Flown again and still not reported: locate it here.
                root = self.bisect(sys, step.dense, x_before, x_after);
            }
        }
        let x_now = root.map_or(step.upto, |(_, t)| t);
        while self.next_sample <= x_now {
            step.dense.eval_last(self.next_sample, &mut self.buf);
            self.samples.push(sample(sys, self.next_sample, &self.buf));
            self.next_sample += self.settings.sample_every;
        }
        let t_now = sys.snapshot(x_now, step.y_upto).t_s;
        let go_on = (self.progress)((t_now / self.duration).clamp(0.0, 1.0));
        match root {
            Some((index, t)) => {
                self.injected = true;
                Verdict::Root { index, t }
            }
            None if !go_on => Verdict::StopAfter,
            None => Verdict::Accept,
        }
    }

    fn on_event(&mut self, sys: &mut EngineSystem, index: usize, t: f64, y: &mut [f64]) -> Action {
        if !std::mem::take(&mut self.injected) {
            self.located += 1;
        }
        let stop = |reason: TerminalReason, me: &mut Self| {
            me.reason = Some(reason);
            Action::Stop
        };
        match sys.event_kind(index) {
            EventKind::Shadow(k) => {
                let g = sys.event(index, t, y);
                if (sys.inside[k] && g < 0.0) || (!sys.inside[k] && g > 0.0) {
                    // A touch, not a crossing: nothing changes (the stepper restarts).
                    return Action::Jump;
                }
                let was = shadow::eclipsed(sys.shadow, &sys.inside);
                sys.inside[k] = !sys.inside[k];
                let now = shadow::eclipsed(sys.shadow, &sys.inside);
                let t_hit = sys.snapshot(t, y).t_s;
                if !was && now {
                    self.eclipses.push(Eclipse {
                        entry_s: t_hit,
                        exit_s: None,
                        started_inside: false,
                    });
                } else if was && !now {
                    if let Some(e) = self.eclipses.last_mut() {
                        e.exit_s = Some(t_hit);
                    }
                }
                Action::Jump
            }
            EventKind::Propellant => {
                // The propellant is gone: the thrust stays off (a discontinuity in the
                // right-hand side, so the multistep history restarts).
                sys.thrust_on = false;
                self.propellant_out_s = Some(sys.snapshot(t, y).t_s);
                Action::Jump
            }
            EventKind::Reentry => stop(TerminalReason::Reentry, self),
            EventKind::Escape => stop(TerminalReason::Escape, self),
            EventKind::TargetA => stop(TerminalReason::TargetA, self),
            EventKind::TargetE => stop(TerminalReason::TargetE, self),
            EventKind::TargetRp => stop(TerminalReason::TargetRp, self),
            EventKind::Arrival => stop(TerminalReason::Arrived, self),
            EventKind::Duration => stop(TerminalReason::Duration, self),
        }
    }
}

/// Propagates `sys` from `(r0, v0)` at `t = 0` with `stepper`. `progress` is called after
/// every step with the fraction of the duration done.
pub fn run<S: Stepper>(
    stepper: &mut S,
    sys: &mut EngineSystem,
    r0: &V3,
    v0: &V3,
    settings: &RunSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<RunResult, Error> {
    run_until(stepper, sys, r0, v0, settings, &mut |f| {
        progress(f);
        true
    })
}

/// [`run`] that the caller can stop: `progress` returns `false` to end the run after the
/// current step, with [`TerminalReason::Interrupted`] and everything flown so far.
///
/// The flight is one [`drive_observed`] integration: the averaging segments and the
/// control hold are its run-time breakpoints (a restart at each), the events are located
/// by the driver and handled by the engine (a shadow crossing toggles the latched flag and
/// restarts, the propellant running out switches the thrust off and restarts, a terminal
/// condition stops), and every step is checked on its dense output for a shadow crossing
/// the event scan missed (flown again once from its start with two forced points, then
/// located by bisection).
pub fn run_until<S: Stepper>(
    stepper: &mut S,
    sys: &mut EngineSystem,
    r0: &V3,
    v0: &V3,
    settings: &RunSettings,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<RunResult, Error> {
    let started = std::time::Instant::now();
    let duration = settings.duration_s;
    sys.t_end_s = duration;
    // Latch the shadow flags from the geometry at the start.
    let sun = sys.ephemeris.sun_km(0.0);
    let moon = sys.ephemeris.moon_km(0.0);
    for k in 0..sys.shadow.n_functions() {
        sys.inside[k] = shadow::function(sys.shadow, k, r0, &sun, &moon, &sys.radii) < 0.0;
    }
    let mut eclipses = Vec::new();
    if shadow::eclipsed(sys.shadow, &sys.inside) {
        eclipses.push(Eclipse {
            entry_s: 0.0,
            exit_s: None,
            started_inside: true,
        });
    }
    let (x0, y0) = sys.initial(0.0, r0, v0);
    let longitude = sys.form == StateForm::MeoeLongitude;
    // In the L form time is a state and the duration an event: the L bound is only a cap.
    let x_cap = if longitude { x0 + 1e12 } else { duration };
    let max_check = if longitude {
        let k = kepler::from_cartesian(r0, v0, sys.mu_km3_s2);
        // The fastest rate of L on the orbit (at perigee), so no gap in time exceeds the
        // interval.
        let e = k.e.min(0.99);
        let rate = kepler::mean_motion(k.a_km.abs(), sys.mu_km3_s2) * (1.0 + e).powi(2)
            / (1.0 - e * e).powf(1.5);
        settings.shadow_max_check_s * rate
    } else {
        settings.shadow_max_check_s
    };
    let mut flight = Flight {
        settings,
        progress,
        duration,
        max_check,
        segment_end: f64::INFINITY,
        // Zero-order hold of the attitude law (time forms only): refreshed at the start
        // and every `control_hold_s`.
        hold: sys
            .control_hold_s
            .filter(|h| h.is_finite() && *h > 0.0 && !longitude),
        hold_end: f64::INFINITY,
        samples: Vec::new(),
        next_sample: x0 + settings.sample_every,
        eclipses,
        propellant_out_s: None,
        reason: None,
        last_refly: None,
        reflown: 0,
        located: 0,
        injected: false,
        buf: vec![0.0; sys.dim()],
    };
    if settings.averaging.is_some() {
        flight.segment_end = flight.start_segment(sys, x0, &y0);
    }
    if let Some(h) = flight.hold {
        sys.refresh_hold(x0, &y0);
        flight.hold_end = x0 + h;
    }
    let initial = sys.snapshot(x0, &y0);
    flight.samples.push(sample(sys, x0, &y0));
    sys.thrust_on = true;
    let before = stepper.stats();
    let tr = drive_observed(stepper, sys, x0, &y0, x_cap, false, &mut flight)?;
    let reason = match (flight.reason, tr.termination) {
        (Some(r), _) => r,
        (None, Termination::Observer { .. }) => TerminalReason::Interrupted,
        (None, _) => TerminalReason::Duration,
    };
    let (x_end, y_end) = (tr.t_final, &tr.y_final);
    let last = sys.snapshot(x_end, y_end);
    let mut samples = flight.samples;
    if samples.last().map(|s| s.t_s) != Some(last.t_s) {
        samples.push(sample(sys, x_end, y_end));
    }
    // The stepper's counts since its construction, as before the driver; the events are
    // the driver's (the stepper no longer sees them), its evaluations include the
    // driver's own (none with a stepper that hands over f at a restart).
    let mut stats = stepper.stats();
    stats.rhs_evals = before.rhs_evals + tr.stats.rhs_evals;
    stats.events_located = before.events_located + flight.located;
    Ok(RunResult {
        reason,
        initial,
        last,
        eclipses: flight.eclipses,
        samples,
        stats,
        steps: stats.accepted_steps,
        reflown_steps: flight.reflown,
        propellant_out_s: flight.propellant_out_s,
        wall_ms: started.elapsed().as_secs_f64() * 1e3,
    })
}

/// Two-body specific energy (km²/s²) of a snapshot.
pub fn energy(s: &Snapshot, mu: f64) -> f64 {
    0.5 * dot(&s.v_km_s, &s.v_km_s) - mu / norm(&s.r_km)
}
