//! Force terms of the Earth-orbit engine, each a small object with one question: the
//! perturbing acceleration at an epoch and state (Orekit's `ForceModel`, nyx's
//! `AccelModel`).
//!
//! Central gravity `μ/r²` is not a term: the state forms carry it (the MEOE Keplerian rate,
//! the Cartesian `−μ r/r³`). Every other acceleration is a [`ForceTerm`], switched on per
//! case and summed by the engine:
//!
//! | term | type | source |
//! | --- | --- | --- |
//! | J2 (J3 optional) | [`gravity::Zonal`] | Vallado §8.7 |
//! | degree-2 field C20, C22, S22 | [`gravity::Degree2`] | 001 eqs 3–5 |
//! | Sun, Moon third body | [`third_body::ThirdBody`] | 001 eqs 6–9 (Battin) |
//! | ideal flat sail | [`sail::IdealSail`] | spec "Forces"; 000 eq 8; 001 eq 10 |
//! | Sun-pointing smart dust | [`sail::SpsdThrust`] | 002 eq 9 |
//! | free-molecular flat-plate drag | [`drag::Drag`] | 000 eqs 12–14 |
//!
//! The [`Environment`] is computed once per right-hand-side evaluation: Sun and Moon
//! positions, the shadow factor and the attitude's sail normal, so that the terms do not
//! each call the ephemerides.
//!
//! Shadow geometry and the event functions that locate eclipse entries and exits are in
//! [`shadow`]; the ephemerides the engine is handed are behind [`Ephemeris`].

pub mod attitude;
pub mod drag;
pub mod ephemeris;
pub mod gravity;
pub mod plate;
pub mod sail;
pub mod shadow;
pub mod third_body;

use crate::model::vec3::V3;

/// Geocentric Sun and Moon positions in the integration frame (EME2000), km, at `t_s`
/// seconds after the case epoch.
pub trait Ephemeris: Send + Sync {
    fn sun_km(&self, t_s: f64) -> V3;
    fn moon_km(&self, t_s: f64) -> V3;
    /// A short name for reports (`analytic`, `uniform_circular`, ...).
    fn name(&self) -> &'static str;
}

/// Everything the force terms share at one evaluation.
#[derive(Debug, Clone, Copy)]
pub struct Environment {
    /// Seconds since the case epoch (SI seconds, the integration's time variable).
    pub t_s: f64,
    /// Geocentric Sun position, km.
    pub sun_km: V3,
    /// Geocentric Moon position, km.
    pub moon_km: V3,
    /// Shadow factor `ν_s ∈ [0, 1]` (1 fully lit).
    pub shadow_factor: f64,
    /// Unit sail (plate) normal chosen by the attitude, inertial.
    pub normal: V3,
    /// Density set by the orbit-averaging driver (000 §2.2.2.1), kg/m³, if active.
    pub density_override_kg_m3: Option<f64>,
    /// `m_ref / m`: the sail's acceleration scale with a mass state (003 eqs 13–14, 20);
    /// exactly 1 without one.
    pub mass_ratio: f64,
    /// SEP acceleration magnitude `T/m` (003 eq 18), km/s²; 0 without an engine, with the
    /// propellant gone, or without a mass state.
    pub sep_accel_km_s2: f64,
    /// Unit SEP thrust direction (inertial) chosen by the attitude law, if it gives one.
    pub thrust_dir: Option<V3>,
}

/// One perturbing acceleration.
pub trait ForceTerm: Send + Sync + std::fmt::Debug {
    /// Name used in reports and CSV columns (`j2`, `sun`, `sail`, `drag`, ...).
    fn name(&self) -> &'static str;
    /// Acceleration in km/s² (inertial) at position `r_km` and velocity `v_km_s`.
    fn acceleration_km_s2(&self, env: &Environment, r_km: &V3, v_km_s: &V3) -> V3;
}
