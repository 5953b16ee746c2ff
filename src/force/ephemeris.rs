//! Ephemerides the engine can be handed (see [`super::Ephemeris`]).

use hifitime::Duration;

use super::Ephemeris;
use crate::astro::ephem::{moon_eme2000_km, SunEphemeris};
use crate::astro::time::Epoch;
use crate::model::vec3::{rot_x, V3};

/// Seed 002's idealised Sun: fixed distance, moving uniformly in the ecliptic at
/// `Ω⊕` from ecliptic longitude `lon0_rad` at `t = 0`; the Moon on a circular orbit in the
/// ecliptic at its mean distance and mean sidereal rate. Positions are returned in EME2000
/// (the ecliptic turned by the obliquity `obliquity_rad` about x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformCircular {
    pub sun_distance_km: f64,
    pub sun_rate_rad_s: f64,
    pub sun_lon0_rad: f64,
    pub moon_distance_km: f64,
    pub moon_rate_rad_s: f64,
    pub moon_lon0_rad: f64,
    pub obliquity_rad: f64,
}

impl UniformCircular {
    /// Mean Earth–Moon distance, km (Meeus, *Astronomical Algorithms*, ch. 47: 385 000.56 km).
    pub const MOON_DISTANCE_KM: f64 = 385_000.56;
    /// Moon's mean sidereal rate, rad/s (sidereal month 27.321 661 d).
    pub const MOON_RATE_RAD_S: f64 = std::f64::consts::TAU / (27.321_661 * 86_400.0);

    fn at(&self, d: f64, lon: f64) -> V3 {
        let (s, c) = lon.sin_cos();
        rot_x(self.obliquity_rad, &[d * c, d * s, 0.0])
    }
}

impl Ephemeris for UniformCircular {
    fn sun_km(&self, t_s: f64) -> V3 {
        self.at(
            self.sun_distance_km,
            self.sun_lon0_rad + self.sun_rate_rad_s * t_s,
        )
    }
    fn moon_km(&self, t_s: f64) -> V3 {
        self.at(
            self.moon_distance_km,
            self.moon_lon0_rad + self.moon_rate_rad_s * t_s,
        )
    }
    fn name(&self) -> &'static str {
        "uniform_circular"
    }
}

/// The real sky: the analytic geocentric Sun and Moon of [`crate::astro::ephem`] (Meeus
/// ch. 25 and 47, precessed to EME2000) at `epoch + t_s`, with `t_s` counted in SI seconds
/// (TT) from the case epoch.
///
/// Every call evaluates the series (a few µs for the Moon); a run that needs many calls per
/// day can tabulate them instead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Analytic {
    /// The case epoch (`t_s = 0`).
    pub epoch: Epoch,
    /// Which Sun: Meeus' ellipse of date (default) or 003's fixed two-body ellipse.
    pub sun: SunEphemeris,
}

impl Analytic {
    /// The default ephemerides (Meeus Sun and Moon) from `epoch`.
    pub fn new(epoch: Epoch) -> Self {
        Analytic {
            epoch,
            sun: SunEphemeris::Analytic,
        }
    }

    fn at(&self, t_s: f64) -> Epoch {
        self.epoch + Duration::from_seconds(t_s)
    }
}

fn to_v3(v: nalgebra::Vector3<f64>) -> V3 {
    [v.x, v.y, v.z]
}

impl Ephemeris for Analytic {
    fn sun_km(&self, t_s: f64) -> V3 {
        to_v3(self.sun.sun_eme2000_km(self.at(t_s)))
    }
    fn moon_km(&self, t_s: f64) -> V3 {
        to_v3(moon_eme2000_km(self.at(t_s)))
    }
    fn name(&self) -> &'static str {
        match self.sun {
            SunEphemeris::Analytic => "analytic",
            SunEphemeris::TwoBody => "analytic_two_body_sun",
        }
    }
}
