//! The SPSD problems of seed 002 (eqs 13–26) as shooting problems, and everything around
//! them: `a*` and the admissible interval `[a*/n, a*]` of eq (23) ([`a_star`]), the
//! costate shooting ([`costate`]), and the fallbacks [`solve_with`] tries in order when a
//! `min_on_time` cold start fails: switch-time shooting near the ends of the interval
//! ([`switch_time`]) and continuation from a larger `a_pmin`.
//!
//! Every bang-bang answer is checked against the maximum principle on probes between its
//! switches ([`PmpCheck`]) and flown again with the state equations alone; it is
//! converged only if the shooting residual, the check and the re-flown terminal
//! conditions all pass.

pub mod costate;
pub mod switch_time;
#[cfg(test)]
mod tests;

use std::time::Instant;

pub use costate::{cold_start_sensitivity, jacobians_at, sample, Sample};

use super::continuation::{self, Step};
use super::{
    Failed, Fallback, NotConverged, PmpCheck, ShootError, Solution, SolveOptions, SolveStats,
    Status,
};
use crate::case::{Case, ProblemKind};
use crate::error::{CaseError, Error};
use crate::numerics::roots::{self, RootStatus, RootTolerance};
use crate::ocp::pmp::{PmpSystem, DIM};
use crate::ode::Stepper;
use crate::propagate::{self, Flight, Scaled, SwitchingLaw};
use crate::thrust::Spsd;

use costate::solve_costate;

/// The admissible interval of eq (23) for one `n`.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct Admissible {
    /// `a*` (eq 21) in L/T²: the constant thrust that achieves the precession.
    pub a_star: f64,
    /// `|ψ|` of the constant-thrust flight at `a*` (the a and e constraints are met by
    /// the symmetry of the problem, not by the secant iteration).
    pub residual_norm: f64,
    /// Secant updates (flights: one more).
    pub secant_iterations: usize,
    /// Why the secant iteration stopped (converged on `|ψ|` or on the step).
    pub status: RootStatus,
}

/// `a*` by the secant method on `ω(2π) − Ω⊕ t(2π)` of constant-thrust flights.
pub fn a_star(
    scaled: &Scaled,
    opts: &SolveOptions,
    stats: &mut SolveStats,
) -> Result<Admissible, Error> {
    let law = SwitchingLaw {
        tau0: 0,
        switches_rad: vec![],
    };
    // Only the end state counts here: no extremum events.
    let fly = |a: f64, stats: &mut SolveStats| -> Result<[f64; 4], Error> {
        let mut st = opts.stepper()?;
        let r = propagate::fly_end(&mut st, scaled, Spsd { n: 1.0, a_pmin: a }, &law);
        // The stepper's own counts: those of a flight that failed too.
        stats.add(st.stats());
        r.map(|(x_f, _)| x_f)
    };
    let psi = |x_f: &[f64; 4]| x_f[2] - scaled.om * x_f[3];
    // ω(2π) − Ω⊕ t(2π) is nearly linear in a: the secant starts from a = 0 (ω stays 0,
    // t = 2π) and from the analytic estimate of eq (39) in canonical units.
    let e0 = scaled.e0;
    let a39 = std::f64::consts::TAU * scaled.om * e0
        / (crate::analytic::g_exact(e0) * (1.0 - e0 * e0).powi(2));
    // Stops when the update is at the level of the integration error (1e-11 relative)
    // or |ψ| ≤ 1e-14; at most 11 updates.
    let tol =
        RootTolerance::new(1e-14, 1e-11, 11).map_err(|e| ShootError::Solver(e.to_string()))?;
    let mut last: Option<[f64; 4]> = None;
    let f0 = -scaled.om * std::f64::consts::TAU;
    let root = roots::secant_from(
        |a: f64| -> Result<f64, Error> {
            let f = fly(a, stats)?;
            let v = psi(&f);
            last = Some(f);
            Ok(v)
        },
        (0.0, f0),
        a39,
        &tol,
    )?;
    // Stopping on the step is the normal end: |ψ| then is at the integration error.
    if !matches!(
        root.status,
        RootStatus::Converged | RootStatus::StepBelowTolerance
    ) {
        return Err(NotConverged {
            reason: format!(
                "the secant iteration for a* (eq 21) stopped ({:?}) at a = {:e} after {} updates",
                root.status, root.x, root.iterations
            ),
            residual_norm: root.f.abs(),
        }
        .into());
    }
    let x_f = last.ok_or(ShootError::Solver("a*: no flight".into()))?;
    let r = scaled.terminal_residual(&x_f);
    Ok(Admissible {
        a_star: root.x,
        residual_norm: (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt(),
        secant_iterations: root.iterations,
        status: root.status,
    })
}

/// Solves the case's SPSD problem: costate shooting first; a `min_on_time` solve that does
/// not converge is retried by every fallback in order — [`switch_time`] shooting within
/// [`switch_time::END_ZONE`] of an end of `[a*/n, a*]` (where the optimal arcs or gaps
/// become too thin for costate shooting), then continuation from a slightly larger
/// `a_pmin` — until one converges. [`Solution::method`] says which answered and what was
/// tried.
///
/// **Accounting.** [`Solution::stats`] is the sum of the work of every attempt — the
/// first, and each fallback whether it converged, did not converge, did not apply or
/// stopped with an error — plus the wall time of the whole solve. A fallback's error
/// does not end the solve (it is reported in `method`, its work counted). An error that
/// ends the solve (invalid options, a case outside the interval, a first attempt that
/// cannot be flown) is a [`Failed`]: the error with the work done before it.
///
/// # Errors
/// [`Failed`] with [`Error::Case`] for invalid options or a case outside the interval,
/// [`Error::Ode`] / [`Error::Shoot`] when the first attempt cannot be flown at all.
pub fn solve_accounted(case: &Case, opts: &SolveOptions) -> Result<Solution, Failed> {
    let start = Instant::now();
    opts.validate()
        .map_err(|e| Failed::after(e.into(), &SolveStats::default(), start))?;
    let first = match solve_costate(case, opts) {
        Ok(s) => s,
        Err(f) => return Err(Failed::after(f.error, &f.stats, start)),
    };
    with_fallbacks(case, opts, first, &FALLBACKS, start)
}

/// The fallbacks of [`solve_accounted`], in the order they are tried.
const FALLBACKS: [(&str, Attempt); 2] = [
    ("switch-time shooting", switch_time::solve_near_end),
    ("continuation from above", solve_from_above),
];

/// `first` if it converged or is not `min_on_time`; otherwise the first of `attempts`
/// that converges, or the best of all by residual norm. The solution's stats are the
/// sum of `first`'s and every attempt's, its wall time the time since `start`.
fn with_fallbacks(
    case: &Case,
    opts: &SolveOptions,
    first: Solution,
    attempts: &[(&str, Attempt)],
    start: Instant,
) -> Result<Solution, Failed> {
    if first.status == Status::Converged || first.problem != ProblemKind::MinOnTime {
        return Ok(first);
    }
    let mut work = first.stats;
    let Some(spsd) = case.spsd_equivalent() else {
        let e = CaseError::invalid("thrust.model", "a steered_sail has no switching law");
        return Err(Failed::after(e.into(), &work, start));
    };
    let mut tried = Vec::new();
    let mut best = first.clone();
    for &(name, attempt) in attempts {
        let mut part = SolveStats::default();
        let outcome = attempt(&spsd, opts, &first, &mut part);
        work.absorb(&part);
        match outcome {
            Ok(Some(s)) => {
                if s.status == Status::Converged {
                    best = s;
                    break;
                }
                tried.push(format!("{name}: {}", s.status.label()));
                if s.residual_norm < best.residual_norm {
                    best = s;
                }
            }
            Ok(None) => tried.push(format!("{name}: not applicable or no start converged")),
            Err(e) => tried.push(format!("{name}: {e}")),
        }
    }
    if best.status != Status::Converged && !tried.is_empty() {
        best.method = format!("{}; fallbacks tried: {}", best.method, tried.join("; "));
    }
    work.wall_ms = start.elapsed().as_secs_f64() * 1e3;
    best.stats = work;
    Ok(best)
}

/// [`solve_accounted`] for callers that need only the error when the solve fails (the
/// work counts of a failed solve are dropped; a solution always carries them).
///
/// # Errors
/// As [`solve_accounted`].
pub fn solve_with(case: &Case, opts: &SolveOptions) -> Result<Solution, Error> {
    solve_accounted(case, opts).map_err(Error::from)
}

/// A fallback of [`solve_accounted`]: `Ok(None)` when it does not apply. Every count of
/// its work goes into the `stats` argument as it is done, whatever it returns.
pub(crate) type Attempt =
    fn(&Case, &SolveOptions, &Solution, &mut SolveStats) -> Result<Option<Solution>, Error>;

/// Retries a failed `min_on_time` solve inside `[a*/n, a*]` by continuation from a larger
/// `a_pmin`. Cold starts fail mostly where the switching structure changes, typically
/// where the two on-arcs are about to merge at apogee; a little higher up the gap between
/// them is wider, the cold start converges, and warm-started steps back down follow the
/// gap as it closes (the direction in which shooting can follow a structure change: a gap
/// that closes, not one that must be born). `None` when no start above converges (a cold
/// start that stops with an error counts as one that did not converge). The returned
/// solution's stats are this fallback's own work, as is what it adds to `stats`.
fn solve_from_above(
    case: &Case,
    opts: &SolveOptions,
    failed: &Solution,
    stats: &mut SolveStats,
) -> Result<Option<Solution>, Error> {
    let (lo, hi) = (failed.a_star / failed.n, failed.a_star);
    let frac = (failed.a_pmin - lo) / (hi - lo);
    let units = Scaled::from_case(case).units;
    let mut base = opts.clone();
    base.a_star_hint = Some(failed.a_star);
    let at = |f: f64| {
        let mut c = case.clone();
        c.thrust.a_pmin_mm_s2 = Some(units.accel_to_mm_s2(lo + f * (hi - lo)));
        c
    };
    // This fallback's work, for the solution it returns.
    let mut own = SolveStats::default();
    for up in [0.01, 0.03, 0.1] {
        let start = frac + up;
        if start > 1.0 - switch_time::END_ZONE {
            break;
        }
        base.warm_start = None;
        let cold = match solve_costate(&at(start), &base) {
            Ok(s) => s,
            Err(f) => {
                own.absorb(&f.stats);
                stats.absorb(&f.stats);
                continue;
            }
        };
        own.absorb(&cold.stats);
        stats.absorb(&cold.stats);
        if cold.status != Status::Converged {
            continue;
        }
        // Steps of at most 1 % of the interval back down to the target.
        let steps = (up / 0.01).round().max(1.0) as usize;
        let path = continuation::linear_path(start, start - up, steps);
        let end = continuation::walk(cold, &path, |prev, step: &Step<f64>| {
            base.warm_start = Some(prev.warm_start());
            let c = if step.last {
                case.clone()
            } else {
                at(step.parameter)
            };
            let r = solve_costate(&c, &base);
            let part = match &r {
                Ok(s) => s.stats,
                Err(f) => *f.stats,
            };
            own.absorb(&part);
            stats.absorb(&part);
            r.map_err(Error::from)
        })?;
        if let continuation::Walk::Reached(mut s) = end {
            s.fallback = Some(Fallback::FromAbove);
            s.method = format!(
                "costate shooting continued in {steps} warm-started steps from the cold solution at {:.4} of the interval (the cold start at {frac:.4} failed: {})",
                start,
                failed.status.label()
            );
            s.stats = own;
            return Ok(Some(s));
        }
    }
    Ok(None)
}

/// The terminal conditions every SPSD problem shares, from the final state–costate vector
/// `y`: eq (14) (scaled `ψ`) and the transversality `λ_t(ν_f) = −Ω⊕ λ_ω(ν_f)` of eq (20),
/// divided by the costate scale.
pub(crate) fn terminal_conditions(scaled: &Scaled, y: &[f64; DIM], lambda_scale: f64) -> Vec<f64> {
    let psi = scaled.terminal_residual(y);
    vec![
        psi[0],
        psi[1],
        psi[2],
        (y[7] + scaled.om * y[6]) / lambda_scale,
    ]
}

/// The maximum-principle check of a bang-bang law (see [`PmpCheck`]): the law flown with
/// its switches prescribed, the switch indicator probed inside every segment.
pub(crate) fn pmp_check(
    sys: PmpSystem,
    scaled: &Scaled,
    opts: &SolveOptions,
    tau0: u8,
    lam0: &[f64; 4],
    switches: &[f64],
    stats: &mut SolveStats,
) -> Result<PmpCheck, Error> {
    switch_time::check_law(sys, scaled, opts, tau0, lam0, switches, stats)
}

/// The status of a bang-bang answer: the shooting's own, unless the maximum-principle
/// check fails or the law flown again with the state equations alone misses the terminal
/// conditions by more than the residual tolerance (which happens when the integration
/// tolerance is too loose for it).
pub(crate) fn judge(
    shooting: Status,
    flight: &Flight,
    check: &PmpCheck,
    opts: &SolveOptions,
) -> Status {
    if shooting != Status::Converged {
        return shooting;
    }
    if let Some((nu_deg, g)) = check.worst_violation {
        return Status::NotConverged(format!(
            "the law violates the maximum principle: switch indicator {g:.3e} at ν = {nu_deg:.6} deg has the wrong sign for τ there"
        ));
    }
    let reflown_ok = flight.residual_norm <= opts.tol_residual; // false for NaN too
    if !reflown_ok {
        return Status::NotConverged(format!(
            "the law flown again with the state equations alone misses the terminal conditions: residual norm {:.3e} above the tolerance {:.1e} (integration tolerances rtol = {:e}, atol = {:e} are too loose for it)",
            flight.residual_norm, opts.tol_residual, opts.ode.rtol, opts.ode.atol
        ));
    }
    Status::Converged
}

/// The switching law of a solution, flown again with the state alone.
pub(crate) fn reflight(
    scaled: &Scaled,
    opts: &SolveOptions,
    spsd: Spsd,
    law: &SwitchingLaw,
    stats: &mut SolveStats,
) -> Result<Flight, Error> {
    let mut st = opts.stepper()?;
    let f = propagate::fly(&mut st, scaled, spsd, law);
    // The flight's counts (the driver's event roots included), or the stepper's own
    // counts of a flight that failed.
    stats.add(f.as_ref().map_or_else(|_| st.stats(), |f| f.stats));
    f
}
