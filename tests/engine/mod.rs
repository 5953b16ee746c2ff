//! The Earth-orbit engine: state forms, force terms, shadow events, and the planar seed-002
//! revolution reproduced in 3D.

mod forces;
mod forms;
mod planar;
mod shadow;
mod tabulated;

use smartdust::engine::run::{run, RunResult, RunSettings};
use smartdust::engine::system::{EngineSystem, StateForm, Terminal};
use smartdust::force::attitude::Attitude;
use smartdust::force::shadow::{Radii, ShadowModel};
use smartdust::force::{Ephemeris, ForceTerm};
use smartdust::model::vec3::V3;
use smartdust::ode::{Adams, Dop853, Options};

pub const MU: f64 = 398600.4418;
pub const RE: f64 = 6378.137;

pub fn radii() -> Radii {
    Radii {
        earth_km: RE,
        sun_km: 695_700.0,
        moon_km: 1737.4,
    }
}

/// Sun (and Moon) fixed in space: the test geometry of the closed-form eclipse durations.
pub struct Fixed {
    pub sun: V3,
    pub moon: V3,
}

impl Ephemeris for Fixed {
    fn sun_km(&self, _t: f64) -> V3 {
        self.sun
    }
    fn moon_km(&self, _t: f64) -> V3 {
        self.moon
    }
    fn name(&self) -> &'static str {
        "fixed"
    }
}

/// A system with the given pieces; no terminal events.
pub fn system(
    form: StateForm,
    terms: Vec<Box<dyn ForceTerm>>,
    eph: Box<dyn Ephemeris>,
    attitude: Attitude,
    shadow: ShadowModel,
) -> EngineSystem {
    EngineSystem::new(
        form,
        MU,
        RE,
        terms,
        eph,
        attitude,
        false,
        shadow,
        radii(),
        Terminal::default(),
        0.0,
    )
}

pub fn fly(sys: &mut EngineSystem, r0: &V3, v0: &V3, days: f64, tol: f64, dop: bool) -> RunResult {
    let max_check_s = 600.0;
    let settings = RunSettings {
        duration_s: days * 86400.0,
        sample_every: f64::INFINITY,
        averaging: None,
        shadow_max_check_s: if dop { f64::INFINITY } else { max_check_s },
    };
    let opts = Options {
        rtol: tol,
        atol: tol * 1e-3,
        max_steps: 5_000_000,
        h_max: if dop && sys.form != StateForm::MeoeLongitude {
            max_check_s
        } else {
            f64::INFINITY
        },
        ..Options::default()
    };
    if dop {
        run(
            &mut Dop853::new(opts).unwrap(),
            sys,
            r0,
            v0,
            &settings,
            &mut |_| {},
        )
        .unwrap()
    } else {
        run(
            &mut Adams::new(opts).unwrap(),
            sys,
            r0,
            v0,
            &settings,
            &mut |_| {},
        )
        .unwrap()
    }
}
