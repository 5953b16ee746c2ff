//! The electrochromic Sun-pointing smart dust (seed 002, eq 9).

/// Sun-pointing smart dust with an electrochromic control system (ECS).
///
/// Eq (9): `|a_p| = a_pmin [1 + τ (n − 1)]`, `τ ∈ {0, 1}` (ECS off / on), always along the
/// Sun→spacecraft line. Accelerations in whatever unit `a_pmin` is given in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spsd {
    /// `n = a_pmax / a_pmin ∈ [1, 2]`.
    pub n: f64,
    /// Acceleration with the ECS off.
    pub a_pmin: f64,
}

impl Spsd {
    /// Thrust magnitude for switching parameter `tau` (eq 9). `tau` may be fractional
    /// (smoothed control during continuation).
    #[inline]
    pub fn magnitude(&self, tau: f64) -> f64 {
        self.a_pmin * (1.0 + tau * (self.n - 1.0))
    }
}
