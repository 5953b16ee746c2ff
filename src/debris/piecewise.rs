//! 003 §IV.C's piecewise control as an engine attitude: one locally optimal law at a
//! time, `a` first, alternating with `e` by the inner and outer tolerances of
//! [`crate::steering::blending::Piecewise`].
//!
//! The phase is a discrete state. It advances only where the law is evaluated, so this
//! law is flown with the engine's control hold (every mission does,
//! [`crate::engine::system::EngineSystem::control_hold_s`]): the law decides at each
//! hold refresh and the integrator never sees a phase change inside a step. The phase
//! sits behind a mutex because the engine shares laws as `Arc<dyn AttitudeLaw>`.
//!
//! Within a phase the primer is `±λ_k` towards the target (McInnes' normal for it, the
//! SEP along it, as in [`super::law`]); once both outer tolerances hold the sail is
//! feathered and the SEP is off.

use std::sync::Mutex;

use crate::force::attitude::AttitudeLaw;
use crate::force::Environment;
use crate::model::vec3::V3;
use crate::steering::blending::Piecewise;
use crate::steering::cone::locally_optimal_normal;
use crate::steering::names::Element;
use crate::steering::primers::{elements, gradient};
use crate::steering::sep::SepDirection;
use crate::steering::v3::{any_perpendicular, scale};

/// The piecewise a/e law.
#[derive(Debug)]
pub struct PiecewiseLaw {
    pub mu_km3_s2: f64,
    pub sep_direction: SepDirection,
    state: Mutex<Piecewise>,
}

impl PiecewiseLaw {
    pub fn new(controller: Piecewise, mu_km3_s2: f64, sep_direction: SepDirection) -> Self {
        PiecewiseLaw {
            mu_km3_s2,
            sep_direction,
            state: Mutex::new(controller),
        }
    }

    /// The controller's state now (phase and switch count).
    pub fn controller(&self) -> Piecewise {
        *self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Advances the phase at `(r, v)` and returns the primer towards the phase's target,
    /// `None` when both targets are met (or the state is unbound, or `e = 0` in the `e`
    /// phase, where its primer does not exist).
    pub fn primer(&self, r: &V3, v: &V3) -> Option<V3> {
        let (el, _) = elements(r, v, self.mu_km3_s2).ok()?;
        let mut st = self.state.lock().unwrap_or_else(|p| p.into_inner());
        let phase = st.update(el.a, el.e)?;
        let (value, target) = match phase {
            Element::SemiMajorAxis => (el.a, st.a_target_km),
            _ => (el.e, st.e_target),
        };
        drop(st);
        let g = gradient(phase, r, v, self.mu_km3_s2).ok()?;
        Some(if value > target { scale(-1.0, &g) } else { g })
    }
}

impl AttitudeLaw for PiecewiseLaw {
    fn name(&self) -> &'static str {
        "piecewise"
    }

    fn normal(&self, env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> V3 {
        self.steer(env, s_hat, r, v).0
    }

    fn counts(&self) -> Vec<(&'static str, u64)> {
        vec![("piecewise_switches", self.controller().switches as u64)]
    }

    fn steer(&self, _env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> (V3, Option<V3>) {
        let Some(l) = self.primer(r, v) else {
            return (any_perpendicular(s_hat), None);
        };
        match locally_optimal_normal(s_hat, &l) {
            Ok(c) => {
                let dir = match self.sep_direction {
                    SepDirection::Primer => crate::steering::v3::unit(&l),
                    SepDirection::SailNormal => Some(c.n_hat),
                };
                (c.n_hat, dir)
            }
            Err(_) => (any_perpendicular(s_hat), None),
        }
    }
}
