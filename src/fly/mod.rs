//! `smartdust fly`: a 3D Earth-orbit case flown by the engine.
//!
//! - [`case`]: the TOML case (spec EARTH_ORBIT.md, "Interfaces"), validated into a
//!   [`FlyCase`]; unknown keys and bad values are refused naming the field;
//! - [`presets`]: the seeds' constant sets (`seed000` … `seed003`) and `[constants]`;
//! - [`control`]: the `[control]` table → the engine's attitude (the steering laws'
//!   extension point);
//! - [`build`]: the case → [`EngineSystem`](crate::engine::system::EngineSystem), run
//!   settings and integrator options;
//! - [`fly`]: builds and runs it, with a progress callback that can stop the run;
//! - [`targets`]: the run to `r_p ≥ target_rp_km` and `e ≤ target_e_max` together.
//!
//! ```
//! let case = smartdust::fly::FlyCase::from_toml_str(r#"
//!     name = "GEO coast"
//!     epoch = "2018-03-20T16:15:00Z"
//!     [orbit]
//!     a_km = 42164.1696
//!     i_deg = 0.0
//!     [run]
//!     days = 0.5
//! "#, "doc").unwrap();
//! let flown = smartdust::fly::fly(&case, None, &mut |_| true).unwrap();
//! let a0 = flown.result.initial;
//! assert_eq!(flown.result.reason.name(), "duration");
//! assert!((flown.final_elements().a_km - case.elements.a_km).abs() < 1e-5);
//! # let _ = a0;
//! ```

pub mod build;
pub mod case;
pub mod control;
pub mod presets;
pub mod targets;
mod validate;

pub use case::FlyCase;

use crate::engine::run::{run_until, RunResult};
use crate::error::{CaseError, Error};
use crate::model::kepler::Keplerian;
use crate::ode::{AnyStepper, Stepper};

/// A flown case: the engine's result and the names of its force terms (CSV columns).
#[derive(Debug, Clone)]
pub struct Flown {
    pub result: RunResult,
    /// Force-term names, in the order of each sample's `accel_km_s2`.
    pub term_names: Vec<&'static str>,
    pub days_requested: f64,
    pub initial: Keplerian,
    pub last: Keplerian,
    /// The integrator's round-off warning, if it fired (tolerance below round-off).
    pub roundoff_rtol_min: Option<f64>,
    /// The control's target was already met at the start: nothing was flown.
    pub target_met_at_start: bool,
    /// The steering law's work and regime counts (`name`, count), when the law keeps them.
    pub law_counts: Vec<(&'static str, u64)>,
}

impl Flown {
    pub fn final_elements(&self) -> Keplerian {
        self.last
    }
}

/// Flies `case` for `days` (its `run.days` if `None`). `progress(fraction)` is called after
/// every step; returning `false` stops the run cleanly (reason `interrupted`).
///
/// # Errors
/// [`Error::Case`] for a bad `days`, [`Error::Ode`] when the integrator fails.
pub fn fly(
    case: &FlyCase,
    days: Option<f64>,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Flown, Error> {
    let days = days.unwrap_or(case.run.days);
    if !(days.is_finite() && days > 0.0 && days <= 36_525.0) {
        return Err(CaseError::bounds("--days", days, "in (0, 36525]").into());
    }
    let mut setup = build::build(case, days)?;
    if let Some(target) = case.control.target() {
        let now = match target.element {
            crate::steering::names::Element::Eccentricity => case.elements.e,
            _ => case.elements.a_km,
        };
        if target.met_by(now) {
            let term_names = setup.system.terms.iter().map(|t| t.name()).collect();
            return Ok(not_flown(case, &mut setup, term_names, days));
        }
    }
    if let (Some(e_max), Some(rp)) = (case.run.target_e_max, case.run.terminal.target_rp_km) {
        return targets::fly_to_both(case, days, rp, e_max, progress);
    }
    fly_setup(case, &mut setup, days, progress)
}

/// Integrates a built `setup` of `case` (flown for `days`, its attitude possibly replaced
/// by the caller's law) with the case's integrator, and reports it as a [`Flown`].
///
/// # Errors
/// [`Error::Ode`] when the integrator fails.
pub fn fly_setup(
    case: &FlyCase,
    setup: &mut build::FlySetup,
    days: f64,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<Flown, Error> {
    let term_names = setup.system.terms.iter().map(|t| t.name()).collect();
    let dop = case.run.integrator == case::Integrator::Dop853;
    let mut stepper = AnyStepper::new(dop, setup.options.clone())?;
    let result = run_until(
        &mut stepper,
        &mut setup.system,
        &setup.r0_km,
        &setup.v0_km_s,
        &setup.settings,
        progress,
    )?;
    let initial = build::elements_in_frame(case, &result.initial.r_km, &result.initial.v_km_s);
    let last = build::elements_in_frame(case, &result.last.r_km, &result.last.v_km_s);
    Ok(Flown {
        term_names,
        days_requested: days,
        initial,
        last,
        roundoff_rtol_min: stepper.roundoff_limit().map(|l| l.rtol_min),
        target_met_at_start: false,
        law_counts: setup.system.attitude.counts(),
        result,
    })
}

/// The zero-length result of a case whose target is met at the start: the initial state,
/// its shadow state and one sample, no integration.
fn not_flown(
    case: &FlyCase,
    setup: &mut build::FlySetup,
    term_names: Vec<&'static str>,
    days: f64,
) -> Flown {
    use crate::engine::run::{Eclipse, Sample, TerminalReason};
    use crate::engine::system::Snapshot;
    use crate::force::shadow;
    let sys = &mut setup.system;
    let s = Snapshot {
        t_s: 0.0,
        r_km: setup.r0_km,
        v_km_s: setup.v0_km_s,
        mass_kg: None,
    };
    let sun = sys.ephemeris.sun_km(0.0);
    let moon = sys.ephemeris.moon_km(0.0);
    for k in 0..sys.shadow.n_functions() {
        sys.inside[k] = shadow::function(sys.shadow, k, &s.r_km, &sun, &moon, &sys.radii) < 0.0;
    }
    let eclipsed = shadow::eclipsed(sys.shadow, &sys.inside);
    let env = sys.environment(&s);
    let sample = Sample {
        t_s: 0.0,
        r_km: s.r_km,
        v_km_s: s.v_km_s,
        eclipsed,
        shadow_factor: env.shadow_factor,
        accel_km_s2: sys.term_magnitudes(&s),
    };
    let eclipses = if eclipsed {
        vec![Eclipse {
            entry_s: 0.0,
            exit_s: None,
            started_inside: true,
        }]
    } else {
        Vec::new()
    };
    let reason = match case.control.target().map(|t| t.element) {
        Some(crate::steering::names::Element::Eccentricity) => TerminalReason::TargetE,
        _ => TerminalReason::TargetA,
    };
    let initial = build::elements_in_frame(case, &s.r_km, &s.v_km_s);
    Flown {
        result: RunResult {
            reason,
            initial: s,
            last: s,
            eclipses,
            samples: vec![sample],
            stats: Default::default(),
            steps: 0,
            reflown_steps: 0,
            propellant_out_s: None,
            wall_ms: 0.0,
        },
        term_names,
        days_requested: days,
        initial,
        last: initial,
        roundoff_rtol_min: None,
        target_met_at_start: true,
        law_counts: sys.attitude.counts(),
    }
}
