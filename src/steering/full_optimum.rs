//! The exact locally optimal normal of the full dynamics (000 §3.3): maximise
//! `J(n̂) = λ̂·(a_SRP(n̂) + a_aero(n̂))` over the sunlit hemisphere `n̂·ŝ ≥ 0`.
//!
//! # Method: circles about v̂, outer search on the slope of the circle maximum
//!
//! With `x = n̂·ŝ`, `y = n̂·v̂`, `z = n̂·λ̂` and `l_v = v̂·λ̂`, the flat-plate forces
//! ([`crate::force::plate`]) give
//! `J = A x² z + q [−C_D(|y|) l_v − 2(σ_N V_R + B|y|) y (z − y l_v)]`
//! `= A x² z − 2q [σ_T l_v |y| + (σ_N V_R + B|y|) y z]`,
//! `A` the SRP acceleration, `q = ½ρv²A/m`, `B = 2 − σ_N − σ_T`: a cubic in `n̂` on each
//! side of the edge-on kink `y = 0`.
//!
//! *Inner problem.* On each circle of constant flow incidence `y = cos ζ` the aerodynamic
//! part is linear in `z`, so `J = z (A x² + K(y)) + c₀(y)`, a trigonometric polynomial of
//! degree 3 in the angle `φ` around `v̂` (at most three maxima). It is sampled at 24
//! angles of the sunlit arc by rotation (one series `sin/cos` per circle, no libm call
//! per sample), every `+ → −` sign change of `∂J/∂φ` is polished by Newton safeguarded
//! with bisection (stopping when a step is below 1e-10 rad: the error is then at rounding
//! level), and the arc ends (the hemisphere's edge `x = 0`) are candidates too.
//!
//! *Outer problem.* The circle maximum `g(ζ)` is sampled on the circles that meet the
//! hemisphere (`|ζ − ζ_s| ≤ π/2`, `ζ_s` the angle between `v̂` and `ŝ`) on a grid of at
//! most 5° whose middle point is the kink `ζ = π/2` (where 000's edge-on optimum sits).
//! At each discrete local maximum, the slope `g'(ζ)` from the envelope theorem
//! (`∂J/∂ζ` at the maximiser, plus `∂J/∂φ · dφ_b/dζ` when the maximiser rides the
//! hemisphere's edge; the min/max of `∂J/∂ζ` over a flat circle such as the edge-on circle
//! of `λ̂ = ±v̂`) decides, per neighbouring interval, whether a maximum lies inside, and
//! its root is found by Illinois on the sign-changing bracket to 1e-12 rad. Only where a
//! slope is undefined (the pole `n̂ = ±v̂`, a circle touching the edge) or the slopes do
//! not confirm a bracket does Brent's search on the values decide (counted as
//! `fallbacks`). All local maxima found are kept, so multiple optima (000 Fig. 6's
//! self-intersecting envelope) are seen rather than averaged.
//!
//! *Cost.* The previous version polished each circle by Newton to an absolute 1e-14 rad
//! (rarely met: ~25 iterations and a libm `sin_cos` each) and the outer ζ by Brent on the
//! values (~80 circle solves per maximum); profiled, 97 % of the time was those circle
//! solves and `sin_cos`. Now a call costs ~41 circle solves (37 grid circles plus the
//! slope root) at ~4 Newton steps per bracket: `cargo bench --bench steering` times both.
//!
//! `J` is invariant under scaling `A` and `q` together, so only `R = A/(q C_D(0))`
//! (000 eq 27) shapes the problem.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::force::plate::FreeMolecular;
use crate::numerics::roots::{illinois_from, RootTolerance};

use super::v3::{any_perpendicular, cross, dot, norm, reject, scale, unit, V3};
use super::SteeringError;

const N_PHI: usize = 24;
const N_ZETA: usize = 36; // ≤ 5° steps; ζ = π/2 is grid point 18.
const ZETA_TOL: f64 = 1e-12;

/// Where on its circle `n̂·v̂ = cos ζ` the circle's maximum lies.
#[derive(Debug, Clone, Copy, PartialEq)]
enum ArcPoint {
    /// A stationary point of `J` along the circle.
    Interior,
    /// The arc end `φ = −acos c` on the hemisphere's edge `n̂·ŝ = 0`.
    Lo,
    /// The arc end `φ = +acos c`.
    Hi,
    /// A circle of one point (the pole `n̂ = ±v̂`, or a circle touching the edge).
    Fixed,
    /// `J` is constant on the arc (e.g. the edge-on circle when `λ̂ = ±v̂`): every point
    /// maximises, so `g` has one-sided slopes `min`/`max` of `∂J/∂ζ` over the arc.
    Flat,
}

/// The maximum of `J` on one circle: `g(ζ)` and its maximiser `φ`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CircleMax {
    value: f64,
    phi: f64,
    at: ArcPoint,
    /// The feasible arc `[lo, hi]` of the circle.
    lo: f64,
    hi: f64,
}

/// One locally optimal normal and its objective `λ̂·a`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalOptimum {
    pub n_hat: V3,
    /// `λ̂·(a_SRP + a_aero)` at `n̂`, in the units of `a_srp` and `q`.
    pub value: f64,
}

/// The best normal, how many distinct local maxima were polished, and the work done.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullOptimum {
    pub best: LocalOptimum,
    pub local_maxima: usize,
    /// Evaluations of the inner (circle) problem.
    pub inner_solves: usize,
    /// Outer polishes that fell back from the slope root (Illinois on `g'`) to Brent's
    /// search on the values (undefined slope at a pole or touching circle, or a bracket
    /// the slopes did not confirm).
    pub fallbacks: usize,
}

/// The problem of one right-hand-side call.
#[derive(Debug, Clone, Copy)]
pub struct FullProblem {
    s_hat: V3,
    v_hat: V3,
    l_hat: V3,
    /// SRP acceleration (shadow and distance scaling applied).
    a_srp: f64,
    /// `½ ρ v² A/m`.
    q: f64,
    coeffs: FreeMolecular,
    // Derived geometry of the circles about v̂.
    e1: V3,
    e2: V3,
    s_v: f64,
    s1: f64,
    l_v: f64,
    l1: f64,
    l2: f64,
    /// Tolerance of the slope root `g'(ζ) = 0`.
    root_tol: RootTolerance,
    /// `a_srp + q C_D(0)`, the largest acceleration.
    scale_j: f64,
}

impl FullProblem {
    /// `s_hat` (Sun → sail) and `v_hat` (velocity relative to the atmosphere) unit vectors,
    /// `lambda` any non-zero primer, `a_srp ≥ 0` and `q ≥ 0` in one unit.
    ///
    /// # Errors
    /// [`SteeringError::ZeroPrimer`], [`SteeringError::ZeroVelocity`],
    /// [`SteeringError::BadSunDirection`], [`SteeringError::NonFinite`].
    pub fn new(
        s_hat: &V3,
        v_hat: &V3,
        lambda: &V3,
        a_srp: f64,
        q: f64,
        coeffs: FreeMolecular,
    ) -> Result<Self, SteeringError> {
        let sn = norm(s_hat);
        if sn.is_nan() || (sn - 1.0).abs() > 1e-9 {
            return Err(SteeringError::BadSunDirection { norm: sn });
        }
        let vn = norm(v_hat);
        if vn.is_nan() || (vn - 1.0).abs() > 1e-9 {
            return Err(SteeringError::ZeroVelocity);
        }
        for (what, value) in [("a_srp", a_srp), ("q", q)] {
            if !value.is_finite() || value < 0.0 {
                return Err(SteeringError::NonFinite { what, value });
            }
        }
        let l_hat = unit(lambda).ok_or(SteeringError::ZeroPrimer)?;
        let s_perp = reject(s_hat, v_hat);
        let e1 = unit(&s_perp)
            .or_else(|| unit(&reject(&l_hat, v_hat)))
            .unwrap_or_else(|| any_perpendicular(v_hat));
        let e2 = cross(v_hat, &e1);
        // |g'| ≤ 1e-15 of the largest acceleration, or the bracket below 1e-12 rad.
        let scale_j = a_srp + q * coeffs.c_d_face_on();
        let root_tol = RootTolerance::new(1e-15 * scale_j, 0.0, 100)
            .and_then(|t| t.with_x_abs(ZETA_TOL))
            .map_err(|_| SteeringError::NonFinite {
                what: "a_srp + q C_D(0)",
                value: scale_j,
            })?;
        Ok(FullProblem {
            s_hat: *s_hat,
            v_hat: *v_hat,
            l_hat,
            a_srp,
            q,
            coeffs,
            e1,
            e2,
            s_v: dot(s_hat, v_hat),
            s1: dot(s_hat, &e1),
            l_v: dot(&l_hat, v_hat),
            l1: dot(&l_hat, &e1),
            l2: dot(&l_hat, &e2),
            root_tol,
            scale_j,
        })
    }

    /// `J(n̂) = λ̂·(a_SRP + a_aero)` for any unit `n̂` (`−∞` outside the sunlit hemisphere).
    pub fn objective(&self, n_hat: &V3) -> f64 {
        let x = dot(n_hat, &self.s_hat);
        if x < 0.0 {
            return f64::NEG_INFINITY;
        }
        let y = dot(n_hat, &self.v_hat);
        let z = dot(n_hat, &self.l_hat);
        self.a_srp * x * x * z + self.aero(y, z)
    }

    #[inline]
    fn aero(&self, y: f64, z: f64) -> f64 {
        let c = &self.coeffs;
        let k = c.sigma_n * c.v_r + (2.0 - c.sigma_n - c.sigma_t) * y.abs();
        self.q * (-c.c_d(y) * self.l_v - 2.0 * k * y * (z - y * self.l_v))
    }

    /// The normal at flow angle `ζ` and circle angle `φ`.
    #[inline]
    fn normal(&self, zeta: f64, phi: f64) -> V3 {
        let (rho, y) = zeta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        let n = scale(y, &self.v_hat);
        std::array::from_fn(|k| n[k] + rho * (cp * self.e1[k] + sp * self.e2[k]))
    }

    /// `∇J` of the cubic `J(n) = A x² z − 2q[σ_T l_v |y| + (σ_N V_R + B|y|) y z]` (the
    /// plate forces with the `σ_N V_R y² l_v` and `B|y|³ l_v` terms cancelled) on the side
    /// `sign(y) = sy` of the edge-on kink, at any `n` (not projected on the sphere).
    #[inline]
    fn gradient(&self, n: &V3, sy: f64) -> V3 {
        let c = &self.coeffs;
        let b = 2.0 - c.sigma_n - c.sigma_t;
        let x = dot(n, &self.s_hat);
        let y = dot(n, &self.v_hat);
        let z = dot(n, &self.l_hat);
        let a = self.a_srp;
        let q2 = 2.0 * self.q;
        let gs = 2.0 * a * x * z;
        let gv = -q2 * (c.sigma_t * self.l_v * sy + (c.sigma_n * c.v_r + 2.0 * b * sy * y) * z);
        let gl = a * x * x - q2 * (c.sigma_n * c.v_r + b * sy * y) * y;
        std::array::from_fn(|k| gs * self.s_hat[k] + gv * self.v_hat[k] + gl * self.l_hat[k])
    }

    /// The slopes `(g'(ζ−), g'(ζ+))` of the circle maximum `g(ζ) = max_φ J` on the side
    /// `sign(cos ζ) = sy`, by the envelope theorem: `∂J/∂ζ` at the maximiser, plus
    /// `∂J/∂φ · dφ_b/dζ` when the maximiser is an arc end `φ_b(ζ)` on the hemisphere's
    /// edge (both slopes equal); on a flat circle the minimum and maximum of `∂J/∂ζ` over
    /// the arc (sampled). `None` where `g` is not differentiable in this way (a degenerate
    /// circle, a circle touching the edge).
    fn slope(&self, zeta: f64, m: &CircleMax, sy: f64) -> Option<(f64, f64)> {
        let (rho, y) = zeta.sin_cos();
        let d_zeta = |phi: f64| {
            let (sp, cp) = phi.sin_cos();
            let n = self.normal(zeta, phi);
            let g = self.gradient(&n, sy);
            let n_zeta: V3 = std::array::from_fn(|k| {
                -rho * self.v_hat[k] + y * (cp * self.e1[k] + sp * self.e2[k])
            });
            (dot(&g, &n_zeta), g, sp, cp)
        };
        let sign = match m.at {
            ArcPoint::Interior => {
                let d = d_zeta(m.phi).0;
                return d.is_finite().then_some((d, d));
            }
            ArcPoint::Fixed => return None,
            ArcPoint::Flat => {
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for j in 0..=N_PHI {
                    let d = d_zeta(m.lo + (m.hi - m.lo) * j as f64 / N_PHI as f64).0;
                    (lo, hi) = (lo.min(d), hi.max(d));
                }
                return (lo.is_finite() && hi.is_finite()).then_some((lo, hi));
            }
            ArcPoint::Lo => -1.0,
            ArcPoint::Hi => 1.0,
        };
        let (d, g, sp, cp) = d_zeta(m.phi);
        // φ_b = ±acos c, c = −cot ζ s_v/s₁, dc/dζ = s_v/(s₁ sin²ζ).
        let c = -(y * self.s_v) / (rho * self.s1);
        let root = (1.0 - c * c).sqrt();
        let dc = self.s_v / (self.s1 * rho * rho);
        let dphi_b = -sign * dc / root;
        let n_phi: V3 = std::array::from_fn(|k| rho * (-sp * self.e1[k] + cp * self.e2[k]));
        let total = d + dot(&g, &n_phi) * dphi_b;
        total.is_finite().then_some((total, total))
    }

    /// The best point on the circle `n̂·v̂ = cos ζ` within the sunlit hemisphere, or `None`
    /// when the circle is entirely in shadow.
    fn inner(&self, zeta: f64) -> Option<CircleMax> {
        let (rho, y) = zeta.sin_cos();
        let c = &self.coeffs;
        let k_lift = c.sigma_n * c.v_r + (2.0 - c.sigma_n - c.sigma_t) * y.abs();
        let kk = -2.0 * self.q * k_lift * y;
        let c0 = self.q * self.l_v * (2.0 * k_lift * y * y - c.c_d(y));
        let a = self.a_srp;
        let (xv, xc) = (y * self.s_v, rho * self.s1);
        let (zv, zc, zs) = (y * self.l_v, rho * self.l1, rho * self.l2);
        // h(φ) = z (A x² + kk) and its first two derivatives from (cos φ, sin φ).
        let h = |cp: f64, sp: f64| {
            let x = xv + xc * cp;
            let z = zv + zc * cp + zs * sp;
            z * (a * x * x + kk)
        };
        let dh1 = |cp: f64, sp: f64| {
            let x = xv + xc * cp;
            let z = zv + zc * cp + zs * sp;
            (-zc * sp + zs * cp) * (a * x * x + kk) - 2.0 * a * z * x * xc * sp
        };
        let dh = |cp: f64, sp: f64| {
            let x = xv + xc * cp;
            let z = zv + zc * cp + zs * sp;
            let x1 = -xc * sp;
            let x2 = -xc * cp;
            let z1 = -zc * sp + zs * cp;
            let z2 = -(zc * cp + zs * sp);
            let d1 = z1 * (a * x * x + kk) + 2.0 * a * z * x * x1;
            let d2 =
                z2 * (a * x * x + kk) + 4.0 * a * z1 * x * x1 + 2.0 * a * z * (x1 * x1 + x * x2);
            (d1, d2)
        };
        let point = |value: f64, phi: f64, at: ArcPoint| CircleMax {
            value: value + c0,
            phi,
            at,
            lo: phi,
            hi: phi,
        };
        if rho == 0.0 {
            return (xv >= 0.0).then(|| point(h(1.0, 0.0), 0.0, ArcPoint::Fixed));
        }
        // Feasible arc: x ≥ 0 ⇔ xc cos φ ≥ −xv.
        // (lo, hi) and (sin, cos) of hi; sin lo = −sin hi, cos lo = cos hi.
        let (lo, hi, bounded, s_hi, c_hi) = if xc.abs() <= 1e-300 {
            if xv < 0.0 {
                return None;
            }
            (-PI, PI, false, 0.0, -1.0)
        } else {
            let cb = -xv / xc;
            if cb >= 1.0 {
                // The circle touches the hemisphere at φ = 0 only (the outer search stays
                // within the touching circles, so cb > 1 is rounding).
                return Some(point(h(1.0, 0.0), 0.0, ArcPoint::Fixed));
            } else if cb <= -1.0 {
                (-PI, PI, false, 0.0, -1.0)
            } else {
                (-cb.acos(), cb.acos(), true, (1.0 - cb * cb).sqrt(), cb)
            }
        };
        let at = |value: f64, phi: f64, at: ArcPoint| CircleMax {
            value: value + c0,
            phi,
            at,
            lo,
            hi,
        };
        let end = |hi_end: bool| match (bounded, hi_end) {
            (false, _) => ArcPoint::Interior,
            (true, false) => ArcPoint::Lo,
            (true, true) => ArcPoint::Hi,
        };
        // Sample h and ∂h/∂φ at N_PHI + 1 angles by rotation (one sin_cos for the whole
        // arc); every + → − sign change of ∂h/∂φ brackets a maximum, polished by Newton
        // safeguarded with bisection. The arc ends are candidates too, so a maximum on
        // the hemisphere's edge is kept.
        let step = (hi - lo) / N_PHI as f64;
        let (sd, cd) = small_sin_cos(step);
        let (mut sp, mut cp) = (-s_hi, c_hi);
        let h_lo = h(cp, sp);
        let mut best = at(h_lo, lo, end(false));
        let mut h_min = h_lo;
        // At a bounded arc's end x = 0, so ∂h/∂φ = z' kk, which on the edge-on circle
        // (y → 0, kk → 0) is rounding with no meaningful sign. There h ≈ A z x², which
        // just inside the arc rises from the lo end and falls into the hi end iff z > 0:
        // that sign is used instead.
        let end_tiny = 1e-12 * self.scale_j;
        let z_at = |cp: f64, sp: f64| zv + zc * cp + zs * sp;
        let mut d_prev = dh1(cp, sp);
        if bounded && d_prev.abs() <= end_tiny {
            d_prev = end_tiny.copysign(z_at(cp, sp));
        }
        for k in 1..=N_PHI {
            let (c_prev, s_prev) = (cp, sp);
            (cp, sp) = (cp * cd - sp * sd, sp * cd + cp * sd);
            let p_hi = if k == N_PHI { hi } else { lo + step * k as f64 };
            if k == N_PHI {
                (sp, cp) = (s_hi, c_hi);
            }
            let v = h(cp, sp);
            h_min = h_min.min(v);
            if v + c0 > best.value {
                best = at(
                    v,
                    p_hi,
                    if k == N_PHI {
                        end(true)
                    } else {
                        ArcPoint::Interior
                    },
                );
            }
            let mut d_here = dh1(cp, sp);
            if bounded && k == N_PHI && d_here.abs() <= end_tiny {
                d_here = -end_tiny.copysign(z_at(cp, sp));
            }
            if d_prev > 0.0 && d_here <= 0.0 {
                // Newton on the offset δ from the bracket's left sample, whose (cos, sin)
                // rotate by a series sin/cos of δ (|δ| ≤ step ≤ 15°), so no libm call.
                let at_offset = |d: f64| {
                    let (sd, cd) = small_sin_cos(d);
                    (c_prev * cd - s_prev * sd, s_prev * cd + c_prev * sd)
                };
                let (mut a_lo, mut a_hi) = (0.0, step);
                // Start from the secant root of ∂h/∂φ on the bracket.
                let mut d = step * d_prev / (d_prev - d_here);
                for _ in 0..50 {
                    let (c, s) = at_offset(d);
                    let (d1, d2) = dh(c, s);
                    if d1 > 0.0 {
                        a_lo = d;
                    } else {
                        a_hi = d;
                    }
                    let mut nd = if d2 < 0.0 { d - d1 / d2 } else { f64::NAN };
                    if !(nd > a_lo && nd < a_hi) {
                        nd = 0.5 * (a_lo + a_hi);
                    }
                    // Quadratic convergence: after a step below 1e-10 rad the error is
                    // at rounding level (the old absolute 1e-14 test on φ was rarely met
                    // and cost ~25 iterations per bracket).
                    let done = (nd - d).abs() < 1e-10 || (a_hi - a_lo) < 1e-13;
                    d = nd;
                    if done {
                        break;
                    }
                }
                let (c, s) = at_offset(d);
                let v = h(c, s);
                if v + c0 > best.value {
                    best = at(v, p_hi - step + d, ArcPoint::Interior);
                }
            }
            d_prev = d_here;
        }
        if best.value - c0 - h_min <= 1e-13 * self.scale_j {
            best.at = ArcPoint::Flat;
        }
        Some(best)
    }

    /// Solve; every local maximum of the outer search is pushed to `sink` if given.
    fn solve_into(&self, mut sink: Option<&mut Vec<LocalOptimum>>) -> FullOptimum {
        let mut inner_solves = 0usize;
        let mut fallbacks = 0usize;
        let none = CircleMax {
            value: f64::NEG_INFINITY,
            phi: 0.0,
            at: ArcPoint::Fixed,
            lo: 0.0,
            hi: 0.0,
        };
        let mut g = |zeta: f64| {
            inner_solves += 1;
            self.inner(zeta).unwrap_or(none)
        };
        // Circles meeting the sunlit hemisphere: ζ within π/2 of the angle ζ_s between v̂
        // and ŝ. Sample each side of the edge-on kink ζ = π/2 uniformly.
        let zeta_s = self.s1.atan2(self.s_v);
        let (z_lo, z_hi) = ((zeta_s - FRAC_PI_2).max(0.0), (zeta_s + FRAC_PI_2).min(PI));
        let half = N_ZETA / 2;
        let grid = |k: usize| {
            if k <= half {
                z_lo + (FRAC_PI_2 - z_lo) * k as f64 / half as f64
            } else {
                FRAC_PI_2 + (z_hi - FRAC_PI_2) * (k - half) as f64 / half as f64
            }
        };
        let mut vals = [none; N_ZETA + 1];
        for (k, v) in vals.iter_mut().enumerate() {
            *v = g(grid(k));
        }
        let mut best = LocalOptimum {
            n_hat: self.s_hat,
            value: f64::NEG_INFINITY,
        };
        let mut count = 0;
        for k in 0..=N_ZETA {
            let left = if k > 0 {
                vals[k - 1].value
            } else {
                f64::NEG_INFINITY
            };
            let right = if k < N_ZETA {
                vals[k + 1].value
            } else {
                f64::NEG_INFINITY
            };
            let here = vals[k].value;
            if !here.is_finite() || here < left || here < right {
                continue;
            }
            // A flat run (ties) is polished once, at its first point.
            if k > 0 && here == left {
                continue;
            }
            let zk = grid(k);
            let (mut zb, mut vb) = (zk, vals[k]);
            // Each neighbouring interval holds a maximum iff g' goes + → − across it; the
            // root of g' is found by Illinois on the bracket. Where a slope is undefined or
            // the signs do not bracket, Brent's search on the values decides instead.
            for (j, towards_right) in [(k.wrapping_sub(1), false), (k + 1, true)] {
                if j > N_ZETA {
                    continue;
                }
                let zj = grid(j);
                let (a, b) = if towards_right { (zk, zj) } else { (zj, zk) };
                if b <= a {
                    continue;
                }
                let sy = if 0.5 * (a + b) < FRAC_PI_2 { 1.0 } else { -1.0 };
                let (ma, mb) = if towards_right {
                    (vals[k], vals[j])
                } else {
                    (vals[j], vals[k])
                };
                // g'(a+) and g'(b−).
                let slopes = self
                    .slope(a, &ma, sy)
                    .map(|d| d.1)
                    .zip(self.slope(b, &mb, sy).map(|d| d.0))
                    .filter(|_| ma.value.is_finite() && mb.value.is_finite());
                let found = match slopes {
                    // No ascent from the grid point into this interval: nothing inside.
                    Some((da, db))
                        if (towards_right && da <= 0.0) || (!towards_right && db >= 0.0) =>
                    {
                        None
                    }
                    Some((da, db)) if da > 0.0 && db < 0.0 => {
                        let mut last = ma;
                        let mut dg = |z: f64| -> Result<f64, SteeringError> {
                            let m = g(z);
                            last = m;
                            Ok(self
                                .slope(z, &m, sy)
                                .map_or(f64::NAN, |d| 0.5 * (d.0 + d.1)))
                        };
                        match illinois_from(&mut dg, (a, da), (b, db), &self.root_tol) {
                            Ok(r) if r.x.is_finite() && r.f.is_finite() => Some((r.x, last)),
                            _ => None,
                        }
                        .or_else(|| {
                            fallbacks += 1;
                            Some(brent_max(&mut g, a, b, ZETA_TOL))
                        })
                    }
                    _ => {
                        fallbacks += 1;
                        Some(brent_max(&mut g, a, b, ZETA_TOL))
                    }
                };
                if let Some((z, v)) = found {
                    if v.value > vb.value {
                        (zb, vb) = (z, v);
                    }
                }
            }
            count += 1;
            let cand = LocalOptimum {
                n_hat: self.normal(zb, vb.phi),
                value: vb.value,
            };
            if let Some(s) = sink.as_deref_mut() {
                s.push(cand);
            }
            if cand.value > best.value {
                best = cand;
            }
        }
        FullOptimum {
            best,
            local_maxima: count,
            inner_solves,
            fallbacks,
        }
    }

    /// The best normal (see the module docs for the method).
    pub fn solve(&self) -> FullOptimum {
        self.solve_into(None)
    }

    /// All polished local maxima, best first.
    pub fn local_optima(&self) -> Vec<LocalOptimum> {
        let mut v = Vec::new();
        self.solve_into(Some(&mut v));
        v.sort_by(|a, b| b.value.total_cmp(&a.value));
        v
    }
}

/// `(sin d, cos d)` by their Taylor series to `d¹⁵`, exact to rounding for `|d| ≤ 0.3`
/// (the next terms are below 1e-22); libm's `sin_cos` beyond.
#[inline]
fn small_sin_cos(d: f64) -> (f64, f64) {
    if d.abs() > 0.3 {
        return d.sin_cos();
    }
    // 1/((2k)(2k+1)) and 1/((2k−1)(2k)), k = 7 … 1.
    const S: [f64; 7] = [
        1.0 / 210.0,
        1.0 / 156.0,
        1.0 / 110.0,
        1.0 / 72.0,
        1.0 / 42.0,
        1.0 / 20.0,
        1.0 / 6.0,
    ];
    const C: [f64; 7] = [
        1.0 / 182.0,
        1.0 / 132.0,
        1.0 / 90.0,
        1.0 / 56.0,
        1.0 / 30.0,
        1.0 / 12.0,
        1.0 / 2.0,
    ];
    let x2 = d * d;
    let (mut s, mut c) = (1.0, 1.0);
    for k in 0..7 {
        s = 1.0 - x2 * S[k] * s;
        c = 1.0 - x2 * C[k] * c;
    }
    (d * s, c)
}

/// Brent's method (golden section with parabolic steps) maximising `f(x).0` on `[a, b]`;
/// returns the best abscissa and value seen (ends included).
fn brent_max<F: FnMut(f64) -> CircleMax>(
    f: &mut F,
    mut a: f64,
    mut b: f64,
    tol: f64,
) -> (f64, CircleMax) {
    const CG: f64 = 0.381_966_011_250_105_1;
    let (a0, b0) = (a, b);
    let fa = f(a);
    let fb = f(b);
    let mut x = a + CG * (b - a);
    let mut fx = f(x);
    let (mut w, mut v) = (x, x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    let neg = |p: CircleMax| -p.value;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let tol1 = tol + 1e-15 * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (neg(fx) - neg(fv));
            let q0 = (x - v) * (neg(fx) - neg(fw));
            let mut p = (x - v) * q0 - (x - w) * r;
            let mut q = 2.0 * (q0 - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let etemp = e;
            e = d;
            if p.abs() < (0.5 * q * etemp).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(m - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= m { a - x } else { b - x };
            d = CG * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = f(u);
        if fu.value >= fx.value {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv) = (w, fw);
            (w, fw) = (x, fx);
            (x, fx) = (u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu.value >= fw.value || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu.value >= fv.value || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    let mut best = (x, fx);
    for (p, fp) in [(a0, fa), (b0, fb)] {
        if fp.value > best.1.value {
            best = (p, fp);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Rng(u64);
    impl Rng {
        fn uniform(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn unit(&mut self) -> V3 {
            let z = 2.0 * self.uniform() - 1.0;
            let phi = std::f64::consts::TAU * self.uniform();
            let s = (1.0 - z * z).sqrt();
            [s * phi.cos(), s * phi.sin(), z]
        }
    }

    /// The envelope slope `g'(ζ)` (interior and arc-end maximisers) against central
    /// differences of the circle maximum `g`.
    #[test]
    fn fd_circle_maximum_slope() {
        let fm = FreeMolecular::SEED000;
        let mut rng = Rng(99);
        let (mut checked, mut ends) = (0, 0);
        for _ in 0..400 {
            let (s, v, l) = (rng.unit(), rng.unit(), rng.unit());
            let ratio = 10f64.powf(3.0 * rng.uniform() - 1.5);
            let p = FullProblem::new(&s, &v, &l, ratio * fm.c_d_face_on(), 1.0, fm).unwrap();
            let zeta = PI * rng.uniform();
            if (zeta - FRAC_PI_2).abs() < 1e-3 {
                continue;
            }
            let Some(m) = p.inner(zeta) else { continue };
            let sy = if zeta < FRAC_PI_2 { 1.0 } else { -1.0 };
            if m.at == ArcPoint::Flat {
                continue;
            }
            let Some((d, d_right)) = p.slope(zeta, &m, sy) else {
                continue;
            };
            assert_eq!(d, d_right);
            let h = 1e-6;
            let (Some(gp), Some(gm)) = (p.inner(zeta + h), p.inner(zeta - h)) else {
                continue;
            };
            if gp.at != m.at || gm.at != m.at {
                continue; // the maximiser switches branch within ±h
            }
            let fd = (gp.value - gm.value) / (2.0 * h);
            let scale = 1.0 + ratio;
            assert!(
                (fd - d).abs() < 1e-6 * scale,
                "zeta {zeta} at {:?}: slope {d} vs fd {fd}",
                m.at
            );
            checked += 1;
            if m.at != ArcPoint::Interior {
                ends += 1;
            }
        }
        assert!(
            checked > 200 && ends > 10,
            "{checked} checked, {ends} arc ends"
        );
    }
}
