//! The propagation driver: steps the integrator, handles shadow events (latch, log,
//! restart), stops at the duration or a terminal event, samples the dense output for the
//! time history, and applies 000's orbit-averaged density when asked.

use super::system::{EngineSystem, EventKind, Snapshot, StateForm};
use crate::error::Error;
use crate::force::drag::Drag;
use crate::force::shadow;
use crate::model::kepler;
use crate::model::vec3::{dot, norm, V3};
use crate::ode::{OdeSystem, Stats, Stepper, Stop};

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

/// The first sample of the last step `[a, b]`, taken every `max_check` on the dense
/// output, at which a shadow function is on the other side from its latched flag: returns
/// the sample before it and that sample. The driver then re-flies the step from `a` with
/// stops at both, so the integrator's own event location (on its dense output, or by
/// re-integration for DOP853) brackets the root between them.
fn scan_shadow<S: Stepper>(
    stepper: &S,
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
        stepper.interpolate(x, buf);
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
    let mut segment_end = f64::INFINITY;
    let start_segment = |sys: &mut EngineSystem, t: f64, y: &[f64]| -> f64 {
        if let Some(av) = &settings.averaging {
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
        } else {
            f64::INFINITY
        }
    };
    if settings.averaging.is_some() {
        segment_end = start_segment(sys, x0, &y0);
    }
    // Zero-order hold of the attitude law (time forms only): refreshed at the start and
    // every `control_hold_s`, with a restart, so the right-hand side is smooth in between.
    let hold = sys
        .control_hold_s
        .filter(|h| h.is_finite() && *h > 0.0 && !longitude);
    let mut hold_end = f64::INFINITY;
    if let Some(h) = hold {
        sys.refresh_hold(x0, &y0);
        hold_end = x0 + h;
    }
    stepper.restart(&*sys, x0, &y0)?;
    let initial = sys.snapshot(x0, &y0);
    let mut samples = vec![sample(sys, x0, &y0)];
    let mut next_sample = x0 + settings.sample_every;
    let mut buf = vec![0.0; sys.dim()];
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
    let reason;
    let mut propellant_out_s = None;
    sys.thrust_on = true;
    let mut y_prev: Vec<f64> = Vec::with_capacity(sys.dim());
    // Stops imposed by the shadow scan (re-flown steps), in order.
    let mut forced: Vec<f64> = Vec::new();
    let mut last_refly: Option<f64> = None;
    let mut reflown = 0usize;
    loop {
        let natural = x_cap.min(segment_end).min(hold_end);
        let x_prev = stepper.t();
        // Stops of a re-flown step already passed (an event restarted beyond them).
        forced.retain(|&x| x > x_prev);
        y_prev.clear();
        y_prev.extend_from_slice(stepper.y());
        let target = forced.first().copied().unwrap_or(natural).min(natural);
        let mut stop = stepper.step(&*sys, target)?;
        let shadow_stop = matches!(&stop, Stop::Event(h) if matches!(sys.event_kind(h.index), EventKind::Shadow(_)));
        if let Some((x_before, x_after)) =
            scan_shadow(&*stepper, sys, x_prev, stepper.t(), max_check, &mut buf)
        {
            if !(shadow_stop && x_after == stepper.t()) && last_refly != Some(x_after) {
                last_refly = Some(x_after);
                reflown += 1;
                // A crossing the step's own event search did not report (a whole eclipse
                // inside one step, or one behind another terminal root): fly the step
                // again from its start, stopping at the two samples that bracket it.
                stepper.restart(&*sys, x_prev, &y_prev)?;
                forced.clear();
                if x_before > x_prev {
                    forced.push(x_before);
                }
                forced.push(x_after);
                continue;
            }
            if !(shadow_stop && x_after == stepper.t()) {
                // Flown again and still not reported (a root the event search masks, at a
                // restart point): locate it on this step's dense output by bisection.
                let wrong = |k: usize, x: f64, buf: &mut [f64]| {
                    stepper.interpolate(x, buf);
                    let g = sys.event(k, x, buf);
                    (sys.inside[k] && g > 0.0) || (!sys.inside[k] && g < 0.0)
                };
                if let Some(k) =
                    (0..sys.shadow.n_functions()).find(|&k| wrong(k, x_after, &mut buf))
                {
                    let (mut lo, mut hi) = (x_before, x_after);
                    for _ in 0..200 {
                        let mid = 0.5 * (lo + hi);
                        if mid <= lo || mid >= hi {
                            break;
                        }
                        if wrong(k, mid, &mut buf) {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    let mut y = vec![0.0; sys.dim()];
                    stepper.interpolate(hi, &mut y);
                    forced.clear();
                    stop = Stop::Event(crate::ode::EventHit { index: k, t: hi, y });
                }
            }
        }
        let x_now = match &stop {
            Stop::Event(hit) => hit.t,
            _ => stepper.t(),
        };
        while next_sample <= x_now {
            stepper.interpolate(next_sample, &mut buf);
            samples.push(sample(sys, next_sample, &buf));
            next_sample += settings.sample_every;
        }
        let t_now = sys.snapshot(x_now, stepper.y()).t_s;
        let go_on = progress((t_now / duration).clamp(0.0, 1.0));
        if !go_on && !matches!(stop, Stop::Event(_)) {
            reason = TerminalReason::Interrupted;
            break;
        }
        match stop {
            Stop::Step => {}
            Stop::Reached => {
                if forced.first() == Some(&x_now) {
                    forced.remove(0);
                }
                if x_now < natural {
                    // A stop of a re-flown step.
                    continue;
                }
                if x_now >= x_cap {
                    reason = TerminalReason::Duration;
                    break;
                }
                let y = stepper.y().to_vec();
                if x_now >= segment_end {
                    // End of a density-averaging segment.
                    segment_end = start_segment(sys, x_now, &y);
                }
                if let (Some(h), true) = (hold, x_now >= hold_end) {
                    // End of a control hold: the law decides again.
                    sys.refresh_hold(x_now, &y);
                    hold_end = x_now + h;
                }
                stepper.restart(&*sys, x_now, &y)?;
            }
            Stop::Event(hit) => match sys.event_kind(hit.index) {
                EventKind::Shadow(k) => {
                    let g = sys.event(hit.index, hit.t, &hit.y);
                    if (sys.inside[k] && g < 0.0) || (!sys.inside[k] && g > 0.0) {
                        // A touch, not a crossing: nothing changes.
                        stepper.restart(&*sys, hit.t, &hit.y)?;
                        continue;
                    }
                    let was = shadow::eclipsed(sys.shadow, &sys.inside);
                    sys.inside[k] = !sys.inside[k];
                    let now = shadow::eclipsed(sys.shadow, &sys.inside);
                    let t_hit = sys.snapshot(hit.t, &hit.y).t_s;
                    if !was && now {
                        eclipses.push(Eclipse {
                            entry_s: t_hit,
                            exit_s: None,
                            started_inside: false,
                        });
                    } else if was && !now {
                        if let Some(e) = eclipses.last_mut() {
                            e.exit_s = Some(t_hit);
                        }
                    }
                    stepper.restart(&*sys, hit.t, &hit.y)?;
                }
                EventKind::Reentry => {
                    reason = TerminalReason::Reentry;
                    break;
                }
                EventKind::Escape => {
                    reason = TerminalReason::Escape;
                    break;
                }
                EventKind::TargetA => {
                    reason = TerminalReason::TargetA;
                    break;
                }
                EventKind::TargetE => {
                    reason = TerminalReason::TargetE;
                    break;
                }
                EventKind::TargetRp => {
                    reason = TerminalReason::TargetRp;
                    break;
                }
                EventKind::Arrival => {
                    reason = TerminalReason::Arrived;
                    break;
                }
                EventKind::Propellant => {
                    // The propellant is gone: the thrust stays off (a discontinuity in
                    // the right-hand side, so the multistep history restarts).
                    sys.thrust_on = false;
                    propellant_out_s = Some(sys.snapshot(hit.t, &hit.y).t_s);
                    stepper.restart(&*sys, hit.t, &hit.y)?;
                }
                EventKind::Duration => {
                    reason = TerminalReason::Duration;
                    break;
                }
            },
        }
    }
    let x_end = stepper.t();
    let y_end = stepper.y().to_vec();
    let last = sys.snapshot(x_end, &y_end);
    if samples.last().map(|s| s.t_s) != Some(last.t_s) {
        samples.push(sample(sys, x_end, &y_end));
    }
    let stats = stepper.stats();
    Ok(RunResult {
        reason,
        initial,
        last,
        eclipses,
        samples,
        stats,
        steps: stats.accepted_steps,
        reflown_steps: reflown,
        propellant_out_s,
        wall_ms: started.elapsed().as_secs_f64() * 1e3,
    })
}

/// Two-body specific energy (km²/s²) of a snapshot.
pub fn energy(s: &Snapshot, mu: f64) -> f64 {
    0.5 * dot(&s.v_km_s, &s.v_km_s) - mu / norm(&s.r_km)
}
