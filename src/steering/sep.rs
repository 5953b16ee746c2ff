//! Seed 003's solar-electric propulsion (eqs 18–20): thrust, mass flow and mass.
//!
//! * `a_SEP = T/m` (eq 18), `ṁ = −T/(I_sp g₀)` (eq 19), `m(t) = m_sail + m_d 1_outward +
//!   ∫ṁ dt` (eq 20; its indicator is one on the outward leg, carrying the debris, as the
//!   text defines it, although the symbol prints `1_inward`).
//! * Direction: 003 §IV.D derives that maximising `λ·(a_SRP + a_SEP)` splits into the two
//!   terms and that the second is largest with the thrust **along the primer λ̂**; the same
//!   paragraph then writes `γ = α*`, `ε = δ*` (thrust along the sail normal). The two
//!   disagree whenever `α* ≠ α_λ`; we follow the derivation ([`SepDirection::Primer`]) and
//!   offer the printed choice as [`SepDirection::SailNormal`].

use crate::error::CaseError;

use super::v3::{scale, unit, V3};
use super::SteeringError;

/// Standard gravity `g₀`, m/s² (003 Table 2).
pub const G0_M_S2: f64 = 9.80665;

/// Where the SEP thrust points.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SepDirection {
    /// Along the primer (003's derivation): the locally optimal choice.
    Primer,
    /// Along the sail normal (003's printed `γ = α*`, `ε = δ*`).
    SailNormal,
}

/// A constant-thrust SEP engine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sep {
    pub thrust_n: f64,
    pub isp_s: f64,
    pub direction: SepDirection,
}

impl Sep {
    /// # Errors
    /// [`CaseError::OutOfBounds`] naming `sep.thrust_mn` (`≥ 0`) or `sep.isp_s` (`> 0`,
    /// required whenever the thrust is non-zero).
    pub fn new(
        thrust_mn: f64,
        isp_s: Option<f64>,
        direction: SepDirection,
    ) -> Result<Self, CaseError> {
        if !(thrust_mn.is_finite() && thrust_mn >= 0.0) {
            return Err(CaseError::bounds(
                "sep.thrust_mn",
                thrust_mn,
                ">= 0 and finite",
            ));
        }
        let isp_s = match isp_s {
            Some(v) if v.is_finite() && v > 0.0 => v,
            Some(v) => return Err(CaseError::bounds("sep.isp_s", v, "> 0 and finite")),
            None if thrust_mn > 0.0 => {
                return Err(CaseError::invalid(
                    "sep.isp_s",
                    format!("missing: a thrust of {thrust_mn} mN needs a specific impulse"),
                ))
            }
            None => f64::INFINITY,
        };
        Ok(Sep {
            thrust_n: thrust_mn * 1e-3,
            isp_s,
            direction,
        })
    }

    /// `ṁ = −T/(I_sp g₀)` in kg/s (eq 19).
    pub fn mass_flow_kg_s(&self) -> f64 {
        -self.thrust_n / (self.isp_s * G0_M_S2)
    }

    /// `a_SEP = T/m` (eq 18) in km/s² along the chosen direction.
    ///
    /// # Errors
    /// [`SteeringError::ZeroPrimer`] for a zero direction vector;
    /// [`SteeringError::NonFinite`] for a non-positive mass.
    pub fn acceleration_km_s2(
        &self,
        mass_kg: f64,
        primer: &V3,
        sail_normal: &V3,
    ) -> Result<V3, SteeringError> {
        if !(mass_kg.is_finite() && mass_kg > 0.0) {
            return Err(SteeringError::NonFinite {
                what: "mass_kg",
                value: mass_kg,
            });
        }
        let d = match self.direction {
            SepDirection::Primer => unit(primer),
            SepDirection::SailNormal => unit(sail_normal),
        }
        .ok_or(SteeringError::ZeroPrimer)?;
        Ok(scale(self.thrust_n / mass_kg * 1e-3, &d))
    }
}

/// Eq 20: the spacecraft mass on a leg, `m_sail + m_debris (outward leg) − propellant`.
pub fn mass_kg(m_sail_kg: f64, m_debris_kg: f64, outward: bool, propellant_used_kg: f64) -> f64 {
    m_sail_kg + if outward { m_debris_kg } else { 0.0 } - propellant_used_kg
}
