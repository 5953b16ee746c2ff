//! Thrust models: how much acceleration the spacecraft gets for a given control.
//!
//! Every model implements [`ThrustModel`]: radial/transverse components for a control
//! value, and — for the Sun-pointing models, which seed 002 shows are one model — the
//! equivalent bang-bang smart dust `(n, a_pmin)` that `solve`, `propagate` and `region`
//! work with.
//!
//! | case `model` | type | control |
//! | --- | --- | --- |
//! | `spsd` | [`Spsd`] | ECS state `τ ∈ {0, 1}` |
//! | `sun_pointing_sail` | [`SunPointingSail`] | none (`n = 1`) |
//! | `panel_sail` | [`PanelSail`] | panel state `τ ∈ {0, 1}` |
//! | `steered_sail` | [`SteeredSail`] | cone angle `α ∈ [−π/2, π/2]` |

pub mod sail;
pub mod spsd;
pub mod steered;

pub use sail::{PanelSail, SunPointingSail};
pub use spsd::Spsd;

/// A thrust model on the planar Sun–spacecraft geometry of seed 002 (eqs 6–11).
pub trait ThrustModel {
    /// The name used in case files.
    fn name(&self) -> &'static str;
    /// `(a_r, a_t)` at true anomaly `nu`, argument of perigee `omega`, time `t`, for the
    /// model's control value (`τ` or `α`).
    fn components(&self, nu: f64, omega: f64, t: f64, omega_sun: f64, control: f64) -> (f64, f64);
    /// The equivalent Sun-pointing bang-bang smart dust. For the steered sail this is its
    /// `α = 0` (Sun-pointing) limit.
    fn bang_bang(&self) -> Spsd;
}

impl ThrustModel for Spsd {
    fn name(&self) -> &'static str {
        "spsd"
    }
    fn components(&self, nu: f64, omega: f64, t: f64, omega_sun: f64, tau: f64) -> (f64, f64) {
        crate::model::sun_pointing_components(nu, omega, t, self.magnitude(tau), omega_sun)
    }
    fn bang_bang(&self) -> Spsd {
        *self
    }
}

/// The attitude-steered ideal flat sail `a = a_c cos²α n̂` ([`steered`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeredSail {
    pub a_c: f64,
}

impl ThrustModel for SteeredSail {
    fn name(&self) -> &'static str {
        "steered_sail"
    }
    fn components(&self, nu: f64, omega: f64, t: f64, omega_sun: f64, alpha: f64) -> (f64, f64) {
        steered::sail_components(nu, omega, t, self.a_c, alpha, omega_sun)
    }
    fn bang_bang(&self) -> Spsd {
        Spsd {
            n: 1.0,
            a_pmin: self.a_c,
        }
    }
}
