//! The engine's right-hand side: a state form, the force terms, the attitude and the
//! shadow, behind the integrator's [`OdeSystem`] interface.
//!
//! Event functions, in order: the shadow model's (1 or 2, see [`crate::force::shadow`]),
//! then the terminal conditions of [`Terminal`] that are set. In the `L` form the
//! independent variable is the true longitude and `t` is state 5; the run's duration is an
//! event there.

use crate::force::attitude::Attitude;
use crate::force::shadow::{self, Radii, ShadowModel};
use crate::force::{Environment, Ephemeris, ForceTerm};
use crate::model::kepler;
use crate::model::meoe::{self, Meoe};
use crate::model::vec3::{components, dot, norm, rtn, sub, unit, V3};
use crate::ode::{Direction, EventSpec, OdeSystem};

/// The integrated state form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StateForm {
    /// `[r (km), v (km/s)]` in time (s).
    Cartesian,
    /// `[p (km), f, g, h, k, L (rad)]` in time (s).
    MeoeTime,
    /// `[p (km), f, g, h, k, t (s)]` in true longitude `L` (rad).
    MeoeLongitude,
}

impl StateForm {
    pub fn name(self) -> &'static str {
        match self {
            StateForm::Cartesian => "cartesian",
            StateForm::MeoeTime => "meoe_time",
            StateForm::MeoeLongitude => "meoe_longitude",
        }
    }
}

/// Terminal conditions beyond the duration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Terminal {
    /// Stop when the geocentric altitude `r − R⊕` falls below this (km).
    pub reentry_altitude_km: Option<f64>,
    /// Stop when the two-body energy becomes positive.
    pub escape: bool,
    /// Stop when the osculating semi-major axis reaches this (km), from either side.
    pub target_a_km: Option<f64>,
    /// Stop when the osculating eccentricity reaches this.
    pub target_e: Option<f64>,
}

/// What a terminal event means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    Shadow(usize),
    Reentry,
    Escape,
    TargetA,
    TargetE,
    /// `t` reached the end (L form only).
    Duration,
}

/// The full model of a run.
pub struct EngineSystem {
    pub form: StateForm,
    pub mu_km3_s2: f64,
    pub r_earth_km: f64,
    pub terms: Vec<Box<dyn ForceTerm>>,
    pub ephemeris: Box<dyn Ephemeris>,
    pub attitude: Attitude,
    /// Whether the attitude needs the sunlight with parallax neglected (002).
    pub parallel_rays: bool,
    pub shadow: ShadowModel,
    pub radii: Radii,
    /// Latched shadow flags: `true` while on the negative side of function `i`.
    pub inside: [bool; 2],
    pub terminal: Terminal,
    /// End time (s) for the L form's duration event.
    pub t_end_s: f64,
    pub density_override_kg_m3: Option<f64>,
    events: Vec<EventKind>,
}

/// A state in every form the reports need.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot {
    pub t_s: f64,
    pub r_km: V3,
    pub v_km_s: V3,
}

impl EngineSystem {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        form: StateForm,
        mu_km3_s2: f64,
        r_earth_km: f64,
        terms: Vec<Box<dyn ForceTerm>>,
        ephemeris: Box<dyn Ephemeris>,
        attitude: Attitude,
        parallel_rays: bool,
        shadow: ShadowModel,
        radii: Radii,
        terminal: Terminal,
        t_end_s: f64,
    ) -> Self {
        let mut events: Vec<EventKind> = (0..shadow.n_functions()).map(EventKind::Shadow).collect();
        if terminal.reentry_altitude_km.is_some() {
            events.push(EventKind::Reentry);
        }
        if terminal.escape {
            events.push(EventKind::Escape);
        }
        if terminal.target_a_km.is_some() {
            events.push(EventKind::TargetA);
        }
        if terminal.target_e.is_some() {
            events.push(EventKind::TargetE);
        }
        if form == StateForm::MeoeLongitude {
            events.push(EventKind::Duration);
        }
        Self {
            form,
            mu_km3_s2,
            r_earth_km,
            terms,
            ephemeris,
            attitude,
            parallel_rays,
            shadow,
            radii,
            inside: [false; 2],
            terminal,
            t_end_s,
            density_override_kg_m3: None,
            events,
        }
    }

    pub fn event_kind(&self, i: usize) -> EventKind {
        self.events[i]
    }

    /// Time, position and velocity of the state `y` at independent variable `x`.
    #[inline]
    pub fn snapshot(&self, x: f64, y: &[f64]) -> Snapshot {
        match self.form {
            StateForm::Cartesian => Snapshot {
                t_s: x,
                r_km: [y[0], y[1], y[2]],
                v_km_s: [y[3], y[4], y[5]],
            },
            StateForm::MeoeTime => {
                let (r, v) = meoe::to_cartesian(&Meoe::from_slice(y), self.mu_km3_s2);
                Snapshot {
                    t_s: x,
                    r_km: r,
                    v_km_s: v,
                }
            }
            StateForm::MeoeLongitude => {
                let m = Meoe {
                    p_km: y[0],
                    f: y[1],
                    g: y[2],
                    h: y[3],
                    k: y[4],
                    l_rad: x,
                };
                let (r, v) = meoe::to_cartesian(&m, self.mu_km3_s2);
                Snapshot {
                    t_s: y[5],
                    r_km: r,
                    v_km_s: v,
                }
            }
        }
    }

    /// The integration state and independent variable for a Cartesian state at `t_s`.
    pub fn initial(&self, t_s: f64, r: &V3, v: &V3) -> (f64, Vec<f64>) {
        match self.form {
            StateForm::Cartesian => (t_s, vec![r[0], r[1], r[2], v[0], v[1], v[2]]),
            StateForm::MeoeTime => {
                let m = meoe::from_cartesian(r, v, self.mu_km3_s2, 0.0);
                (t_s, m.to_array().to_vec())
            }
            StateForm::MeoeLongitude => {
                let m = meoe::from_cartesian(r, v, self.mu_km3_s2, 0.0);
                (m.l_rad, vec![m.p_km, m.f, m.g, m.h, m.k, t_s])
            }
        }
    }

    /// Environment (ephemerides, shadow factor, normal) at a snapshot.
    #[inline]
    pub fn environment(&self, s: &Snapshot) -> Environment {
        let sun = self.ephemeris.sun_km(s.t_s);
        let moon = self.ephemeris.moon_km(s.t_s);
        let nu = shadow::factor(self.shadow, &self.inside, &s.r_km, &sun, &self.radii);
        let mut env = Environment {
            t_s: s.t_s,
            sun_km: sun,
            moon_km: moon,
            shadow_factor: nu,
            normal: [1.0, 0.0, 0.0],
            density_override_kg_m3: self.density_override_kg_m3,
        };
        let s_hat = if self.parallel_rays {
            unit(&[-sun[0], -sun[1], -sun[2]])
        } else {
            unit(&sub(&s.r_km, &sun))
        };
        env.normal = self.attitude.normal(&env, &s_hat, &s.r_km, &s.v_km_s);
        env
    }

    /// Sum of the perturbing accelerations (km/s², inertial).
    #[inline]
    pub fn perturbation(&self, env: &Environment, s: &Snapshot) -> V3 {
        let mut a = [0.0; 3];
        for t in &self.terms {
            let d = t.acceleration_km_s2(env, &s.r_km, &s.v_km_s);
            a[0] += d[0];
            a[1] += d[1];
            a[2] += d[2];
        }
        a
    }

    /// Each term's acceleration magnitude (km/s²), in the order of `terms`.
    pub fn term_magnitudes(&self, s: &Snapshot) -> Vec<f64> {
        let env = self.environment(s);
        self.terms
            .iter()
            .map(|t| norm(&t.acceleration_km_s2(&env, &s.r_km, &s.v_km_s)))
            .collect()
    }

    fn event_value(&self, i: usize, x: f64, y: &[f64]) -> f64 {
        let s = self.snapshot(x, y);
        match self.events[i] {
            EventKind::Shadow(k) => {
                let sun = self.ephemeris.sun_km(s.t_s);
                // Only the segment test looks at the Moon.
                let moon = if self.shadow == ShadowModel::Segment {
                    self.ephemeris.moon_km(s.t_s)
                } else {
                    [0.0; 3]
                };
                shadow::function(self.shadow, k, &s.r_km, &sun, &moon, &self.radii)
            }
            EventKind::Reentry => {
                norm(&s.r_km) - self.r_earth_km - self.terminal.reentry_altitude_km.unwrap_or(0.0)
            }
            EventKind::Escape => 0.5 * dot(&s.v_km_s, &s.v_km_s) - self.mu_km3_s2 / norm(&s.r_km),
            EventKind::TargetA => {
                // 1/a − 1/a_target keeps its sign continuous through escape (a → ∞).
                let inv_a = 2.0 / norm(&s.r_km) - dot(&s.v_km_s, &s.v_km_s) / self.mu_km3_s2;
                1.0 / self.terminal.target_a_km.unwrap_or(1.0) - inv_a
            }
            EventKind::TargetE => {
                let k = kepler::from_cartesian(&s.r_km, &s.v_km_s, self.mu_km3_s2);
                k.e - self.terminal.target_e.unwrap_or(0.0)
            }
            EventKind::Duration => s.t_s - self.t_end_s,
        }
    }
}

impl OdeSystem for EngineSystem {
    fn dim(&self) -> usize {
        6
    }

    fn rhs(&self, x: f64, y: &[f64], dy: &mut [f64]) {
        let s = self.snapshot(x, y);
        let env = self.environment(&s);
        let a = self.perturbation(&env, &s);
        match self.form {
            StateForm::Cartesian => {
                let r = norm(&s.r_km);
                let k = -self.mu_km3_s2 / (r * r * r);
                dy[0] = y[3];
                dy[1] = y[4];
                dy[2] = y[5];
                dy[3] = k * y[0] + a[0];
                dy[4] = k * y[1] + a[1];
                dy[5] = k * y[2] + a[2];
            }
            StateForm::MeoeTime => {
                let d = components(&rtn(&s.r_km, &s.v_km_s), &a);
                let m = [y[0], y[1], y[2], y[3], y[4], y[5]];
                dy.copy_from_slice(&meoe::rates_time(&m, &d, self.mu_km3_s2));
            }
            StateForm::MeoeLongitude => {
                let d = components(&rtn(&s.r_km, &s.v_km_s), &a);
                let m = [y[0], y[1], y[2], y[3], y[4], x];
                dy.copy_from_slice(&meoe::rates_longitude(&m, &d, self.mu_km3_s2));
            }
        }
    }

    fn n_events(&self) -> usize {
        self.events.len()
    }

    fn event(&self, i: usize, x: f64, y: &[f64]) -> f64 {
        self.event_value(i, x, y)
    }

    /// `dg/dx` by a central difference along the solution's tangent `(1, dy)`: the shadow
    /// functions move with the Sun and Moon too, which a tangent built from `dy` alone
    /// would miss. Step: 1 s in time, 1e-5 rad in `L` (both far below the time scales of
    /// the functions, far above round-off).
    fn event_rate(&self, i: usize, x: f64, y: &[f64], dy: &[f64]) -> Option<f64> {
        let h = match self.form {
            StateForm::MeoeLongitude => 1e-5,
            _ => 1.0,
        };
        let mut yp = [0.0; 6];
        let mut ym = [0.0; 6];
        for k in 0..6 {
            yp[k] = y[k] + h * dy[k];
            ym[k] = y[k] - h * dy[k];
        }
        Some((self.event_value(i, x + h, &yp) - self.event_value(i, x - h, &ym)) / (2.0 * h))
    }

    fn event_spec(&self, i: usize) -> EventSpec {
        let direction = match self.events[i] {
            EventKind::Shadow(_) | EventKind::TargetA | EventKind::TargetE => Direction::Either,
            EventKind::Reentry => Direction::Falling,
            EventKind::Escape | EventKind::Duration => Direction::Rising,
        };
        EventSpec {
            direction,
            terminal: true,
        }
    }
}
