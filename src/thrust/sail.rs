//! Sun-pointing solar sails on the smart-dust model (seed 002, end of Section 3.3, Fig. 14).
//!
//! Force model (McInnes, *Solar Sailing*, 1999, §2.3, at normal incidence): a flat surface
//! facing the Sun with specular reflectivity `ρ` and the rest of the light absorbed gets a
//! pressure `P (1 + ρ)` along the Sun line (absorbed photons give 1, reflected ones 2;
//! diffuse reflection and thermal re-emission neglected). The characteristic acceleration
//! `a_c` is that of the ideal sail (`ρ = 1` everywhere), so a surface of reflectivity `ρ`
//! gives `a_c (1 + ρ)/2`.
//!
//! - [`SunPointingSail`]: the whole sail at `ρ = 1`: constant `a_c`. It is the SPSD with
//!   `n = 1` (`τ` changes nothing); its `min_a_c` is the `max_a_pmin` of eq (22), `a*`.
//! - [`PanelSail`]: a fraction `f` of the sail covered by electrochromic panels switching
//!   between reflectivities `ρ_on` and `ρ_off` (Aliasi, Mengali & Quarta 2013, seed 002
//!   ref. [34]), the rest at `ρ_s`. Then
//!   `a_pmin = a_c [(1 − f)(1 + ρ_s) + f (1 + ρ_off)]/2`,
//!   `a_pmax = a_c [(1 − f)(1 + ρ_s) + f (1 + ρ_on)]/2`, `n = a_pmax / a_pmin`:
//!   the SPSD model with these two values.

use super::{Spsd, ThrustModel};
use crate::error::CaseError;

/// Ideal Sun-pointing sail: constant thrust `a_c` along the Sun line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SunPointingSail {
    pub a_c: f64,
}

/// Sun-pointing sail partly covered by electrochromic panels.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PanelSail {
    /// Characteristic acceleration of the ideal sail (all `ρ = 1`).
    pub a_c: f64,
    /// Panel area fraction `f ∈ (0, 1]`.
    pub panel_fraction: f64,
    /// Specular reflectivity of the uncovered sail film.
    pub rho_sail: f64,
    /// Panel reflectivity with the ECS on (reflective state).
    pub rho_panel_on: f64,
    /// Panel reflectivity with the ECS off (absorbing state).
    pub rho_panel_off: f64,
}

impl PanelSail {
    /// Checks the optical parameters, naming the field and the bound.
    pub fn validate(&self) -> Result<(), CaseError> {
        let unit = |field: &str, v: f64| {
            if v.is_finite() && (0.0..=1.0).contains(&v) {
                Ok(())
            } else {
                Err(CaseError::bounds(field, v, "in [0, 1]"))
            }
        };
        if !(self.panel_fraction.is_finite()
            && self.panel_fraction > 0.0
            && self.panel_fraction <= 1.0)
        {
            return Err(CaseError::bounds(
                "thrust.panel_fraction",
                self.panel_fraction,
                "in (0, 1]",
            ));
        }
        unit("thrust.rho_sail", self.rho_sail)?;
        unit("thrust.rho_panel_on", self.rho_panel_on)?;
        unit("thrust.rho_panel_off", self.rho_panel_off)?;
        if self.rho_panel_on < self.rho_panel_off {
            return Err(CaseError::bounds(
                "thrust.rho_panel_on",
                self.rho_panel_on,
                format!(">= thrust.rho_panel_off = {}", self.rho_panel_off),
            ));
        }
        Ok(())
    }

    /// `(1 − f)(1 + ρ_s) + f (1 + ρ)` / 2: thrust per unit `a_c` with the panels at `ρ`.
    fn factor(&self, rho: f64) -> f64 {
        0.5 * ((1.0 - self.panel_fraction) * (1.0 + self.rho_sail)
            + self.panel_fraction * (1.0 + rho))
    }

    /// Thrust per unit `a_c` with the ECS off.
    pub fn factor_off(&self) -> f64 {
        self.factor(self.rho_panel_off)
    }

    /// Thrust per unit `a_c` with the ECS on.
    pub fn factor_on(&self) -> f64 {
        self.factor(self.rho_panel_on)
    }

    /// `n = a_pmax / a_pmin`.
    pub fn n(&self) -> f64 {
        self.factor_on() / self.factor_off()
    }
}

impl ThrustModel for SunPointingSail {
    fn name(&self) -> &'static str {
        "sun_pointing_sail"
    }
    fn components(&self, nu: f64, omega: f64, t: f64, omega_sun: f64, _control: f64) -> (f64, f64) {
        self.bang_bang().components(nu, omega, t, omega_sun, 0.0)
    }
    fn bang_bang(&self) -> Spsd {
        Spsd {
            n: 1.0,
            a_pmin: self.a_c,
        }
    }
}

impl ThrustModel for PanelSail {
    fn name(&self) -> &'static str {
        "panel_sail"
    }
    fn components(&self, nu: f64, omega: f64, t: f64, omega_sun: f64, tau: f64) -> (f64, f64) {
        self.bang_bang().components(nu, omega, t, omega_sun, tau)
    }
    fn bang_bang(&self) -> Spsd {
        Spsd {
            n: self.n(),
            a_pmin: self.a_c * self.factor_off(),
        }
    }
}
