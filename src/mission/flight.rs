//! One revolution of the mission in the full engine model: the fixed pieces of a run
//! ([`World`]: ephemeris, force terms, design) and the flight of a law given as a clock
//! [`Schedule`], stopping at every switch to swap the thrust term and restart.

use std::sync::Arc;

use crate::astro::ephem::{AU_KM, EARTH_MOON_MASS_RATIO, MU_EARTH_MOON_KM3_S2, MU_SUN_KM3_S2};
use crate::case::{Case, Constants, IntegratorKind, Orbit, ProblemKind, SolverSettings};
use crate::constants::{
    J2_EGM96, MU_EARTH_KM3_S2, OMEGA_SUN_RAD_S, R_EARTH_KM, R_MOON_KM, R_SUN_NOMINAL_KM,
};
use crate::engine::run::{run as run_engine, RunSettings};
use crate::engine::system::{EngineSystem, StateForm, Terminal};
use crate::error::Error;
use crate::force::attitude::Attitude;
use crate::force::ephemeris::{Analytic, UniformCircular};
use crate::force::gravity::Zonal;
use crate::force::sail::SpsdThrust;
use crate::force::shadow::{Radii, ShadowModel};
use crate::force::third_body::{Body, ThirdBody};
use crate::force::{Ephemeris, ForceTerm};
use crate::model::vec3::V3;
use crate::model::Dynamics;
use crate::ode::{Adams, Options, Stats};
use crate::units::Units;

use super::case::{Perturbations, Sky};
use super::guidance::MissionSettings;
use super::sky::{ecliptic_orbit, from_ecliptic, sun_at, wrap_pi, ShiftedOwned};

/// Largest spacing (s) at which the shadow functions are checked on the dense output.
const SHADOW_MAX_CHECK_S: f64 = 600.0;
/// Spacing (s) of the samples on which the in-revolution apse-line error is taken.
const SAMPLE_S: f64 = 1800.0;

/// A law as a clock schedule from its perigee epoch.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Schedule {
    /// ECS state on `[0, first switch)`.
    pub tau0: u8,
    /// Switch times since the perigee epoch (s), increasing.
    pub switch_s: Vec<f64>,
    /// Duration of the revolution (s).
    pub duration_s: f64,
    /// Switch anomalies of the re-solve (deg), for the report.
    pub switches_deg: Vec<f64>,
    /// ECS on-fraction of the re-solve's anomaly span (eq 24's `−J_ac / 2π`).
    pub on_fraction: f64,
}

impl Schedule {
    /// `τ` after `k` switches.
    fn tau_after(&self, k: usize) -> u8 {
        if k.is_multiple_of(2) {
            self.tau0
        } else {
            1 - self.tau0
        }
    }

    /// Fraction of the duration with the ECS on.
    pub fn on_time_fraction(&self) -> f64 {
        let mut edges = vec![0.0];
        edges.extend_from_slice(&self.switch_s);
        edges.push(self.duration_s);
        let on: f64 = edges
            .windows(2)
            .enumerate()
            .filter(|(k, _)| self.tau_after(*k) == 1)
            .map(|(_, w)| w[1] - w[0])
            .sum();
        on / self.duration_s
    }
}

/// The fixed pieces of one mission: ephemeris, constants, design.
pub(super) struct World {
    pub(super) eph: Arc<dyn Ephemeris>,
    pub(super) ideal: bool,
    pub(super) p: Perturbations,
    pub(super) mu: f64,
    pub(super) a0_km: f64,
    pub(super) e0: f64,
    pub(super) n: f64,
    pub(super) a_pmin_mm_s2: f64,
    pub(super) engine_tol: f64,
}

impl World {
    pub(super) fn new(s: &MissionSettings) -> Self {
        let c = &s.case;
        let (a0_km, e0) = c.design();
        let real = Analytic::new(c.epoch);
        let eph: Arc<dyn Ephemeris> = match c.sky {
            Sky::Real => Arc::new(real),
            Sky::Ideal => Arc::new(UniformCircular {
                sun_distance_km: AU_KM,
                sun_rate_rad_s: OMEGA_SUN_RAD_S,
                // The real Sun's longitude at the epoch, so the two skies start alike.
                sun_lon0_rad: sun_at(&real, 0.0).lon_rad,
                moon_distance_km: UniformCircular::MOON_DISTANCE_KM,
                moon_rate_rad_s: UniformCircular::MOON_RATE_RAD_S,
                moon_lon0_rad: 0.0,
                obliquity_rad: crate::astro::frames::OBLIQUITY_J2000_RAD,
            }),
        };
        Self {
            eph,
            ideal: c.sky == Sky::Ideal,
            p: s.perturbations,
            mu: MU_EARTH_KM3_S2,
            a0_km,
            e0,
            n: c.n,
            a_pmin_mm_s2: c.a_pmin_mm_s2,
            engine_tol: c.engine_tol,
        }
    }

    pub(super) fn units(&self) -> Units {
        Units::new(self.a0_km, self.mu)
    }

    /// Perigee on the Sun line at the epoch, in the ecliptic: the EME2000 state.
    pub(super) fn initial_state(&self) -> (V3, V3) {
        let lon = sun_at(&*self.eph, 0.0).lon_rad;
        let rp = self.a0_km * (1.0 - self.e0);
        let vp = (self.mu * (1.0 + self.e0) / rp).sqrt();
        let (s, c) = lon.sin_cos();
        (
            from_ecliptic(&[rp * c, rp * s, 0.0]),
            from_ecliptic(&[-vp * s, vp * c, 0.0]),
        )
    }

    /// `(AU/r⊙)²` if the thrust is scaled by distance.
    pub(super) fn thrust_scale(&self, sun_distance_km: f64) -> f64 {
        if self.p.distance_scaling {
            (AU_KM / sun_distance_km).powi(2)
        } else {
            1.0
        }
    }

    pub(super) fn terms(&self, tau: u8) -> Vec<Box<dyn ForceTerm>> {
        let a_mm = self.a_pmin_mm_s2 * (1.0 + f64::from(tau) * (self.n - 1.0));
        let mut t: Vec<Box<dyn ForceTerm>> = vec![Box::new(SpsdThrust {
            a_km_s2: a_mm * 1e-6,
            distance_scaling: self.p.distance_scaling,
            au_km: AU_KM,
            parallel_rays: self.ideal,
        })];
        if self.p.j2 {
            t.push(Box::new(Zonal {
                mu_km3_s2: self.mu,
                r_eq_km: R_EARTH_KM,
                j2: J2_EGM96,
                j3: 0.0,
            }));
        }
        if self.p.sun {
            t.push(Box::new(ThirdBody {
                body: Body::Sun,
                mu_km3_s2: MU_SUN_KM3_S2,
            }));
        }
        if self.p.moon {
            t.push(Box::new(ThirdBody {
                body: Body::Moon,
                mu_km3_s2: MU_EARTH_MOON_KM3_S2 / (1.0 + EARTH_MOON_MASS_RATIO),
            }));
        }
        t
    }

    /// The apse-line error (rad) of an EME2000 state at `t_s`.
    pub(super) fn apse_error(&self, t_s: f64, r: &V3, v: &V3) -> f64 {
        let o = ecliptic_orbit(r, v, self.mu);
        wrap_pi(o.perigee_lon_rad - sun_at(&*self.eph, t_s).lon_rad)
    }

    /// Seed 002's design-orbit `min_on_time` solution (exact dynamics, Ω⊕ of the seed):
    /// the first warm start.
    pub(super) fn design_solution(&self) -> Result<crate::shoot::Solution, Error> {
        let case = Case {
            name: "design".into(),
            orbit: Orbit {
                a0_km: self.a0_km,
                e0: self.e0,
            },
            model: crate::case::ThrustKind::Spsd,
            thrust: crate::case::SpsdThrust {
                n: self.n,
                a_pmin_mm_s2: Some(self.a_pmin_mm_s2),
            },
            problem: ProblemKind::MinOnTime,
            dynamics: Dynamics::Exact,
            constants: Constants::default(),
            solver: SolverSettings {
                integrator: IntegratorKind::Adams,
                ..SolverSettings::default()
            },
        };
        crate::shoot::solve(&case)
    }
}

/// What one engine flight of a schedule gave.
pub(super) struct Flown {
    pub(super) r: V3,
    pub(super) v: V3,
    pub(super) eclipse_s: f64,
    pub(super) max_apse_error: f64,
    pub(super) stats: Stats,
    pub(super) steps: usize,
    pub(super) ms: f64,
}

/// Flies `sched` from `(r, v)` at `t0_s` in the full model.
pub(super) fn fly_schedule(
    w: &World,
    t0_s: f64,
    r: &V3,
    v: &V3,
    sched: &Schedule,
) -> Result<Flown, Error> {
    let start = std::time::Instant::now();
    let mut edges = vec![0.0];
    edges.extend_from_slice(&sched.switch_s);
    edges.push(sched.duration_s);
    let (mut r, mut v) = (*r, *v);
    let mut eclipse_s = 0.0;
    let mut stats = Stats::default();
    let mut steps = 0;
    let mut max_err = w.apse_error(t0_s, &r, &v).abs();
    let opts = Options {
        rtol: w.engine_tol,
        atol: w.engine_tol * 1e-3,
        max_steps: 5_000_000,
        ..Options::default()
    };
    for (k, seg) in edges.windows(2).enumerate() {
        let dur = seg[1] - seg[0];
        if dur <= 0.0 {
            continue;
        }
        let t_seg = t0_s + seg[0];
        let mut sys = EngineSystem::new(
            StateForm::Cartesian,
            w.mu,
            R_EARTH_KM,
            w.terms(sched.tau_after(k)),
            Box::new(ShiftedOwned {
                inner: w.eph.clone(),
                t0_s: t_seg,
            }),
            Attitude::SunPointing,
            w.ideal,
            if w.p.shadow {
                ShadowModel::Conical
            } else {
                ShadowModel::None
            },
            Radii {
                earth_km: R_EARTH_KM,
                sun_km: R_SUN_NOMINAL_KM,
                moon_km: R_MOON_KM,
            },
            Terminal::default(),
            0.0,
        );
        let settings = RunSettings {
            duration_s: dur,
            sample_every: SAMPLE_S,
            averaging: None,
            shadow_max_check_s: SHADOW_MAX_CHECK_S,
        };
        let mut st = Adams::new(opts.clone())?;
        let res = run_engine(&mut st, &mut sys, &r, &v, &settings, &mut |_| {})?;
        for e in &res.eclipses {
            eclipse_s += e.exit_s.unwrap_or(dur) - e.entry_s;
        }
        for s in &res.samples {
            let err = w.apse_error(t_seg + s.t_s, &s.r_km, &s.v_km_s).abs();
            max_err = max_err.max(err);
        }
        stats += res.stats;
        steps += res.steps;
        r = res.last.r_km;
        v = res.last.v_km_s;
    }
    Ok(Flown {
        r,
        v,
        eclipse_s,
        max_apse_error: max_err,
        stats,
        steps,
        ms: start.elapsed().as_secs_f64() * 1e3,
    })
}
