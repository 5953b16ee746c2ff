//! Flying a given switching law for one revolution (no optimisation).
//!
//! The state `[a, e, ω, t]` is integrated over `ν ∈ [0, 2π]` in canonical units
//! (`L = a0`, `T = sqrt(a0³/μ)`), with the ECS state `τ` toggled at each prescribed switch.
//! The integrator is stopped exactly at every switch and its multistep history restarted
//! there. `max |ω − δ|` is found from the roots of `d(ω − δ)/dν` located as events on the
//! dense output, plus the values at the switches and the ends (where `ω − δ` has kinks).

use std::cell::Cell;

use crate::case::{Case, IntegratorKind, SolverSettings};
use crate::error::{CaseError, Error};
use crate::model::{cartesian, rates, Dynamics};
use crate::ode::{
    drive, Action, Adams, Direction, Dop853, EventSpec, OdeSystem, Options, Plan, Stats, Stepper,
    Termination,
};
use crate::thrust::Spsd;
pub use crate::units::Scaled;

/// An ECS switching law: the state at `ν = 0` and the switch angles in `(0, 2π)`.
#[derive(Debug, Clone, PartialEq)]
pub struct SwitchingLaw {
    /// `τ` on `[0, ν₁)`: 0 (off) or 1 (on).
    pub tau0: u8,
    /// Strictly increasing switch angles in rad, inside `(0, 2π)`.
    pub switches_rad: Vec<f64>,
}

impl SwitchingLaw {
    /// Builds a law from angles in degrees, checking order and range.
    pub fn from_degrees(tau0: u8, switches_deg: &[f64]) -> Result<Self, CaseError> {
        if tau0 > 1 {
            return Err(CaseError::bounds("--tau0", tau0 as f64, "0 or 1"));
        }
        let mut prev = 0.0;
        for (i, &s) in switches_deg.iter().enumerate() {
            if !s.is_finite() || s <= prev || s >= 360.0 {
                return Err(CaseError::bounds(
                    format!("--switches-deg[{i}]"),
                    s,
                    format!("strictly increasing, in ({prev}, 360)"),
                ));
            }
            prev = s;
        }
        Ok(Self {
            tau0,
            switches_rad: switches_deg.iter().map(|d| d.to_radians()).collect(),
        })
    }

    /// `τ` on the arc that starts after `k` switches.
    pub fn tau_after(&self, k: usize) -> u8 {
        if k.is_multiple_of(2) {
            self.tau0
        } else {
            1 - self.tau0
        }
    }

    /// The on-arcs `[start, end)` in rad over `[0, 2π]`.
    pub fn on_arcs(&self) -> Vec<(f64, f64)> {
        let mut edges = vec![0.0];
        edges.extend_from_slice(&self.switches_rad);
        edges.push(std::f64::consts::TAU);
        (0..edges.len() - 1)
            .filter(|&k| self.tau_after(k) == 1)
            .map(|k| (edges[k], edges[k + 1]))
            .collect()
    }

    /// Fraction of `[0, 2π]` with the ECS on: `−J_ac / 2π` (eq 24).
    pub fn on_fraction(&self) -> f64 {
        let on: f64 = self.on_arcs().iter().map(|(a, b)| b - a).sum();
        (on + 0.0) / std::f64::consts::TAU
    }
}

/// The state equations with a fixed thrust magnitude, and one event: the extrema of
/// `ω − δ` (roots of `dω/dν − Ω⊕ dt/dν`).
pub struct StateSystem {
    pub dynamics: Dynamics,
    pub om: f64,
    /// Current thrust magnitude in L/T².
    pub amag: f64,
    /// Whether the extremum event of `ω − δ` is on (off when only the end state counts).
    pub track_extrema: bool,
}

impl OdeSystem for StateSystem {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, nu: f64, y: &[f64], dy: &mut [f64]) {
        let f = rates(
            self.dynamics,
            nu,
            [y[0], y[1], y[2], y[3]],
            self.amag,
            1.0,
            self.om,
        );
        dy.copy_from_slice(&f);
    }
    fn n_events(&self) -> usize {
        usize::from(self.track_extrema)
    }
    fn event(&self, _i: usize, nu: f64, y: &[f64]) -> f64 {
        let f = rates(
            self.dynamics,
            nu,
            [y[0], y[1], y[2], y[3]],
            self.amag,
            1.0,
            self.om,
        );
        f[2] - self.om * f[3]
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Either,
            terminal: false,
        }
    }
}

/// What one revolution along a switching law gives.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Flight {
    /// Final `[a/a0, e, ω (rad), t (T)]` at `ν = 2π`.
    pub x_f: [f64; 4],
    /// `[a/a0 − 1, e − e0, ω − Ω⊕ t_f (deg)]`.
    pub terminal_residual: [f64; 3],
    /// Euclidean norm of the residual with ω in rad.
    pub residual_norm: f64,
    pub max_abs_omega_minus_delta_deg: f64,
    pub max_at_nu_deg: f64,
    pub t_f_days: f64,
    pub stats: Stats,
}

/// Flies `law` for one revolution with thrust model `spsd` (accelerations in L/T²).
pub fn fly<S: Stepper>(
    stepper: &mut S,
    scaled: &Scaled,
    spsd: Spsd,
    law: &SwitchingLaw,
) -> Result<Flight, Error> {
    fly_tracking(stepper, scaled, spsd, law, true)
}

/// The end of one revolution along `law`: `[a/a0, e, ω (rad), t (T)]` at `ν = 2π` and the
/// integration work, without locating the extrema of `ω − δ` (cheaper than [`fly`] when
/// only the end state counts, as in the secant iteration for `a*`).
pub fn fly_end<S: Stepper>(
    stepper: &mut S,
    scaled: &Scaled,
    spsd: Spsd,
    law: &SwitchingLaw,
) -> Result<([f64; 4], Stats), Error> {
    let f = fly_tracking(stepper, scaled, spsd, law, false)?;
    Ok((f.x_f, f.stats))
}

fn fly_tracking<S: Stepper>(
    stepper: &mut S,
    scaled: &Scaled,
    spsd: Spsd,
    law: &SwitchingLaw,
    track_extrema: bool,
) -> Result<Flight, Error> {
    let mut sys = StateSystem {
        dynamics: scaled.dynamics,
        om: scaled.om,
        amag: spsd.magnitude(law.tau_after(0) as f64),
        track_extrema,
    };
    let x0 = scaled.x0();
    // (|ω − δ|, ν) of the largest deviation seen: at the extremum events, the switches and
    // the end, in the order of integration.
    let best = Cell::new((0.0_f64, 0.0_f64));
    let consider = |nu: f64, y: &[f64]| {
        let d = (y[2] - scaled.om * y[3]).abs();
        if d > best.get().0 {
            best.set((d, nu));
        }
    };
    // The switches are breakpoints: the stepper lands on each, τ flips, it restarts.
    let plan = Plan {
        breaks: &law.switches_rad,
        keep_dense: false,
    };
    let tr = drive(
        stepper,
        &mut sys,
        0.0,
        &x0,
        std::f64::consts::TAU,
        plan,
        |_, _, nu, y| {
            consider(nu, y);
            Action::Continue
        },
        |sys, k, nu, y| {
            consider(nu, y);
            sys.amag = spsd.magnitude(law.tau_after(k + 1) as f64);
            Action::Jump
        },
    )?;
    if tr.termination != Termination::Reached {
        return Err(Error::Other(format!(
            "unexpected stop {:?} before ν = 2π",
            tr.termination
        )));
    }
    consider(tr.t_final, &tr.y_final);
    let best = best.get();
    let y = &tr.y_final;
    let x_f = [y[0], y[1], y[2], y[3]];
    let r = scaled.terminal_residual(&x_f);
    Ok(Flight {
        x_f,
        terminal_residual: [r[0], r[1], r[2].to_degrees()],
        residual_norm: (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt(),
        max_abs_omega_minus_delta_deg: best.0.to_degrees(),
        max_at_nu_deg: best.1.to_degrees(),
        t_f_days: scaled.units.time_to_days(x_f[3], scaled.day_s),
        stats: tr.stats,
    })
}

/// Integrator options for a case's tolerances.
pub fn ode_options(settings: &SolverSettings) -> Options {
    Options {
        rtol: settings.rtol,
        atol: settings.atol,
        ..Options::default()
    }
}

/// [`fly`] with the integrator chosen by name.
pub fn fly_with(
    kind: IntegratorKind,
    settings: &SolverSettings,
    scaled: &Scaled,
    spsd: Spsd,
    law: &SwitchingLaw,
) -> Result<Flight, Error> {
    let opts = ode_options(settings);
    match kind {
        IntegratorKind::Adams => fly(&mut Adams::new(opts)?, scaled, spsd, law),
        IntegratorKind::Dop853 => fly(&mut Dop853::new(opts)?, scaled, spsd, law),
    }
}

/// Flies `law` for one revolution with the case's smart dust (or a sail's equivalent
/// one): what `smartdust propagate` does. Returns the `a_pmin` flown (mm/s²) and the flight.
///
/// # Errors
/// A `steered_sail` case (it has a cone-angle law, not a switching law) or a case without
/// `a_pmin` / `a_c` is refused naming the field; integration failures.
pub fn fly_case(
    case: &Case,
    law: &SwitchingLaw,
    kind: IntegratorKind,
) -> Result<(f64, Flight), Error> {
    flies_switching_laws(case)?;
    let a_pmin_mm_s2 = case.a_pmin_mm_s2()?;
    let scaled = Scaled::from_case(case);
    let spsd = Spsd {
        n: case.thrust.n,
        a_pmin: scaled.units.accel_from_mm_s2(a_pmin_mm_s2),
    };
    let flight = fly_with(kind, &case.solver, &scaled, spsd, law)?;
    Ok((a_pmin_mm_s2, flight))
}

/// Refuses a `steered_sail` case, naming `thrust.model`: it has a cone-angle law, not a
/// switching law to fly.
pub fn flies_switching_laws(case: &Case) -> Result<(), CaseError> {
    if case.model == crate::case::ThrustKind::SteeredSail {
        return Err(CaseError::invalid(
            "thrust.model",
            "propagate flies switching laws; a steered_sail has a cone-angle law (use solve or plot)",
        ));
    }
    Ok(())
}

/// The Cartesian check system: thrust magnitude fixed per segment, one terminal event at
/// osculating true anomaly `target` (root of `sin(ν − target)`, rising).
struct CartesianSystem {
    om: f64,
    amag: f64,
    target: f64,
}

impl OdeSystem for CartesianSystem {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy.copy_from_slice(&cartesian::rates(t, y, self.amag, self.om));
    }
    fn n_events(&self) -> usize {
        1
    }
    fn event(&self, _i: usize, _t: f64, y: &[f64]) -> f64 {
        let (_, _, _, nu) = cartesian::elements(y);
        (nu - self.target).sin()
    }
    fn event_spec(&self, _i: usize) -> EventSpec {
        EventSpec {
            direction: Direction::Rising,
            terminal: true,
        }
    }
}

/// Osculating `[a/a0, e, ω (rad), t (T)]` at `ν = 2π` from the Cartesian check model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CartesianFlight {
    pub x_f: [f64; 4],
    pub stats: Stats,
}

/// Flies `law` in the Cartesian check model: switches happen where the *osculating* true
/// anomaly reaches each switch angle, as in the ν-forms. Intermediate stops every quarter
/// revolution keep every event bracket shorter than π in ν.
pub fn fly_cartesian<S: Stepper>(
    stepper: &mut S,
    scaled: &Scaled,
    spsd: Spsd,
    law: &SwitchingLaw,
) -> Result<CartesianFlight, Error> {
    use std::f64::consts::{FRAC_PI_2, TAU};
    // Targets: switches (toggle τ) and quarter-revolution stops (no toggle).
    let mut targets: Vec<(f64, bool)> = law.switches_rad.iter().map(|&s| (s, true)).collect();
    for q in [FRAC_PI_2, 2.0 * FRAC_PI_2, 3.0 * FRAC_PI_2, TAU] {
        if law.switches_rad.iter().all(|s| (s - q).abs() > 1e-3) {
            targets.push((q, false));
        }
    }
    targets.sort_by(|a, b| a.0.total_cmp(&b.0));
    let period = TAU;
    let mut switches_done = 0;
    let mut sys = CartesianSystem {
        om: scaled.om,
        amag: spsd.magnitude(law.tau_after(0) as f64),
        target: 0.0,
    };
    // One integration: each osculating-ν target is a terminal root; τ toggles at the
    // switches, the next target is armed and the stepper restarts there.
    sys.target = targets[0].0;
    let mut next = 0;
    let tr = drive(
        stepper,
        &mut sys,
        0.0,
        &cartesian::perigee_state(1.0, scaled.e0),
        2.0 * period,
        Plan {
            breaks: &[],
            keep_dense: false,
        },
        |sys, _, _, _| {
            if targets[next].1 {
                switches_done += 1;
                sys.amag = spsd.magnitude(law.tau_after(switches_done) as f64);
            }
            next += 1;
            match targets.get(next) {
                Some(&(target, _)) => {
                    sys.target = target;
                    Action::Jump
                }
                None => Action::Stop,
            }
        },
        |_, _, _, _| Action::Continue,
    )?;
    if next < targets.len() {
        return Err(Error::Other(format!(
            "Cartesian check: osculating ν = {} not reached ({:?})",
            targets[next].0, tr.termination
        )));
    }
    let (a, e, omega, _) = cartesian::elements(&tr.y_final);
    Ok(CartesianFlight {
        x_f: [a, e, omega, tr.t_final],
        stats: tr.stats,
    })
}
