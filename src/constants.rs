//! Physical constants, each with its unit in the name and its source in the doc.
//!
//! These are the defaults of seed 002 (Quarta, Mengali & Niccolai) and of
//! `spec/MISSION.md`; a case file may override them.

/// Earth's equatorial radius R⊕, in km.
///
/// Source: WGS 84 semi-major axis (NIMA TR8350.2, 3rd ed., 2000), 6378.137 km; the value
/// the mission spec prescribes for R⊕ (seed 002 calls it the "mean radius").
pub const R_EARTH_KM: f64 = 6378.137;

/// Earth's gravitational parameter μ⊕, in km³/s².
///
/// Source: WGS 84 / EGM96 value GM = 3.986004418 × 10¹⁴ m³/s² (NIMA TR8350.2, 2000;
/// also the IERS Conventions 2010 TT-compatible value).
pub const MU_EARTH_KM3_S2: f64 = 398600.4418;

/// One (mean solar) day, in s.
///
/// Source: definition, 1 d = 86 400 s (SI brochure, 9th ed., Table 8).
pub const DAY_S: f64 = 86400.0;

/// Earth's mean heliocentric angular velocity Ω⊕, in deg/day.
///
/// Source: seed 002, below eq. (8): Ω⊕ ≜ 0.9856 deg/day (≈ 360° / 365.26 d), assuming
/// a circular Earth orbit.
pub const OMEGA_SUN_DEG_DAY: f64 = 0.9856;

/// Ω⊕ converted to rad/s: `OMEGA_SUN_DEG_DAY · π/180 / DAY_S` ≈ 1.991 × 10⁻⁷ rad/s.
///
/// Source: derived from [`OMEGA_SUN_DEG_DAY`] and [`DAY_S`].
pub const OMEGA_SUN_RAD_S: f64 = OMEGA_SUN_DEG_DAY * (std::f64::consts::PI / 180.0) / DAY_S;

/// IAU 2015 Resolution B3 nominal solar radius, km.
///
/// Source: IAU 2015 Resolution B3, R⊙ = 695 700 km.
pub const R_SUN_NOMINAL_KM: f64 = 695_700.0;

/// Mean lunar radius, km.
///
/// Source: IAU WG on Cartographic Coordinates and Rotational Elements (Archinal et al.
/// 2011), R☾ = 1737.4 km.
pub const R_MOON_KM: f64 = 1737.4;

/// Earth's J2 (unnormalised), EGM96, used where a seed prints none.
///
/// Source: Lemoine et al. 1998 (NASA/TP-1998-206861), `C̄20 = −4.841 653 717 36e−4`,
/// `J2 = −√5 C̄20`.
pub const J2_EGM96: f64 = 1.082_626_683_553e-3;
