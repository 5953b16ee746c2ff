//! Solar radiation pressure on an ideal flat sail, and seed 002's Sun-pointing smart dust.

use super::{Environment, ForceTerm};
use crate::model::vec3::{dot, norm, scale, sub, unit, V3};

/// Sunlight direction `ŝ` (Sun → spacecraft, unit) and Sun–spacecraft distance (km).
/// With `parallel_rays` the parallax is neglected, `ŝ = −r̂⊙` and the distance is `|r⊙|`
/// (seed 002 neglects the spacecraft–Earth distance against 1 au).
#[inline]
pub fn sunlight(env: &Environment, r: &V3, parallel_rays: bool) -> (V3, f64) {
    if parallel_rays {
        let d = norm(&env.sun_km);
        (scale(-1.0 / d, &env.sun_km), d)
    } else {
        let s = sub(r, &env.sun_km);
        let d = norm(&s);
        (scale(1.0 / d, &s), d)
    }
}

/// Ideal flat sail, spec "Forces": `a = ν_s a_c (AU/r⊙)^k cos²α n̂`, `cos α = n̂·ŝ`.
/// A normal with `n̂·ŝ < 0` is the sail's other face: the force is along `−n̂` then, always
/// away from the Sun. `k = 2` (001, 003) or `k = 0` (000 prints no distance scaling).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealSail {
    /// Characteristic acceleration `a_c = 2 P⊙ A/m` at 1 au, km/s².
    pub a_c_km_s2: f64,
    /// Exponent `k` of `(AU/r⊙)^k`.
    pub distance_exponent: i32,
    pub au_km: f64,
    pub parallel_rays: bool,
}

impl IdealSail {
    /// `a_c (AU/d)^k cos²α n̂`, unshadowed, for normal `n` and sunlight `s_hat`.
    #[inline]
    pub fn unshadowed(&self, n: &V3, s_hat: &V3, d_km: f64) -> V3 {
        let c = dot(n, s_hat);
        let scale_d = if self.distance_exponent == 0 {
            1.0
        } else {
            (self.au_km / d_km).powi(self.distance_exponent)
        };
        // cos²α along the face away from the Sun: c·|c|·n̂ = cos²α · sign(c) n̂.
        scale(self.a_c_km_s2 * scale_d * c * c.abs(), n)
    }
}

impl ForceTerm for IdealSail {
    fn name(&self) -> &'static str {
        "sail"
    }
    fn acceleration_km_s2(&self, env: &Environment, r: &V3, _v: &V3) -> V3 {
        if env.shadow_factor == 0.0 {
            return [0.0; 3];
        }
        let (s_hat, d) = sunlight(env, r, self.parallel_rays);
        // `mass_ratio` is exactly 1 without a mass state: the product is bit-identical.
        scale(
            env.shadow_factor * env.mass_ratio,
            &self.unshadowed(&unit(&env.normal), &s_hat, d),
        )
    }
}

/// Sun-pointing smart dust, 002 eq (9): thrust along Sun → spacecraft of magnitude
/// `a_pmin [1 + τ (n − 1)]` (fixed ECS state here), scaled by `(AU/r⊙)²` when asked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpsdThrust {
    /// Thrust magnitude at 1 au for the ECS state flown, km/s².
    pub a_km_s2: f64,
    pub distance_scaling: bool,
    pub au_km: f64,
    pub parallel_rays: bool,
}

impl ForceTerm for SpsdThrust {
    fn name(&self) -> &'static str {
        "spsd"
    }
    fn acceleration_km_s2(&self, env: &Environment, r: &V3, _v: &V3) -> V3 {
        let (s_hat, d) = sunlight(env, r, self.parallel_rays);
        let k = if self.distance_scaling {
            (self.au_km / d).powi(2)
        } else {
            1.0
        };
        scale(env.shadow_factor * self.a_km_s2 * k, &s_hat)
    }
}
