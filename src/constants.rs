//! Physical constants used unless a case overrides them (MISSION.md; seed 002).

/// Earth's equatorial radius R⊕ in km (WGS-84; the value MISSION.md prescribes).
pub const R_EARTH_KM: f64 = 6378.137;
/// Earth's gravitational parameter μ⊕ in km³/s² (EGM-96 / WGS-84).
pub const MU_EARTH_KM3_S2: f64 = 398_600.441_8;
/// One day in s.
pub const DAY_S: f64 = 86_400.0;
/// Earth's mean orbital angular velocity Ω⊕ in deg/day (seed 002, after eq 8).
pub const OMEGA_SUN_DEG_DAY: f64 = 0.9856;
