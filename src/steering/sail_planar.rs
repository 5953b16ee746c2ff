//! The planar steered sail's control law (seed 002 geometry): McInnes' locally optimal
//! cone angle as a signed in-plane angle, applied to the primer `(∂H/∂a_r, ∂H/∂a_t)` of
//! the Hamiltonian, and the optimal cone angle of `H` itself ([`optimal_alpha`]), which
//! for the exact ν-form (thrust also in `dt/dν`) is polished by a safeguarded Newton
//! iteration. The sail's thrust components are in [`crate::thrust::steered`].
//!
//! References: C. R. McInnes, *Solar Sailing*, Springer 1999, §4.4; seed 000 eq (18);
//! seed 001 eq (24a).

use std::f64::consts::{FRAC_PI_2, PI};

use crate::model::Dynamics;
use crate::ocp::steered_generated::{exact, paper};
use crate::thrust::steered::sun_line_angle;

/// McInnes' locally optimal cone angle: the `α ∈ [−π/2, π/2]` that maximises
/// [`crate::thrust::steered::sail_work_fraction`] `cos²α cos(α̃ − α)` for a primer vector at signed angle
/// `α̃ ∈ (−π, π]` from the Sun→sail line `r̂⊙` (any real `α̃` is accepted; only its
/// sine and cosine are used).
///
/// Setting the derivative to zero gives `2 sin α̃ tan²α + 3 cos α̃ tan α − sin α̃ = 0`,
/// whose maximising root is (seed 000 eq 18, seed 001 eq 24a)
///
/// ```text
/// tan α = (−3 cos α̃ + √(9 cos²α̃ + 8 sin²α̃)) / (4 sin α̃)
///       = 2 sin α̃ / (3 cos α̃ + √(9 cos²α̃ + 8 sin²α̃)).
/// ```
///
/// The second form is used for `cos α̃ ≥ 0` and the first otherwise, so that neither
/// cancels; `α` has the sign of `α̃`, `|α| < |α̃|`, `α = 0` at `α̃ = 0`, and
/// `|α| → π/2` as `|α̃| → π`. Example values: `α̃ = π/2` gives `α = atan(1/√2) ≈ 35.26°`.
///
/// The attained maximum `max_α cos²α cos(α̃ − α)` is positive for `|α̃| < π` (some
/// attitude always does positive work on the primer), falls to zero as `|α̃| → π`, and
/// is `0` at `|α̃| = π`: a primer pointing exactly sunward cannot be served by any
/// attitude (every `|α| < π/2` does negative work), so the sail is feathered,
/// `α = ±π/2` with zero thrust; `α̃ = π` returns `+π/2` (and `α̃ = −π`, outside the
/// nominal range, `−π/2`).
///
/// ```
/// use smartdust::steering::sail_planar::locally_optimal_cone_angle;
/// let a = locally_optimal_cone_angle(std::f64::consts::FRAC_PI_2);
/// assert!((a.tan() - 0.5f64.sqrt()).abs() < 1e-15);
/// assert_eq!(locally_optimal_cone_angle(0.0), 0.0);
/// assert_eq!(locally_optimal_cone_angle(std::f64::consts::PI), std::f64::consts::FRAC_PI_2);
/// ```
pub fn locally_optimal_cone_angle(primer_angle_from_sun_line: f64) -> f64 {
    let (s, c) = primer_angle_from_sun_line.sin_cos();
    cone_angle_from_sin_cos(s, c)
}

/// [`locally_optimal_cone_angle`] from `sin α̃`, `cos α̃` (need not be normalised): the
/// unsigned law of [`crate::steering::cone`] with the sign of `α̃` (`s = ±0` gives `±0`
/// for `cos α̃ ≥ 0` and `±π/2`, feathered, otherwise).
fn cone_angle_from_sin_cos(s: f64, c: f64) -> f64 {
    super::cone::cone_angle_from_sin_cos(s.abs(), c).copysign(s)
}

/// Signed angle `α̃ ∈ (−π, π]` of a primer `p = (p_r, p_t)` from `r̂⊙` (eqs 6–8), or
/// `None` when `p = 0` (the thrust does not enter `H` to first order).
pub fn primer_angle_from_sun_line(
    nu: f64,
    x: &[f64; 4],
    primer: [f64; 2],
    omega_sun: f64,
) -> Option<f64> {
    let [pr, pt] = primer;
    if pr == 0.0 && pt == 0.0 {
        return None;
    }
    let (sp, cp) = sun_line_angle(nu, x[2], x[3], omega_sun).sin_cos();
    let cross = cp * pt - sp * pr;
    let dot = cp * pr + sp * pt;
    let angle = cross.atan2(dot);
    Some(if angle == -PI { PI } else { angle })
}

/// `H(α) = λ·f` for the steered sail at cone angle `alpha` (generated, eqs 16–17).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn hamiltonian(
    dynamics: Dynamics,
    nu: f64,
    x: &[f64; 4],
    lam: &[f64; 4],
    ac: f64,
    alpha: f64,
    mu: f64,
    om: f64,
) -> f64 {
    match dynamics {
        Dynamics::Paper => paper::hamiltonian(nu, x, lam, ac, alpha, mu, om),
        Dynamics::Exact => exact::hamiltonian(nu, x, lam, ac, alpha, mu, om),
    }
}

/// Primer vector `(∂H/∂a_r, ∂H/∂a_t)` at the thrust of cone angle `alpha`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn primer(
    dynamics: Dynamics,
    nu: f64,
    x: &[f64; 4],
    lam: &[f64; 4],
    ac: f64,
    alpha: f64,
    mu: f64,
    om: f64,
) -> [f64; 2] {
    match dynamics {
        Dynamics::Paper => paper::primer(nu, x, lam, ac, alpha, mu, om),
        Dynamics::Exact => exact::primer(nu, x, lam, ac, alpha, mu, om),
    }
}

/// The optimal cone angle and the work spent finding it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimalAlpha {
    /// Cone angle `α ∈ [−π/2, π/2]`, rad.
    pub alpha: f64,
    /// Newton iterations on `∂H/∂α = 0` (always 0 for `Dynamics::Paper`).
    pub newton_iterations: u32,
    /// False when Newton stopped at its iteration limit without meeting its step test
    /// (for `Paper`, where the law is explicit, always true).
    pub converged: bool,
}

/// Newton iterations allowed for `Dynamics::Exact` (the tests see at most 3).
const MAX_NEWTON: u32 = 20;
/// Newton steps at most this long (rad) where `∂²H/∂α² < 0` are taken without checking `H`.
const NEWTON_TRUSTED_STEP: f64 = 1e-6;
/// Newton stops after an accepted step at most this long (rad) where `∂²H/∂α² < 0`.
const NEWTON_DONE_STEP: f64 = 1e-10;

/// The cone angle that maximises `H(α)` (Pontryagin), `α ∈ [−π/2, π/2]`.
///
/// * `Dynamics::Paper`: `H` is linear in `(a_r, a_t)` (eqs 1–4, 17), so the maximiser is
///   McInnes' law [`locally_optimal_cone_angle`] applied to the primer direction. This is
///   exact, not an approximation.
/// * `Dynamics::Exact`: every rate carries `dt/dν = 1/(h/r² − ω̇)` with `ω̇` linear in the
///   thrust, so `H` is not linear in `(a_r, a_t)` and the primer depends on the thrust.
///   Start from the law with the small-thrust primer (`a_c = 0`), take one fixed-point
///   sweep (the law with the primer at that thrust), then polish with safeguarded Newton
///   iterations on `∂H/∂α = 0` using the generated `dh_dalpha` and `d2h_dalpha2` (the
///   fixed point of the law applied to the primer at the current thrust is exactly a
///   stationary point of `H`). Steps are clamped to `[−π/2, π/2]`; a non-concave point
///   (`∂²H/∂α² ≥ 0`) takes the fixed-point step instead of Newton's; a step longer than
///   `1e-6` rad is halved until it does not decrease `H` beyond the rounding of its
///   terms `|λ_k f_k|`. Newton stops after a concave step shorter than `1e-10` rad
///   (the error is then at rounding level) or after 20 iterations.
///
/// If the primer vanishes the thrust does not enter `H` to first order and `α = 0` is
/// returned for `Paper`. See [`optimal_alpha_counted`] for the iteration count.
///
/// ```
/// use smartdust::model::Dynamics;
/// use smartdust::steering::sail_planar::{hamiltonian, optimal_alpha};
/// let (nu, x, lam) = (1.0, [1.0, 0.35, 0.0, 0.5], [1.0, -2.0, 3.0, 0.5]);
/// let a = optimal_alpha(Dynamics::Exact, nu, &x, &lam, 2e-3, 1.0, 0.0113);
/// let h = |al| hamiltonian(Dynamics::Exact, nu, &x, &lam, 2e-3, al, 1.0, 0.0113);
/// assert!(h(a) >= h(a + 1e-4) && h(a) >= h(a - 1e-4));
/// ```
#[allow(clippy::too_many_arguments)]
pub fn optimal_alpha(
    dynamics: Dynamics,
    nu: f64,
    x: &[f64; 4],
    lam: &[f64; 4],
    ac: f64,
    mu: f64,
    om: f64,
) -> f64 {
    optimal_alpha_counted(dynamics, nu, x, lam, ac, mu, om).alpha
}

/// [`optimal_alpha`] with the number of Newton iterations it took.
#[allow(clippy::too_many_arguments)]
pub fn optimal_alpha_counted(
    dynamics: Dynamics,
    nu: f64,
    x: &[f64; 4],
    lam: &[f64; 4],
    ac: f64,
    mu: f64,
    om: f64,
) -> OptimalAlpha {
    // The law applied to the primer at the thrust of cone angle `al`.
    let law_at = |thrust: f64, al: f64| {
        let p = primer(dynamics, nu, x, lam, thrust, al, mu, om);
        primer_angle_from_sun_line(nu, x, p, om).map_or(0.0, locally_optimal_cone_angle)
    };
    match dynamics {
        Dynamics::Paper => OptimalAlpha {
            alpha: law_at(ac, 0.0),
            newton_iterations: 0,
            converged: true,
        },
        Dynamics::Exact => {
            let start = law_at(0.0, 0.0);
            let alpha = law_at(ac, start);
            newton_exact(nu, x, lam, ac, mu, om, alpha, law_at)
        }
    }
}

/// Safeguarded Newton on `∂H/∂α = 0` for `Dynamics::Exact` (see [`optimal_alpha`]).
#[allow(clippy::too_many_arguments)]
fn newton_exact(
    nu: f64,
    x: &[f64; 4],
    lam: &[f64; 4],
    ac: f64,
    mu: f64,
    om: f64,
    mut alpha: f64,
    law_at: impl Fn(f64, f64) -> f64,
) -> OptimalAlpha {
    let ham = |al: f64| exact::hamiltonian(nu, x, lam, ac, al, mu, om);
    // Rounding allowance for comparing H values: H = Σ λ_k f_k is evaluated to some tens
    // of ulps of its largest terms |λ_k f_k|, which may be much larger than |H|.
    let noise = |al: f64| {
        let f = exact::state_rhs(nu, x, ac, al, mu, om);
        64.0 * f64::EPSILON * (0..4).map(|k| (lam[k] * f[k]).abs()).sum::<f64>()
    };
    let mut h = ham(alpha);
    let mut iterations = 0;
    let mut converged = false;
    while iterations < MAX_NEWTON {
        iterations += 1;
        let g = exact::dh_dalpha(nu, x, lam, ac, alpha, mu, om);
        let curv = exact::d2h_dalpha2(nu, x, lam, ac, alpha, mu, om);
        let concave = curv < 0.0;
        let mut step = if concave {
            -g / curv
        } else {
            law_at(ac, alpha) - alpha
        };
        // A short Newton step where H is concave is taken as it is: there H changes by
        // less than its rounding and value comparisons would only stall the iteration.
        let trust = concave && step.abs() <= NEWTON_TRUSTED_STEP;
        let allowance = noise(alpha);
        let mut accepted = None;
        for _ in 0..40 {
            let trial = (alpha + step).clamp(-FRAC_PI_2, FRAC_PI_2);
            let h_trial = ham(trial);
            if trust || h_trial >= h - allowance {
                accepted = Some((trial, h_trial));
                break;
            }
            step *= 0.5;
        }
        let Some((trial, h_trial)) = accepted else {
            // No step raises H beyond its rounding: a maximum to rounding level.
            converged = true;
            break;
        };
        let moved = (trial - alpha).abs();
        alpha = trial;
        h = h_trial;
        // Quadratic convergence: after a step of 1e-10 the error is ~1e-20.
        if (concave && moved <= NEWTON_DONE_STEP) || moved == 0.0 {
            converged = true;
            break;
        }
    }
    OptimalAlpha {
        alpha,
        newton_iterations: iterations,
        converged,
    }
}
