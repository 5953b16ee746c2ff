//! McInnes' locally optimal cone angle (000 eq 18 ≡ 001 eq 24a; 003 eq 30 with its
//! missing `cos α̃` restored), as a scalar law and as a 3-D sail normal.
//!
//! For an ideal flat sail `a = a_c cos²α n̂` and a primer `λ̂` at angle `α_λ` from the
//! sunlight direction `ŝ` (Sun → sail, never from the Sun-pointing vector: spec misprint 3),
//! `λ̂·a` is largest for `n̂` in the plane of `ŝ` and `λ̂`, on `λ̂`'s side, at the cone angle
//! `tan α* = (−3 cos α_λ + √(9 cos²α_λ + 8 sin²α_λ)) / (4 sin α_λ)`.

use super::v3::{any_perpendicular, dot, norm, reject, scale, unit, V3};
use super::SteeringError;

/// McInnes' cone angle `α* ∈ [0, π/2]` for a primer at `α_λ ∈ [0, π]` from the sunlight
/// direction (000 eq 18). Values outside `[0, π]` are read as the angle between two
/// directions (`|sin α_λ|` is used).
///
/// Evaluated without cancellation: for `cos α_λ ≥ 0` as `tan α* = 2 sin α_λ / (3 cos α_λ +
/// √(9 cos² + 8 sin²))` (the printed form multiplied through by its conjugate), otherwise
/// as printed, both through `atan2` so `α_λ = 0` gives 0 and `α_λ = π` gives `π/2`
/// (feathered: a primer pointing at the Sun cannot be served).
///
/// Facts (tested): `α*(π/2) = atan(1/√2)`, `α*(0) = 0`, `α* → π/2` as `α_λ → π`,
/// `α*/α_λ → 1/3` as `α_λ → 0`, `α*(π − x) = α*(x) + π/2 − x`.
///
/// This is the scalar law the planar steered sail (`thrust::steered`) applies to its
/// primer angle as well.
///
/// ```
/// use smartdust::steering::cone::cone_angle_from_primer_angle;
/// let a = cone_angle_from_primer_angle(std::f64::consts::FRAC_PI_2);
/// assert!((a - (1.0f64 / 2.0f64.sqrt()).atan()).abs() < 1e-15);
/// ```
pub fn cone_angle_from_primer_angle(alpha_lambda: f64) -> f64 {
    let (s, c) = alpha_lambda.sin_cos();
    cone_angle_from_sin_cos(s.abs(), c)
}

/// [`cone_angle_from_primer_angle`] from `sin α_λ ≥ 0` and `cos α_λ` (any common scale).
#[inline]
pub(crate) fn cone_angle_from_sin_cos(s: f64, c: f64) -> f64 {
    let d = (9.0 * c * c + 8.0 * s * s).sqrt();
    if c >= 0.0 {
        (2.0 * s).atan2(3.0 * c + d)
    } else {
        (d - 3.0 * c).atan2(4.0 * s)
    }
}

/// A sail normal chosen by McInnes' law, with the angles that produced it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConeNormal {
    /// Unit sail normal, `n̂·ŝ = cos α ≥ 0`.
    pub n_hat: [f64; 3],
    /// Primer angle `α_λ ∈ [0, π]` from the sunlight direction.
    pub alpha_lambda: f64,
    /// Cone angle `α* ∈ [0, π/2]`.
    pub alpha: f64,
}

/// The locally optimal normal for the unit sunlight direction `s_hat` (Sun → sail) and a
/// primer `lambda` (any length): `n̂ = cos α* ŝ + sin α* t̂`, `t̂` the unit part of `λ`
/// perpendicular to `ŝ` (000 eqs 18–19: the clock angle of `n̂` is the primer's).
///
/// With `λ̂ = −ŝ` (primer at the Sun) the law feathers the sail (`α* = π/2`, zero
/// thrust); any normal perpendicular to `ŝ` is then optimal and a deterministic one is
/// returned.
///
/// # Errors
/// [`SteeringError::ZeroPrimer`] for a zero or non-finite primer,
/// [`SteeringError::BadSunDirection`] when `s_hat` is not a unit vector.
///
/// ```
/// use smartdust::steering::cone::locally_optimal_normal;
/// // Primer perpendicular to the sunlight: α* = atan(1/√2), tilted towards the primer.
/// let n = locally_optimal_normal(&[1.0, 0.0, 0.0], &[0.0, 2.0, 0.0]).unwrap();
/// assert!((n.n_hat[1] / n.n_hat[0] - 0.5f64.sqrt()).abs() < 1e-15);
/// ```
pub fn locally_optimal_normal(s_hat: &V3, lambda: &V3) -> Result<ConeNormal, SteeringError> {
    let s_norm = norm(s_hat);
    if s_norm.is_nan() || (s_norm - 1.0).abs() >= 1e-9 {
        return Err(SteeringError::BadSunDirection { norm: s_norm });
    }
    let l_hat = unit(lambda).ok_or(SteeringError::ZeroPrimer)?;
    let cos_l = dot(&l_hat, s_hat);
    let perp = reject(&l_hat, s_hat);
    let sin_l = norm(&perp);
    let alpha_lambda = sin_l.atan2(cos_l);
    let alpha = cone_angle_from_sin_cos(sin_l, cos_l);
    let t_hat = if sin_l > 0.0 {
        scale(1.0 / sin_l, &perp)
    } else {
        any_perpendicular(s_hat)
    };
    let (sa, ca) = alpha.sin_cos();
    let n_hat = [
        ca * s_hat[0] + sa * t_hat[0],
        ca * s_hat[1] + sa * t_hat[1],
        ca * s_hat[2] + sa * t_hat[2],
    ];
    Ok(ConeNormal {
        n_hat,
        alpha_lambda,
        alpha,
    })
}
