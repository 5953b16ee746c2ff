//! The geometry the guidance loop reads off the sky: the Sun's ecliptic longitude, rate
//! and distance at an epoch, the osculating orbit seen in the ecliptic of J2000, and an
//! ephemeris whose clock starts at a later epoch (the engine counts `t` from each run's
//! start).
//!
//! Frames: the engine integrates in EME2000; seed 002's plane is the ecliptic of J2000,
//! obtained from EME2000 by a rotation of `−ε` (ε = 23.439 291°, IAU 1976) about x.

use crate::astro::frames::OBLIQUITY_J2000_RAD;
use crate::force::Ephemeris;
use crate::model::kepler;
use crate::model::vec3::{cross, dot, norm, rot_x, sub, V3};

/// An ephemeris read `t0_s` seconds later, `sun_km(t) = inner.sun_km(t0 + t)`: the engine
/// counts `t` from each run's start.
pub struct ShiftedOwned {
    pub inner: std::sync::Arc<dyn Ephemeris>,
    pub t0_s: f64,
}

impl Ephemeris for ShiftedOwned {
    fn sun_km(&self, t_s: f64) -> V3 {
        self.inner.sun_km(self.t0_s + t_s)
    }
    fn moon_km(&self, t_s: f64) -> V3 {
        self.inner.moon_km(self.t0_s + t_s)
    }
    fn name(&self) -> &'static str {
        self.inner.name()
    }
}

/// EME2000 → ecliptic of J2000.
pub fn to_ecliptic(v: &V3) -> V3 {
    rot_x(-OBLIQUITY_J2000_RAD, v)
}

/// Ecliptic of J2000 → EME2000.
pub fn from_ecliptic(v: &V3) -> V3 {
    rot_x(OBLIQUITY_J2000_RAD, v)
}

/// `x` wrapped into `(−π, π]`.
pub fn wrap_pi(x: f64) -> f64 {
    let t = kepler::wrap_tau(x);
    if t > std::f64::consts::PI {
        t - std::f64::consts::TAU
    } else {
        t
    }
}

/// The Sun as the re-solve needs it at one epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunAt {
    /// Geocentric ecliptic longitude (rad, J2000 ecliptic).
    pub lon_rad: f64,
    /// Rate of that longitude (rad/s), by a central difference over ±1 h.
    pub rate_rad_s: f64,
    /// Geocentric distance (km).
    pub distance_km: f64,
}

/// Half-width of the central difference of the Sun's longitude (s): the rate changes by
/// 3 % over a year, so the truncation error over ±1 h is below 1e-9 relative.
const SUN_RATE_STEP_S: f64 = 3600.0;

/// The Sun at `t_s` of `eph`.
pub fn sun_at(eph: &dyn Ephemeris, t_s: f64) -> SunAt {
    let lon = |t: f64| {
        let s = to_ecliptic(&eph.sun_km(t));
        s[1].atan2(s[0])
    };
    let h = SUN_RATE_STEP_S;
    let rate = wrap_pi(lon(t_s + h) - lon(t_s - h)) / (2.0 * h);
    SunAt {
        lon_rad: lon(t_s),
        rate_rad_s: rate,
        distance_km: norm(&eph.sun_km(t_s)),
    }
}

/// The osculating orbit in the ecliptic of J2000, as seed 002's planar state reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EclipticOrbit {
    pub a_km: f64,
    pub e: f64,
    /// Inclination to the ecliptic of J2000 (rad).
    pub i_rad: f64,
    /// Ecliptic longitude of the perigee direction (the eccentricity vector projected on
    /// the ecliptic), rad.
    pub perigee_lon_rad: f64,
    /// Osculating true anomaly (rad, in `(−π, π]`).
    pub nu_rad: f64,
}

/// The osculating ecliptic orbit of an EME2000 state.
pub fn ecliptic_orbit(r_eme_km: &V3, v_eme_km_s: &V3, mu: f64) -> EclipticOrbit {
    let r = to_ecliptic(r_eme_km);
    let v = to_ecliptic(v_eme_km_s);
    let k = kepler::from_cartesian(&r, &v, mu);
    let h = cross(&r, &v);
    let rn = norm(&r);
    // e = (v × h)/μ − r̂.
    let vxh = cross(&v, &h);
    let e_vec = sub(
        &[vxh[0] / mu, vxh[1] / mu, vxh[2] / mu],
        &[r[0] / rn, r[1] / rn, r[2] / rn],
    );
    let cos_i = (h[2] / norm(&h)).clamp(-1.0, 1.0);
    // True anomaly from the eccentricity vector, signed by the radial velocity.
    let en = norm(&e_vec);
    let c = (dot(&e_vec, &r) / (en * rn)).clamp(-1.0, 1.0);
    let nu = if dot(&r, &v) >= 0.0 {
        c.acos()
    } else {
        -c.acos()
    };
    EclipticOrbit {
        a_km: k.a_km,
        e: en,
        i_rad: cos_i.acos(),
        perigee_lon_rad: e_vec[1].atan2(e_vec[0]),
        nu_rad: nu,
    }
}
