//! Locally optimal sail steering in Earth orbit: the laws of seeds 000 and 003.
//!
//! A law answers one question: given the sunlight direction, the state and a primer
//! (the direction along which thrust raises the chosen element fastest), which sail
//! normal? The pieces, each in its own file:
//!
//! * [`cone`]: McInnes' cone angle (000 eq 18), scalar and 3-D;
//! * [`primers`]: primers of `a`, `e`, `i`, `r_p` from Gauss' equations (003 eqs 24–28);
//! * [`drag_aware`]: 000 §3's choice by the acceleration ratio `R` (eq 27) between the
//!   SRP-based law, the aerodynamic law (ψ_max, edge-on, eq 26) and the full dynamics;
//! * [`full_optimum`]: the exact maximiser of `λ·(a_SRP + a_aero)` over the sunlit
//!   hemisphere;
//! * [`point`]: 000's POINT table (pre-computed optima, inverse-distance weights eqs 29–31,
//!   clustering of local optima);
//! * [`blending`]: 003's AⁿD blended primer and its piecewise a/e alternation;
//! * [`sep`]: 003's solar-electric thrust and mass flow (eqs 18–20);
//! * [`sail_planar`]: the planar steered sail's signed cone angle and the optimal `α` of
//!   its Hamiltonian (seed 002 geometry; used by `shoot::steered`);
//! * [`names`]: the `[control]` names of a case (`attitude`, `primer`, `drag_regime`).

pub mod blending;
pub mod cone;
pub mod drag_aware;
pub mod full_optimum;
pub mod names;
pub mod point;
pub mod primers;
pub mod sail_planar;
pub mod sep;
pub(crate) mod v3;

use thiserror::Error;

/// A steering input that cannot produce a normal (a numerical, not a user, failure).
#[derive(Debug, Clone, Error, PartialEq)]
pub enum SteeringError {
    #[error("the primer is zero or not finite")]
    ZeroPrimer,
    #[error("the sunlight direction must be a unit vector (|s| = {norm})")]
    BadSunDirection { norm: f64 },
    #[error("the velocity relative to the atmosphere is zero or not finite")]
    ZeroVelocity,
    #[error("{what} = {value} is not finite")]
    NonFinite { what: &'static str, value: f64 },
    #[error("the orbit is degenerate for this primer: {what}")]
    Degenerate { what: &'static str },
    #[error("{what} = {value} lies outside the POINT table's range [{lo}, {hi}]")]
    OutsideTable {
        what: &'static str,
        value: f64,
        lo: f64,
        hi: f64,
    },
}
