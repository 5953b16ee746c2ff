//! Geocentric Sun and Moon in EME2000, from analytic series (no data files).
//!
//! Default ephemerides:
//! - Sun: Meeus, *Astronomical Algorithms* (2nd ed., 1998) ch. 25 "low accuracy" solar
//!   coordinates, an ellipse with secular elements of date ([`super::sun`]);
//! - Moon: Meeus ch. 47, the 60 + 60 largest terms of ELP-2000/82 ([`super::moon`]).
//!
//! Both series give geometric coordinates in the mean ecliptic and equinox of date; they
//! are rotated into EME2000 by the mean obliquity of date and the IAU 1976 precession
//! from date to J2000 ([`super::frames::ecliptic_of_date_to_eme2000`]). The measured
//! accuracy against JPL DE421 over 2000–2035 is in the README ("Ephemerides and time") and
//! checked by `tests/astro/ephem.rs`.
//!
//! Variant: [`sun_two_body_eme2000_km`], the Sun on a fixed Keplerian ellipse (seed 003's
//! "two-body propagation of the Earth in the Earth–Sun system"); not the default.

use nalgebra::Vector3;

use super::frames::{ecliptic_j2000_to_eme2000, ecliptic_of_date_to_eme2000};
use super::moon::{moon_ecliptic_of_date, moon_ecliptic_of_date_coarse};
use super::sun::{sun_ecliptic_of_date, two_body_ecliptic_j2000, SUN_J2000_ELEMENTS};
use super::time::{tdb_centuries_since_j2000, tt_centuries_since_j2000, Epoch};

/// The astronomical unit, in km.
///
/// Source: IAU 2012 Resolution B2, 1 au = 149 597 870 700 m exactly.
pub const AU_KM: f64 = 149_597_870.7;

/// The Sun's gravitational parameter GM⊙, in km³/s² (TDB-compatible).
///
/// Source: JPL DE421 (Folkner et al. 2008, IPN PR 42-178), GM⊙ = 132 712 440 040.9 km³/s²;
/// DE430/DE440 carry the same value to 10 digits.
pub const MU_SUN_KM3_S2: f64 = 1.327_124_400_41e11;

/// GM of the Earth–Moon system, in km³/s².
///
/// Source: JPL DE421, GM⊕ + GM☾ = 403 503.235 5 km³/s².
pub const MU_EARTH_MOON_KM3_S2: f64 = 403_503.235_5;

/// Earth/Moon mass ratio of DE421, EMRAT = GM⊕ / GM☾ = 81.30056.
///
/// Source: Folkner et al. 2008 (IPN PR 42-178), Table 4.
pub const EARTH_MOON_MASS_RATIO: f64 = 81.300_56;

/// Spherical (ecliptic) coordinates to a Cartesian vector: `r (cos β cos λ, cos β sin λ, sin β)`.
fn spherical(lon: f64, lat: f64, r: f64) -> Vector3<f64> {
    let (sl, cl) = lon.sin_cos();
    let (sb, cb) = lat.sin_cos();
    Vector3::new(r * cb * cl, r * cb * sl, r * sb)
}

/// Geocentric position of the Sun in EME2000, km (Meeus ch. 25, precessed to J2000).
///
/// # Example
/// ```
/// use smartdust::astro::{ephem::{sun_eme2000_km, AU_KM}, time::parse_epoch_utc};
/// let e = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap(); // March equinox
/// let s = sun_eme2000_km(e);
/// assert!((s.norm() / AU_KM - 0.996).abs() < 0.001);
/// // On the equator of date; the J2000 equator is 18 years of precession (≈ 0.1°) away.
/// assert!((s.z / s.norm()).asin().to_degrees().abs() < 0.15);
/// ```
///
/// Meeus' ellipse is the motion of the Earth–Moon barycentre; the Earth's offset from it,
/// `r☾/(1 + EMRAT)`, is added from a 12-term Moon ([`super::moon::moon_ecliptic_of_date_coarse`],
/// whose ≈ 0.1° error moves the Sun by < 0.01″).
pub fn sun_eme2000_km(e: Epoch) -> Vector3<f64> {
    let t = tt_centuries_since_j2000(e);
    let (lon, r_au) = sun_ecliptic_of_date(t);
    let m = moon_ecliptic_of_date_coarse(t);
    let earth_offset = spherical(
        m.lon_rad,
        m.lat_rad,
        m.distance_km / (1.0 + EARTH_MOON_MASS_RATIO),
    );
    ecliptic_of_date_to_eme2000(e) * (spherical(lon, 0.0, r_au * AU_KM) + earth_offset)
}

/// Geocentric position of the Moon in EME2000, km (Meeus ch. 47, precessed to J2000).
pub fn moon_eme2000_km(e: Epoch) -> Vector3<f64> {
    let m = moon_ecliptic_of_date(tt_centuries_since_j2000(e));
    ecliptic_of_date_to_eme2000(e) * spherical(m.lon_rad, m.lat_rad, m.distance_km)
}

/// Sun and Moon together (one precession matrix): `(sun_km, moon_km)` in EME2000.
pub fn sun_moon_eme2000_km(e: Epoch) -> (Vector3<f64>, Vector3<f64>) {
    let t = tt_centuries_since_j2000(e);
    let rot = ecliptic_of_date_to_eme2000(e);
    let (lon, r_au) = sun_ecliptic_of_date(t);
    let m = moon_ecliptic_of_date(t);
    let moon = spherical(m.lon_rad, m.lat_rad, m.distance_km);
    // The full Moon here, where `sun_eme2000_km` uses the coarse one: they differ by < 0.01″.
    let sun = spherical(lon, 0.0, r_au * AU_KM) + moon / (1.0 + EARTH_MOON_MASS_RATIO);
    (rot * sun, rot * moon)
}

/// Geocentric Sun on a fixed two-body ellipse, in EME2000, km: seed 003's model, offered as
/// a variant and not the default.
///
/// The ellipse is Meeus' solar orbit frozen at J2000 (perihelion longitude 282.93735°,
/// e = 0.016708634, a = 1.000001018 AU, in the ecliptic of J2000) with the Keplerian mean
/// motion `n = √((GM⊙ + GM⊕☾)/a³)`; no perturbation, precession or perihelion motion. Its
/// error grows with |t − J2000| (see the README for the figures).
pub fn sun_two_body_eme2000_km(e: Epoch) -> Vector3<f64> {
    let el = SUN_J2000_ELEMENTS;
    let a_km = el.a_au * AU_KM;
    let n = ((MU_SUN_KM3_S2 + MU_EARTH_MOON_KM3_S2) / (a_km * a_km * a_km)).sqrt();
    let dt_s = tdb_centuries_since_j2000(e) * 36_525.0 * 86_400.0;
    let (lon, r_au) = two_body_ecliptic_j2000(&el, n, dt_s);
    ecliptic_j2000_to_eme2000(&spherical(lon, 0.0, r_au * AU_KM))
}

/// Which Sun ephemeris a model uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SunEphemeris {
    /// Meeus ch. 25 with precession to J2000 ([`sun_eme2000_km`]); the default.
    #[default]
    Analytic,
    /// A fixed two-body ellipse ([`sun_two_body_eme2000_km`]), seed 003's model.
    TwoBody,
}

impl SunEphemeris {
    /// Geocentric Sun in EME2000, km, by this ephemeris.
    pub fn sun_eme2000_km(self, e: Epoch) -> Vector3<f64> {
        match self {
            SunEphemeris::Analytic => sun_eme2000_km(e),
            SunEphemeris::TwoBody => sun_two_body_eme2000_km(e),
        }
    }
}
