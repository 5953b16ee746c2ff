//! Baseline for `benches/steering.rs`: the full-dynamics optimum as it was before the
//! slope-root outer search (nested 1-D searches: 24-sample circles polished by Newton to
//! an absolute 1e-14 rad, the outer ζ polished by Brent's search on the values to
//! 1e-11 rad), kept only so one bench run times old and new side by side.
#![allow(dead_code)]

use std::f64::consts::{FRAC_PI_2, PI};

use smartdust::force::plate::FreeMolecular;

use super::v3::{any_perpendicular, cross, dot, norm, reject, scale, unit, V3};
use smartdust::steering::SteeringError;

const N_PHI: usize = 24;
const N_ZETA: usize = 36; // ≤ 5° steps; ζ = π/2 is grid point 18.
const ZETA_TOL: f64 = 1e-11;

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

    /// Best `(J, φ)` on the circle `n̂·v̂ = cos ζ` within the sunlit hemisphere, or `None`
    /// when the circle is entirely in shadow.
    fn inner(&self, zeta: f64) -> Option<(f64, f64)> {
        let (rho, y) = zeta.sin_cos();
        let c = &self.coeffs;
        let k_lift = c.sigma_n * c.v_r + (2.0 - c.sigma_n - c.sigma_t) * y.abs();
        let kk = -2.0 * self.q * k_lift * y;
        let c0 = self.q * self.l_v * (2.0 * k_lift * y * y - c.c_d(y));
        let a = self.a_srp;
        let (xv, xc) = (y * self.s_v, rho * self.s1);
        let (zv, zc, zs) = (y * self.l_v, rho * self.l1, rho * self.l2);
        let h = |p: f64| {
            let (sp, cp) = p.sin_cos();
            let x = xv + xc * cp;
            let z = zv + zc * cp + zs * sp;
            z * (a * x * x + kk)
        };
        let dh = |p: f64| {
            let (sp, cp) = p.sin_cos();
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
        // Feasible arc: x ≥ 0 ⇔ xc cos φ ≥ −xv.
        let (lo, hi) = if xc.abs() <= 1e-300 {
            if xv < 0.0 {
                return None;
            }
            (-PI, PI)
        } else {
            let c = -xv / xc;
            if c >= 1.0 {
                // The circle touches the hemisphere at φ = 0 only (the outer search stays
                // within the touching circles, so c > 1 is rounding).
                return Some((h(0.0) + c0, 0.0));
            } else if c <= -1.0 {
                (-PI, PI)
            } else {
                let b = c.acos();
                (-b, b)
            }
        };
        let mut best = (f64::NEG_INFINITY, 0.0);
        let consider = |p: f64, best: &mut (f64, f64)| {
            let v = h(p);
            if v > best.0 {
                *best = (v, p);
            }
        };
        consider(hi, &mut best);
        if rho == 0.0 {
            consider(0.0, &mut best);
            return Some((best.0 + c0, best.1));
        }
        // Sample ∂h/∂φ on N_PHI intervals; every + → − sign change brackets a maximum,
        // polished by Newton safeguarded with bisection. Samples and arc ends are also
        // candidates, so a maximum at the hemisphere's edge is kept.
        let step = (hi - lo) / N_PHI as f64;
        let mut d_prev = dh(lo).0;
        consider(lo, &mut best);
        for k in 1..=N_PHI {
            let (mut a_lo, mut a_hi) = (lo + step * (k - 1) as f64, lo + step * k as f64);
            let d_here = dh(a_hi).0;
            consider(a_hi, &mut best);
            if d_prev > 0.0 && d_here <= 0.0 {
                let mut p = 0.5 * (a_lo + a_hi);
                for _ in 0..60 {
                    let (d1, d2) = dh(p);
                    if d1 > 0.0 {
                        a_lo = p;
                    } else {
                        a_hi = p;
                    }
                    let mut np = if d2 < 0.0 { p - d1 / d2 } else { f64::NAN };
                    if !(np > a_lo && np < a_hi) {
                        np = 0.5 * (a_lo + a_hi);
                    }
                    let done = (np - p).abs() < 1e-14 || (a_hi - a_lo) < 1e-14;
                    p = np;
                    if done {
                        break;
                    }
                }
                consider(p, &mut best);
            }
            d_prev = d_here;
        }
        Some((best.0 + c0, best.1))
    }

    /// Solve; every local maximum of the outer search is pushed to `sink` if given.
    fn solve_into(&self, mut sink: Option<&mut Vec<LocalOptimum>>) -> FullOptimum {
        let mut inner_solves = 0usize;
        let mut g = |zeta: f64| {
            inner_solves += 1;
            self.inner(zeta).unwrap_or((f64::NEG_INFINITY, 0.0))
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
        let mut vals = [(0.0, 0.0); N_ZETA + 1];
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
                vals[k - 1].0
            } else {
                f64::NEG_INFINITY
            };
            let right = if k < N_ZETA {
                vals[k + 1].0
            } else {
                f64::NEG_INFINITY
            };
            let here = vals[k].0;
            if !here.is_finite() || here < left || here < right {
                continue;
            }
            // A flat run (ties) is polished once, at its first point.
            if k > 0 && here == left {
                continue;
            }
            let zk = grid(k);
            let (mut zb, mut vb) = (zk, vals[k]);
            let left_z = if k > 0 { grid(k - 1) } else { zk };
            let right_z = if k < N_ZETA { grid(k + 1) } else { zk };
            for (a, b) in [(left_z, zk), (zk, right_z)] {
                if b <= a {
                    continue;
                }
                let (z, v) = brent_max(&mut g, a, b, ZETA_TOL);
                if v.0 > vb.0 {
                    (zb, vb) = (z, v);
                }
            }
            count += 1;
            let cand = LocalOptimum {
                n_hat: self.normal(zb, vb.1),
                value: vb.0,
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

/// Brent's method (golden section with parabolic steps) maximising `f(x).0` on `[a, b]`;
/// returns the best abscissa and value seen (ends included).
fn brent_max<F: FnMut(f64) -> (f64, f64)>(
    f: &mut F,
    mut a: f64,
    mut b: f64,
    tol: f64,
) -> (f64, (f64, f64)) {
    const CG: f64 = 0.381_966_011_250_105_1;
    let (a0, b0) = (a, b);
    let fa = f(a);
    let fb = f(b);
    let mut x = a + CG * (b - a);
    let mut fx = f(x);
    let (mut w, mut v) = (x, x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    let neg = |p: (f64, f64)| -p.0;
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
        if fu.0 >= fx.0 {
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
            if fu.0 >= fw.0 || w == x {
                (v, fv) = (w, fw);
                (w, fw) = (u, fu);
            } else if fu.0 >= fv.0 || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    let mut best = (x, fx);
    for (p, fp) in [(a0, fa), (b0, fb)] {
        if fp.0 > best.1 .0 {
            best = (p, fp);
        }
    }
    best
}
