//! 003 Appendix A.2: Macdonald's (2005) Earth-escape blend, the check 003 flies its
//! blending machinery against.
//!
//! The blended primer is `λ̂_b = (W_a λ̂_a + W_rp λ̂_rp) / |W_a + W_rp|` (eq A.1, each
//! `λ̂_k` a unit vector), fed to McInnes' cone-angle law, with weights that depend on the
//! perigee radius only (eqs A.2–A.4):
//!
//! * `W_f = r_p / 10⁶ − 2.5`, `W_a = exp(W_f / 10)`, `W_rp = 2500 / exp(W_f)`.
//!
//! 003 does not print `r_p`'s unit. In metres the two weights are equal at
//! `1.1 W_f = ln 2500`, `r_p = 9 612.8 km`, the "about 10 000 km" of the text, and `W_rp`
//! dominates below 7 500 km and `W_a` above 15 000 km, as the text says; in km the
//! weights would never cross on any Earth orbit. So `r_p` is in metres here.
//!
//! At `e = 0` (the GEO start) the `r_p` primer does not exist; that call blends `a` alone
//! (at GEO `W_rp = 2500 e^{−39.7} ≈ 10⁻¹⁴` anyway). Escape (`C3 ≥ 0`) is the engine's
//! `escape` event.

use crate::force::attitude::AttitudeLaw;
use crate::force::Environment;
use crate::model::vec3::V3;
use crate::steering::cone::locally_optimal_normal;
use crate::steering::primers::MIN_ECCENTRICITY;
use crate::steering::v3::{any_perpendicular, axpy, cross, dot, norm, scale, unit};
use crate::steering::SteeringError;

/// Eqs A.2–A.4 at perigee radius `rp_km`: `(W_a, W_rp)`.
///
/// ```
/// use smartdust::debris::escape::macdonald_weights;
/// // Equal at 1.1 (r_p/1e6 m − 2.5) = ln 2500.
/// let rp_km = ((2500f64).ln() / 1.1 + 2.5) * 1e3;
/// let (wa, wrp) = macdonald_weights(rp_km);
/// assert!((wa - wrp).abs() < 1e-12 * wa);
/// ```
pub fn macdonald_weights(rp_km: f64) -> (f64, f64) {
    let wf = rp_km * 1e3 / 1e6 - 2.5;
    ((wf / 10.0).exp(), 2500.0 / wf.exp())
}

/// The escape law (an engine attitude).
#[derive(Debug, Clone, PartialEq)]
pub struct EscapeBlend {
    pub mu_km3_s2: f64,
}

impl EscapeBlend {
    /// The blended primer direction at `(r, v)` (unit) and the weights used.
    ///
    /// `λ̂_a = v̂` (the `a` law is along the velocity for any `e`); the `r_p` primer is
    /// taken from `r_p = p/(1 + e)`, `λ_rp = ((1 + e) λ_p − p λ_e)/(1 + e)²` with
    /// `λ_p = 2 (h × r)/μ`, which stays finite as the orbit opens towards escape (the
    /// form `(1 − e) λ_a − a λ_e` carries `a → ∞`).
    ///
    /// # Errors
    /// [`SteeringError::Degenerate`] for a rectilinear state or a non-finite blend.
    pub fn direction(&self, r: &V3, v: &V3) -> Result<(V3, f64, f64), SteeringError> {
        let mu = self.mu_km3_s2;
        let h = cross(r, v);
        let p = dot(&h, &h) / mu;
        let rn = norm(r);
        let v2 = dot(v, v);
        let rv = dot(r, v);
        let e_vec = scale(1.0 / mu, &axpy(&scale(v2 - mu / rn, r), -rv, v));
        let e = norm(&e_vec);
        if !(p > 0.0 && p.is_finite()) {
            return Err(SteeringError::Degenerate {
                what: "zero angular momentum",
            });
        }
        let rp = p / (1.0 + e);
        let (wa, wrp) = macdonald_weights(rp);
        let la = unit(v).ok_or(SteeringError::ZeroPrimer)?;
        let lrp = if e >= MIN_ECCENTRICITY {
            let eh = scale(1.0 / e, &e_vec);
            let mut le = scale(2.0 * dot(&eh, r), v);
            le = axpy(&le, -dot(&eh, v), r);
            le = axpy(&le, -rv, &eh);
            let le = scale(1.0 / mu, &le);
            let lp = scale(2.0 / mu, &cross(&h, r));
            unit(&axpy(&scale(1.0 + e, &lp), -p, &le))
        } else {
            None
        };
        let (b, wrp_used) = match lrp {
            Some(l) => (axpy(&scale(wa, &la), wrp, &l), wrp),
            None => (la, 0.0),
        };
        // Eq A.1 divides by |ΣW| (> 0): the direction is that of the sum.
        let d = unit(&b).filter(|d| d.iter().all(|x| x.is_finite())).ok_or(
            SteeringError::Degenerate {
                what: "the blend is not finite",
            },
        )?;
        Ok((d, wa, wrp_used))
    }
}

impl AttitudeLaw for EscapeBlend {
    fn name(&self) -> &'static str {
        "escape_blend"
    }

    /// An unbound state (after escape) or a cancelling blend feathers the sail.
    fn normal(&self, _env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> V3 {
        match self
            .direction(r, v)
            .and_then(|(d, _, _)| locally_optimal_normal(s_hat, &d))
        {
            Ok(c) => c.n_hat,
            Err(_) => any_perpendicular(s_hat),
        }
    }
}

/// Flies `case` (its `[sail]`, forces and shadow) with [`EscapeBlend`] until escape or
/// `days` (the case's `run.days` if `None`). The result's reason is `escape` when it
/// escaped.
///
/// # Errors
/// [`Error::Case`] for a bad `days`, [`Error::Ode`] when the integrator fails.
pub fn fly_escape(
    case: &crate::fly::FlyCase,
    days: Option<f64>,
    progress: &mut dyn FnMut(f64) -> bool,
) -> Result<crate::fly::Flown, crate::error::Error> {
    let days = days.unwrap_or(case.run.days);
    if !(days.is_finite() && days > 0.0 && days <= 36_525.0) {
        return Err(crate::error::CaseError::bounds("--days", days, "in (0, 36525]").into());
    }
    let mut leg = case.clone();
    leg.run.terminal.escape = true;
    let mut setup = crate::fly::build::build(&leg, days)?;
    setup.system.attitude =
        crate::force::attitude::Attitude::Law(std::sync::Arc::new(EscapeBlend {
            mu_km3_s2: case.constants.mu_km3_s2,
        }));
    // EscapeBlend keeps no counts: the report's law_counts stay empty.
    crate::fly::fly_setup(case, &mut setup, days, progress)
}
