//! General numerical tools with no knowledge of orbits or sails: scalar root finding
//! ([`roots`]: Newton, secant, Illinois), adaptive Gauss–Kronrod quadrature
//! ([`quadrature`]) and golden-section maximisation ([`golden`]).
//!
//! Used by [`crate::analytic`] (G(e0) quadrature, the fit-error scan, the fit's first
//! exceedance of 0.1), [`crate::design`] (the apogee radius where a* meets a target) and
//! [`crate::shoot`] (a* by the secant method).

pub mod golden;
pub mod quadrature;
pub mod roots;

/// `n_points` equally spaced values from `lo` to `hi` inclusive; the last value is `hi`
/// exactly. `n_points = 1` gives `lo`, `0` gives nothing.
///
/// # Example
/// ```
/// let v: Vec<f64> = smartdust::numerics::linspace(0.0, 1.0, 5).collect();
/// assert_eq!(v, [0.0, 0.25, 0.5, 0.75, 1.0]);
/// ```
pub fn linspace(lo: f64, hi: f64, n_points: usize) -> impl Iterator<Item = f64> {
    let last = n_points.saturating_sub(1).max(1);
    (0..n_points).map(move |i| {
        if i == last {
            hi
        } else {
            lo + (hi - lo) * (i as f64) / (last as f64)
        }
    })
}
