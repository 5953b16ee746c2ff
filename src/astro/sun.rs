//! The geocentric Sun: Meeus' solar coordinates of "low accuracy" (an ellipse with secular
//! elements of date) and a fixed two-body ellipse as seed 003 used.
//!
//! Reference: J. Meeus, *Astronomical Algorithms*, 2nd ed. (Willmann-Bell, 1998), ch. 25,
//! eqs. 25.2–25.5 and the equation of the centre; its stated accuracy is 0.01° in
//! longitude. The elements are referred to the mean equinox of date, and the perihelion
//! moves with them (L₀ − M advances 1.72°/century): this is what keeps it within 0.01°,
//! where Montenbruck & Gill's low-precision Sun, printed with a fixed perihelion, drifts
//! (spec, misprint 0).
//!
//! The series' elliptic motion is that of the Earth–Moon barycentre (it has no monthly
//! term); the geocentric Sun adds the Earth's offset from the barycentre, `r☾ / (1 +
//! EMRAT)`, up to 4670 km or 6.4″ ([`super::ephem::sun_eme2000_km`]). Measured against
//! DE421 this lowers the largest error over 2000–2035 from 0.0095° to 0.0079° in direction
//! and from 8.0e-5 to 4.9e-5 in relative distance.

use std::f64::consts::TAU;

/// Degrees to radians.
const DEG: f64 = std::f64::consts::PI / 180.0;

/// The Sun's geometric ecliptic longitude (rad, mean ecliptic and equinox of date) and
/// distance (AU) at `t` TT centuries since J2000, with ecliptic latitude 0.
///
/// Meeus ch. 25 (T in Julian centuries of TT):
/// `L₀ = 280.46646° + 36000.76983° T + 0.0003032° T²` (geometric mean longitude, 25.2),
/// `M = 357.52911° + 35999.05029° T − 0.0001537° T²` (mean anomaly, 25.3),
/// `e = 0.016708634 − 0.000042037 T − 0.0000001267 T²` (eccentricity, 25.4),
/// `C = (1.914602° − 0.004817° T − 0.000014° T²) sin M + (0.019993° − 0.000101° T) sin 2M
///  + 0.000289° sin 3M` (equation of the centre),
/// `☉ = L₀ + C`, `ν = M + C`, `R = 1.000001018 (1 − e²)/(1 + e cos ν)` (25.5).
///
/// Geometric: no aberration (−20.5″) and no nutation, i.e. the true direction of the Sun
/// at that instant, as forces and shadows need.
pub fn sun_ecliptic_of_date(t: f64) -> (f64, f64) {
    let l0 = 280.46646 + t * (36000.76983 + t * 0.0003032);
    let m = (357.52911 + t * (35999.05029 - t * 0.0001537)) * DEG;
    let e = 0.016708634 - t * (0.000042037 + t * 0.0000001267);
    let c = (1.914602 - t * (0.004817 + t * 0.000014)) * m.sin()
        + (0.019993 - t * 0.000101) * (2.0 * m).sin()
        + 0.000289 * (3.0 * m).sin();
    let lon = ((l0 + c) * DEG).rem_euclid(TAU);
    let nu = m + c * DEG;
    let r_au = 1.000001018 * (1.0 - e * e) / (1.0 + e * nu.cos());
    (lon, r_au)
}

/// Mean elements of the Sun's apparent orbit at J2000 (Meeus ch. 25 at T = 0), for the
/// two-body variant: longitude of perihelion ϖ = L₀ − M = 282.93735° (ecliptic and
/// equinox of J2000), mean anomaly M₀ = 357.52911°, e = 0.016708634, a = 1.000001018 AU.
pub const SUN_J2000_ELEMENTS: TwoBodyElements = TwoBodyElements {
    perihelion_lon_deg: 280.46646 - 357.52911,
    mean_anomaly_deg: 357.52911,
    e: 0.016708634,
    a_au: 1.000001018,
};

/// Osculating-style elements of a fixed ellipse in the ecliptic of J2000.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoBodyElements {
    /// Longitude of perihelion ϖ, deg.
    pub perihelion_lon_deg: f64,
    /// Mean anomaly at J2000 TDB, deg.
    pub mean_anomaly_deg: f64,
    /// Eccentricity.
    pub e: f64,
    /// Semi-major axis, AU.
    pub a_au: f64,
}

/// Position on the fixed two-body ellipse of `el` at `dt_s` seconds after J2000, with mean
/// motion `n_rad_s`: ecliptic-J2000 longitude (rad) and distance (AU). Kepler's equation
/// `E − e sin E = M` is solved by Newton's method from `E = M` (converges in ≤ 6 steps for
/// e < 0.1, to 1e-15 rad).
pub fn two_body_ecliptic_j2000(el: &TwoBodyElements, n_rad_s: f64, dt_s: f64) -> (f64, f64) {
    let m = (el.mean_anomaly_deg * DEG + n_rad_s * dt_s).rem_euclid(TAU);
    let e = el.e;
    let mut ea = m;
    for _ in 0..20 {
        let f = ea - e * ea.sin() - m;
        let step = f / (1.0 - e * ea.cos());
        ea -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    let nu = 2.0 * ((1.0 + e).sqrt() * (ea / 2.0).sin()).atan2((1.0 - e).sqrt() * (ea / 2.0).cos());
    let r = el.a_au * (1.0 - e * ea.cos());
    ((el.perihelion_lon_deg * DEG + nu).rem_euclid(TAU), r)
}
