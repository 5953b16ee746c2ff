//! Canonical units of a design orbit (`L = a0`, `T = sqrt(a0³/μ)`, so `μ = 1`) and the
//! orbit and environment expressed in them ([`Scaled`]): what every flight and solver
//! integrates in. Conversions to and from the units users read (mm/s², rad/s, days).

use crate::case::Case;
use crate::model::Dynamics;

/// Canonical units of one design orbit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Units {
    /// Length unit in km (`a0`).
    pub l_km: f64,
    /// Time unit in s (`sqrt(a0³/μ)`).
    pub t_s: f64,
}

impl Units {
    pub fn new(a0_km: f64, mu_km3_s2: f64) -> Self {
        Self {
            l_km: a0_km,
            t_s: (a0_km.powi(3) / mu_km3_s2).sqrt(),
        }
    }
    /// mm/s² → L/T².
    pub fn accel_from_mm_s2(&self, a: f64) -> f64 {
        a * 1e-6 / (self.l_km / (self.t_s * self.t_s))
    }
    /// L/T² → mm/s².
    pub fn accel_to_mm_s2(&self, a: f64) -> f64 {
        a * (self.l_km / (self.t_s * self.t_s)) * 1e6
    }
    /// rad/s → rad/T.
    pub fn rate_from_rad_s(&self, w: f64) -> f64 {
        w * self.t_s
    }
    /// T → days.
    pub fn time_to_days(&self, t: f64, day_s: f64) -> f64 {
        t * self.t_s / day_s
    }
}

/// A design orbit and environment in canonical units (`a0 = 1`, `μ = 1`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaled {
    pub dynamics: Dynamics,
    /// Design eccentricity `e0`.
    pub e0: f64,
    /// `Ω⊕` in rad per time unit.
    pub om: f64,
    pub units: Units,
    pub day_s: f64,
}

impl Scaled {
    pub fn from_case(case: &Case) -> Self {
        let units = case.units();
        Self {
            dynamics: case.dynamics,
            e0: case.orbit.e0,
            om: units.rate_from_rad_s(case.constants.omega_sun_rad_s()),
            units,
            day_s: case.constants.day_s,
        }
    }

    /// Initial state of eq (12): perigee, `a = a0`, `e = e0`, `ω = 0`, `t = 0`.
    pub fn x0(&self) -> [f64; 4] {
        [1.0, self.e0, 0.0, 0.0]
    }

    /// Terminal residuals of eq (14): `[a/a0 − 1, e − e0, ω − Ω⊕ t]` (the last in rad).
    pub fn terminal_residual(&self, x: &[f64]) -> [f64; 3] {
        [x[0] - 1.0, x[1] - self.e0, x[2] - self.om * x[3]]
    }
}
