//! Globally adaptive Gauss–Kronrod 7-15 quadrature (QUADPACK QAG strategy).
//!
//! Written here because no maintained Rust crate in our dependency set provides it; used
//! by [`crate::analytic`] for G(e0) of seed 002 eq. (35) and by the tests as an
//! independent check of closed forms.

use serde::Serialize;
use thiserror::Error;

/// Why a quadrature was refused or did not converge.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum QuadratureError {
    /// The limits are not finite or reversed (`a > b`).
    #[error("integration limits [{a}, {b}] are not finite with a <= b")]
    InvalidLimits {
        /// Lower limit.
        a: f64,
        /// Upper limit.
        b: f64,
    },
    /// A tolerance is not finite, negative, a relative one ≥ 1, or both are 0.
    #[error("quadrature tolerance {tol} is unusable (need abs >= 0, 0 <= rel < 1, not both 0)")]
    InvalidTolerance {
        /// The rejected tolerance.
        tol: f64,
    },
    /// Adaptive quadrature stopped before reaching the requested tolerance.
    #[error("adaptive Gauss-Kronrod quadrature on [{a}, {b}] did not converge: value {value}, error estimate {abs_error:e} > target {target:e} after {intervals} subintervals")]
    NotConverged {
        /// Lower limit.
        a: f64,
        /// Upper limit.
        b: f64,
        /// Best value reached.
        value: f64,
        /// Its error estimate.
        abs_error: f64,
        /// The error target `max(abs_tol, rel_tol·|value|)`.
        target: f64,
        /// Subintervals used.
        intervals: usize,
    },
    /// The integrand returned a non-finite value.
    #[error("integrand is not finite (value {value}) at x = {x}")]
    NonFiniteIntegrand {
        /// Abscissa.
        x: f64,
        /// The value returned there.
        value: f64,
    },
}

/// Result of an adaptive quadrature, with the work it took.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quadrature {
    /// The integral (sum of the 15-point Kronrod values over all subintervals).
    pub value: f64,
    /// Error estimate: sum over subintervals of `|K15 − G7|` (conservative for smooth
    /// integrands, where K15 is far more accurate than this difference suggests).
    pub abs_error: f64,
    /// Integrand evaluations.
    pub evals: usize,
    /// Subintervals in the final partition.
    pub intervals: usize,
}

/// Kronrod 15-point abscissae on `[-1, 1]` (non-negative half, descending to 0);
/// odd indices 1, 3, 5 and the centre 7 are the Gauss 7-point nodes.
/// Source: QUADPACK `qk15.f` (Piessens et al., 1983).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod 15-point weights matching [`XGK`]. Source: QUADPACK `qk15.f`.
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];
/// Gauss 7-point weights for the nodes `XGK[1], XGK[3], XGK[5], XGK[7]`.
/// Source: QUADPACK `qk15.f`.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// One 15-point Kronrod / 7-point Gauss pair on `[a, b]`: `(K15, |K15 − G7|)`.
fn gk15_panel<F: Fn(f64) -> f64>(f: &F, a: f64, b: f64) -> Result<(f64, f64), QuadratureError> {
    let centre = 0.5 * (a + b);
    let half = 0.5 * (b - a);
    let eval = |x: f64| -> Result<f64, QuadratureError> {
        let value = f(x);
        if value.is_finite() {
            Ok(value)
        } else {
            Err(QuadratureError::NonFiniteIntegrand { x, value })
        }
    };
    let fc = eval(centre)?;
    let mut kronrod = WGK[7] * fc;
    let mut gauss = WG[3] * fc;
    for (j, (&x, &w)) in XGK.iter().zip(WGK.iter()).take(7).enumerate() {
        let dx = half * x;
        let pair = eval(centre - dx)? + eval(centre + dx)?;
        kronrod += w * pair;
        if j % 2 == 1 {
            gauss += WG[j / 2] * pair;
        }
    }
    Ok((kronrod * half, ((kronrod - gauss) * half).abs()))
}

/// Integrate `f` over `[a, b]` by globally adaptive Gauss–Kronrod 7-15 quadrature.
///
/// The subinterval with the largest error estimate `|K15 − G7|` is bisected until the
/// summed estimate is at most `max(abs_tol, rel_tol·|value|)` (QUADPACK QAG strategy,
/// written here because no maintained Rust crate in our dependency set provides it).
/// The Kronrod rule is exact for polynomials of degree ≤ 22.
///
/// # Errors
/// [`QuadratureError::InvalidLimits`] for non-finite or reversed limits,
/// [`QuadratureError::InvalidTolerance`] if both tolerances are unusable,
/// [`QuadratureError::NonFiniteIntegrand`] if `f` returns NaN/∞,
/// [`QuadratureError::NotConverged`] after `max_intervals` subintervals.
///
/// # Example
/// ```
/// let q = smartdust::numerics::quadrature::integrate_gk15(|x: f64| x.sin(), 0.0, std::f64::consts::PI,
///                                            0.0, 1e-13, 200).unwrap();
/// assert!((q.value - 2.0).abs() < 1e-13);
/// ```
pub fn integrate_gk15<F: Fn(f64) -> f64>(
    f: F,
    a: f64,
    b: f64,
    abs_tol: f64,
    rel_tol: f64,
    max_intervals: usize,
) -> Result<Quadrature, QuadratureError> {
    if !(a.is_finite() && b.is_finite() && a <= b) {
        return Err(QuadratureError::InvalidLimits { a, b });
    }
    if !(abs_tol.is_finite() && abs_tol >= 0.0) {
        return Err(QuadratureError::InvalidTolerance { tol: abs_tol });
    }
    if !(rel_tol.is_finite() && (0.0..1.0).contains(&rel_tol)) || (abs_tol == 0.0 && rel_tol == 0.0)
    {
        return Err(QuadratureError::InvalidTolerance { tol: rel_tol });
    }
    if a == b {
        return Ok(Quadrature {
            value: 0.0,
            abs_error: 0.0,
            evals: 0,
            intervals: 0,
        });
    }
    // (a, b, value, error) per subinterval.
    let mut panels: Vec<(f64, f64, f64, f64)> = Vec::new();
    let (v, e) = gk15_panel(&f, a, b)?;
    panels.push((a, b, v, e));
    let mut evals = 15;
    let max_intervals = max_intervals.max(1);
    loop {
        let value: f64 = panels.iter().map(|p| p.2).sum();
        let abs_error: f64 = panels.iter().map(|p| p.3).sum();
        let target = abs_tol.max(rel_tol * value.abs());
        if abs_error <= target {
            return Ok(Quadrature {
                value,
                abs_error,
                evals,
                intervals: panels.len(),
            });
        }
        // Worst panel.
        let worst = panels
            .iter()
            .enumerate()
            .max_by(|x, y| x.1 .3.total_cmp(&y.1 .3))
            .map(|(i, _)| i)
            .unwrap_or(0);
        let (pa, pb, _, _) = panels[worst];
        let mid = 0.5 * (pa + pb);
        let too_narrow = !(pa < mid && mid < pb);
        if panels.len() >= max_intervals || too_narrow {
            return Err(QuadratureError::NotConverged {
                a,
                b,
                value,
                abs_error,
                target,
                intervals: panels.len(),
            });
        }
        let (vl, el) = gk15_panel(&f, pa, mid)?;
        let (vr, er) = gk15_panel(&f, mid, pb)?;
        evals += 30;
        panels[worst] = (pa, mid, vl, el);
        panels.push((mid, pb, vr, er));
    }
}
