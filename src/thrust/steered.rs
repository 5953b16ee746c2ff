//! The attitude-steered ideal solar sail (GeoSail): thrust components and the locally
//! optimal cone-angle law.
//!
//! The steering law (McInnes' locally optimal cone angle applied to the primer of the
//! Hamiltonian, [`optimal_alpha`]) lives in [`crate::steering::sail_planar`] and is
//! re-exported here.
//!
//! An ideal flat sail of characteristic acceleration `a_c` whose normal `n̂` lies in the
//! orbit plane at cone angle `α ∈ [−π/2, π/2]` from the Sun→sail unit vector `r̂⊙`
//! (seed 002, eqs 6–8: `r̂⊙ = cos φ î_r + sin φ î_t`, `φ = π − ν + δ − ω`, `δ = Ω⊕ t`)
//! feels `a = a_c cos²α n̂`, `n̂ = cos(φ + α) î_r + sin(φ + α) î_t`, i.e.
//!
//! ```text
//! a_r = a_c cos²α cos(φ + α),   a_t = a_c cos²α sin(φ + α).
//! ```
//!
//! `α = 0` is the Sun-pointing sail of eqs (10)–(11) with `A = a_c`. Angles are positive
//! from `î_r` towards `î_t`. The Hamiltonian `H = λ·f` and its derivatives are generated
//! by `tools/derive_steered.py` into [`crate::ocp::steered_generated`].
//!
//! References: C. R. McInnes, *Solar Sailing*, Springer 1999, §4.4 (locally optimal
//! steering); seed 000 eq (18); seed 001 eq (24a).

use std::f64::consts::PI;

use num_dual::DualNum;

pub use crate::steering::sail_planar::{
    hamiltonian, locally_optimal_cone_angle, optimal_alpha, optimal_alpha_counted, primer,
    primer_angle_from_sun_line, OptimalAlpha,
};

/// Angle `φ = π − ν + Ω⊕ t − ω` of the Sun→sail unit vector `r̂⊙` from `î_r` (eqs 7–8), rad.
#[inline]
pub fn sun_line_angle(nu: f64, omega: f64, t: f64, omega_sun: f64) -> f64 {
    PI - nu + omega_sun * t - omega
}

/// Radial and transverse thrust `(a_r, a_t)` of the ideal sail at cone angle `alpha`:
/// `a_c cos²α (cos(φ + α), sin(φ + α))` with `φ` of [`sun_line_angle`].
///
/// Generic over [`num_dual::DualNum`] like [`crate::model::rates_rt`], so that
/// `rates_rt(d, ν, x, a_r, a_t, μ)` can be differentiated automatically.
///
/// ```
/// use smartdust::thrust::steered::sail_components;
/// let (ar, at) = sail_components(0.3, 0.1, 2.0, 1e-3, 0.0, 0.0113);
/// let theta: f64 = 0.3 + 0.1 - 0.0113 * 2.0;
/// assert!((ar + 1e-3 * theta.cos()).abs() < 1e-18 && (at - 1e-3 * theta.sin()).abs() < 1e-18);
/// ```
#[inline]
pub fn sail_components<D: DualNum<f64> + Copy>(
    nu: f64,
    omega: D,
    t: D,
    ac: D,
    alpha: D,
    omega_sun: f64,
) -> (D, D) {
    let psi = t * omega_sun - omega + alpha + (PI - nu);
    let k = alpha.cos().powi(2) * ac;
    (k * psi.cos(), k * psi.sin())
}

/// Work fraction `cos²α cos(α̃ − α)`: the primer-vector component of the sail thrust,
/// `p·a / (|p| a_c)`, for a primer at angle `α̃` from `r̂⊙` and cone angle `α`.
#[inline]
pub fn sail_work_fraction(primer_angle_from_sun_line: f64, alpha: f64) -> f64 {
    alpha.cos().powi(2) * (primer_angle_from_sun_line - alpha).cos()
}
