//! Sun and Moon as third bodies, in the form of 001 eqs (7)–(9) (Battin, *An Introduction
//! to the Mathematics and Methods of Astrodynamics*, §8.4), which equals the direct
//! difference `μ_b [(d − r)/|d − r|³ − d/d³]` but keeps its precision when `r ≪ d`.
//!
//! With `ρ = |r − d|`: `1/ρ³ − 1/d³ = Q = (2 r·d − r²)(d² + dρ + ρ²) / (d³ ρ³ (d + ρ))`
//! (eq 8, its first factor `r² + 2 r_⊕,sat·r_sat,n` written out so that nothing cancels),
//! and the acceleration is `−μ_b [Q (r − d) + r/d³]` (eq 9). 001 prints eqs (6) and (9) with
//! the opposite overall sign (a repulsive third body under its own `r_ij ≜ r_i − r_j`); the
//! sign here is the attractive one, and `analytic_third_body_*` tests it against the direct
//! difference.

use super::{Environment, ForceTerm};
use crate::model::vec3::{dot, norm, V3};

/// Which body the term pulls towards.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Body {
    Sun,
    Moon,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThirdBody {
    pub body: Body,
    pub mu_km3_s2: f64,
}

/// Eqs (7)–(9): perturbing acceleration (km/s²) at `r` of a body of parameter `mu` at
/// geocentric position `d`.
#[inline]
pub fn battin(mu: f64, r: &V3, d: &V3) -> V3 {
    let rd = [r[0] - d[0], r[1] - d[1], r[2] - d[2]];
    let rho = norm(&rd);
    let dn = norm(d);
    let d3 = dn * dn * dn;
    let q = (2.0 * dot(r, d) - dot(r, r)) * (dn * dn + dn * rho + rho * rho)
        / (d3 * rho * rho * rho * (dn + rho));
    [
        -mu * (q * rd[0] + r[0] / d3),
        -mu * (q * rd[1] + r[1] / d3),
        -mu * (q * rd[2] + r[2] / d3),
    ]
}

/// The direct difference `μ [(d − r)/|d − r|³ − d/d³]` (001 eq 6 with the attractive sign),
/// for tests.
pub fn direct(mu: f64, r: &V3, d: &V3) -> V3 {
    let dr = [d[0] - r[0], d[1] - r[1], d[2] - r[2]];
    let rho3 = norm(&dr).powi(3);
    let d3 = norm(d).powi(3);
    [
        mu * (dr[0] / rho3 - d[0] / d3),
        mu * (dr[1] / rho3 - d[1] / d3),
        mu * (dr[2] / rho3 - d[2] / d3),
    ]
}

impl ForceTerm for ThirdBody {
    fn name(&self) -> &'static str {
        match self.body {
            Body::Sun => "sun",
            Body::Moon => "moon",
        }
    }
    fn acceleration_km_s2(&self, env: &Environment, r: &V3, _v: &V3) -> V3 {
        let d = match self.body {
            Body::Sun => env.sun_km,
            Body::Moon => env.moon_km,
        };
        battin(self.mu_km3_s2, r, &d)
    }
}
