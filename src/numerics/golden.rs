//! Golden-section search for the maximum of a unimodal function, and a dense scan that
//! brackets a global maximum before refining it.

use super::linspace;

/// Golden-section maximisation of `g` on `[lo, hi]`, assumed unimodal there.
///
/// The bracket shrinks by the golden ratio `r = (√5 − 1)/2` per evaluation until its
/// width is at most `1e-13·(1 + max(|lo|, |hi|))` or 200 reductions were made (Kiefer
/// 1953; Press et al., *Numerical Recipes*, §10.2). The interior optimum is then compared
/// with the two ends, so a maximum on the boundary is returned as such.
///
/// Returns `(x, g(x))` of the best point found.
///
/// # Example
/// ```
/// use smartdust::numerics::golden::golden_max;
/// let (x, g) = golden_max(|x: f64| -(x - 0.3).powi(2), 0.0, 1.0);
/// assert!((x - 0.3).abs() < 1e-7 && g <= 0.0);
/// ```
pub fn golden_max<F: Fn(f64) -> f64>(g: F, mut lo: f64, mut hi: f64) -> (f64, f64) {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - r * (hi - lo);
    let mut x2 = lo + r * (hi - lo);
    let mut g1 = g(x1);
    let mut g2 = g(x2);
    for _ in 0..200 {
        if hi - lo <= 1e-13 * (1.0 + lo.abs().max(hi.abs())) {
            break;
        }
        if g1 < g2 {
            lo = x1;
            x1 = x2;
            g1 = g2;
            x2 = lo + r * (hi - lo);
            g2 = g(x2);
        } else {
            hi = x2;
            x2 = x1;
            g2 = g1;
            x1 = hi - r * (hi - lo);
            g1 = g(x1);
        }
    }
    // Compare the interior optimum with the interval ends (the maximum may sit on one).
    [(x1, g1), (x2, g2), (lo, g(lo)), (hi, g(hi))]
        .into_iter()
        .fold((x1, g1), |best, c| if c.1 > best.1 { c } else { best })
}

/// Dense scan plus refinement of `g` on `[lo, hi]`: the largest of `n_points` equally
/// spaced samples ([`linspace`]) is refined by [`golden_max`] on its two neighbouring grid
/// cells. Finds the global maximum when the grid resolves the function's peaks.
///
/// Returns `(x, g(x))`.
///
/// # Example
/// ```
/// use smartdust::numerics::golden::scan_max;
/// // Two peaks; the taller one at x = 2.5.
/// let g = |x: f64| (-(x - 0.5f64).powi(2) * 20.0).exp() + 2.0 * (-(x - 2.5f64).powi(2) * 20.0).exp();
/// let (x, v) = scan_max(g, 0.0, 3.0, 61);
/// assert!((x - 2.5).abs() < 1e-6 && (v - 2.0).abs() < 1e-9);
/// ```
pub fn scan_max<F: Fn(f64) -> f64>(g: F, lo: f64, hi: f64, n_points: usize) -> (f64, f64) {
    let grid: Vec<f64> = linspace(lo, hi, n_points).collect();
    if grid.is_empty() {
        return golden_max(&g, lo, hi);
    }
    let (i_best, _) =
        grid.iter()
            .map(|&x| g(x))
            .enumerate()
            .fold((0usize, f64::NEG_INFINITY), |best, (i, v)| {
                if v > best.1 {
                    (i, v)
                } else {
                    best
                }
            });
    let a = grid[i_best.saturating_sub(1)];
    let b = grid[(i_best + 1).min(grid.len() - 1)];
    golden_max(&g, a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_golden_max_of_sine_and_boundary_max() {
        let (x, g) = golden_max(f64::sin, 0.0, 3.0);
        assert!((x - std::f64::consts::FRAC_PI_2).abs() < 1e-7);
        assert!((g - 1.0).abs() < 1e-14);
        // Increasing function: the maximum is the right end.
        let (x, g) = golden_max(|x| x, -1.0, 2.0);
        assert_eq!((x, g), (2.0, 2.0));
    }
}
