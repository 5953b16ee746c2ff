//! The MEOE geometry and rates of the minimum-time OCP, generic over [`num_dual::DualNum`]
//! so that the perturbation's dependence on the state is differentiated by machine.
//!
//! Same formulas as [`crate::model::meoe`] (the corrected rates of spec/EARTH_ORBIT.md,
//! Betts eq 6.34 for the frame); the generated [`super::generated`] functions are checked
//! against these by num-dual in `tests/mintime/`.

use num_dual::DualNum;

/// A 3-vector of (dual) numbers.
pub type V3d<D> = [D; 3];

#[inline]
pub fn dot<D: DualNum<f64> + Copy>(a: &V3d<D>, b: &V3d<D>) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub fn norm<D: DualNum<f64> + Copy>(a: &V3d<D>) -> D {
    dot(a, a).sqrt()
}

#[inline]
pub fn sub<D: DualNum<f64> + Copy>(a: &V3d<D>, b: &V3d<D>) -> V3d<D> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
pub fn cross<D: DualNum<f64> + Copy>(a: &V3d<D>, b: &V3d<D>) -> V3d<D> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Constant (f64) vector lifted to dual numbers.
#[inline]
pub fn lift<D: DualNum<f64> + Copy>(a: &[f64; 3]) -> V3d<D> {
    [D::from(a[0]), D::from(a[1]), D::from(a[2])]
}

/// Position (km, inertial) and the RTN basis `[r̂, ŝ, ŵ]` at `y = [p, f, g, h, k, …]` and
/// true longitude `l`: with the equinoctial frame `f̂, ĝ, ŵ` (Betts eq 6.34),
/// `r̂ = cos L f̂ + sin L ĝ`, `ŝ = −sin L f̂ + cos L ĝ`, `r = p/w`.
pub fn position_and_rtn<D: DualNum<f64> + Copy>(y: &[D], l: D) -> (V3d<D>, [V3d<D>; 3]) {
    let (p, f, g, h, k) = (y[0], y[1], y[2], y[3], y[4]);
    let one = D::one();
    let two = D::from(2.0);
    let s2 = one + h * h + k * k;
    let a2 = h * h - k * k;
    let fh = [(one + a2) / s2, two * h * k / s2, -two * k / s2];
    let gh = [two * h * k / s2, (one - a2) / s2, two * h / s2];
    let wh = [two * k / s2, -two * h / s2, (one - h * h - k * k) / s2];
    let (sl, cl) = (l.sin(), l.cos());
    let w = one + f * cl + g * sl;
    let r = p / w;
    let rh = [
        fh[0] * cl + gh[0] * sl,
        fh[1] * cl + gh[1] * sl,
        fh[2] * cl + gh[2] * sl,
    ];
    let sh = [
        gh[0] * cl - fh[0] * sl,
        gh[1] * cl - fh[1] * sl,
        gh[2] * cl - fh[2] * sl,
    ];
    ([rh[0] * r, rh[1] * r, rh[2] * r], [rh, sh, wh])
}

/// RTN components `Cᵀ a` of an inertial vector.
#[inline]
pub fn to_rtn<D: DualNum<f64> + Copy>(basis: &[V3d<D>; 3], a: &V3d<D>) -> V3d<D> {
    [dot(&basis[0], a), dot(&basis[1], a), dot(&basis[2], a)]
}

/// Inertial vector from RTN components.
#[inline]
pub fn from_rtn<D: DualNum<f64> + Copy>(basis: &[V3d<D>; 3], c: &V3d<D>) -> V3d<D> {
    let mut out = [D::zero(); 3];
    for (j, o) in out.iter_mut().enumerate() {
        *o = basis[0][j] * c[0] + basis[1][j] * c[1] + basis[2][j] * c[2];
    }
    out
}

/// `L̇` (rad/s) for the RTN perturbation `d` (spec/EARTH_ORBIT.md, "State forms").
#[inline]
pub fn l_dot<D: DualNum<f64> + Copy>(y: &[D], l: D, d: &V3d<D>, mu: f64) -> D {
    let (p, f, g, h, k) = (y[0], y[1], y[2], y[3], y[4]);
    let (sl, cl) = (l.sin(), l.cos());
    let w = D::one() + f * cl + g * sl;
    let q = (p / mu).sqrt();
    let wp = w / p;
    (p * mu).sqrt() * wp * wp + q * (h * sl - k * cl) * d[2] / w
}

/// `d[p, f, g, h, k, t]/dL` (001 eqs 21–22 with the corrected rates): the time rates
/// divided by `L̇`, and `dt/dL = 1/L̇`.
pub fn rates_longitude<D: DualNum<f64> + Copy>(y: &[D], l: D, d: &V3d<D>, mu: f64) -> [D; 6] {
    let (p, f, g, h, k) = (y[0], y[1], y[2], y[3], y[4]);
    let [dr, dt, dn] = *d;
    let one = D::one();
    let (sl, cl) = (l.sin(), l.cos());
    let w = one + f * cl + g * sl;
    let s2 = one + h * h + k * k;
    let q = (p / mu).sqrt();
    let hk = h * sl - k * cl;
    let inv = l_dot(y, l, d, mu).recip();
    [
        p * D::from(2.0) / w * q * dt * inv,
        q * (dr * sl + ((w + one) * cl + f) * dt / w - hk * g * dn / w) * inv,
        q * (-dr * cl + ((w + one) * sl + g) * dt / w + hk * f * dn / w) * inv,
        q * s2 * dn * cl / (w * D::from(2.0)) * inv,
        q * s2 * dn * sl / (w * D::from(2.0)) * inv,
        inv,
    ]
}
