//! The engine's right-hand side: a state form, the force terms, the attitude and the
//! shadow, behind the integrator's [`OdeSystem`] interface.
//!
//! Event functions, in order: the shadow model's (1 or 2, see [`crate::force::shadow`]),
//! then the terminal conditions of [`Terminal`] that are set. In the `L` form the
//! independent variable is the true longitude and `t` is state 5; the run's duration is an
//! event there. With a [`MassModel`] (003's SEP, eqs 18–20) the mass is one more state,
//! the last, and the propellant running out is one more (non-terminal) event.
//!
//! Without a mass model the state, the right-hand side and every event are exactly what
//! they were before the mass state existed (the sail's mass ratio is then exactly 1).

use crate::force::attitude::Attitude;
use crate::force::shadow::{self, Radii, ShadowModel};
use crate::force::{Environment, Ephemeris, ForceTerm};
use crate::model::kepler;
use crate::model::meoe::{self, Meoe};
use crate::model::vec3::{components, dot, norm, rtn, sub, unit, V3};
use crate::ode::{Direction, EventSpec, OdeSystem};
use crate::steering::sep::Sep;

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
    /// Stop when the osculating perigee radius `r_p = a(1 − e)` reaches this (km), from
    /// either side (003's outward leg).
    pub target_rp_km: Option<f64>,
    /// Stop when `a` and `e` are both within their tolerances of their targets (003 §V:
    /// `|a − a_t| < 1 km`, `|e − e_t| < 5e-4`).
    pub arrival: Option<Arrival>,
}

/// A box around target `a` and `e`: the event function is
/// `max(|a − a_t|/tol_a, |e − e_t|/tol_e) − 1`, negative inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrival {
    pub a_km: f64,
    pub tol_a_km: f64,
    pub e: f64,
    pub tol_e: f64,
}

impl Arrival {
    /// The event function at osculating `a_km`, `e`.
    pub fn function(&self, a_km: f64, e: f64) -> f64 {
        ((a_km - self.a_km).abs() / self.tol_a_km).max((e - self.e).abs() / self.tol_e) - 1.0
    }
}

/// 003's spacecraft mass as a state (eqs 18–20).
///
/// The mass `m` (kg) is integrated as the last state component: `ṁ = −T/(I_sp g₀)` while
/// the engine thrusts (eq 19), 0 otherwise. The sail's acceleration is scaled by
/// `reference_kg / m` (its `a_c` is given at the reference mass: `a_c = 2P A/m`, eq 13–14)
/// and the SEP's is `T/m` (eq 18) along the attitude law's thrust direction. When `m`
/// falls to `dry_kg` the propellant is gone: an event switches the thrust off for the rest
/// of the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassModel {
    /// Mass at which the sail's characteristic acceleration is given (kg).
    pub reference_kg: f64,
    /// Mass at the start of the run (kg).
    pub initial_kg: f64,
    /// Mass with no propellant left (kg).
    pub dry_kg: f64,
    /// The engine; `None` for a mass that only scales the sail.
    pub sep: Option<Sep>,
}

impl MassModel {
    fn thrusts(&self) -> bool {
        self.sep.is_some_and(|s| s.thrust_n > 0.0)
    }
}

/// What a terminal event means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    Shadow(usize),
    Reentry,
    Escape,
    TargetA,
    TargetE,
    TargetRp,
    Arrival,
    /// The mass reached the dry mass (not terminal: the thrust goes off).
    Propellant,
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
    /// 003's mass state, if any ([`EngineSystem::add_mass`]).
    pub mass: Option<MassModel>,
    /// Whether the SEP may thrust: `false` once the propellant is gone (latched by the
    /// driver at the propellant event).
    pub thrust_on: bool,
    /// Zero-order hold of the attitude (s, time forms): the driver re-evaluates the law
    /// every `control_hold_s` and holds its normal and thrust direction (inertial) in
    /// between, restarting the integrator at each update. `None`: the law is evaluated at
    /// every right-hand-side call. For laws that switch faster than any step can follow
    /// (003's eccentricity law near `e = 0`), as a flight computer would fly them.
    pub control_hold_s: Option<f64>,
    /// The held normal and thrust direction, while a hold is active.
    pub held: Option<(V3, Option<V3>)>,
    events: Vec<EventKind>,
}

/// A state in every form the reports need.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot {
    pub t_s: f64,
    pub r_km: V3,
    pub v_km_s: V3,
    /// Spacecraft mass (kg) with a mass state, `None` without.
    pub mass_kg: Option<f64>,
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
        if terminal.target_rp_km.is_some() {
            events.push(EventKind::TargetRp);
        }
        if terminal.arrival.is_some() {
            events.push(EventKind::Arrival);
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
            mass: None,
            thrust_on: true,
            control_hold_s: None,
            held: None,
            events,
        }
    }

    /// Adds 003's mass state (the state grows by one component, the mass) and, when the
    /// engine thrusts, the propellant event. Call once, before the run.
    pub fn add_mass(&mut self, mass: MassModel) {
        if mass.thrusts() && !self.events.contains(&EventKind::Propellant) {
            self.events.push(EventKind::Propellant);
        }
        self.mass = Some(mass);
    }

    /// Re-evaluates the attitude law at `(x, y)` and holds its output
    /// ([`EngineSystem::control_hold_s`]).
    pub fn refresh_hold(&mut self, x: f64, y: &[f64]) {
        self.held = None;
        let s = self.snapshot(x, y);
        let env = self.environment(&s);
        self.held = Some((env.normal, env.thrust_dir));
    }

    /// `reference/m` for the sail and `T/m` (km/s²) for the SEP at mass `m_kg`.
    #[inline]
    fn mass_factors(&self, m_kg: Option<f64>) -> (f64, f64) {
        match (self.mass, m_kg) {
            (Some(mm), Some(m)) => {
                let sep = match mm.sep {
                    Some(sep) if self.thrust_on && m > mm.dry_kg => sep.thrust_n / m * 1e-3,
                    _ => 0.0,
                };
                (mm.reference_kg / m, sep)
            }
            _ => (1.0, 0.0),
        }
    }

    pub fn event_kind(&self, i: usize) -> EventKind {
        self.events[i]
    }

    /// Time, position and velocity of the state `y` at independent variable `x`.
    #[inline]
    pub fn snapshot(&self, x: f64, y: &[f64]) -> Snapshot {
        let mass_kg = self.mass.map(|_| y[6]);
        match self.form {
            StateForm::Cartesian => Snapshot {
                t_s: x,
                r_km: [y[0], y[1], y[2]],
                v_km_s: [y[3], y[4], y[5]],
                mass_kg,
            },
            StateForm::MeoeTime => {
                let (r, v) = meoe::to_cartesian(&Meoe::from_slice(y), self.mu_km3_s2);
                Snapshot {
                    t_s: x,
                    r_km: r,
                    v_km_s: v,
                    mass_kg,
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
                    mass_kg,
                }
            }
        }
    }

    /// The integration state and independent variable for a Cartesian state at `t_s`.
    pub fn initial(&self, t_s: f64, r: &V3, v: &V3) -> (f64, Vec<f64>) {
        let (x, mut y) = self.initial_motion(t_s, r, v);
        if let Some(m) = self.mass {
            y.push(m.initial_kg);
        }
        (x, y)
    }

    fn initial_motion(&self, t_s: f64, r: &V3, v: &V3) -> (f64, Vec<f64>) {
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
        let (mass_ratio, sep_accel_km_s2) = self.mass_factors(s.mass_kg);
        let mut env = Environment {
            t_s: s.t_s,
            sun_km: sun,
            moon_km: moon,
            shadow_factor: nu,
            normal: [1.0, 0.0, 0.0],
            density_override_kg_m3: self.density_override_kg_m3,
            mass_ratio,
            sep_accel_km_s2,
            thrust_dir: None,
        };
        let s_hat = if self.parallel_rays {
            unit(&[-sun[0], -sun[1], -sun[2]])
        } else {
            unit(&sub(&s.r_km, &sun))
        };
        let (normal, thrust_dir) = match self.held {
            Some(h) => h,
            None => self.attitude.steer(&env, &s_hat, &s.r_km, &s.v_km_s),
        };
        env.normal = normal;
        env.thrust_dir = thrust_dir;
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
        if let (true, Some(d)) = (env.sep_accel_km_s2 > 0.0, env.thrust_dir) {
            // 003 eq 18 along the law's thrust direction (unit).
            for k in 0..3 {
                a[k] += env.sep_accel_km_s2 * d[k];
            }
        }
        a
    }

    /// The SEP acceleration (km/s², inertial) at a snapshot: zero without a mass state, with
    /// the propellant gone, or when the law gives no thrust direction.
    pub fn sep_acceleration(&self, s: &Snapshot) -> V3 {
        let env = self.environment(s);
        match env.thrust_dir {
            Some(d) if env.sep_accel_km_s2 > 0.0 => [
                env.sep_accel_km_s2 * d[0],
                env.sep_accel_km_s2 * d[1],
                env.sep_accel_km_s2 * d[2],
            ],
            _ => [0.0; 3],
        }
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
            EventKind::TargetRp => {
                let (a, e) = a_e(&s.r_km, &s.v_km_s, self.mu_km3_s2);
                a * (1.0 - e) - self.terminal.target_rp_km.unwrap_or(0.0)
            }
            EventKind::Arrival => match self.terminal.arrival {
                Some(arr) => {
                    let (a, e) = a_e(&s.r_km, &s.v_km_s, self.mu_km3_s2);
                    arr.function(a, e)
                }
                None => 1.0,
            },
            EventKind::Propellant => match (self.mass, s.mass_kg) {
                (Some(m), Some(mk)) => mk - m.dry_kg,
                _ => 1.0,
            },
            EventKind::Duration => s.t_s - self.t_end_s,
        }
    }
}

/// Osculating `a` (km) and `e` of a bound or unbound state.
fn a_e(r: &V3, v: &V3, mu: f64) -> (f64, f64) {
    let rn = norm(r);
    let v2 = dot(v, v);
    let a = 1.0 / (2.0 / rn - v2 / mu);
    let rv = dot(r, v);
    let c = v2 - mu / rn;
    let e_vec = [
        (c * r[0] - rv * v[0]) / mu,
        (c * r[1] - rv * v[1]) / mu,
        (c * r[2] - rv * v[2]) / mu,
    ];
    (a, norm(&e_vec))
}

impl OdeSystem for EngineSystem {
    fn dim(&self) -> usize {
        if self.mass.is_some() {
            7
        } else {
            6
        }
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
                dy[..6].copy_from_slice(&meoe::rates_time(&m, &d, self.mu_km3_s2));
            }
            StateForm::MeoeLongitude => {
                let d = components(&rtn(&s.r_km, &s.v_km_s), &a);
                let m = [y[0], y[1], y[2], y[3], y[4], x];
                dy[..6].copy_from_slice(&meoe::rates_longitude(&m, &d, self.mu_km3_s2));
            }
        }
        if let Some(mm) = self.mass {
            // Eq 19 while the engine thrusts; dt/dx is 1 in the time forms, dy[5] in L.
            let mdot = match mm.sep {
                Some(sep) if env.sep_accel_km_s2 > 0.0 && env.thrust_dir.is_some() => {
                    sep.mass_flow_kg_s()
                }
                _ => 0.0,
            };
            dy[6] = match self.form {
                StateForm::MeoeLongitude => mdot * dy[5],
                _ => mdot,
            };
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
        let n = self.dim();
        let mut yp = [0.0; 7];
        let mut ym = [0.0; 7];
        for k in 0..n {
            yp[k] = y[k] + h * dy[k];
            ym[k] = y[k] - h * dy[k];
        }
        Some(
            (self.event_value(i, x + h, &yp[..n]) - self.event_value(i, x - h, &ym[..n]))
                / (2.0 * h),
        )
    }

    fn event_spec(&self, i: usize) -> EventSpec {
        let direction = match self.events[i] {
            EventKind::Shadow(_)
            | EventKind::TargetA
            | EventKind::TargetE
            | EventKind::TargetRp => Direction::Either,
            EventKind::Reentry | EventKind::Arrival | EventKind::Propellant => Direction::Falling,
            EventKind::Escape | EventKind::Duration => Direction::Rising,
        };
        EventSpec {
            direction,
            terminal: true,
        }
    }
}
