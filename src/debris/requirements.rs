//! 003 §II: how far the debris must be raised.
//!
//! * Eq 1 (IADC re-orbit): `Δr_p = 235 km + 1000 C_r A_d/m_d km` (A/m in m²/kg).
//! * Eq 2 (Badhwar & Anz-Meador's mean GEO mass–area relation): `m̃_d = 37.97 Ã_d^1.86`
//!   (kg, m²), so `Ã_d = (m̃_d/37.97)^(1/1.86)`.
//!
//! For the 500 kg of the tuning case: `A_d = 4.00 m²`, `A/m = 0.0080 m²/kg`,
//! `Δr_p = 243.0 km` (Table 3 prints 243). The text's "0.006 m²/kg for m_d = 250 kg to
//! 0.02 m²/kg for m_d = 1000 kg" has the two ends swapped: eq 2 gives 0.0110 m²/kg at
//! 250 kg and 0.0058 m²/kg at 1000 kg (A/m falls with mass as `m^(1/1.86 − 1)`), which
//! is what Table 6's Δr_p of 241–246 km needs.

use crate::error::CaseError;

/// Eq 1's constant part, km.
pub const IADC_BASE_KM: f64 = 235.0;
/// Eq 2's coefficient (kg per m^1.86) and exponent.
pub const BADHWAR_COEFF: f64 = 37.97;
pub const BADHWAR_EXPONENT: f64 = 1.86;

/// Mean cross-sectional area (m²) of a GEO object of mass `m_kg` (eq 2 inverted).
///
/// ```
/// let a = smartdust::debris::requirements::badhwar_area_m2(500.0);
/// assert!((a - 4.00).abs() < 0.01);
/// ```
pub fn badhwar_area_m2(m_kg: f64) -> f64 {
    (m_kg / BADHWAR_COEFF).powf(1.0 / BADHWAR_EXPONENT)
}

/// Eq 1: the perigee rise (km) for reflectivity `c_r` and area-to-mass `am_m2_kg`.
pub fn delta_rp_km(c_r: f64, am_m2_kg: f64) -> f64 {
    IADC_BASE_KM + 1000.0 * c_r * am_m2_kg
}

/// Eq 1 with eq 2's area for a debris object of `m_kg`.
///
/// # Errors
/// [`CaseError::OutOfBounds`] naming `mission.debris_mass_kg` (`> 0`) or
/// `mission.debris_cr` (`≥ 0`).
pub fn delta_rp_badhwar_km(c_r: f64, m_kg: f64) -> Result<f64, CaseError> {
    if !(m_kg.is_finite() && m_kg > 0.0) {
        return Err(CaseError::bounds(
            "mission.debris_mass_kg",
            m_kg,
            "> 0 and finite",
        ));
    }
    if !(c_r.is_finite() && c_r >= 0.0) {
        return Err(CaseError::bounds(
            "mission.debris_cr",
            c_r,
            ">= 0 and finite",
        ));
    }
    Ok(delta_rp_km(c_r, badhwar_area_m2(m_kg) / m_kg))
}
