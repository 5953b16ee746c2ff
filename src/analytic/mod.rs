//! Analytic approximations of the admissible region (seed 002, Section 3, eqs. 28–45).
//!
//! With `a = a0`, `e = e0` and the apse line kept on the Sun–Earth line (`δ = ω`), the
//! Sun-pointing thrust has the components (28)–(29) and the perigee drifts as (30):
//!
//! ```text
//! dω/dν = a_pmin [1 + τ(n − 1)] (a0²/μ⊕) f(e0, ν)                                  (30)
//! f(e0, ν) = (2 − cos²ν + e0 cos ν)(1 − e0²)² / (e0 (1 + e0 cos ν)³)               (31)
//! F(e0) = ∫₀^{2π} f dν = (1 − e0²)² G(e0) / e0                                     (34)
//! G(e0) = ∫₀^{2π} (2 − cos²ν + e0 cos ν)/(1 + e0 cos ν)³ dν = 3π (1 − e0²)^(−3/2)  (35)
//! ```
//!
//! Matching the perigee rotation over one revolution to the Sun's motion, `2π Ω⊕ √(a0³/μ⊕)`
//! (37)–(38), gives the two ends of the admissible interval of `a_pmin`: (39) for `τ ≡ 0`
//! and (41) for `τ ≡ 1`. The scientific-phase time `Δt_sp` (43)–(45) is the time spent
//! beyond `r*` per revolution; Figs 11–13 trade it against (39) and (41).
//!
//! The closed form of G (derived symbolically in `tools/derive_g_closed_form.py`) makes
//! (39) collapse to `a_pmin^(max) = (2/3) Ω⊕ e0 √(μ⊕/a0) / √(1 − e0²)`. The paper's
//! curve fit (36) is kept for comparison; its true error is measured by
//! [`g_fit_error_scan`] (it exceeds the paper's "absolute error below 0.1" near e0 = 0.9).
//!
//! Everything here is a pure function: no files, no printing. Inputs a user can get wrong
//! are validated and rejected with an [`AnalyticError`] that carries the offending numbers.
//!
//! Units: distances in km, μ in km³/s², Ω⊕ in rad/s, accelerations returned in mm/s²,
//! times returned in days (86 400 s), angles in rad unless a name says `_deg`.
//!
//! The files: `g.rs` (f, F, G and the fit's measured error),
//! `requirements.rs` (eqs. 39 and 41 and the orbit helpers), `phase.rs` (Δt_sp, eqs.
//! 43–45) and `report.rs` (the Section 3 report behind `smartdust analytic`); everything is
//! re-exported here, so `smartdust::analytic::g_exact` is the one path.

use thiserror::Error;

use crate::numerics::quadrature::QuadratureError;
pub use crate::numerics::quadrature::{integrate_gk15, Quadrature};
use crate::numerics::roots::RootNotConverged;

/// Why an analytic evaluation was refused or did not converge.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AnalyticError {
    /// The eccentricity must lie in `[0, 1)` (closed orbit).
    #[error("e0 = {e0} is outside [0, 1)")]
    EccentricityOutOfRange {
        /// The rejected eccentricity.
        e0: f64,
    },
    /// A quantity that must be finite and strictly positive was not.
    #[error("{name} = {value} must be finite and > 0")]
    NotPositive {
        /// Parameter name, with its unit.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A quantity that must be finite and non-negative was not.
    #[error("{name} = {value} must be finite and >= 0")]
    Negative {
        /// Parameter name, with its unit.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The apogee radius is below the perigee radius.
    #[error("apogee radius r_a = {ra_km} km is below perigee radius r_p = {rp_km} km")]
    ApogeeBelowPerigee {
        /// Perigee radius, km.
        rp_km: f64,
        /// Apogee radius, km.
        ra_km: f64,
    },
    /// The thrust ratio `n = a_pmax/a_pmin` must lie in `[1, 2]` (seed 002, below eq. 9).
    #[error("n = {n} is outside [1, 2]")]
    ThrustRatioOutOfRange {
        /// The rejected ratio.
        n: f64,
    },
    /// A scan or table range is empty, reversed, not finite or has too few points.
    #[error("invalid range {name} = [{lo}, {hi}] with {n_points} points (need lo < hi, finite, n_points >= {min_points})")]
    InvalidRange {
        /// Range name, with its unit.
        name: &'static str,
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
        /// Requested number of points.
        n_points: usize,
        /// Minimum number of points accepted.
        min_points: usize,
    },
    /// A quadrature tolerance is not finite, negative, a relative one ≥ 1, or both are 0.
    #[error("quadrature tolerance {tol} is unusable (need abs >= 0, 0 <= rel < 1, not both 0)")]
    InvalidTolerance {
        /// The rejected tolerance.
        tol: f64,
    },
    /// A quadrature was refused or did not converge.
    #[error(transparent)]
    Quadrature(#[from] QuadratureError),
    /// A root search did not meet its residual tolerance.
    #[error(transparent)]
    RootNotConverged(#[from] RootNotConverged),
}

// ---------------------------------------------------------------------------------------
// Validation helpers
// ---------------------------------------------------------------------------------------

fn check_e0(e0: f64) -> Result<(), AnalyticError> {
    if e0.is_finite() && (0.0..1.0).contains(&e0) {
        Ok(())
    } else {
        Err(AnalyticError::EccentricityOutOfRange { e0 })
    }
}

fn check_positive(name: &'static str, value: f64) -> Result<(), AnalyticError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(AnalyticError::NotPositive { name, value })
    }
}

fn check_non_negative(name: &'static str, value: f64) -> Result<(), AnalyticError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(AnalyticError::Negative { name, value })
    }
}

fn check_n(n: f64) -> Result<(), AnalyticError> {
    if n.is_finite() && (1.0..=2.0).contains(&n) {
        Ok(())
    } else {
        Err(AnalyticError::ThrustRatioOutOfRange { n })
    }
}

fn check_range(
    name: &'static str,
    lo: f64,
    hi: f64,
    n_points: usize,
    min_points: usize,
) -> Result<(), AnalyticError> {
    if lo.is_finite() && hi.is_finite() && lo < hi && n_points >= min_points {
        Ok(())
    } else {
        Err(AnalyticError::InvalidRange {
            name,
            lo,
            hi,
            n_points,
            min_points,
        })
    }
}

/// Subinterval budget used by [`g_quadrature`] and the scientific-phase checks.
pub const QUADRATURE_MAX_INTERVALS: usize = 2000;

mod g;
mod phase;
mod report;
mod requirements;

pub use g::*;
pub use phase::*;
pub use report::*;
pub use requirements::*;
