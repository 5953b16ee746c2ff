//! Reference frames: EME2000, the ecliptic of J2000, the mean frames of date, an
//! approximate Earth-fixed frame, and the local frames of the orbit and of seed 000.
//!
//! Conventions. A frame is named in every function name (`a_to_b`). A matrix returned as
//! "basis" or "frame" has as its columns the frame's unit axes expressed in the inertial
//! (EME2000) frame, so `v_eme2000 = M · v_local` and `v_local = Mᵀ · v_eme2000`. A matrix
//! returned by `a_to_b(epoch)` maps components: `v_b = M · v_a`.
//!
//! Elementary rotations are *frame* rotations (Seidelmann 1992, *Explanatory Supplement*,
//! §11.21): `R₁(a)`, `R₂(a)`, `R₃(a)` rotate the axes by `+a` about x, y, z, so a fixed
//! vector's components change by the transpose of the matching vector rotation.

use nalgebra::{Matrix3, Vector3};

use super::time::{jd_utc_split, tt_centuries_since_j2000, Epoch};

/// Arcseconds to radians.
const ARCSEC_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);

/// Obliquity of the ecliptic at J2000, ε₀ = 84381.448″ = 23°26′21.448″ ≈ 23.4392911°,
/// in rad.
///
/// Source: IAU 1976 (Lieske et al. 1977, A&A 58, 1), the obliquity of the J2000
/// ecliptic that defines the ecliptic-J2000 frame of JPL and of seed 002 cases; the spec's
/// 23.439291° is this value rounded.
pub const OBLIQUITY_J2000_RAD: f64 = 84_381.448 * ARCSEC_RAD;

/// Frame rotation about x by `a` (rad).
pub fn r1(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Frame rotation about y by `a` (rad).
pub fn r2(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// Frame rotation about z by `a` (rad).
pub fn r3(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Ecliptic of J2000 → EME2000: a rotation about the common x axis (the J2000 equinox) by
/// the obliquity, `v_eme = R₁(−ε₀) v_ecl`.
pub fn ecliptic_j2000_to_eme2000(v: &Vector3<f64>) -> Vector3<f64> {
    r1(-OBLIQUITY_J2000_RAD) * v
}

/// EME2000 → ecliptic of J2000, `v_ecl = R₁(ε₀) v_eme` (inverse of
/// [`ecliptic_j2000_to_eme2000`]).
pub fn eme2000_to_ecliptic_j2000(v: &Vector3<f64>) -> Vector3<f64> {
    r1(OBLIQUITY_J2000_RAD) * v
}

/// Mean obliquity of the ecliptic of date, ε_A, in rad, with `t_tt` the TT centuries since
/// J2000: `ε_A = 84381.448″ − 46.8150″ T − 0.00059″ T² + 0.001813″ T³`.
///
/// Source: IAU 1976 (Lieske et al. 1977; Meeus, *Astronomical Algorithms*, 2nd ed., eq. 22.2).
pub fn mean_obliquity_of_date_rad(t_tt: f64) -> f64 {
    (84_381.448 + t_tt * (-46.8150 + t_tt * (-0.00059 + t_tt * 0.001813))) * ARCSEC_RAD
}

/// Precession EME2000 → mean equator and equinox of date, `v_date = P v_J2000` with
/// `P = R₃(−z_A) R₂(θ_A) R₃(−ζ_A)` and the IAU 1976 angles (arcsec, T in TT centuries
/// from J2000):
/// `ζ_A = 2306.2181 T + 0.30188 T² + 0.017998 T³`,
/// `z_A = 2306.2181 T + 1.09468 T² + 0.018203 T³`,
/// `θ_A = 2004.3109 T − 0.42665 T² − 0.041833 T³`.
///
/// Source: Lieske et al. 1977, A&A 58, 1 (Meeus eq. 21.3). Differs from IAU 2006 by
/// ≈ 0.3 mas/yr, i.e. < 0.00001° over 2000–2035; nutation is not included (mean frames).
pub fn precession_eme2000_to_mean_of_date(e: Epoch) -> Matrix3<f64> {
    let t = tt_centuries_since_j2000(e);
    let zeta = t * (2306.2181 + t * (0.30188 + t * 0.017998)) * ARCSEC_RAD;
    let z = t * (2306.2181 + t * (1.09468 + t * 0.018203)) * ARCSEC_RAD;
    let theta = t * (2004.3109 + t * (-0.42665 - t * 0.041833)) * ARCSEC_RAD;
    r3(-z) * r2(theta) * r3(-zeta)
}

/// Mean ecliptic and equinox of date → EME2000: `Pᵀ R₁(−ε_A)`, the rotation that carries
/// a position given by a series "of date" (Meeus' Sun and Moon) into EME2000.
pub fn ecliptic_of_date_to_eme2000(e: Epoch) -> Matrix3<f64> {
    let eps = mean_obliquity_of_date_rad(tt_centuries_since_j2000(e));
    precession_eme2000_to_mean_of_date(e).transpose() * r1(-eps)
}

/// Earth rotation angle θ (IERS Conventions 2010, eq. 5.15), in rad in [0, 2π):
/// `θ = 2π (0.7790572732640 + 1.00273781191135448 D_U)`, `D_U` = Julian UT1 date −
/// 2451545.0, with UT1 ≈ UTC (|UT1 − UTC| < 0.9 s, i.e. < 0.004° of rotation).
pub fn earth_rotation_angle_rad(e: Epoch) -> f64 {
    let (jd0, frac) = jd_utc_split(e);
    // Split as the IERS recommends: the whole-day part's fraction and the day fraction
    // carry the 1.0 rate exactly, the 0.0027… excess rate multiplies the full count.
    let du = (jd0 - 2_451_545.0) + frac;
    let turns = (jd0 - 2_451_545.0).rem_euclid(1.0)
        + frac
        + 0.779_057_273_264_0
        + 0.002_737_811_911_354_48 * du;
    std::f64::consts::TAU * turns.rem_euclid(1.0)
}

/// Greenwich mean sidereal time (IAU 2006, IERS Conventions 2010 eq. 5.32), in rad in
/// [0, 2π): `GMST = θ + (0.014506 + 4612.156534 T + 1.3915817 T² − 0.00000044 T³ −
/// 0.000029956 T⁴ − 0.0000000368 T⁵)″`, T in TT centuries, θ from
/// [`earth_rotation_angle_rad`] (UT1 ≈ UTC).
pub fn gmst_rad(e: Epoch) -> f64 {
    let t = tt_centuries_since_j2000(e);
    let poly = 0.014506
        + t * (4612.156534
            + t * (1.3915817 + t * (-0.00000044 + t * (-0.000029956 + t * -0.0000000368))));
    (earth_rotation_angle_rad(e) + poly * ARCSEC_RAD).rem_euclid(std::f64::consts::TAU)
}

/// EME2000 → Earth-fixed (Greenwich meridian in the x–z plane): `v_ef = R₃(θ) v_eme` with
/// θ the Earth rotation angle.
///
/// Approximation, stated: precession, nutation and polar motion are neglected. The angle
/// is the ERA, not GMST, because the ERA is measured from the celestial intermediate origin,
/// which stays within 0.1″ of the EME2000 x axis, while GMST is measured from the moving
/// equinox of date (0.45° away from the J2000 one by 2035). The pole is left at the J2000
/// pole: its precession, 20″/yr, puts the frame ≈ 0.2° off by 2035, and nutation adds
/// ≤ 9″. Enough for degree-2 tesseral gravity (C22/S22); not for precise Earth-fixed
/// positions.
pub fn eme2000_to_earth_fixed(e: Epoch) -> Matrix3<f64> {
    r3(earth_rotation_angle_rad(e))
}

/// Unit vector, or `None` when the norm is zero or not finite.
fn unit(v: &Vector3<f64>) -> Option<Vector3<f64>> {
    let n = v.norm();
    (n > 0.0 && n.is_finite()).then(|| v / n)
}

/// A unit vector perpendicular to `a` (unit), chosen from the inertial axis least aligned
/// with it: the fallback when a frame's defining cross product vanishes.
fn any_perpendicular(a: &Vector3<f64>) -> Vector3<f64> {
    let k = if a.x.abs() <= a.y.abs() && a.x.abs() <= a.z.abs() {
        Vector3::x()
    } else if a.y.abs() <= a.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let p = a.cross(&k);
    p / p.norm()
}

/// RTN / LVLH basis of the orbit: columns `r̂`, `ŝ = ŵ × r̂`, `ŵ = ĥ = (r × v)/|r × v|`, in
/// the frame of `r` and `v`.
///
/// For `r ∥ v` (rectilinear motion, `h = 0`) `ŵ` is not defined; then any unit vector
/// perpendicular to `r̂` is used, so the basis stays orthonormal. `r = 0` gives the
/// identity (no direction to align with).
pub fn rtn_basis(r: &Vector3<f64>, v: &Vector3<f64>) -> Matrix3<f64> {
    let Some(rh) = unit(r) else {
        return Matrix3::identity();
    };
    let wh = unit(&r.cross(v)).unwrap_or_else(|| any_perpendicular(&rh));
    let sh = wh.cross(&rh);
    Matrix3::from_columns(&[rh, sh, wh])
}

/// Seed 000's sunlight frame O_S (Section 2.1.2): `x̂_S = ŝ` (the Sun → sail direction,
/// i.e. along the sunlight), `ŷ_S = ẑ_I × ŝ / |ẑ_I × ŝ|`, `ẑ_S = x̂_S × ŷ_S`. Columns in
/// EME2000. `s_sun_to_sail` need not be unit length.
///
/// Singular only when the sunlight is along the EME2000 pole, which the Sun (|δ| ≤ 23.44°)
/// never is; there `ŷ_S = x̂_I × ŝ` is used so the frame stays orthonormal.
pub fn sunlight_frame(s_sun_to_sail: &Vector3<f64>) -> Matrix3<f64> {
    let Some(x) = unit(s_sun_to_sail) else {
        return Matrix3::identity();
    };
    let y = unit(&Vector3::z().cross(&x)).unwrap_or_else(|| {
        let p = Vector3::x().cross(&x);
        p / p.norm()
    });
    let z = x.cross(&y);
    Matrix3::from_columns(&[x, y, z])
}

/// Seed 000's velocity frame O_V (Section 2.1.3): `x̂_V = v̂`, `ẑ_V = ĥ`, `ŷ_V = ẑ_V × x̂_V`.
/// Columns in the frame of `r` and `v`. For `h = 0`, `ẑ_V` is any unit vector ⟂ `v̂`.
pub fn velocity_frame(r: &Vector3<f64>, v: &Vector3<f64>) -> Matrix3<f64> {
    let Some(x) = unit(v) else {
        return Matrix3::identity();
    };
    let z = unit(&r.cross(v)).unwrap_or_else(|| any_perpendicular(&x));
    let y = z.cross(&x);
    Matrix3::from_columns(&[x, y, z])
}

/// Seed 000's optimisation frame O_O (Section 2.1.4): `x̂_O = D̂ = −v̂` (the drag
/// direction, relative velocity `v`), `ẑ_O = D̂ × ŝ / |D̂ × ŝ|` with `ŝ` the sunlight
/// (Sun → sail) direction, `ŷ_O = ẑ_O × x̂_O`. The angle η = acos(D̂·ŝ) of eq. (5) then
/// lies in the x–y plane, `ŝ = cos η x̂_O + sin η ŷ_O`.
///
/// For `ŝ ∥ D̂` (η = 0 or π) the plane is not defined; any `ẑ_O` ⟂ `D̂` is used.
pub fn optimisation_frame(v: &Vector3<f64>, s_sun_to_sail: &Vector3<f64>) -> Matrix3<f64> {
    let Some(x) = unit(&-v) else {
        return Matrix3::identity();
    };
    let z = unit(&x.cross(s_sun_to_sail)).unwrap_or_else(|| any_perpendicular(&x));
    let y = z.cross(&x);
    Matrix3::from_columns(&[x, y, z])
}
