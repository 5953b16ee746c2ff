//! Primers: the gradient `λ = ∂k̇/∂a` of one element's rate with respect to the
//! perturbing acceleration, so that `dk/dt = λ·a` exactly (Gauss' equations in vector
//! form, equivalent to 003 eqs 24–28; spec "Primers").
//!
//! For a Cartesian state `(r, v)` about a body of parameter `μ` (frame-free: any inertial
//! frame, km and km/s or any consistent units):
//! * `a`: `λ_a = 2a² v / μ` (from the energy rate; exact for any `e`, along `v̂`);
//! * `e`: from `ė_vec = [2(v·a) r − (r·a) v − (r·v) a] / μ`, `λ_e = [2(ê·r) v − (ê·v) r −
//!   (r·v) ê] / μ` (equals 003 eq 25 in RTN);
//! * `r_p = a(1 − e)`: `λ_rp = (1 − e) λ_a − a λ_e`;
//! * `i`: `λ_i = (r cos u / h) ĥ` (its direction is `sign(cos u) ĥ`).
//!
//! Negate a primer to decrease the element. The `e` and `r_p` primers need `e > 0` and the
//! `i` primer a defined node (`i > 0`): at `e = 0` or `i = 0` the rate is not linear in
//! the acceleration (its gradient does not exist) and a [`SteeringError::Degenerate`] is
//! returned; callers pick the circular/equatorial limit they want.

use super::names::{Element, PrimerChoice};
use super::v3::{axpy, cross, dot, norm, scale, V3};
use super::SteeringError;

/// Eccentricities below this have no usable perigee direction.
pub const MIN_ECCENTRICITY: f64 = 1e-12;
/// `|ẑ × ĥ|` below this (inclination below ~1e-12 rad) has no usable node.
pub const MIN_NODE: f64 = 1e-12;

/// Osculating `a`, `e`, `i` and `r_p` of a bound state, the values the primers differentiate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elements {
    pub a: f64,
    pub e: f64,
    pub i_rad: f64,
    pub rp: f64,
}

/// [`Elements`] of `(r, v)`, with the eccentricity vector.
///
/// # Errors
/// [`SteeringError::Degenerate`] for an unbound or rectilinear state.
pub fn elements(r: &V3, v: &V3, mu: f64) -> Result<(Elements, V3), SteeringError> {
    let rn = norm(r);
    let v2 = dot(v, v);
    let energy = 0.5 * v2 - mu / rn;
    if energy >= 0.0 || !energy.is_finite() {
        return Err(SteeringError::Degenerate {
            what: "the orbit is not bound",
        });
    }
    let a = -mu / (2.0 * energy);
    let h = cross(r, v);
    let hn = norm(&h);
    if hn == 0.0 {
        return Err(SteeringError::Degenerate {
            what: "zero angular momentum",
        });
    }
    let rv = dot(r, v);
    let e_vec = scale(1.0 / mu, &axpy(&scale(v2 - mu / rn, r), -rv, v));
    let e = norm(&e_vec);
    let i_rad = (h[0].hypot(h[1])).atan2(h[2]);
    Ok((
        Elements {
            a,
            e,
            i_rad,
            rp: a * (1.0 - e),
        },
        e_vec,
    ))
}

/// The gradient `∂k̇/∂a` for the element of `choice`, negated for a decrease.
///
/// # Errors
/// [`SteeringError::Degenerate`] as described in the module docs.
///
/// ```
/// use smartdust::steering::primers::primer;
/// let (r, v) = ([7000.0, 0.0, 0.0], [0.0, 7.5, 0.1]);
/// let l = primer(&"a".parse().unwrap(), &r, &v, 398600.4415).unwrap();
/// assert!(l[0] == 0.0 && l[1] > 0.0);
/// ```
pub fn primer(choice: &PrimerChoice, r: &V3, v: &V3, mu: f64) -> Result<V3, SteeringError> {
    let g = gradient(choice.element, r, v, mu)?;
    Ok(if choice.decrease { scale(-1.0, &g) } else { g })
}

/// `∂k̇/∂a` for raising `element`.
///
/// # Errors
/// [`SteeringError::Degenerate`] as described in the module docs.
pub fn gradient(element: Element, r: &V3, v: &V3, mu: f64) -> Result<V3, SteeringError> {
    let (el, e_vec) = elements(r, v, mu)?;
    let lambda_a = || scale(2.0 * el.a * el.a / mu, v);
    let lambda_e = || -> Result<V3, SteeringError> {
        if el.e < MIN_ECCENTRICITY {
            return Err(SteeringError::Degenerate {
                what: "the e and r_p primers need e > 0",
            });
        }
        let eh = scale(1.0 / el.e, &e_vec);
        let mut l = scale(2.0 * dot(&eh, r), v);
        l = axpy(&l, -dot(&eh, v), r);
        l = axpy(&l, -dot(r, v), &eh);
        Ok(scale(1.0 / mu, &l))
    };
    match element {
        Element::SemiMajorAxis => Ok(lambda_a()),
        Element::Eccentricity => lambda_e(),
        Element::PerigeeRadius => {
            let le = lambda_e()?;
            Ok(axpy(&scale(1.0 - el.e, &lambda_a()), -el.a, &le))
        }
        Element::Inclination => {
            let h = cross(r, v);
            let hn = norm(&h);
            // Node direction ẑ × h; r cos u = r·N̂.
            let node = [-h[1], h[0], 0.0];
            let nn = norm(&node);
            if nn < MIN_NODE * hn {
                return Err(SteeringError::Degenerate {
                    what: "the i primer needs a defined ascending node (i > 0)",
                });
            }
            let r_cos_u = dot(r, &node) / nn;
            Ok(scale(r_cos_u / (hn * hn), &h))
        }
    }
}
