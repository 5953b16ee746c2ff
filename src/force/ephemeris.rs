//! Ephemerides the engine can be handed (see [`super::Ephemeris`]).

use super::Ephemeris;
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
