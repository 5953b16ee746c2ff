//! Seed 003's controllers for several elements: the accessibility-and-deficit (AⁿD)
//! blended primer of Macdonald & McInnes (003 eqs 32–35) and the piecewise a/e
//! alternation (003 §IV.C).
//!
//! # AⁿD (eqs 32–35, misprints fixed)
//! For each element `k` with primer gradient `λ_k` (`k̇ = λ_k·a`, [`super::primers`]),
//! current value `k` and target `k_target`:
//! * direction `d̂_k = sign(k_target − k) λ̂_k` (minus to decrease, 003 §IV.A);
//! * McInnes' normal `n̂_k` for `d̂_k` ([`super::cone`]: 003 eq 30 printed without its
//!   `cos α̃` would give −2.46° for 35.26°; eq 31's clock angle is the atan2 form and
//!   eq 34's third component is `sin α cos δ` — the 3-D construction makes both implicit);
//! * accessibility `S_acc,k = cos²α*_k` normalised by the largest (eq 33);
//! * deficit `S_def,k = t_end,k = (k_target − k)/k̇_k` with `k̇_k = λ_k·(a_srp cos²α*_k n̂_k
//!   + a_other)` (eq 35), normalised by the largest; an element whose rate cannot move it
//!   towards its target (`t_end ≤ 0` or not finite while `k ≠ k_target`) is maximally
//!   deficient (`S_def = 1`, the others then 0 unless equally stuck);
//! * `W_k = M_k (S_acc,k + S_def,k)` and `λ̂_b = Σ W_k d̂_k / |Σ W_k|` (eq 32; the
//!   directions are blended as unit vectors since the gradients carry different units).
//!
//! # The signed reading of eq 35 ([`DeficitReading::Signed`])
//! 003 never says "minus λ to decrease" inside the blend: its `λ_k` are Gauss' raising
//! gradients (eqs 24–28) and eq 32 divides by `|Σ W_k|`, which only matters if a weight
//! can be negative. Read literally: `d̂_k = λ̂_k` (raise), the rate of eq 35 under `k`'s own
//! optimal raising normal, `t_end,k = (k_target − k)/k̇_k` with its sign, normalised by the
//! largest `|t_end|` (so `S_def ∈ [−1, 1]`), `W_k = M_k (S_acc,k + S_def,k)` and
//! `λ̂_b ∝ Σ W_k λ̂_k`: an element past its target, or whose target is below it, gets a
//! negative deficit and is lowered once `|S_def,k| > S_acc,k`, raised otherwise. On 003's
//! outward leg from `e = 0` (target `e` 0) this raises `e` while `e` is small.
//!
//! # Piecewise (§IV.C)
//! Steer `a` until `|a − a_t| < T_inner(a)`, then `e` until `|e − e_t| < T_inner(e)`; then
//! back to `a` if `|a − a_t| ≥ T_outer(a)`; done when both are within their outer
//! tolerances (003: `T_outer = 1 km, 1e-4`, `T_inner = 0.1 km, 1e-5`).

use crate::error::CaseError;

use super::cone::locally_optimal_normal;
use super::names::Element;
use super::v3::{dot, scale, unit, V3};
use super::SteeringError;

/// How eq 35's deficit and the directions' signs are read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DeficitReading {
    /// Each direction points towards its target (`sign(k_target − k) λ̂_k`); an element
    /// that cannot move towards its target is maximally deficient; weights `≥ 0`.
    #[default]
    TowardsTarget,
    /// The literal reading (module docs): raising directions, signed deficits normalised
    /// by the largest `|t_end|`, weights of either sign.
    Signed,
}

impl DeficitReading {
    pub fn name(self) -> &'static str {
        match self {
            DeficitReading::TowardsTarget => "towards_target",
            DeficitReading::Signed => "signed",
        }
    }
}

/// One element's part in the blend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlendTerm {
    /// `∂k̇/∂a` for raising the element.
    pub gradient: V3,
    pub value: f64,
    pub target: f64,
    /// `M_W`, the weight multiplier (`≥ 0`; 003's tuned inward value for `a` is 0).
    pub multiplier: f64,
}

/// The blend's intermediate numbers, per term, and the blended direction.
#[derive(Debug, Clone, PartialEq)]
pub struct Blend {
    /// `λ̂_b` (unit), or `None` when every target is met or the weights cancel.
    pub direction: Option<V3>,
    pub accessibility: Vec<f64>,
    pub deficit: Vec<f64>,
    pub weights: Vec<f64>,
    /// `t_end,k` of eq 35 before normalisation (s, or the caller's time unit).
    pub time_to_target: Vec<f64>,
}

/// 003 eqs 32–35 for unit sunlight `s_hat`, SRP acceleration `a_srp` and the other
/// accelerations `a_other` (same units).
///
/// # Errors
/// [`SteeringError::BadSunDirection`]; [`SteeringError::NonFinite`] for a multiplier that
/// is negative or not finite.
///
/// ```
/// use smartdust::steering::blending::{blend, BlendTerm};
/// // One term: the blend is that term's direction.
/// let t = BlendTerm { gradient: [0.0, 2.0, 0.0], value: 1.0, target: 2.0, multiplier: 1.0 };
/// let b = blend(&[t], &[1.0, 0.0, 0.0], 1e-3, &[0.0; 3]).unwrap();
/// assert_eq!(b.direction, Some([0.0, 1.0, 0.0]));
/// ```
pub fn blend(
    terms: &[BlendTerm],
    s_hat: &V3,
    a_srp: f64,
    a_other: &V3,
) -> Result<Blend, SteeringError> {
    blend_hybrid(terms, s_hat, a_srp, 0.0, a_other)
}

/// [`blend`] for 003's hybrid sail + SEP (§IV.D): each term's rate in eq 35 adds the SEP
/// acceleration `a_sep` (magnitude, same units as `a_srp`) along that term's own direction
/// `d̂_k`, which is where the locally optimal SEP thrust for that term points. With
/// `a_sep = 0` this is [`blend`].
///
/// # Errors
/// As [`blend`]; [`SteeringError::NonFinite`] for a negative or non-finite `a_sep`.
pub fn blend_hybrid(
    terms: &[BlendTerm],
    s_hat: &V3,
    a_srp: f64,
    a_sep: f64,
    a_other: &V3,
) -> Result<Blend, SteeringError> {
    blend_read(
        terms,
        s_hat,
        a_srp,
        a_sep,
        a_other,
        DeficitReading::TowardsTarget,
    )
}

/// [`blend_hybrid`] with eq 35 read as `reading` says.
///
/// # Errors
/// As [`blend_hybrid`].
pub fn blend_read(
    terms: &[BlendTerm],
    s_hat: &V3,
    a_srp: f64,
    a_sep: f64,
    a_other: &V3,
    reading: DeficitReading,
) -> Result<Blend, SteeringError> {
    let signed = reading == DeficitReading::Signed;
    if !(a_sep.is_finite() && a_sep >= 0.0) {
        return Err(SteeringError::NonFinite {
            what: "a_sep",
            value: a_sep,
        });
    }
    let n = terms.len();
    let mut dirs = Vec::with_capacity(n);
    let mut acc = Vec::with_capacity(n);
    let mut t_end = Vec::with_capacity(n);
    for t in terms {
        if !(t.multiplier.is_finite() && t.multiplier >= 0.0) {
            return Err(SteeringError::NonFinite {
                what: "multiplier",
                value: t.multiplier,
            });
        }
        let gap = t.target - t.value;
        let sign = if gap < 0.0 && !signed { -1.0 } else { 1.0 };
        let d = unit(&scale(sign, &t.gradient));
        let Some(d) = d else {
            dirs.push(None);
            acc.push(0.0);
            t_end.push(if gap == 0.0 {
                0.0
            } else if signed {
                gap.signum() * f64::INFINITY
            } else {
                f64::INFINITY
            });
            continue;
        };
        let cone = locally_optimal_normal(s_hat, &d)?;
        let c2 = cone.alpha.cos().powi(2);
        let a_sail = scale(a_srp * c2, &cone.n_hat);
        let mut a_tot = [
            a_sail[0] + a_other[0],
            a_sail[1] + a_other[1],
            a_sail[2] + a_other[2],
        ];
        if a_sep > 0.0 {
            a_tot = super::v3::axpy(&a_tot, a_sep, &d);
        }
        let rate = dot(&t.gradient, &a_tot);
        let te = if gap == 0.0 {
            0.0
        } else if signed {
            // A rate of zero leaves the target out of reach on the side of the gap.
            let te = gap / rate;
            if te.is_finite() {
                te
            } else {
                gap.signum() * f64::INFINITY
            }
        } else {
            let te = gap / rate;
            if te > 0.0 && te.is_finite() {
                te
            } else {
                f64::INFINITY
            }
        };
        dirs.push(Some(d));
        acc.push(c2);
        t_end.push(te);
    }
    let normalise = |v: &[f64]| -> Vec<f64> {
        if v.iter().any(|x| x.is_infinite()) {
            return v
                .iter()
                .map(|x| if x.is_infinite() { 1.0 } else { 0.0 })
                .collect();
        }
        let m = v.iter().cloned().fold(0.0, f64::max);
        v.iter()
            .map(|x| if m > 0.0 { x / m } else { 0.0 })
            .collect()
    };
    // Signed: by the largest |t_end|, an infinite one being ±1 and the finite ones 0.
    let normalise_signed = |v: &[f64]| -> Vec<f64> {
        if v.iter().any(|x| x.is_infinite()) {
            return v
                .iter()
                .map(|x| if x.is_infinite() { x.signum() } else { 0.0 })
                .collect();
        }
        let m = v.iter().map(|x| x.abs()).fold(0.0, f64::max);
        v.iter()
            .map(|x| if m > 0.0 { x / m } else { 0.0 })
            .collect()
    };
    let accessibility = normalise(&acc);
    let deficit = if signed {
        normalise_signed(&t_end)
    } else {
        normalise(&t_end)
    };
    let weights: Vec<f64> = terms
        .iter()
        .zip(accessibility.iter().zip(&deficit))
        .map(|(t, (a, d))| t.multiplier * (a + d))
        .collect();
    let all_met = terms.iter().all(|t| t.target == t.value);
    let mut sum = [0.0; 3];
    let mut wsum = 0.0;
    for (d, w) in dirs.iter().zip(&weights) {
        if let Some(d) = d {
            for k in 0..3 {
                sum[k] += w * d[k];
            }
            wsum += w;
        }
    }
    // Eq 32 divides by |Σ W_k|, a positive scale; in the signed reading the weights may
    // cancel in sum while the directions do not, so only the sum's own length decides.
    let direction = if all_met || (wsum == 0.0 && !signed) {
        None
    } else if signed {
        unit(&sum)
    } else {
        unit(&scale(1.0 / wsum.abs(), &sum))
    };
    Ok(Blend {
        direction,
        accessibility,
        deficit,
        weights,
        time_to_target: t_end,
    })
}

/// Tolerances of the piecewise a/e alternation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiecewiseTolerances {
    pub inner_a_km: f64,
    pub outer_a_km: f64,
    pub inner_e: f64,
    pub outer_e: f64,
}

impl PiecewiseTolerances {
    /// 003 §V's analytical comparison case.
    pub const SEED003: PiecewiseTolerances = PiecewiseTolerances {
        inner_a_km: 0.1,
        outer_a_km: 1.0,
        inner_e: 1e-5,
        outer_e: 1e-4,
    };

    /// # Errors
    /// [`CaseError::OutOfBounds`] naming the `control.*` tolerance: each `> 0`, outer ≥ inner.
    pub fn validate(&self) -> Result<(), CaseError> {
        for (field, v) in [
            ("control.inner_a_km", self.inner_a_km),
            ("control.inner_e", self.inner_e),
        ] {
            super::names::check_tolerance(field, v, false)?;
        }
        for (field, v, inner) in [
            ("control.outer_a_km", self.outer_a_km, self.inner_a_km),
            ("control.outer_e", self.outer_e, self.inner_e),
        ] {
            if !(v.is_finite() && v >= inner) {
                return Err(CaseError::bounds(
                    field,
                    v,
                    format!(">= {inner} (the inner tolerance)"),
                ));
            }
        }
        Ok(())
    }
}

/// The piecewise controller's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piecewise {
    pub tolerances: PiecewiseTolerances,
    pub a_target_km: f64,
    pub e_target: f64,
    /// The element now steered, `None` once both targets are met.
    pub phase: Option<Element>,
    /// Phase changes so far.
    pub switches: usize,
}

impl Piecewise {
    /// Starts on `a` (003), or done at once when both targets are met at the start.
    ///
    /// # Errors
    /// [`PiecewiseTolerances::validate`].
    pub fn new(
        tolerances: PiecewiseTolerances,
        a_target_km: f64,
        e_target: f64,
        a_km: f64,
        e: f64,
    ) -> Result<Self, CaseError> {
        tolerances.validate()?;
        let mut p = Piecewise {
            tolerances,
            a_target_km,
            e_target,
            phase: Some(Element::SemiMajorAxis),
            switches: 0,
        };
        if p.met_outer(a_km, e) {
            p.phase = None;
        }
        Ok(p)
    }

    fn met_outer(&self, a_km: f64, e: f64) -> bool {
        (a_km - self.a_target_km).abs() < self.tolerances.outer_a_km
            && (e - self.e_target).abs() < self.tolerances.outer_e
    }

    /// Advance with the current `a`, `e`; returns the element to steer now.
    pub fn update(&mut self, a_km: f64, e: f64) -> Option<Element> {
        let tol = self.tolerances;
        let next = match self.phase {
            None => None,
            Some(Element::SemiMajorAxis) => {
                if (a_km - self.a_target_km).abs() < tol.inner_a_km {
                    if self.met_outer(a_km, e) {
                        None
                    } else {
                        Some(Element::Eccentricity)
                    }
                } else {
                    Some(Element::SemiMajorAxis)
                }
            }
            Some(_) => {
                if (e - self.e_target).abs() < tol.inner_e {
                    if self.met_outer(a_km, e) {
                        None
                    } else {
                        Some(Element::SemiMajorAxis)
                    }
                } else {
                    Some(Element::Eccentricity)
                }
            }
        };
        if next != self.phase {
            self.switches += 1;
            self.phase = next;
        }
        next
    }
}
