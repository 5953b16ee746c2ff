//! 003's AⁿD blended law as an engine attitude: the sail normal from the blended primer
//! (eqs 29–35 through [`crate::steering::blending`]) and the SEP thrust along it (§IV.D).
//!
//! At every right-hand-side call, from the osculating state:
//! 1. for each blended element (`a`, `e` or `r_p`) its gradient `λ_k` ([`primers`]),
//!    its value and target; an element whose gradient does not exist (the `e` primer at
//!    `e < 1e-12`, a circular orbit) drops out of the blend for that call; the `r_p`
//!    primer there takes its `e → 0` limit along the apsides' mean, `λ_a` (on a circular
//!    orbit `ṙ_p = ȧ − a|ė|`, largest with no `e` growth, i.e. along `v̂`);
//! 2. the sail acceleration scale `a_SRP = ν_s a_c (AU/d)² m_ref/m` (what eq 12 gives at
//!    `α = 0`, in shadow 0) and the SEP's `T/m`;
//! 3. the AⁿD weights and blended direction `λ̂_b` ([`blend_hybrid`]);
//! 4. McInnes' normal for `λ̂_b` ([`locally_optimal_normal`]); the SEP thrust along `λ̂_b`
//!    (the derivation of §IV.D: `λ·a_SEP` is largest along `λ`) or, as printed
//!    (`γ = α*`, `ε = δ*`), along the sail normal ([`SepDirection`]).
//!
//! When every target is met, or every weight is zero, there is nothing to steer for: the
//! sail is feathered (edge-on, no SRP) and the SEP is off.
//!
//! The deficit's rates use the sail and SEP accelerations only; the law does not see
//! the gravity and third-body terms (they are not steerable, and 003 does not say whether
//! its deficit includes them).

use crate::force::attitude::AttitudeLaw;
use crate::force::sail::sunlight;
use crate::force::Environment;
use crate::model::vec3::V3;
use crate::steering::blending::{blend_read, Blend, BlendTerm, DeficitReading};
use crate::steering::cone::locally_optimal_normal;
use crate::steering::names::Element;
use crate::steering::primers::{elements, gradient};
use crate::steering::sep::SepDirection;
use crate::steering::v3::any_perpendicular;
use crate::steering::SteeringError;

/// One blended element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Goal {
    pub element: Element,
    /// Target value (km for `a` and `r_p`).
    pub target: f64,
    /// `M_W` (≥ 0).
    pub multiplier: f64,
    /// Drive the element one way only: once past its target it counts as met (deficit 0,
    /// its direction kept, weight `M_W·S_acc`) instead of being driven back. The outward
    /// leg's `a` goal is one-sided: 003's outward `a` overshoots by hundreds of km
    /// (Table 5) and a two-sided goal would chatter about its target.
    pub one_sided: bool,
    /// For a one-sided goal: the element started above its target (it is to be lowered).
    pub start_above: bool,
}

/// The AⁿD law for an ideal flat sail (and optionally an SEP engine).
#[derive(Debug, Clone, PartialEq)]
pub struct BlendedLaw {
    pub goals: Vec<Goal>,
    pub mu_km3_s2: f64,
    /// The sail's characteristic acceleration at 1 au and the engine's reference mass, km/s².
    pub a_c_km_s2: f64,
    /// Exponent `k` of `(AU/d)^k` (2 for 003).
    pub distance_exponent: i32,
    pub au_km: f64,
    pub parallel_rays: bool,
    pub sep_direction: SepDirection,
    /// How eq 35 is read ([`DeficitReading`]).
    pub reading: DeficitReading,
}

/// What the law decided at one state (for tests and diagnostics).
#[derive(Debug, Clone, PartialEq)]
pub struct Decision {
    pub blend: Blend,
    /// Unit sail normal.
    pub normal: V3,
    /// Cone angle `α*` of the normal from the sunlight direction, rad.
    pub cone_rad: f64,
    /// Unit SEP thrust direction, `None` when the law does not steer (targets met).
    pub thrust_dir: Option<V3>,
}

impl BlendedLaw {
    /// The decision at `(r, v)` with sunlight `s_hat` in environment `env`.
    ///
    /// # Errors
    /// [`SteeringError`] for an unbound state or a bad sunlight direction.
    pub fn decide(
        &self,
        env: &Environment,
        s_hat: &V3,
        r: &V3,
        v: &V3,
    ) -> Result<Decision, SteeringError> {
        let (el, _) = elements(r, v, self.mu_km3_s2)?;
        let mut terms = Vec::with_capacity(self.goals.len());
        for g in &self.goals {
            let raw = match g.element {
                Element::SemiMajorAxis => el.a,
                Element::Eccentricity => el.e,
                Element::PerigeeRadius => el.rp,
                Element::Inclination => el.i_rad,
            };
            // A one-sided goal never reverses: the value is held at the target once past it
            // (the side is the one the goal started on, which is the side of the start value
            // recorded in `start_above`).
            let value = match (g.one_sided, g.start_above) {
                (true, false) => raw.min(g.target),
                (true, true) => raw.max(g.target),
                _ => raw,
            };
            let grad = match gradient(g.element, r, v, self.mu_km3_s2) {
                Ok(l) => l,
                Err(SteeringError::Degenerate { .. }) if g.element == Element::PerigeeRadius => {
                    gradient(Element::SemiMajorAxis, r, v, self.mu_km3_s2)?
                }
                // No gradient at e = 0: the element drops out of this call's blend.
                Err(SteeringError::Degenerate { .. }) => [0.0; 3],
                Err(e) => return Err(e),
            };
            terms.push(BlendTerm {
                gradient: grad,
                value,
                target: g.target,
                multiplier: g.multiplier,
            });
        }
        let (_, d_km) = sunlight(env, r, self.parallel_rays);
        let dist = if self.distance_exponent == 0 {
            1.0
        } else {
            (self.au_km / d_km).powi(self.distance_exponent)
        };
        let a_srp = self.a_c_km_s2 * dist * env.mass_ratio * env.shadow_factor;
        let blend = blend_read(
            &terms,
            s_hat,
            a_srp,
            env.sep_accel_km_s2,
            &[0.0; 3],
            self.reading,
        )?;
        Ok(match blend.direction {
            Some(lb) => {
                let cone = locally_optimal_normal(s_hat, &lb)?;
                let thrust_dir = Some(match self.sep_direction {
                    SepDirection::Primer => lb,
                    SepDirection::SailNormal => cone.n_hat,
                });
                Decision {
                    blend,
                    normal: cone.n_hat,
                    cone_rad: cone.alpha,
                    thrust_dir,
                }
            }
            None => Decision {
                blend,
                normal: any_perpendicular(s_hat),
                cone_rad: std::f64::consts::FRAC_PI_2,
                thrust_dir: None,
            },
        })
    }
}

impl AttitudeLaw for BlendedLaw {
    fn name(&self) -> &'static str {
        "blended"
    }

    fn normal(&self, env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> V3 {
        self.steer(env, s_hat, r, v).0
    }

    /// A state the law cannot steer from (unbound) feathers the sail and stops the SEP.
    fn steer(&self, env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> (V3, Option<V3>) {
        match self.decide(env, s_hat, r, v) {
            Ok(d) => (d.normal, d.thrust_dir),
            Err(_) => (any_perpendicular(s_hat), None),
        }
    }
}
